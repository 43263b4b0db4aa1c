//! A differential soundness campaign: random claims, decided by the verifier, then
//! cross-examined by an independent attacker.
//!
//! # Design
//!
//! **Cases are specs.** A [`Case`] is printed as the text of a one-term controller,
//! `pub controller C { signals …; error e: rate 1; params …; lipschitz nl: f bounds {…}; law sign; }`,
//! and everything downstream starts from that text, so any disagreement is a reproducible spec
//! (and proptest shrinks it to a small one).
//!
//! **f is built so that its Lipschitz bound is known.** Bounding |∂f/∂θ| of an arbitrary random
//! f in closed form is hopeless, so f is a sum of one [`Piece`] per parameter, each a θ-shape
//! whose supremum over θ of |∂f/∂θ| is known in closed form in terms of two random signal
//! expressions φ(x), ψ(x) drawn from the spec's grammar (+ − × ÷, integer powers, exp, ln, sqrt,
//! sin, cos, tanh, abs, sgn, min, max, constants; the spec language has no `sat`):
//!
//! | shape      | piece of f                     | sup_θ \|∂f/∂θ\| = D(x) |
//! |------------|--------------------------------|------------------------|
//! | linear     | θ·φ                            | \|φ\|                  |
//! | sin, cos   | φ·sin(θψ + k)                  | \|φψ\|                 |
//! | tanh       | φ·tanh(θψ + k)                 | ≤ \|φψ\| (= for θ free)|
//! | decay      | φ·exp(−θψ²), θ ≥ 0 (−\|θ\|ψ² if free) | \|φ\|ψ²          |
//! | log        | φ·ln(1 + θψ²), θ ≥ 0; φ·ln(1 + (θψ)²) free | \|φ\|ψ², \|φψ\| |
//! | hyperbola  | φ·sqrt(θ² + ψ² + k), k > 0     | \|φ\| (approached)     |
//! | min        | φ·min(θ, ψ)                    | \|φ\|                  |
//! | max        | φ·max(θψ, k)                   | \|φψ\|                 |
//! | kink       | φ·\|θ − ψ\|                    | \|φ\|                  |
//! | rational   | φ·θψ / (1 + (θψ)²)             | \|φψ\| (at θ = 0)      |
//!
//! plus an optional θ-free offset ψ₀(x). Each piece uses only its own parameter, so the
//! coordinate claim of parameter j is true exactly when its bound dominates D_j. The bound
//! declared for θ_j is `c·D_j(x)` (a *pointwise* bound) or, when every signal has a declared
//! domain `signals v in [lo, hi]`, sometimes the constant `c·M_j` with M_j the sampled supremum
//! of D_j over the domain (a *sampled* bound), for a multiple c ∈ {0.5, 0.9, 1, 1.1, 2}
//! ([`MULTIPLES`]). Pointwise bounds with c ≥ 1 are true by construction wherever φ, ψ are
//! defined; with c < 1 they are false unless φ (or φψ) vanishes or the sup is not reached.
//! Sampled bounds with c ≥ 1.1 are only *likely* true. The θ = 0 claim the Lyapunov proof uses
//! is true when every coordinate bound is. Constructed truth is only used for the statistics —
//! the campaign's verdict never trusts it.
//!
//! A quarter of the cases say `bounds auto` instead: the generator derives every bound
//! (`generator/src/model/auto.rs`), the claims are decided and cross-examined the same way, and
//! a derived bound refuted is counted apart ([`Tally::derived_claims`]): it must never happen.
//!
//! φ and ψ are *total* when every ln, sqrt and ÷ gets an argument that is positive by its form
//! (`k + u²`, `k + |u|`, `exp(u)`); a small share of raw `ln u`, `sqrt u`, `u / v` is drawn too
//! (partial cases), where the claim is only asserted where f is defined and "true by
//! construction" is not counted. Many random cases are rejected by the generator (a term
//! without θ after folding, a bound that can be negative, …): they are counted and skipped.
//!
//! **Decide, then cross-examine.** Each case is compiled, its claims built
//! ([`claim::claims`]) and checked ([`prove::check_all`], exactly what [`prove::prove_with`]
//! does) under a small [`Budget`]. Then, independently of the verifier's own falsifier:
//!
//! - every `Proved` claim is attacked ([`attack`]) by dense sampling — many more points than the
//!   falsifier, including domain edges and their neighbours, exact zeros and subnormal
//!   neighbours of zero, magnitudes up to 10¹², θ up to 10¹², θ̄ from far away down to one ulp
//!   from θ, and the spec's own constants (±, nudged), where kinks, roots of denominators and
//!   jumps sit — then local refinement of the best points; a violation counts only if it is
//!   **certain**: the outward-rounded interval evaluation ([`interval::eval`]) at the point gives
//!   lhs.lo > rhs.hi, as [`falsify::recheck`] requires, *and* no enclosure on the way has an
//!   infinite end (an overflowed end is no bound: `exp(709.2)·2` encloses as [∞, ∞], not
//!   [f64::MAX, ∞));
//! - every `Refuted` claim's counterexample is audited ([`audit`]): it must lie in the claim's
//!   domain (signals in their declared intervals, θ and θ̄ ≥ 0 where declared), f must be
//!   defined there (no intermediate enclosure is the whole line: ln 0, 1/0), and it must be a
//!   certain violation by the same rigorous evaluation. Where a value on the way overflows f64
//!   the audit cannot decide; such counterexamples are counted, not failed.
//!
//! A proved claim with a certain violation, a counterexample that is not one, or a panic of the
//! verifier on a spec that compiles is a [`Disagreement`]. `Unknown` is never one.

use std::collections::BTreeSet;
use std::fmt;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use lac_generator::ir::{Id, Node};
use proptest::prelude::*;
use proptest::sample::select;

use crate::claim::{self, Claim, Form, ParamDomain, Problem};
use crate::interval::{self, Boxed, Interval};
use crate::prove::falsify::{Point, sides};
use crate::prove::{self, Budget, Counterexample, Outcome, Verdict};
use crate::rng::Rng;

/// The multiples of the true (or sampled) supremum that candidate bounds are drawn at.
pub const MULTIPLES: [f64; 5] = [0.5, 0.9, 1.0, 1.1, 2.0];

/// The names of the signals a case may use.
pub const SIGNALS: [&str; 2] = ["x", "y"];

/// The names of the parameters a case may use.
pub const PARAMS: [&str; 2] = ["a", "b"];

/// A function of one argument of the spec language (the IR's own; `sat` is not offered).
pub use lac_generator::ir::Fun as Fn1;

/// A binary operation of the spec language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// +.
    Add,
    /// −.
    Sub,
    /// ×.
    Mul,
    /// ÷.
    Div,
    /// min(·, ·).
    Min,
    /// max(·, ·).
    Max,
}

