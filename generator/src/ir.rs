//! The expression IR: an arena of hash-consed nodes, children before parents (like egg's
//! `RecExpr`). Every law, bound and model of a spec lives in one [`Graph`]; evaluation
//! ([`crate::eval`]), differentiation ([`crate::diff`]), emission ([`crate::emit`]) and the
//! verifier all read the same nodes, so what is proved is what is emitted.
//!
//! The constructors simplify as they build (constant folding, neutral elements, canonical order
//! of commutative operands), so equal subexpressions share one node and are computed once in the
//! emitted code.

use std::collections::HashMap;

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

/// One node of the arena.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant, stored as its bits so nodes can be hashed.
    Const(u64),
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
}

impl Node {
    /// The node's children, in order.
    pub fn children(&self) -> impl Iterator<Item = Id> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Var(_) => (None, None),
            Node::Neg(a) | Node::Powi(a, _) | Node::Call(_, a) => (Some(a), None),
            Node::Add(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Min(a, b)
            | Node::Max(a, b) => (Some(a), Some(b)),
        };
        a.into_iter().chain(b)
    }
}

/// The arena. Nodes are unique: building the same node twice returns the same [`Id`].
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    memo: HashMap<Node, Id>,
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

    /// The constant value of a node, if it is a constant.
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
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

    /// A constant (−0 is stored as 0 so that equal values share a node).
    pub fn constant(&mut self, value: f64) -> Id {
        let value = if value == 0.0 { 0.0 } else { value };
        self.intern(Node::Const(value.to_bits()))
    }

    /// A variable.
    pub fn var(&mut self, var: Var) -> Id {
        self.intern(Node::Var(var))
    }

    /// a + b, simplified.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), None) => return b,
            (None, Some(0.0)) => return a,
            _ => {}
        }
        if let Node::Neg(nb) = self.node(b) {
            if nb == a {
                return self.constant(0.0);
            }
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

    /// Σ of the given terms (0 for none).
    pub fn sum(&mut self, terms: impl IntoIterator<Item = Id>) -> Id {
        let mut acc: Option<Id> = None;
        for t in terms {
            acc = Some(match acc {
                None => t,
                Some(s) => self.add(s, t),
            });
        }
        acc.unwrap_or_else(|| self.constant(0.0))
    }

    /// a · b, simplified (a constant factor is kept first).
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(0.0), None) | (None, Some(0.0)) => return self.constant(0.0),
            (Some(1.0), None) => return b,
            (None, Some(1.0)) => return a,
            (Some(-1.0), None) => return self.neg(b),
            (None, Some(-1.0)) => return self.neg(a),
            (None, Some(_)) => return self.mul(b, a),
            _ => {}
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
        if self.as_const(a).is_some() {
            if let (Node::Mul(c, rest), Some(x)) = (self.node(b), self.as_const(a)) {
                if let Some(y) = self.as_const(c) {
                    let k = self.constant(x * y);
                    return self.mul(k, rest);
                }
            }
            return self.intern(Node::Mul(a, b));
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// Π of the given factors (1 for none).
    pub fn product(&mut self, factors: impl IntoIterator<Item = Id>) -> Id {
        let mut acc: Option<Id> = None;
        for f in factors {
            acc = Some(match acc {
                None => f,
                Some(p) => self.mul(p, f),
            });
        }
        acc.unwrap_or_else(|| self.constant(1.0))
    }

    /// a / b, simplified.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) if y != 0.0 => return self.constant(x / y),
            (Some(0.0), None) => return self.constant(0.0),
            (None, Some(1.0)) => return a,
            _ => {}
        }
        if a == b {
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
        if let Some(x) = self.as_const(a) {
            return self.constant(-x);
        }
        match self.node(a) {
            Node::Neg(x) => x,
            Node::Add(x, y) => {
                // −(x + y) = −x − y
                let (nx, ny) = (self.neg(x), self.neg(y));
                self.add(nx, ny)
            }
            Node::Mul(c, rest) if self.as_const(c).is_some() => {
                let k = self.constant(-self.as_const(c).unwrap_or(0.0));
                self.mul(k, rest)
            }
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// aⁿ, simplified.
    pub fn powi(&mut self, a: Id, n: i32) -> Id {
        if let Some(x) = self.as_const(a) {
            return self.constant(x.powi(n));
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
                Node::Powi(x, m) => self.powi(x, m.saturating_mul(n)),
                _ => self.intern(Node::Powi(a, n)),
            },
        }
    }

    /// f(a), simplified.
    pub fn call(&mut self, f: Fun, a: Id) -> Id {
        if let Some(x) = self.as_const(a) {
            let y = f.apply(x);
            if y.is_finite() {
                return self.constant(y);
            }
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
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x.min(y));
        }
        if a == b {
            return a;
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Min(a, b))
    }

    /// Whether the expression is ≥ 0 by its form (|x|, even powers, exp, sqrt, constants ≥ 0).
    pub fn nonnegative(&self, id: Id) -> bool {
        match self.node(id) {
            Node::Const(bits) => f64::from_bits(bits) >= 0.0,
            Node::Call(Fun::Abs | Fun::Exp | Fun::Sqrt, _) => true,
            Node::Powi(_, n) => n % 2 == 0,
            Node::Mul(a, b) => self.nonnegative(a) && self.nonnegative(b),
            Node::Add(a, b) | Node::Max(a, b) => self.nonnegative(a) && self.nonnegative(b),
            _ => false,
        }
    }

    /// max(a, b), simplified (max(x, x) = x, max(0, x) = x for x ≥ 0 by its form).
    pub fn max(&mut self, a: Id, b: Id) -> Id {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x.max(y));
        }
        if a == b {
            return a;
        }
        if self.as_const(a) == Some(0.0) && self.nonnegative(b) {
            return b;
        }
        if self.as_const(b) == Some(0.0) && self.nonnegative(a) {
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

#[cfg(test)]
mod tests {
    use super::*;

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
