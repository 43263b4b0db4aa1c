//! The expression IR: an arena of hash-consed nodes, children before parents (like egg's
//! `RecExpr`). Every law, bound and model of a spec lives in one [`Graph`]; evaluation
//! ([`crate::ir::eval`]), differentiation ([`crate::ir::diff`]), emission ([`crate::emit::rust`]) and the
//! verifier all read the same nodes, so what is proved is what is emitted.
//!
//! The constructors simplify as they build (constant folding, neutral elements, canonical order
//! of commutative operands), so equal subexpressions share one node and are computed once in the
//! emitted code.

pub mod diff;
pub mod eval;
pub mod exact;
pub mod print;

use std::collections::HashMap;

use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

/// Sums and products of more operands than this are built as balanced trees, so that a sum of
/// thousands of terms nests log₂ n deep in the IR and in the emitted code, not n deep; shorter
/// ones keep their left-to-right grouping.
pub const BALANCE_ABOVE: usize = 16;

/// Index of a node in a [`Graph`]; a node's children always have smaller ids.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

/// A leaf that is not a constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Var {
    /// A measured signal x_i, by declaration order.
    Signal(u16),
    /// The error variable e.
    Error,
    /// An unknown parameter θ_j, by declaration order.
    Param(u16),
    /// An estimate (θ̂, α̂, …), by its index in the law.
    Estimate(u16),
    /// The adaptation gain γ of an estimate, by the estimate's index.
    Gain(u16),
    /// The boundary-layer width ε of the smooth law, eq. (14).
    Eps,
    /// A state of the spec's plant block, by declaration order.
    State(u16),
    /// The plant's input u.
    Input,
    /// Time t, in the plant block.
    Time,
    /// A robot law's run-time tuning value of joint i (Λ_i, K_D,i or ε_i), read from the
    /// controller's fields; the law [`crate::robot::law::derive`]s for the provers folds them.
    Knob(Knob, u16),
}

/// The robot law's design values the controller keeps as fields, one per joint ([`Var::Knob`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Knob {
    /// Λ of s = q̃' + Λq̃ (eq. 66).
    Lambda,
    /// K_D of the torque's −K_D s.
    Kd,
    /// The boundary-layer width ε (eqs. 78–79, 84).
    Eps,
}

impl Knob {
    /// All three, in the order of [`crate::ir::eval::Env::knobs`].
    pub const ALL: [Knob; 3] = [Knob::Lambda, Knob::Kd, Knob::Eps];

    /// The field the emitted code keeps it in (`lambda`, `kd`, `eps`), an array over the joints.
    pub fn field(self) -> &'static str {
        match self {
            Knob::Lambda => "lambda",
            Knob::Kd => "kd",
            Knob::Eps => "eps",
        }
    }
}

/// Functions of one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Fun {
    /// e^x.
    Exp,
    /// Natural logarithm.
    Ln,
    /// Square root.
    Sqrt,
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Hyperbolic tangent.
    Tanh,
    /// |x|.
    Abs,
    /// sgn(x), with sgn(0) = 0.
    Sgn,
    /// sat(x) = clamp(x, −1, 1), eq. (14) with the division by ε done by the caller.
    Sat,
}

impl Fun {
    /// The name used in specs and in readable output.
    pub fn name(self) -> &'static str {
        match self {
            Fun::Exp => "exp",
            Fun::Ln => "ln",
            Fun::Sqrt => "sqrt",
            Fun::Sin => "sin",
            Fun::Cos => "cos",
            Fun::Tanh => "tanh",
            Fun::Abs => "abs",
            Fun::Sgn => "sgn",
            Fun::Sat => "sat",
        }
    }

    /// The function for a spec name; `sat` is internal to the laws and not offered.
    pub fn from_name(name: &str) -> Option<Fun> {
        Some(match name {
            "exp" => Fun::Exp,
            "ln" => Fun::Ln,
            "sqrt" => Fun::Sqrt,
            "sin" => Fun::Sin,
            "cos" => Fun::Cos,
            "tanh" => Fun::Tanh,
            "abs" => Fun::Abs,
            "sgn" => Fun::Sgn,
            _ => return None,
        })
    }

    /// The function applied to a number (f64 semantics, sgn(0) = 0).
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Fun::Exp => x.exp(),
            Fun::Ln => x.ln(),
            Fun::Sqrt => x.sqrt(),
            Fun::Sin => x.sin(),
            Fun::Cos => x.cos(),
            Fun::Tanh => x.tanh(),
            Fun::Abs => x.abs(),
            Fun::Sgn => sgn(x),
            Fun::Sat => x.clamp(-1.0, 1.0),
        }
    }
}