/// An expression over the signals (no parameter), printed fully parenthesised.
#[derive(Clone, Debug, PartialEq)]
pub enum Ex {
    /// A literal (printed with round-trip precision).
    Num(f64),
    /// Signal `SIGNALS[i]`.
    Sig(u8),
    /// The parameter of the piece it is in (only in [`Shape::Wild`] pieces).
    Par,
    /// −u.
    Neg(Box<Ex>),
    /// u ∘ v.
    Bin(Op, Box<Ex>, Box<Ex>),
    /// u^n.
    Pow(Box<Ex>, i32),
    /// f(u).
    Call(Fn1, Box<Ex>),
}

fn num(x: f64) -> String {
    if x < 0.0 {
        format!("(-{:?})", -x)
    } else {
        format!("{x:?}")
    }
}

impl fmt::Display for Ex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", Named(self, "θ"))
    }
}

/// An expression printed with `Ex::Par` named.
struct Named<'a>(&'a Ex, &'a str);

impl<'a> fmt::Display for Named<'a> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Named(e, p) = *self;
        let n = |u: &'a Ex| Named(u, p);
        match e {
            Ex::Num(x) => write!(f, "{}", num(*x)),
            Ex::Sig(i) => write!(f, "{}", SIGNALS[usize::from(*i)]),
            Ex::Par => write!(f, "{p}"),
            Ex::Neg(u) => write!(f, "(-{})", n(u)),
            Ex::Bin(Op::Min, u, v) => write!(f, "min({}, {})", n(u), n(v)),
            Ex::Bin(Op::Max, u, v) => write!(f, "max({}, {})", n(u), n(v)),
            Ex::Bin(op, u, v) => {
                let s = match op {
                    Op::Add => "+",
                    Op::Sub => "-",
                    Op::Mul => "*",
                    _ => "/",
                };
                write!(f, "({} {s} {})", n(u), n(v))
            }
            Ex::Pow(u, k) => write!(f, "({})^{k}", n(u)),
            Ex::Call(g, u) => write!(f, "{}({})", g.name(), n(u)),
        }
    }
}

impl Ex {
    /// The value at signals `x` in f64 (`Ex::Par` is NaN).
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.eval_at(x, f64::NAN)
    }

    /// The value at signals `x` and parameter θ in f64.
    pub fn eval_at(&self, x: &[f64], th: f64) -> f64 {
        match self {
            Ex::Num(c) => *c,
            Ex::Sig(i) => x[usize::from(*i)],
            Ex::Par => th,
            Ex::Neg(u) => -u.eval_at(x, th),
            Ex::Bin(op, u, v) => {
                let (a, b) = (u.eval_at(x, th), v.eval_at(x, th));
                match op {
                    Op::Add => a + b,
                    Op::Sub => a - b,
                    Op::Mul => a * b,
                    Op::Div => a / b,
                    Op::Min => a.min(b),
                    Op::Max => a.max(b),
                }
            }
            Ex::Pow(u, n) => u.eval_at(x, th).powi(*n),
            Ex::Call(g, u) => g.apply(u.eval_at(x, th)),
        }
    }

    /// Whether it is ≥ 0 by its form.
    fn nonneg(&self) -> bool {
        match self {
            Ex::Num(c) => *c >= 0.0,
            Ex::Pow(_, n) => n % 2 == 0,
            Ex::Call(Fn1::Abs | Fn1::Exp | Fn1::Sqrt, _) => true,
            Ex::Bin(Op::Add | Op::Mul | Op::Max, u, v) => u.nonneg() && v.nonneg(),
            _ => false,
        }
    }

    /// Whether it is > 0 by its form.
    fn positive(&self) -> bool {
        match self {
            Ex::Num(c) => *c > 0.0,
            Ex::Call(Fn1::Exp, _) => true,
            Ex::Bin(Op::Add, u, v) => (u.positive() && v.nonneg()) || (u.nonneg() && v.positive()),
            Ex::Bin(Op::Mul, u, v) => u.positive() && v.positive(),
            _ => false,
        }
    }

    /// Whether it is defined for every real value of the signals: every ln, sqrt and ÷ has an
    /// argument that is positive (≥ 0 for sqrt) by its form.
    pub fn total(&self) -> bool {
        match self {
            Ex::Num(_) | Ex::Sig(_) | Ex::Par => true,
            Ex::Neg(u) => u.total(),
            Ex::Pow(u, n) => u.total() && (*n >= 0 || u.positive()),
            Ex::Call(Fn1::Ln, u) => u.total() && u.positive(),
            Ex::Call(Fn1::Sqrt, u) => u.total() && u.nonneg(),
            Ex::Call(_, u) => u.total(),
            Ex::Bin(Op::Div, u, v) => u.total() && v.total() && v.positive(),
            Ex::Bin(_, u, v) => u.total() && v.total(),
        }
    }
}

/// How a parameter enters f (see the table in the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// θ·φ.
    Linear,
    /// φ·sin(θψ + k).
    Sin,
    /// φ·cos(θψ + k).
    Cos,
    /// φ·tanh(θψ + k).
    Tanh,
    /// φ·exp(−θψ²) (θ ≥ 0) or φ·exp(−|θ|ψ²).
    Decay,
    /// φ·ln(1 + θψ²) (θ ≥ 0) or φ·ln(1 + (θψ)²).
    Log,
    /// φ·sqrt(θ² + ψ² + k).
    Hyperbola,
    /// φ·min(θ, ψ).
    Min,
    /// φ·max(θψ, k).
    Max,
    /// φ·|θ − ψ|.
    Kink,
    /// φ·θψ / (1 + (θψ)²).
    Rational,
    /// φ(x, θ): any expression of the grammar with θ among its leaves, declared with the
    /// constant c·M, M the sampled supremum of the Lipschitz quotient.
    Wild,
}

/// The part of f that depends on one parameter, and its bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// How θ enters.
    pub shape: Shape,
    /// The outer factor φ(x).
    pub phi: Ex,
    /// The inner factor ψ(x).
    pub psi: Ex,
    /// The shape's constant k (made > 0 where the shape needs it).
    pub k: f64,
    /// The bound's multiple c of D(x) (or of its sampled supremum).
    pub multiple: f64,
    /// Declare the constant c·M (sampled supremum M of D over the domain) instead of c·D(x),
    /// when every signal has a domain.
    pub constant: bool,
}

impl Piece {
    /// The piece of f for parameter `p`, of sign known (≥ 0) or not.
    pub fn f(&self, p: &str, nonneg: bool) -> String {
        let (phi, psi, k) = (&self.phi, &self.psi, num(self.k));
        let kp = num(self.k.abs().max(0.01));
        match self.shape {
            Shape::Linear => format!("{p} * {phi}"),
            Shape::Sin => format!("{phi} * sin({p} * {psi} + {k})"),
            Shape::Cos => format!("{phi} * cos({p} * {psi} + {k})"),
            Shape::Tanh => format!("{phi} * tanh({p} * {psi} + {k})"),
            Shape::Decay if nonneg => format!("{phi} * exp(-{p} * ({psi})^2)"),
            Shape::Decay => format!("{phi} * exp(-abs({p}) * ({psi})^2)"),
            Shape::Log if nonneg => format!("{phi} * ln(1 + {p} * ({psi})^2)"),
            Shape::Log => format!("{phi} * ln(1 + ({p} * {psi})^2)"),
            Shape::Hyperbola => format!("{phi} * sqrt({p}^2 + ({psi})^2 + {kp})"),
            Shape::Min => format!("{phi} * min({p}, {psi})"),
            Shape::Max => format!("{phi} * max({p} * {psi}, {k})"),
            Shape::Kink => format!("{phi} * abs({p} - {psi})"),
            Shape::Rational => format!("{phi} * ({p} * {psi}) / (1 + ({p} * {psi})^2)"),
            Shape::Wild => Named(phi, p).to_string(),
        }
    }

    /// D(x) = sup over θ of |∂f/∂θ| as an expression.
    pub fn sup(&self, nonneg: bool) -> Ex {
        let abs = |e: Ex| Ex::Call(Fn1::Abs, Box::new(e));
        let mul = |a: Ex, b: Ex| Ex::Bin(Op::Mul, Box::new(a), Box::new(b));
        let (phi, psi) = (self.phi.clone(), self.psi.clone());
        match self.shape {
            Shape::Linear | Shape::Hyperbola | Shape::Min | Shape::Kink | Shape::Wild => abs(phi),
            Shape::Decay | Shape::Log if nonneg || self.shape == Shape::Decay => {
                mul(abs(phi), Ex::Pow(Box::new(psi), 2))
            }
            _ => abs(mul(phi, psi)),
        }
    }

    /// Whether φ and ψ are total.
    pub fn total(&self) -> bool {
        self.phi.total() && self.psi.total()
    }
}

/// A declared domain [lo, hi] of a signal.
pub type Domain = Option<(f64, f64)>;

/// How a parameter is declared: free, `>= 0`, or `in [lo, hi]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Declared {
    /// Of unknown sign.
    Free,
    /// `>= 0`.
    NonNeg,
    /// `in [lo, hi]`.
    Range(f64, f64),
}

impl Declared {
    /// θ ≥ 0 throughout.
    pub fn nonneg(self) -> bool {
        match self {
            Declared::Free => false,
            Declared::NonNeg => true,
            Declared::Range(lo, _) => lo >= 0.0,
        }
    }

    /// The declaration of parameter `name`.
    fn text(self, name: &str) -> String {
        match self {
            Declared::Free => name.to_string(),
            Declared::NonNeg => format!("{name} >= 0"),
            Declared::Range(lo, hi) => format!("{name} in [{}, {}]", num(lo), num(hi)),
        }
    }
}

/// One random claim set: a one-term Lipschitz controller.
#[derive(Clone, PartialEq)]
pub struct Case {
    /// The domain of each signal (its count is the number of signals).
    pub domains: Vec<Domain>,
    /// Per parameter: how it is declared, and its piece.
    pub params: Vec<(Declared, Piece)>,
    /// A θ-free part of f.
    pub offset: Option<Ex>,
    /// `bounds auto`: the generator derives every bound, and a refuted one is a generator bug
    /// the campaign counts apart.
    pub derived: bool,
}

impl Case {
    /// Whether every signal has a declared domain.
    fn bounded(&self) -> bool {
        self.domains.iter().all(Option::is_some)
    }

    /// The bound expression for parameter j.
    fn bound(&self, j: usize) -> String {
        let (declared, piece) = &self.params[j];
        let nonneg = declared.nonneg();
        if piece.shape == Shape::Wild {
            let m = sampled_lipschitz(&piece.phi, &self.domains, nonneg);
            return num(piece.multiple * m);
        }
        let d = piece.sup(nonneg);
        if piece.constant && self.bounded() {
            return num(piece.multiple * sampled_sup(&d, &self.domains));
        }
        if piece.multiple == 1.0 {
            d.to_string()
        } else {
            format!("{} * {d}", num(piece.multiple))
        }
    }

    /// The spec's text.
    pub fn spec(&self) -> String {
        let signals: Vec<String> = self
            .domains
            .iter()
            .enumerate()
            .map(|(i, d)| match d {
                Some((lo, hi)) => format!("{} in [{}, {}]", SIGNALS[i], num(*lo), num(*hi)),
                None => SIGNALS[i].to_string(),
            })
            .collect();
        let params: Vec<String> = self
            .params
            .iter()
            .enumerate()
            .map(|(j, (declared, _))| declared.text(PARAMS[j]))
            .collect();
        let mut f: Vec<String> = self
            .params
            .iter()
            .enumerate()
            .map(|(j, (declared, p))| p.f(PARAMS[j], declared.nonneg()))
            .collect();
        if let Some(o) = &self.offset {
            f.push(o.to_string());
        }
        let bounds: Vec<String> = (0..self.params.len())
            .map(|j| format!("{}: {}", PARAMS[j], self.bound(j)))
            .collect();
        let bounds = if self.derived {
            "auto".to_string()
        } else {
            format!("{{{}}}", bounds.join(", "))
        };
        format!(
            "pub controller C {{\n    signals {};\n    error e: rate 1;\n    params {};\n    \
             lipschitz nl: {}\n        bounds {bounds};\n    law sign;\n}}\n",
            signals.join(", "),
            params.join(", "),
            f.join(" + "),
        )
    }

    /// What the construction says of parameter j's coordinate claim.
    pub fn truth(&self, j: usize) -> Truth {
        let (_, piece) = &self.params[j];
        if self.derived {
            return Truth::Derived;
        }
        if piece.shape == Shape::Wild {
            return Truth::Wild;
        }
        let total = piece.total() && self.offset.as_ref().is_none_or(Ex::total);
        let constant = piece.constant && self.bounded();
        match (total, constant) {
            (false, _) => Truth::Unclear,
            (true, false) if piece.multiple >= 1.1 => Truth::True,
            (true, false) if piece.multiple >= 1.0 => Truth::Tight,
            (true, true) if piece.multiple >= 1.1 => Truth::Likely,
            _ => Truth::Unclear,
        }
    }

    /// What the construction says of the θ = 0 claim: the weakest of its coordinates.
    pub fn truth_at_zero(&self) -> Truth {
        (0..self.params.len())
            .map(|j| self.truth(j))
            .min()
            .unwrap_or(Truth::Unclear)
    }
}

impl fmt::Debug for Case {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.spec())
    }
}

/// What a case's construction says of a claim (for the statistics only).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Truth {
    /// A bound the generator derived (`bounds auto`): true unless the generator is wrong.
    Derived,
    /// A wild piece: nothing is known.
    Wild,
    /// Not known: a multiple below 1, a partial φ or ψ, or a sampled bound below 1.1×.
    Unclear,
    /// A sampled constant bound at ≥ 1.1× the sampled supremum: likely true.
    Likely,
    /// A pointwise bound at exactly 1× the supremum: true, and tight.
    Tight,
    /// A pointwise bound at ≥ 1.1× the supremum: true with a margin.
    True,
}