/// sgn with sgn(0) = 0 (NaN stays NaN), as in the paper.
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x
    }
}

/// A constant of the spec: the exact rational of its decimal text and of every fold of such
/// constants by + − × ÷, integer powers, abs, sgn, sat, min and max; otherwise (π, and folds
/// involving it) only a value and a rigorous enclosure. Claims reason with `exact`, or with
/// `lo ≤ c ≤ hi` where there is none; `value` (nearest f64) is for evaluation and emission.
#[derive(Clone, Debug, PartialEq)]
pub struct Constant {
    /// The exact value, where the constant has one.
    pub exact: Option<BigRational>,
    /// The f64 nearest to it (NaN for the stand-in of an expression already reported wrong).
    pub value: f64,
    /// A rigorous lower end: lo ≤ the constant.
    pub lo: f64,
    /// A rigorous upper end: the constant ≤ hi.
    pub hi: f64,
    /// For a constant without an exact rational, its exact value as a + b·π where it is one
    /// (π, 2π, π/2, 1 + π): z3 names π once, so `a in [0, pi]` and a bound `2 * pi * x`
    /// speak of the same π, where two separate enclosures could not be compared.
    pub pi: Option<PiMultiple>,
}

/// a + b·π with rational a and b.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct PiMultiple {
    /// The rational part a.
    pub a: BigRational,
    /// The coefficient b of π.
    pub b: BigRational,
}

impl PiMultiple {
    /// The form of a constant: its exact rational as a + 0·π, or its π-multiple.
    fn of(c: &Constant) -> Option<PiMultiple> {
        match (&c.exact, &c.pi) {
            (Some(q), _) => Some(PiMultiple {
                a: q.clone(),
                b: BigRational::zero(),
            }),
            (None, pi) => pi.clone(),
        }
    }

    fn add(x: &PiMultiple, y: &PiMultiple) -> Option<PiMultiple> {
        Some(PiMultiple {
            a: &x.a + &y.a,
            b: &x.b + &y.b,
        })
    }

    /// (a + b·π)(c + d·π), when b·d = 0 (π² is not a π-multiple).
    fn mul(x: &PiMultiple, y: &PiMultiple) -> Option<PiMultiple> {
        (x.b.is_zero() || y.b.is_zero()).then(|| PiMultiple {
            a: &x.a * &y.a,
            b: &x.a * &y.b + &x.b * &y.a,
        })
    }

    /// (a + b·π)/c for a rational c ≠ 0.
    fn div(x: &PiMultiple, y: &PiMultiple) -> Option<PiMultiple> {
        (y.b.is_zero() && !y.a.is_zero()).then(|| PiMultiple {
            a: &x.a / &y.a,
            b: &x.b / &y.a,
        })
    }

    /// Whether both parts stay within [`exact::MAX_BITS`].
    fn small(&self) -> bool {
        exact::bits(&self.a) <= exact::MAX_BITS && exact::bits(&self.b) <= exact::MAX_BITS
    }
}

/// How constants are interned: by exact value, or by value, enclosure and π-multiple.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum ConstKey {
    Exact(BigRational),
    Inexact(u64, u64, u64, Option<PiMultiple>),
}

/// One node of the arena.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant: an index into the graph's [`Constant`] table.
    Const(u32),
    /// A variable.
    Var(Var),
    /// a + b.
    Add(Id, Id),
    /// a · b.
    Mul(Id, Id),
    /// a / b.
    Div(Id, Id),
    /// −a.
    Neg(Id),
    /// aⁿ for an integer n ∉ {0, 1}.
    Powi(Id, i32),
    /// f(a).
    Call(Fun, Id),
    /// min(a, b).
    Min(Id, Id),
    /// max(a, b).
    Max(Id, Id),
    /// `if c ≤ 0 { a } else { b }` (a NaN c takes b): a piecewise expression whose branches are
    /// evaluated only where they are taken (in emitted code), so the common branch of c(s) of
    /// eq. (79) costs no square root.
    Select(Id, Id, Id),
}