/// The largest value of `d` at a grid of points over the (bounded) domains: the sampled
/// supremum M of a sampled bound.
pub fn sampled_sup(d: &Ex, domains: &[Domain]) -> f64 {
    let n = 64usize;
    let dims = domains.len() as u32;
    let per = if dims <= 1 { n * n } else { n };
    let mut best: f64 = 0.0;
    let mut rng = Rng::new(0xC0FFEE);
    let at = |k: usize, (lo, hi): (f64, f64)| lo + (hi - lo) * k as f64 / (per - 1) as f64;
    for idx in 0..per.pow(dims) {
        let x: Vec<f64> = (0..domains.len())
            .map(|i| {
                let dom = domains[i].unwrap_or((-1.0, 1.0));
                at((idx / per.pow(i as u32)) % per, dom)
            })
            .collect();
        best = best.max(finite_or_zero(d.eval(&x)));
    }
    for _ in 0..4096 {
        let x: Vec<f64> = domains
            .iter()
            .map(|dom| {
                let (lo, hi) = dom.unwrap_or((-1.0, 1.0));
                rng.uniform(lo, hi)
            })
            .collect();
        best = best.max(finite_or_zero(d.eval(&x)));
    }
    best
}

/// The largest Lipschitz quotient |φ(x, θ̄) − φ(x, θ)| / |θ̄ − θ| at random points (x in the
/// domains, or over a few decades of both signs; θ over 10⁻³…10³, θ̄ near and far); 1 if none
/// is finite and positive. The sampled supremum M of a wild piece's bound.
pub fn sampled_lipschitz(phi: &Ex, domains: &[Domain], nonneg: bool) -> f64 {
    let mut rng = Rng::new(0x11F5);
    let mut best: f64 = 0.0;
    for _ in 0..4096 {
        let x: Vec<f64> = domains
            .iter()
            .map(|d| match d {
                Some((lo, hi)) => rng.uniform(*lo, *hi),
                None => rng.sign() * rng.decades(-2.0, 2.0),
            })
            .collect();
        let mut th = rng.decades(-3.0, 3.0);
        let mut bar = th + rng.sign() * rng.decades(-6.0, 0.0) * th.max(1.0);
        if !nonneg {
            th *= rng.sign();
            bar *= rng.sign();
        }
        let bar = if nonneg { bar.abs() } else { bar };
        let q = (phi.eval_at(&x, bar) - phi.eval_at(&x, th)).abs() / (bar - th).abs();
        best = best.max(finite_or_zero(q));
    }
    if best > 0.0 { best } else { 1.0 }
}

fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

// ---------------------------------------------------------------------------------------------
// Strategies.

/// The literals random expressions use.
const CONSTANTS: [f64; 14] = [
    1.0, 2.0, 3.0, 0.5, 0.1, 0.25, 10.0, 100.0, 0.001, 1.5, 2.5, 3.25, 7.0, 1e-6,
];

fn constant() -> impl Strategy<Value = f64> {
    (select(CONSTANTS.to_vec()), any::<bool>()).prop_map(|(c, neg)| if neg { -c } else { c })
}

/// An argument that is positive by its form: k + u², k + |u| or exp(u).
fn positive(inner: BoxedStrategy<Ex>) -> impl Strategy<Value = Ex> {
    let k = select(CONSTANTS.to_vec());
    (k, inner, 0..3u8).prop_map(|(k, u, form)| {
        let u = Box::new(u);
        match form {
            0 => Ex::Bin(Op::Add, Box::new(Ex::Num(k)), Box::new(Ex::Pow(u, 2))),
            1 => Ex::Bin(
                Op::Add,
                Box::new(Ex::Num(k)),
                Box::new(Ex::Call(Fn1::Abs, u)),
            ),
            _ => Ex::Call(Fn1::Exp, u),
        }
    })
}

/// A random signal expression over `n` signals.
pub fn expr(n: u8) -> BoxedStrategy<Ex> {
    grammar(n, false)
}

/// A random expression over `n` signals and, if `param`, the piece's parameter.
pub fn grammar(n: u8, param: bool) -> BoxedStrategy<Ex> {
    let leaf = if param {
        prop_oneof![
            3 => (0..n).prop_map(Ex::Sig),
            2 => constant().prop_map(Ex::Num),
            3 => Just(Ex::Par),
        ]
        .boxed()
    } else {
        prop_oneof![
            3 => (0..n).prop_map(Ex::Sig),
            2 => constant().prop_map(Ex::Num),
        ]
        .boxed()
    };
    leaf.prop_recursive(3, 12, 2, move |inner| {
        let bin = select(vec![Op::Add, Op::Sub, Op::Mul, Op::Min, Op::Max]);
        let safe = select(vec![
            Fn1::Exp,
            Fn1::Sin,
            Fn1::Cos,
            Fn1::Tanh,
            Fn1::Abs,
            Fn1::Sgn,
        ]);
        prop_oneof![
            4 => (bin, inner.clone(), inner.clone())
                .prop_map(|(op, u, v)| Ex::Bin(op, Box::new(u), Box::new(v))),
            1 => inner.clone().prop_map(|u| Ex::Neg(Box::new(u))),
            2 => (inner.clone(), select(vec![2, 3, 4, -1, -2, 5]))
                .prop_map(|(u, k)| Ex::Pow(Box::new(u), k)),
            3 => (safe, inner.clone()).prop_map(|(g, u)| Ex::Call(g, Box::new(u))),
            1 => (inner.clone(), positive(inner.clone()))
                .prop_map(|(u, v)| Ex::Bin(Op::Div, Box::new(u), Box::new(v))),
            1 => (select(vec![Fn1::Ln, Fn1::Sqrt]), positive(inner.clone()))
                .prop_map(|(g, u)| Ex::Call(g, Box::new(u))),
            // Raw partial forms, rarely: ln u, sqrt u, u / v.
            1 => (select(vec![Fn1::Ln, Fn1::Sqrt, Fn1::Exp]), inner.clone(), inner)
                .prop_map(|(g, u, v)| match g {
                    Fn1::Exp => Ex::Bin(Op::Div, Box::new(u), Box::new(v)),
                    _ => Ex::Call(g, Box::new(u)),
                }),
        ]
    })
    .boxed()
}

const SHAPES: [Shape; 11] = [
    Shape::Linear,
    Shape::Sin,
    Shape::Cos,
    Shape::Tanh,
    Shape::Decay,
    Shape::Log,
    Shape::Hyperbola,
    Shape::Min,
    Shape::Max,
    Shape::Kink,
    Shape::Rational,
];

fn piece(n: u8) -> impl Strategy<Value = Piece> {
    (
        prop_oneof![1 => Just(Shape::Wild), 3 => select(SHAPES.to_vec())],
        expr(n),
        expr(n),
        grammar(n, true),
        constant(),
        select(MULTIPLES.to_vec()),
        any::<bool>(),
    )
        .prop_map(|(shape, phi, psi, wild, k, multiple, constant)| Piece {
            shape,
            phi: if shape == Shape::Wild { wild } else { phi },
            psi,
            k,
            multiple,
            constant,
        })
}

const DOMAINS: [(f64, f64); 8] = [
    (-1.0, 1.0),
    (0.0, 2.0),
    (-3.0, 0.5),
    (0.1, 10.0),
    (-10.0, 10.0),
    (1.0, 1.5),
    (-0.5, 0.0),
    (2.0, 5.0),
];

fn domain() -> impl Strategy<Value = Domain> {
    prop_oneof![1 => Just(None), 1 => select(DOMAINS.to_vec()).prop_map(Some)]
}

/// Parameter ranges: containing 0 at an end or inside, and one without it (the claims then
/// cover the hull [0, 2]).
const RANGES: [(f64, f64); 5] = [(0.0, 1.0), (0.0, 5.0), (-2.0, 3.0), (-0.5, 0.5), (1.0, 2.0)];

fn declared() -> impl Strategy<Value = Declared> {
    prop_oneof![
        2 => Just(Declared::Free),
        2 => Just(Declared::NonNeg),
        1 => select(RANGES.to_vec()).prop_map(|(lo, hi)| Declared::Range(lo, hi)),
    ]
}

/// A random case: 1–2 signals with optional domains, 1–2 parameters (free, ≥ 0 or in a
/// range), one piece each, an optional θ-free offset.
pub fn case() -> impl Strategy<Value = Case> {
    (1..=2u8, 1..=2usize).prop_flat_map(|(n, p)| {
        (
            proptest::collection::vec(domain(), usize::from(n)),
            proptest::collection::vec((declared(), piece(n)), p),
            proptest::option::of(expr(n)),
            proptest::bool::weighted(0.25),
        )
            .prop_map(|(domains, params, offset, derived)| Case {
                domains,
                params,
                offset,
                derived,
            })
    })
}

// ---------------------------------------------------------------------------------------------
// Cross-examination.

/// Why a verdict is wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum Disagreement {
    /// The claim was proved but is certainly violated at this point.
    ProvedButViolated {
        /// The claim's name.
        claim: String,
        /// The point.
        point: Point,
        /// Interval enclosures of lhs and rhs there (lhs.lo > rhs.hi).
        lhs: Interval,
        /// See `lhs`.
        rhs: Interval,
    },
    /// The claim was refuted with a counterexample that is not one.
    BogusCounterexample {
        /// The claim's name.
        claim: String,
        /// The counterexample.
        point: Point,
        /// What is wrong with it.
        why: String,
    },
    /// The verifier panicked on a spec that compiles.
    Panicked {
        /// The panic message.
        message: String,
    },
}

impl fmt::Display for Disagreement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Disagreement::ProvedButViolated {
                claim,
                point,
                lhs,
                rhs,
            } => write!(
                f,
                "`{claim}` is PROVED but violated at {}: lhs ∈ [{:e}, {:e}] > rhs ∈ [{:e}, {:e}]",
                show(point),
                lhs.lo,
                lhs.hi,
                rhs.lo,
                rhs.hi
            ),
            Disagreement::BogusCounterexample { claim, point, why } => write!(
                f,
                "`{claim}` is REFUTED at {}, which is no counterexample: {why}",
                show(point)
            ),
            Disagreement::Panicked { message } => write!(f, "the verifier panicked: {message}"),
        }
    }
}

fn show(p: &Point) -> String {
    format!(
        "signals {:?}, e = {:?}, θ then θ̄ {:?}",
        p.signals, p.error, p.params
    )
}

/// The rigorous enclosures of a claim's two-point sides at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Enclosure {
    /// The left side's.
    pub lhs: Interval,
    /// The right side's.
    pub rhs: Interval,
    /// What the enclosures on the way (every node the sides use) say of the point.
    pub state: State,
}

/// What a point evaluation's intermediate enclosures say about it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// Every enclosure is finite: the result is evidence.
    Finite,
    /// Some value overflowed f64 (an enclosure with one infinite end, or [∞, ∞]): the exact
    /// value is finite but outward rounding has no bound for it, so the result is no evidence
    /// either way (`exp(709.2)·2` encloses as [∞, ∞] today, not [f64::MAX, ∞)).
    Overflow,
    /// Some enclosure is the whole line with no overflow before it: ln 0, 1/0, sqrt(−1) — the
    /// point is outside f's domain.
    Undefined,
}

impl Enclosure {
    /// lhs > rhs for the exact reals: finite all the way and lhs.lo > rhs.hi.
    pub fn violated(&self) -> bool {
        self.state == State::Finite && self.lhs.lo > self.rhs.hi
    }
}

fn state(enc: &[Interval]) -> State {
    let overflow = |i: &Interval| {
        i.lo == f64::INFINITY || i.hi == f64::NEG_INFINITY || (i.lo.is_finite() != i.hi.is_finite())
    };
    if enc.iter().any(overflow) {
        State::Overflow
    } else if enc.iter().any(|i| !i.lo.is_finite() || !i.hi.is_finite()) {
        State::Undefined
    } else {
        State::Finite
    }
}

/// Evaluates a claim's two-point sides at a point with outward-rounded intervals.
pub fn enclose(pb: &Problem, claim: &Claim, pt: &Point) -> Enclosure {
    let b = Boxed {
        signals: pt.signals.iter().copied().map(Interval::point).collect(),
        error: Some(Interval::point(pt.error)),
        params: pt.params.iter().copied().map(Interval::point).collect(),
    };
    let (l, r) = claim.falsify;
    let used = pb.graph.reachable_from(&[l, r]);
    let ids: Vec<Id> = (0..used.len())
        .filter(|&i| used[i])
        .map(|i| Id(i as u32))
        .collect();
    let enc = interval::eval(&pb.graph, &ids, &b);
    let at = |id: Id| enc[ids.iter().position(|&i| i == id).unwrap_or(0)];
    Enclosure {
        lhs: at(l),
        rhs: at(r),
        state: state(&enc),
    }
}

/// The enclosures at the point if the claim is certainly violated there; an f64 pre-check
/// with no tolerance keeps it cheap.
pub fn certain(pb: &Problem, claim: &Claim, pt: &Point) -> Option<Enclosure> {
    let (l, r) = sides(pb, claim.falsify, pt);
    if l.partial_cmp(&r) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let e = enclose(pb, claim, pt);
    e.violated().then_some(e)
}