impl Node {
    /// The node's children, in order.
    pub fn children(&self) -> impl Iterator<Item = Id> {
        let (a, b, c) = match *self {
            Node::Const(_) | Node::Var(_) => (None, None, None),
            Node::Neg(a) | Node::Powi(a, _) | Node::Call(_, a) => (Some(a), None, None),
            Node::Add(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Min(a, b)
            | Node::Max(a, b) => (Some(a), Some(b), None),
            Node::Select(c, a, b) => (Some(c), Some(a), Some(b)),
        };
        a.into_iter().chain(b).chain(c)
    }
}

/// The arena. Nodes are unique: building the same node twice returns the same [`Id`].
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    memo: HashMap<Node, Id>,
    consts: Vec<Constant>,
    const_memo: HashMap<ConstKey, u32>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.0 as usize]
    }

    /// All nodes, children before parents.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The constant behind a node, if it is a constant.
    pub fn constant_of(&self, id: Id) -> Option<&Constant> {
        match self.node(id) {
            Node::Const(k) => Some(&self.consts[k as usize]),
            _ => None,
        }
    }

    /// The constant with index `k` of a [`Node::Const`].
    pub fn constant_at(&self, k: u32) -> &Constant {
        &self.consts[k as usize]
    }

    /// The f64 value of a node, if it is a constant (the nearest f64 to its exact value): for
    /// evaluation and emission only. A decision on a constant (zero, sign, integer, equality)
    /// reads its exact value ([`Graph::exact`], [`Graph::is_zero`], [`Graph::is_int`]).
    pub fn as_const(&self, id: Id) -> Option<f64> {
        self.constant_of(id).map(|c| c.value)
    }

    /// The exact value of a node, if it is a constant that has one.
    pub fn exact(&self, id: Id) -> Option<&BigRational> {
        self.constant_of(id).and_then(|c| c.exact.as_ref())
    }

    /// Whether the node is a constant (of any value: no f64 is looked at).
    pub fn is_const(&self, id: Id) -> bool {
        self.constant_of(id).is_some()
    }

    /// Whether the node is exactly the constant 0, decided on its exact rational: 10⁻⁴⁰⁰ is
    /// not 0 though its nearest f64 is. A constant without an exact value (π − 3.14159…) is
    /// never called 0: that is the conservative answer, since its rigorous enclosure only
    /// bounds it.
    pub fn is_zero(&self, id: Id) -> bool {
        self.is_int(id, 0)
    }

    /// Whether the node is a constant that is certainly < 0: exactly, or by its rigorous upper
    /// end where it has no exact value.
    pub fn is_negative(&self, id: Id) -> bool {
        self.constant_of(id).is_some_and(|c| match &c.exact {
            Some(q) => q.is_negative(),
            None => c.hi < 0.0,
        })
    }

    /// Whether the node is the exact constant k.
    pub fn is_int(&self, id: Id, k: i64) -> bool {
        self.exact(id)
            .is_some_and(|q| *q == BigRational::from_integer(k.into()))
    }

    /// Whether either operand is the stand-in of an expression already reported wrong (a NaN
    /// constant): such a node is kept whole, so the parameters around it still count as used.
    fn poisoned(&self, a: Id, b: Id) -> bool {
        [a, b].into_iter().any(|x| self.is_poison(x))
    }

    /// Whether the node is the stand-in of an expression already reported wrong: the inexact
    /// constant whose value is NaN (a marker, not a number decided in f64).
    pub fn is_poison(&self, id: Id) -> bool {
        self.constant_of(id)
            .is_some_and(|c| c.exact.is_none() && c.value.is_nan())
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("expression graph exceeds u32 nodes"));
        self.nodes.push(node);
        self.memo.insert(node, id);
        id
    }

    fn intern_constant(&mut self, key: ConstKey, c: Constant) -> Id {
        let k = match self.const_memo.get(&key) {
            Some(&k) => k,
            None => {
                let k = u32::try_from(self.consts.len()).expect("more than u32 constants");
                self.consts.push(c);
                self.const_memo.insert(key, k);
                k
            }
        };
        self.intern(Node::Const(k))
    }

    /// An exact constant.
    pub fn rational(&mut self, q: BigRational) -> Id {
        let value = exact::nearest(&q);
        let (lo, hi) = exact::enclosure(&q);
        let c = Constant {
            exact: Some(q.clone()),
            value,
            lo,
            hi,
            pi: None,
        };
        self.intern_constant(ConstKey::Exact(q), c)
    }

    /// A constant known only by its nearest value and an enclosure lo ≤ c ≤ hi (π).
    pub fn inexact(&mut self, value: f64, lo: f64, hi: f64) -> Id {
        self.inexact_pi(value, lo, hi, None)
    }

    /// [`Graph::inexact`], with its exact value a + b·π where it is one.
    fn inexact_pi(&mut self, value: f64, lo: f64, hi: f64, pi: Option<PiMultiple>) -> Id {
        let key = ConstKey::Inexact(value.to_bits(), lo.to_bits(), hi.to_bits(), pi.clone());
        let c = Constant {
            exact: None,
            value,
            lo,
            hi,
            pi,
        };
        self.intern_constant(key, c)
    }

    /// π: the f64 `PI` lies below it, the next f64 above.
    pub fn pi(&mut self) -> Id {
        use std::f64::consts::PI;
        let one = PiMultiple {
            a: BigRational::zero(),
            b: BigRational::one(),
        };
        self.inexact_pi(PI, PI, PI.next_up(), Some(one))
    }

    /// The constant equal to the f64 `value` (exactly: every finite f64 is a rational); a
    /// non-finite value is a constant with no exact value and an unbounded enclosure.
    pub fn constant(&mut self, value: f64) -> Id {
        match exact::of_f64(value) {
            Some(q) => self.rational(q),
            None => self.inexact(value, f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// Folds two constants: exactly when both are exact (and the result stays small), else
    /// in f64 with an outward-rounded enclosure.
    fn fold(
        &mut self,
        a: Id,
        b: Id,
        exact_op: fn(&BigRational, &BigRational) -> Option<BigRational>,
        float_op: fn(f64, f64) -> f64,
        pi_op: fn(&PiMultiple, &PiMultiple) -> Option<PiMultiple>,
    ) -> Option<Id> {
        let (ca, cb) = (self.constant_of(a)?, self.constant_of(b)?);
        if let (Some(x), Some(y)) = (&ca.exact, &cb.exact) {
            return exact_op(x, y)
                .filter(|q| exact::bits(q) <= exact::MAX_BITS)
                .map(|q| self.rational(q));
        }
        let pi = match (PiMultiple::of(ca), PiMultiple::of(cb)) {
            (Some(x), Some(y)) => pi_op(&x, &y).filter(PiMultiple::small),
            _ => None,
        };
        if let Some(m) = pi.as_ref().filter(|m| m.b.is_zero()) {
            // π cancelled (π − π, 0·π): the exact rational.
            let q = m.a.clone();
            return Some(self.rational(q));
        }
        let value = float_op(ca.value, cb.value);
        let (lo, hi) = exact::hull(float_op, (ca.lo, ca.hi), (cb.lo, cb.hi));
        Some(self.inexact_pi(value, lo, hi, pi))
    }

    /// A variable.
    pub fn var(&mut self, var: Var) -> Id {
        self.intern(Node::Var(var))
    }

    /// a + b, simplified.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        if self.poisoned(a, b) {
            return self.intern(Node::Add(a, b));
        }
        if let Some(c) = self.fold(a, b, |x, y| Some(x + y), |x, y| x + y, PiMultiple::add) {
            return c;
        }
        if self.is_int(a, 0) {
            return b;
        }
        if self.is_int(b, 0) {
            return a;
        }
        if let Node::Neg(nb) = self.node(b)
            && nb == a
        {
            return self.constant(0.0);
        }
        if let Node::Neg(na) = self.node(a) {
            if na == b {
                return self.constant(0.0);
            }
            if !matches!(self.node(b), Node::Neg(_)) {
                // Keep the positive operand first so it prints as `b - na`.
                return self.intern(Node::Add(b, a));
            }
        }
        if matches!(self.node(b), Node::Neg(_)) {
            return self.intern(Node::Add(a, b));
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// a − b.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// Σ of the given terms (0 for none), left to right; more than [`BALANCE_ABOVE`] terms as a
    /// balanced tree.
    pub fn sum(&mut self, terms: impl IntoIterator<Item = Id>) -> Id {
        let ids: Vec<Id> = terms.into_iter().collect();
        if ids.is_empty() {
            return self.constant(0.0);
        }
        self.combine(&ids, Graph::add)
    }

    /// op over a non-empty list: a left fold, or a balanced tree (depth ⌈log₂ n⌉) when the list
    /// is longer than [`BALANCE_ABOVE`], so no sum or product nests deeper than that.
    fn combine(&mut self, ids: &[Id], op: fn(&mut Graph, Id, Id) -> Id) -> Id {
        if ids.len() > BALANCE_ABOVE {
            let (l, r) = ids.split_at(ids.len() / 2);
            let (l, r) = (self.combine(l, op), self.combine(r, op));
            return op(self, l, r);
        }
        let mut acc = ids[0];
        for &t in &ids[1..] {
            acc = op(self, acc, t);
        }
        acc
    }

    /// a · b, simplified (a constant factor is kept first).
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        if self.poisoned(a, b) {
            return self.intern(Node::Mul(a, b));
        }
        if self.is_int(a, 0) || self.is_int(b, 0) {
            return self.constant(0.0);
        }
        if let Some(c) = self.fold(a, b, |x, y| Some(x * y), |x, y| x * y, PiMultiple::mul) {
            return c;
        }
        match (self.is_int(a, 1), self.is_int(b, 1)) {
            (true, _) => return b,
            (_, true) => return a,
            _ => {}
        }
        match (self.is_int(a, -1), self.is_int(b, -1)) {
            (true, _) => return self.neg(b),
            (_, true) => return self.neg(a),
            _ => {}
        }
        if !self.is_const(a) && self.is_const(b) {
            return self.mul(b, a);
        }
        match (self.node(a), self.node(b)) {
            (Node::Neg(x), Node::Neg(y)) => return self.mul(x, y),
            (Node::Neg(x), _) => {
                let m = self.mul(x, b);
                return self.neg(m);
            }
            (_, Node::Neg(y)) => {
                let m = self.mul(a, y);
                return self.neg(m);
            }
            _ => {}
        }
        if a == b {
            return self.powi(a, 2);
        }
        if self.is_const(a) {
            if let Node::Mul(c, rest) = self.node(b)
                && self.is_const(c)
            {
                let k = self.mul(a, c);
                return self.mul(k, rest);
            }
            return self.intern(Node::Mul(a, b));
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// Π of the given factors (1 for none), grouped as [`Graph::sum`] groups terms.
    pub fn product(&mut self, factors: impl IntoIterator<Item = Id>) -> Id {
        let ids: Vec<Id> = factors.into_iter().collect();
        if ids.is_empty() {
            return self.constant(1.0);
        }
        self.combine(&ids, Graph::mul)
    }

    /// a / b, simplified.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if self.poisoned(a, b) {
            return self.intern(Node::Div(a, b));
        }
        let nonzero = self
            .constant_of(b)
            .is_some_and(|c| c.lo > 0.0 || c.hi < 0.0);
        if nonzero {
            let q = |x: &BigRational, y: &BigRational| (!y.is_zero()).then(|| x / y);
            if let Some(c) = self.fold(a, b, q, |x, y| x / y, PiMultiple::div) {
                return c;
            }
        }
        if self.is_int(a, 0) && !self.is_const(b) {
            return self.constant(0.0);
        }
        if self.is_int(b, 1) {
            return a;
        }
        if a == b && !self.is_int(a, 0) {
            return self.constant(1.0);
        }
        if let Node::Neg(x) = self.node(a) {
            let d = self.div(x, b);
            return self.neg(d);
        }
        self.intern(Node::Div(a, b))
    }

    /// −a, simplified.
    pub fn neg(&mut self, a: Id) -> Id {
        if let Some(c) = self.constant_of(a) {
            return match &c.exact {
                Some(q) => {
                    let q = -q;
                    self.rational(q)
                }
                None => {
                    let (v, lo, hi) = (-c.value, -c.hi, -c.lo);
                    let pi = c.pi.as_ref().map(|m| PiMultiple { a: -&m.a, b: -&m.b });
                    self.inexact_pi(v, lo, hi, pi)
                }
            };
        }
        match self.node(a) {
            Node::Neg(x) => x,
            Node::Add(x, y) => {
                // −(x + y) = −x − y
                let (nx, ny) = (self.neg(x), self.neg(y));
                self.add(nx, ny)
            }
            Node::Mul(c, rest) if self.is_const(c) => {
                let k = self.neg(c);
                self.mul(k, rest)
            }
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// aⁿ, simplified.
    pub fn powi(&mut self, a: Id, n: i32) -> Id {
        if let Some(q) = self.exact(a)
            && let Some(p) = exact::powi(q, n)
        {
            return self.rational(p);
        }
        match n {
            0 => self.constant(1.0),
            1 => a,
            _ => match self.node(a) {
                Node::Neg(x) if n % 2 == 0 => self.powi(x, n),
                Node::Neg(x) => {
                    let p = self.powi(x, n);
                    self.neg(p)
                }
                Node::Powi(x, m) => match m.checked_mul(n) {
                    Some(k) => self.powi(x, k),
                    None => self.intern(Node::Powi(a, n)),
                },
                _ => self.intern(Node::Powi(a, n)),
            },
        }
    }

    /// f(a), simplified.
    pub fn call(&mut self, f: Fun, a: Id) -> Id {
        if let Some(y) = self.exact(a).and_then(|q| exact_call(f, q)) {
            return self.rational(y);
        }
        match (f, self.node(a)) {
            (Fun::Abs, Node::Call(Fun::Abs, _)) => a,
            (Fun::Abs, Node::Neg(x)) => self.call(Fun::Abs, x),
            (Fun::Abs, Node::Powi(_, n)) if n % 2 == 0 => a,
            (Fun::Abs, Node::Call(Fun::Exp, _)) => a,
            (Fun::Abs, _) if self.nonnegative(a) => a,
            (Fun::Sgn, Node::Neg(x)) => {
                let s = self.call(Fun::Sgn, x);
                self.neg(s)
            }
            _ => self.intern(Node::Call(f, a)),
        }
    }

    /// min(a, b).
    pub fn min(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.exact(a), self.exact(b)) {
            return if x <= y { a } else { b };
        }
        if a == b {
            return a;
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Min(a, b))
    }

    /// `if c ≤ 0 { a } else { b }`: the branch itself when c is an exact constant or both
    /// branches are one node.
    pub fn select(&mut self, c: Id, a: Id, b: Id) -> Id {
        if a == b {
            return a;
        }
        if let Some(x) = self.exact(c) {
            return if *x <= BigRational::zero() { a } else { b };
        }
        self.intern(Node::Select(c, a, b))
    }

    /// Whether the expression is ≥ 0 by its form (|x|, even powers, exp, sqrt, constants ≥ 0).
    pub fn nonnegative(&self, id: Id) -> bool {
        match self.node(id) {
            Node::Const(k) => self.consts[k as usize].lo >= 0.0,
            Node::Call(Fun::Abs | Fun::Exp | Fun::Sqrt, _) => true,
            Node::Powi(_, n) => n % 2 == 0,
            Node::Mul(a, b) => self.nonnegative(a) && self.nonnegative(b),
            Node::Add(a, b) | Node::Max(a, b) => self.nonnegative(a) && self.nonnegative(b),
            Node::Select(_, a, b) => self.nonnegative(a) && self.nonnegative(b),
            _ => false,
        }
    }

    /// max(a, b), simplified (max(x, x) = x, max(0, x) = x for x ≥ 0 by its form).
    pub fn max(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.exact(a), self.exact(b)) {
            return if x >= y { a } else { b };
        }
        if a == b {
            return a;
        }
        if self.is_int(a, 0) && self.nonnegative(b) {
            return b;
        }
        if self.is_int(b, 0) && self.nonnegative(a) {
            return a;
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Max(a, b))
    }

    /// max of a non-empty list, folding constants; 0 for an empty list.
    pub fn max_of(&mut self, items: impl IntoIterator<Item = Id>) -> Id {
        let mut acc: Option<Id> = None;
        for it in items {
            acc = Some(match acc {
                None => it,
                Some(m) => self.max(m, it),
            });
        }
        acc.unwrap_or_else(|| self.constant(0.0))
    }

    /// Whether the expression at `id` mentions a variable for which `pred` holds.
    pub fn depends_on(&self, id: Id, pred: impl Fn(Var) -> bool) -> bool {
        let live = self.reachable(id);
        self.nodes
            .iter()
            .zip(live)
            .any(|(n, l)| l && matches!(*n, Node::Var(v) if pred(v)))
    }

    /// Which nodes the expression at `root` uses (indexed like [`Graph::nodes`], up to `root`).
    pub fn reachable(&self, root: Id) -> Vec<bool> {
        self.reachable_from(&[root])
    }

    /// Which nodes any of `roots` uses.
    pub fn reachable_from(&self, roots: &[Id]) -> Vec<bool> {
        let top = roots.iter().map(|r| r.0 as usize + 1).max().unwrap_or(0);
        let mut seen = vec![false; top];
        for r in roots {
            seen[r.0 as usize] = true;
        }
        for i in (0..top).rev() {
            if seen[i] {
                for c in self.nodes[i].children() {
                    seen[c.0 as usize] = true;
                }
            }
        }
        seen
    }

    /// The expression at `id` with every variable `v` replaced by `subst(v)` where that is
    /// `Some`, rebuilt through the simplifying constructors.
    pub fn substitute(
        &mut self,
        id: Id,
        subst: &mut impl FnMut(&mut Graph, Var) -> Option<Id>,
    ) -> Id {
        let mut map: HashMap<Id, Id> = HashMap::new();
        self.rebuild(id, subst, &mut map)
    }

    fn rebuild(
        &mut self,
        id: Id,
        subst: &mut impl FnMut(&mut Graph, Var) -> Option<Id>,
        map: &mut HashMap<Id, Id>,
    ) -> Id {
        if let Some(&done) = map.get(&id) {
            return done;
        }
        let mut r = |g: &mut Graph, c: Id, map: &mut HashMap<Id, Id>| g.rebuild(c, subst, map);
        let out = match self.node(id) {
            Node::Const(_) => id,
            Node::Var(v) => {
                let mut s = |g: &mut Graph, v| subst(g, v);
                s(self, v).unwrap_or(id)
            }
            Node::Add(a, b) => {
                let (a, b) = (r(self, a, map), r(self, b, map));
                self.add(a, b)
            }
            Node::Mul(a, b) => {
                let (a, b) = (r(self, a, map), r(self, b, map));
                self.mul(a, b)
            }
            Node::Div(a, b) => {
                let (a, b) = (r(self, a, map), r(self, b, map));
                self.div(a, b)
            }
            Node::Min(a, b) => {
                let (a, b) = (r(self, a, map), r(self, b, map));
                self.min(a, b)
            }
            Node::Max(a, b) => {
                let (a, b) = (r(self, a, map), r(self, b, map));
                self.max(a, b)
            }
            Node::Select(c, a, b) => {
                let (c, a, b) = (r(self, c, map), r(self, a, map), r(self, b, map));
                self.select(c, a, b)
            }
            Node::Neg(a) => {
                let a = r(self, a, map);
                self.neg(a)
            }
            Node::Powi(a, n) => {
                let a = r(self, a, map);
                self.powi(a, n)
            }
            Node::Call(f, a) => {
                let a = r(self, a, map);
                self.call(f, a)
            }
        };
        map.insert(id, out);
        out
    }

    /// The expression with every parameter θ_j set to 0: f(x, 0).
    pub fn at_theta_zero(&mut self, id: Id) -> Id {
        self.substitute(id, &mut |g, v| {
            matches!(v, Var::Param(_)).then(|| g.constant(0.0))
        })
    }
}

/// f(q) where it is rational and known exactly: abs, sgn, sat everywhere, and the values
/// exp(0) = 1, ln(1) = 0, sqrt(0) = 0, sqrt(1) = 1, sin(0) = tanh(0) = 0, cos(0) = 1.
fn exact_call(f: Fun, q: &BigRational) -> Option<BigRational> {
    let one = BigRational::one();
    match f {
        Fun::Abs => Some(q.abs()),
        Fun::Sgn => Some(q.signum()),
        Fun::Sat => Some(q.clone().clamp(-one.clone(), one)),
        Fun::Exp | Fun::Cos if q.is_zero() => Some(one),
        Fun::Sin | Fun::Tanh | Fun::Sqrt if q.is_zero() => Some(BigRational::zero()),
        Fun::Sqrt if q.is_one() => Some(one),
        Fun::Ln if q.is_one() => Some(BigRational::zero()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The a + b·π of a constant node, as (a, b) in f64.
    fn pi_form(g: &Graph, id: Id) -> Option<(f64, f64)> {
        let m = g.constant_of(id)?.pi.as_ref()?;
        Some((exact::nearest(&m.a), exact::nearest(&m.b)))
    }

    #[test]
    fn folds_of_pi_keep_their_exact_form_and_pi_squared_has_none() {
        let mut g = Graph::new();
        let pi = g.pi();
        let (one, two) = (g.constant(1.0), g.constant(2.0));
        assert_eq!(pi_form(&g, pi), Some((0.0, 1.0)));
        let two_pi = g.mul(two, pi);
        assert_eq!(pi_form(&g, two_pi), Some((0.0, 2.0)));
        let half_pi = g.div(pi, two);
        assert_eq!(pi_form(&g, half_pi), Some((0.0, 0.5)));
        let one_plus_pi = g.add(one, pi);
        assert_eq!(pi_form(&g, one_plus_pi), Some((1.0, 1.0)));
        let minus_pi = g.neg(pi);
        assert_eq!(pi_form(&g, minus_pi), Some((0.0, -1.0)));
        let zero = g.add(pi, minus_pi);
        assert!(g.is_zero(zero), "π − π is exactly 0");
        let z = g.constant(0.0);
        let nought = g.mul(z, pi);
        assert!(g.is_zero(nought));
        let pi2 = g.mul(pi, pi);
        assert!(g.constant_of(pi2).is_some() && pi_form(&g, pi2).is_none());
        let over_pi = g.div(one, pi);
        assert!(pi_form(&g, over_pi).is_none());
        // The values and enclosures are those of the f64 folds, as before.
        let c = g.constant_of(two_pi).unwrap();
        assert_eq!(c.value, 2.0 * std::f64::consts::PI);
        assert!(c.lo < c.value && c.value < c.hi);
    }

    #[test]
    fn equal_subexpressions_share_one_node() {
        let mut g = Graph::new();
        let v = g.var(Var::Signal(0));
        let w = g.var(Var::Param(0));
        let v2 = g.powi(v, 2);
        let a = g.mul(v2, w);
        let b = g.mul(w, v2);
        assert_eq!(a, b);
        let na = g.neg(a);
        let e1 = g.call(Fun::Exp, na);
        let nb = g.neg(b);
        let e2 = g.call(Fun::Exp, nb);
        assert_eq!(e1, e2);
    }

    #[test]
    fn simplification_facts() {
        let mut g = Graph::new();
        let x = g.var(Var::Signal(0));
        let zero = g.constant(0.0);
        let one = g.constant(1.0);
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.mul(one, x), x);
        assert_eq!(g.mul(zero, x), zero);
        let nx = g.neg(x);
        assert_eq!(g.neg(nx), x);
        assert_eq!(g.sub(x, x), zero);
        let e0 = g.call(Fun::Exp, zero);
        assert_eq!(g.as_const(e0), Some(1.0));
        let mx = g.mul(nx, nx);
        assert_eq!(g.node(mx), Node::Powi(x, 2));
    }

    #[test]
    fn constants_fold_exactly() {
        let mut g = Graph::new();
        let x = g.var(Var::Signal(0));
        let tenth = g.rational(BigRational::new(1.into(), 10.into()));
        let three = g.constant(3.0);
        let s = g.mul(tenth, three);
        // 0.1·3 is exactly 3/10, not the f64 product 0.30000000000000004.
        assert_eq!(g.exact(s), Some(&BigRational::new(3.into(), 10.into())));
        assert_eq!(g.as_const(s), Some(0.3));
        let tiny = g.rational(BigRational::new(1.into(), num_traits::pow(10.into(), 200)));
        let t2 = g.mul(tiny, tiny);
        // 10⁻⁴⁰⁰ is not 0, though its f64 is: x + 10⁻⁴⁰⁰ is not simplified to x.
        assert_eq!(g.as_const(t2), Some(0.0));
        assert_ne!(g.add(x, t2), x);
        let zero = g.constant(0.0);
        let zz = g.div(zero, zero);
        assert!(g.as_const(zz).is_none(), "0/0 is not folded");
        let pi = g.pi();
        let six = g.constant(6.0);
        let p6 = g.div(pi, six);
        let c = g.constant_of(p6).unwrap();
        assert!(c.exact.is_none() && c.lo < c.value && c.value < c.hi);
        assert_eq!(c.value, std::f64::consts::PI / 6.0);
        assert!(c.lo < std::f64::consts::FRAC_PI_6 && std::f64::consts::FRAC_PI_6 < c.hi);
    }

    #[test]
    fn exponents_never_wrap() {
        let mut g = Graph::new();
        let x = g.var(Var::Signal(0));
        let p = g.powi(x, 65536);
        let pp = g.powi(p, 65536);
        assert_eq!(g.node(pp), Node::Powi(p, 65536));
        let s = g.powi(x, 2);
        let odd = g.powi(s, 1431655765);
        assert_eq!(g.node(odd), Node::Powi(s, 1431655765));
        let m = g.powi(x, -65536);
        let min = g.powi(m, 32768);
        assert_eq!(g.node(min), Node::Powi(x, i32::MIN));
        let d = crate::ir::diff::derivative(&mut g, min, Var::Signal(0));
        assert!(d.is_ok());
    }

    #[test]
    fn theta_zero_removes_parameters() {
        let mut g = Graph::new();
        let v = g.var(Var::Signal(0));
        let w = g.var(Var::Param(0));
        let v2 = g.powi(v, 2);
        let p = g.mul(v2, w);
        let np = g.neg(p);
        let e = g.call(Fun::Exp, np);
        let s = g.call(Fun::Sgn, v);
        let h = g.mul(s, e);
        let h0 = g.at_theta_zero(h);
        assert_eq!(h0, s);
    }
}