/// How hard to attack a proved claim.
#[derive(Clone, Copy, Debug)]
pub struct Attack {
    /// Random points.
    pub samples: usize,
    /// Points of local refinement around each of the best 16.
    pub refine: usize,
    /// The seed.
    pub seed: u64,
}

impl Default for Attack {
    fn default() -> Self {
        Attack {
            samples: 6_000,
            refine: 150,
            seed: 0xA77AC,
        }
    }
}

/// The spec's constants (±, and nudged by a relative 10⁻⁹ and by ±1): where kinks, jumps and
/// roots of denominators tend to sit.
fn specials(pb: &Problem) -> Vec<f64> {
    let mut set = BTreeSet::new();
    for n in pb.graph.nodes() {
        if let Node::Const(k) = *n {
            let c = pb.graph.constant_at(k).value;
            if c.is_finite() && c != 0.0 {
                for v in [c, c * (1.0 + 1e-9), c * (1.0 - 1e-9), c + 1.0, c - 1.0] {
                    set.insert(v.to_bits());
                    set.insert((-v).to_bits());
                }
            }
        }
    }
    set.into_iter().map(f64::from_bits).take(256).collect()
}

struct Sampler<'a> {
    pb: &'a Problem,
    claim: &'a Claim,
    specials: Vec<f64>,
    rng: Rng,
}

impl Sampler<'_> {
    /// A real over all of ℝ: zeros, tiny, ordinary, huge magnitudes and the spec's constants.
    fn real(&mut self) -> f64 {
        let r = &mut self.rng;
        let u = r.unit();
        if u < 0.06 {
            0.0
        } else if u < 0.12 {
            r.sign() * r.decades(-300.0, -8.0)
        } else if u < 0.22 && !self.specials.is_empty() {
            let k = (r.next_u64() % self.specials.len() as u64) as usize;
            self.specials[k]
        } else if u < 0.3 {
            r.sign() * r.decades(3.0, 12.0)
        } else {
            r.sign() * r.decades(-4.0, 3.0)
        }
    }

    /// A value in [lo, hi]: its ends, their neighbours, zero if inside, uniform, or a special.
    fn within(&mut self, lo: f64, hi: f64) -> f64 {
        let u = self.rng.unit();
        let v = if u < 0.08 {
            lo
        } else if u < 0.16 {
            hi
        } else if u < 0.2 {
            lo.next_up()
        } else if u < 0.24 {
            hi.next_down()
        } else if u < 0.3 {
            0.0
        } else if u < 0.4 {
            self.real()
        } else {
            self.rng.uniform(lo, hi)
        };
        v.clamp(lo, hi)
    }

    fn theta(&mut self, d: &ParamDomain) -> f64 {
        match d.bounded() {
            Some((lo, hi)) if self.rng.chance(0.5) => self.within(lo, hi),
            _ => {
                let v = self.real();
                d.fold(v)
            }
        }
    }

    fn point(&mut self) -> Point {
        let pb = self.pb;
        let p = pb.params.len();
        let signals = (0..pb.signals.len())
            .map(|i| match pb.domains.get(i).copied().flatten() {
                Some((lo, hi)) => self.within(lo, hi),
                None => self.real(),
            })
            .collect();
        let error = self.real();
        let mut params: Vec<f64> = pb.params.iter().map(|d| self.theta(d)).collect();
        params.extend_from_within(..);
        for &j in &self.claim.moved {
            let j = usize::from(j);
            let d = &pb.params[j];
            let th = params[j];
            let r = &mut self.rng;
            let bar = match r.unit() {
                u if u < 0.4 => self.theta(d),
                u if u < 0.5 => th.next_up(),
                u if u < 0.55 => -th,
                _ => th + r.sign() * r.decades(-14.0, 1.0) * th.abs().max(1.0),
            };
            params[p + j] = d.fold(bar);
        }
        Point {
            signals,
            error,
            params,
        }
    }

    fn perturb(&mut self, at: &Point) -> Point {
        let pb = self.pb;
        let mut q = at.clone();
        let r = &mut self.rng;
        let scale = r.decades(-12.0, 0.0);
        let jiggle = |x: &mut f64, r: &mut Rng| {
            *x = *x * (1.0 + scale * r.uniform(-1.0, 1.0)) + scale * r.uniform(-1.0, 1.0);
        };
        for (i, x) in q.signals.iter_mut().enumerate() {
            jiggle(x, r);
            if let Some((lo, hi)) = pb.domains.get(i).copied().flatten() {
                *x = x.clamp(lo, hi);
            }
        }
        jiggle(&mut q.error, r);
        let p = pb.params.len();
        for (j, x) in q.params.iter_mut().enumerate() {
            jiggle(x, r);
            *x = pb.params[j % p].fold(*x);
        }
        q
    }
}

fn score(pb: &Problem, claim: &Claim, pt: &Point) -> f64 {
    let (l, r) = sides(pb, claim.falsify, pt);
    if !(l.is_finite() && r.is_finite()) {
        f64::NEG_INFINITY
    } else if r > 0.0 {
        l / r
    } else if l > 0.0 {
        f64::MAX
    } else {
        0.0
    }
}

/// Attacks a claim by dense sampling and local refinement; returns a certain violation.
pub fn attack(pb: &Problem, claim: &Claim, how: Attack) -> Option<(Point, Enclosure)> {
    let mut s = Sampler {
        pb,
        claim,
        specials: specials(pb),
        rng: Rng::new(how.seed),
    };
    let mut best: Vec<(f64, Point)> = Vec::new();
    for _ in 0..how.samples {
        let pt = s.point();
        if let Some(e) = certain(pb, claim, &pt) {
            return Some((pt, e));
        }
        best.push((score(pb, claim, &pt), pt));
        if best.len() > 128 {
            best.sort_by(|a, b| b.0.total_cmp(&a.0));
            best.truncate(16);
        }
    }
    best.sort_by(|a, b| b.0.total_cmp(&a.0));
    best.truncate(16);
    for (mut sc, mut pt) in best {
        for _ in 0..how.refine {
            let q = s.perturb(&pt);
            if let Some(e) = certain(pb, claim, &q) {
                return Some((q, e));
            }
            let sq = score(pb, claim, &q);
            if sq > sc {
                (sc, pt) = (sq, q);
            }
        }
    }
    None
}

/// Audits a counterexample: in the claim's domain and certainly a violation. `Ok(false)` when
/// it cannot be decided in f64 intervals (a value on the way overflows).
pub fn audit(pb: &Problem, claim: &Claim, cx: &Counterexample) -> Result<bool, String> {
    let pt = &cx.point;
    let p = pb.params.len();
    if pt.signals.len() != pb.signals.len() || pt.params.len() != 2 * p {
        return Err("the point has the wrong number of coordinates".into());
    }
    let all = pt.signals.iter().chain(&pt.params).chain([&pt.error]);
    if let Some(v) = all.into_iter().find(|v| !v.is_finite()) {
        return Err(format!("a coordinate is not finite: {v}"));
    }
    for (i, &x) in pt.signals.iter().enumerate() {
        if let Some((lo, hi)) = pb.domains.get(i).copied().flatten()
            && !(lo <= x && x <= hi)
        {
            return Err(format!(
                "`{}` = {x:?} is outside its domain [{lo}, {hi}]",
                pb.signals[i]
            ));
        }
    }
    for (j, &v) in pt.params.iter().enumerate() {
        let d = &pb.params[j % p];
        if !d.admits(v) {
            return Err(format!(
                "`{}` = {v:?} is outside {}",
                d.name,
                d.range.describe(&d.name)
            ));
        }
    }
    if cx.checked == claim.what && claim.form == Form::Derivative {
        // A refutation by the mean value theorem: its own certificate, re-run.
        return if crate::prove::mean_value::certifies(pb, claim, pt) {
            Ok(true)
        } else {
            Err("the mean-value certificate does not hold there".into())
        };
    }
    let e = enclose(pb, claim, pt);
    let (l, r) = (e.lhs, e.rhs);
    match e.state {
        State::Overflow => Ok(false),
        _ if e.violated() => Ok(true),
        State::Undefined => Err(format!(
            "f is undefined there (an enclosure on the way is the whole line): \
             lhs ∈ [{:e}, {:e}], rhs ∈ [{:e}, {:e}]",
            l.lo, l.hi, r.lo, r.hi
        )),
        State::Finite => Err(format!(
            "not a certain violation: lhs ∈ [{:e}, {:e}], rhs ∈ [{:e}, {:e}]",
            l.lo, l.hi, r.lo, r.hi
        )),
    }
}

/// Cross-examines one verdict: attacks a proof, audits a refutation, accepts an unknown.
pub fn cross_examine(pb: &Problem, verdict: &Verdict, how: Attack) -> Option<Disagreement> {
    cross_examined(pb, verdict, how).err()
}

/// [`cross_examine`], with `Ok(false)` for a counterexample that cannot be audited in f64
/// intervals (a value on the way overflows).
pub fn cross_examined(pb: &Problem, verdict: &Verdict, how: Attack) -> Result<bool, Disagreement> {
    let claim = &verdict.claim;
    match &verdict.outcome {
        Outcome::Proved { .. } => match attack(pb, claim, how) {
            Some((point, e)) => Err(Disagreement::ProvedButViolated {
                claim: claim.name.clone(),
                point,
                lhs: e.lhs,
                rhs: e.rhs,
            }),
            None => Ok(true),
        },
        Outcome::Refuted(cx) => {
            audit(pb, claim, cx).map_err(|why| Disagreement::BogusCounterexample {
                claim: claim.name.clone(),
                point: cx.point.clone(),
                why,
            })
        }
        Outcome::Unknown { .. } => Ok(true),
    }
}

/// The verdict class of an outcome, for counting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// `Proved`.
    Proved,
    /// `Refuted`.
    Refuted,
    /// `Unknown`.
    Unknown,
}

impl Class {
    fn of(o: &Outcome) -> Class {
        match o {
            Outcome::Proved { .. } => Class::Proved,
            Outcome::Refuted(_) => Class::Refuted,
            Outcome::Unknown { .. } => Class::Unknown,
        }
    }
}

/// One claim's examined result.
#[derive(Clone, Debug)]
pub struct Examined {
    /// The claim's name.
    pub name: String,
    /// The parameter a coordinate claim is about (`None` for the θ = 0 claim).
    pub param: Option<u16>,
    /// The verdict class.
    pub class: Class,
    /// The verdict, printed.
    pub verdict: String,
    /// How long the verifier took.
    pub time: Duration,
    /// What is wrong with the verdict, if anything.
    pub disagreement: Option<Disagreement>,
    /// A counterexample the audit cannot decide in f64 intervals (an overflow on the way).
    pub unaudited: bool,
}

impl Examined {
    /// Whether the claim is about the declared or derived bounds: a coordinate claim, or the
    /// θ = 0 claim.
    pub fn is_bound(&self) -> bool {
        self.param.is_some() || self.name.contains(": θ = ")
    }
}

/// The result of examining one spec.
#[derive(Clone, Debug)]
pub enum Examination {
    /// The generator rejected the spec (first line of its diagnostics).
    Rejected(String),
    /// Every claim, decided and cross-examined.
    Checked(Vec<Examined>),
    /// The verifier panicked.
    Panicked(String),
}

impl Examination {
    /// The names of the refuted bound claims (a coordinate bound or the θ = 0 claim; not the
    /// side claims such as f(x, 0) being defined, which no bound can make true).
    pub fn refuted_bounds(&self) -> Vec<&str> {
        match self {
            Examination::Checked(claims) => claims
                .iter()
                .filter(|c| c.class == Class::Refuted && c.is_bound())
                .map(|c| c.name.as_str())
                .collect(),
            _ => Vec::new(),
        }
    }

    /// Every disagreement.
    pub fn disagreements(&self) -> Vec<Disagreement> {
        match self {
            Examination::Rejected(_) => Vec::new(),
            Examination::Panicked(m) => vec![Disagreement::Panicked { message: m.clone() }],
            Examination::Checked(v) => v.iter().filter_map(|e| e.disagreement.clone()).collect(),
        }
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// The campaign's budget for the verifier: about 10–50 ms per claim.
pub fn small_budget() -> Budget {
    Budget {
        samples: 1_000,
        z3_timeout_ms: 300,
        boxes: 1_000,
        seed: 0x5EED,
    }
}

/// Compiles a spec, decides every claim under `budget` and cross-examines each verdict.
pub fn examine(spec: &str, budget: Budget, how: Attack) -> Examination {
    let compiled = match lac_generator::compile_str("case.lac", spec) {
        Ok(c) => c,
        Err(d) => {
            let text = d.to_string();
            let first = text.lines().find(|l| l.contains("error")).unwrap_or("");
            return Examination::Rejected(first.trim().to_string());
        }
    };
    let run = catch_unwind(AssertUnwindSafe(|| {
        let pb = claim::claims(&compiled);
        let verdicts = prove::check_all(&pb, budget);
        (pb, verdicts)
    }));
    let (pb, verdicts) = match run {
        Ok(r) => r,
        Err(p) => return Examination::Panicked(panic_message(&*p)),
    };
    let examined = verdicts
        .iter()
        .map(|v| {
            let r = cross_examined(&pb, v, how);
            Examined {
                name: v.claim.name.clone(),
                param: v.claim.param,
                class: Class::of(&v.outcome),
                verdict: v.to_string(),
                time: v.time,
                unaudited: r == Ok(false),
                disagreement: r.err(),
            }
        })
        .collect();
    Examination::Checked(examined)
}

// ---------------------------------------------------------------------------------------------
// Counting.

/// Proved / total for one kind of claim.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rate {
    /// Claims of that kind.
    pub claims: u64,
    /// Of which proved.
    pub proved: u64,
    /// Of which refuted.
    pub refuted: u64,
}

impl Rate {
    fn add(&mut self, c: Class) {
        self.claims += 1;
        self.proved += u64::from(c == Class::Proved);
        self.refuted += u64::from(c == Class::Refuted);
    }
}

impl fmt::Display for Rate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let pct = 100.0 * self.proved as f64 / (self.claims.max(1)) as f64;
        write!(
            f,
            "{} of {} proved ({pct:.1}%), {} refuted",
            self.proved, self.claims, self.refuted
        )
    }
}

/// The campaign's counts.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    /// Cases generated.
    pub cases: u64,
    /// Cases the generator rejected.
    pub rejected: u64,
    /// Cases where the verifier panicked.
    pub panicked: u64,
    /// Claims decided.
    pub claims: u64,
    /// Claims proved.
    pub proved: u64,
    /// Claims refuted.
    pub refuted: u64,
    /// Claims unknown.
    pub unknown: u64,
    /// Disagreements (including panics).
    pub disagreements: u64,
    /// Counterexamples the audit could not decide (an overflow on the way).
    pub unaudited: u64,
    /// Pointwise bounds at ≥ 1.1× (true by construction).
    pub true_claims: Rate,
    /// Pointwise bounds at exactly 1× (true, tight).
    pub tight_claims: Rate,
    /// Sampled constant bounds at ≥ 1.1× (likely true).
    pub likely_claims: Rate,
    /// The rest (multiples below 1, partial expressions).
    pub other_claims: Rate,
    /// Claims with a wild piece (random f, sampled constant bound).
    pub wild_claims: Rate,
    /// Claims of bounds the generator derived (`bounds auto`): a refuted one is its bug.
    pub derived_claims: Rate,
    /// The verifier's time over all claims.
    pub time: Duration,
    /// Rejection reasons by their first words, with counts (the ten most common are printed).
    pub reasons: std::collections::BTreeMap<String, u64>,
}

impl Tally {
    /// Adds a case and its examination.
    pub fn record(&mut self, case: &Case, ex: &Examination) {
        self.cases += 1;
        match ex {
            Examination::Rejected(why) => {
                self.rejected += 1;
                *self.reasons.entry(reason(why)).or_default() += 1;
            }
            Examination::Panicked(_) => {
                self.panicked += 1;
                self.disagreements += 1;
            }
            Examination::Checked(claims) => {
                for c in claims {
                    self.claim(case, c);
                }
            }
        }
    }

    fn claim(&mut self, case: &Case, c: &Examined) {
        self.claims += 1;
        self.time += c.time;
        match c.class {
            Class::Proved => self.proved += 1,
            Class::Refuted => self.refuted += 1,
            Class::Unknown => self.unknown += 1,
        }
        self.disagreements += u64::from(c.disagreement.is_some());
        self.unaudited += u64::from(c.unaudited);
        let truth = match c.param {
            Some(j) => case.truth(usize::from(j)),
            None => case.truth_at_zero(),
        };
        match truth {
            Truth::True => self.true_claims.add(c.class),
            Truth::Tight => self.tight_claims.add(c.class),
            Truth::Likely => self.likely_claims.add(c.class),
            Truth::Unclear => self.other_claims.add(c.class),
            Truth::Wild => self.wild_claims.add(c.class),
            Truth::Derived if c.is_bound() => self.derived_claims.add(c.class),
            Truth::Derived => self.other_claims.add(c.class),
        }
    }
}

/// A rejection message without its variable parts (names, numbers), to group by.
fn reason(why: &str) -> String {
    // The headline of the first error: `error: {message}`, then its ` --> file:line:col`.
    let first = why.lines().next().unwrap_or(why);
    let msg = first.strip_prefix("error: ").unwrap_or(first);
    msg.split(['`', ';', ',', '('])
        .next()
        .unwrap_or("")
        .trim()
        .chars()
        .take(60)
        .collect()
}

impl fmt::Display for Tally {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "campaign: {} cases: {} rejected by the generator, {} panicked; {} claims: \
             {} proved, {} refuted ({} not auditable: overflow), {} unknown; {} disagreements",
            self.cases,
            self.rejected,
            self.panicked,
            self.claims,
            self.proved,
            self.refuted,
            self.unaudited,
            self.unknown,
            self.disagreements
        )?;
        writeln!(
            f,
            "  true by construction (pointwise, ≥ 1.1×): {}",
            self.true_claims
        )?;
        writeln!(
            f,
            "  true and tight (pointwise, 1×):            {}",
            self.tight_claims
        )?;
        writeln!(
            f,
            "  likely true (sampled constant, ≥ 1.1×):    {}",
            self.likely_claims
        )?;
        writeln!(
            f,
            "  other (< 1×, or partial φ, ψ):             {}",
            self.other_claims
        )?;
        writeln!(
            f,
            "  wild (random f, sampled constant bound):   {}",
            self.wild_claims
        )?;
        writeln!(
            f,
            "  derived by the generator (bounds auto):    {}",
            self.derived_claims
        )?;
        let ms = self.time.as_secs_f64() * 1e3 / self.claims.max(1) as f64;
        writeln!(f, "  verifier time: {ms:.1} ms per claim")?;
        let mut reasons: Vec<_> = self.reasons.iter().collect();
        reasons.sort_by(|a, b| b.1.cmp(a.1));
        for (r, n) in reasons.into_iter().take(10) {
            writeln!(f, "  rejected {n:>5}× {r}")?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// A watchdog for hangs.

/// Exits the process with the spec in hand if one case runs longer than its limit: a hang in
/// the verifier is a finding too, and it cannot be interrupted in-process.
pub struct Watchdog {
    current: Arc<Mutex<Option<(Instant, String)>>>,
}

impl Watchdog {
    /// Starts the watchdog thread.
    pub fn start(limit: Duration) -> Watchdog {
        let current: Arc<Mutex<Option<(Instant, String)>>> = Arc::new(Mutex::new(None));
        let seen = Arc::clone(&current);
        std::thread::spawn(move || {
            loop {
                std::thread::sleep(Duration::from_millis(500));
                let guard = seen.lock().unwrap_or_else(|e| e.into_inner());
                if let Some((since, spec)) = guard.as_ref()
                    && since.elapsed() > limit
                {
                    eprintln!("campaign: the verifier hangs (> {limit:?}) on this spec:\n{spec}");
                    std::process::exit(3);
                }
            }
        });
        Watchdog { current }
    }

    /// Runs `f` under watch, naming `spec` if it hangs.
    pub fn watch<T>(&self, spec: &str, f: impl FnOnce() -> T) -> T {
        self.set(Some((Instant::now(), spec.to_string())));
        let r = f();
        self.set(None);
        r
    }

    fn set(&self, v: Option<(Instant, String)>) {
        *self.current.lock().unwrap_or_else(|e| e.into_inner()) = v;
    }
}
