//! The axiom schemas of the SMT translation, listed once, as data.
//!
//! z3 knows nothing of exp, ln, sqrt, sin, cos and tanh: the translator ([`crate::prove::smt`]) gives
//! each application y = f(u) a fresh constant and asserts these schemas about it, the
//! [`Unary`] ones for every application and the [`Pairwise`] ones for every ordered pair of
//! applications. Each schema is written once, generically over [`Arith`], so the same text is
//! turned into z3 formulas (`impl Arith for z3::ast::Real`) and evaluated at concrete points
//! with outward-rounded enclosures ([`Enclosure`]), which is how the property tests
//! (`verify/tests/axioms.rs`) check that each one is sound: true for the real functions at
//! every real argument. A schema that is false somewhere lets z3 "prove" false bounds.
//!
//! Where a function is undefined (ln u for u ≤ 0, sqrt u for u < 0) the translator's y is an
//! unconstrained constant, so a schema must hold for *any* y there: such schemas are
//! implications whose premise puts u in the domain.

use lac_generator::ir::Fun;
use z3::ast::{Bool, Real};

/// The arithmetic an axiom is written in: real terms with comparisons and connectives.
pub trait Arith: Sized {
    /// Truth values (z3 formulas, or [`Truth`] for enclosures).
    type Bool;
    /// The rational `num / den`.
    fn ratio(num: i32, den: u32) -> Self;
    /// self + other.
    fn plus(&self, other: &Self) -> Self;
    /// self − other.
    fn minus(&self, other: &Self) -> Self;
    /// self · other.
    fn times(&self, other: &Self) -> Self;
    /// self ≤ other.
    fn at_most(&self, other: &Self) -> Self::Bool;
    /// self < other.
    fn below(&self, other: &Self) -> Self::Bool;
    /// self = other.
    fn same(&self, other: &Self) -> Self::Bool;
    /// The conjunction of `parts`.
    fn all(parts: Vec<Self::Bool>) -> Self::Bool;
    /// premise ⇒ conclusion.
    fn imply(premise: Self::Bool, conclusion: Self::Bool) -> Self::Bool;
}

fn int<T: Arith>(n: i32) -> T {
    T::ratio(n, 1)
}

fn square<T: Arith>(x: &T) -> T {
    x.times(x)
}

/// −1 ≤ y ≤ 1.
fn unit_bounded<T: Arith>(y: &T) -> T::Bool {
    T::all(vec![int::<T>(-1).at_most(y), y.at_most(&int(1))])
}

/// Where `f` is defined, if not everywhere: sqrt for u ≥ 0, ln for u > 0.
pub fn domain<T: Arith>(f: Fun, u: &T) -> Option<T::Bool> {
    match f {
        Fun::Sqrt => Some(int::<T>(0).at_most(u)),
        Fun::Ln => Some(int::<T>(0).below(u)),
        _ => None,
    }
}

/// `fact`, for u in the domain of `f`.
fn in_domain<T: Arith>(f: Fun, u: &T, fact: T::Bool) -> T::Bool {
    match domain(f, u) {
        Some(d) => T::imply(d, fact),
        None => fact,
    }
}

/// A fact about one application y = f(u).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unary {
    /// e^u > 0.
    ExpPositive,
    /// e^u ≥ 1 + u (the tangent at 0).
    ExpAboveTangent,
    /// u ≤ 0 ⇒ e^u ≤ 1.
    ExpAtMostOne,
    /// u ≥ 0 ⇒ e^u ≥ 1.
    ExpAtLeastOne,
    /// u < 1 ⇒ e^u·(1 − u) ≤ 1 (e^u ≤ 1/(1 − u), from e^{−u} ≥ 1 − u).
    ExpBelowReciprocal,
    /// |sin u| ≤ 1.
    SinBounded,
    /// sin² u ≤ u².
    SinBelowIdentity,
    /// |cos u| ≤ 1.
    CosBounded,
    /// cos u ≥ 1 − u²/2.
    CosAboveParabola,
    /// −1 < tanh u < 1.
    TanhBounded,
    /// tanh(u)·u ≥ 0.
    TanhSameSign,
    /// tanh² u ≤ u².
    TanhBelowIdentity,
    /// u ≥ 0 ⇒ sqrt u ≥ 0.
    SqrtNonNegative,
    /// u ≥ 0 ⇒ (sqrt u)² = u.
    SqrtSquared,
    /// u > 0 ⇒ ln u ≤ u − 1 (the tangent at 1).
    LnBelowTangent,
    /// u > 0 ⇒ u·ln u ≥ u − 1 (ln u ≥ 1 − 1/u).
    LnAboveSecant,
}

/// Every unary schema, asserted for each application of its function.
pub const UNARY: [Unary; 16] = [
    Unary::ExpPositive,
    Unary::ExpAboveTangent,
    Unary::ExpAtMostOne,
    Unary::ExpAtLeastOne,
    Unary::ExpBelowReciprocal,
    Unary::SinBounded,
    Unary::SinBelowIdentity,
    Unary::CosBounded,
    Unary::CosAboveParabola,
    Unary::TanhBounded,
    Unary::TanhSameSign,
    Unary::TanhBelowIdentity,
    Unary::SqrtNonNegative,
    Unary::SqrtSquared,
    Unary::LnBelowTangent,
    Unary::LnAboveSecant,
];

impl Unary {
    /// The function the schema is about.
    pub fn fun(self) -> Fun {
        use Unary::*;
        match self {
            ExpPositive | ExpAboveTangent | ExpAtMostOne | ExpAtLeastOne | ExpBelowReciprocal => {
                Fun::Exp
            }
            SinBounded | SinBelowIdentity => Fun::Sin,
            CosBounded | CosAboveParabola => Fun::Cos,
            TanhBounded | TanhSameSign | TanhBelowIdentity => Fun::Tanh,
            SqrtNonNegative | SqrtSquared => Fun::Sqrt,
            LnBelowTangent | LnAboveSecant => Fun::Ln,
        }
    }

    /// The schema as a formula, for test reports.
    pub fn name(self) -> &'static str {
        use Unary::*;
        match self {
            ExpPositive => "exp u > 0",
            ExpAboveTangent => "exp u ≥ 1 + u",
            ExpAtMostOne => "u ≤ 0 ⇒ exp u ≤ 1",
            ExpAtLeastOne => "u ≥ 0 ⇒ exp u ≥ 1",
            ExpBelowReciprocal => "u < 1 ⇒ exp u·(1 − u) ≤ 1",
            SinBounded => "|sin u| ≤ 1",
            SinBelowIdentity => "sin² u ≤ u²",
            CosBounded => "|cos u| ≤ 1",
            CosAboveParabola => "cos u ≥ 1 − u²/2",
            TanhBounded => "−1 < tanh u < 1",
            TanhSameSign => "tanh(u)·u ≥ 0",
            TanhBelowIdentity => "tanh² u ≤ u²",
            SqrtNonNegative => "u ≥ 0 ⇒ sqrt u ≥ 0",
            SqrtSquared => "u ≥ 0 ⇒ (sqrt u)² = u",
            LnBelowTangent => "u > 0 ⇒ ln u ≤ u − 1",
            LnAboveSecant => "u > 0 ⇒ u·ln u ≥ u − 1",
        }
    }

    /// The schema at u with y = f(u).
    pub fn holds<T: Arith>(self, u: &T, y: &T) -> T::Bool {
        use Unary::*;
        let (zero, one) = (int::<T>(0), int::<T>(1));
        let fact = match self {
            ExpPositive => zero.below(y),
            ExpAboveTangent => one.plus(u).at_most(y),
            ExpAtMostOne => T::imply(u.at_most(&zero), y.at_most(&one)),
            ExpAtLeastOne => T::imply(zero.at_most(u), one.at_most(y)),
            ExpBelowReciprocal => T::imply(u.below(&one), y.times(&one.minus(u)).at_most(&one)),
            SinBounded | CosBounded => unit_bounded(y),
            SinBelowIdentity | TanhBelowIdentity => square(y).at_most(&square(u)),
            CosAboveParabola => one.minus(&T::ratio(1, 2).times(&square(u))).at_most(y),
            TanhBounded => T::all(vec![int::<T>(-1).below(y), y.below(&one)]),
            TanhSameSign => zero.at_most(&y.times(u)),
            SqrtNonNegative => zero.at_most(y),
            SqrtSquared => square(y).same(u),
            LnBelowTangent => y.at_most(&u.minus(&one)),
            LnAboveSecant => u.minus(&one).at_most(&u.times(y)),
        };
        in_domain(self.fun(), u, fact)
    }
}

/// A fact about two applications y₁ = f(u₁), y₂ = g(u₂), asserted for both orders of each
/// pair (so a schema states one order, u₁ ≤ u₂, and the other follows by symmetry).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pairwise {
    /// u₁ ≤ u₂ ⇒ f(u₁) ≤ f(u₂), for u₁ in the domain of f.
    Monotone(Fun),
    /// The mean-value bounds of exp: u₁ ≤ u₂ ⇒ e^{u₁}(u₂ − u₁) ≤ e^{u₂} − e^{u₁} ≤ e^{u₂}(u₂ − u₁).
    ExpMeanValue,
    /// The mean-value bounds of ln: 0 < u₁ ≤ u₂ ⇒ (u₂ − u₁)/u₂ ≤ ln u₂ − ln u₁ ≤ (u₂ − u₁)/u₁,
    /// multiplied out as u₁(ln u₂ − ln u₁) ≤ u₂ − u₁ ≤ u₂(ln u₂ − ln u₁).
    LnMeanValue,
    /// 1-Lipschitz: u₁ ≤ u₂ ⇒ |f(u₂) − f(u₁)| ≤ u₂ − u₁.
    Lipschitz(Fun),
    /// sin² u + cos² u = 1: u₁ = u₂ ⇒ sin² u₁ + cos² u₂ = 1 (instantiated only for the same
    /// argument term).
    Pythagoras,
}

/// An identity the translator rewrites by, so that z3 sees one argument where the spec wrote
/// two: f(2u) in terms of s = sin u and c = cos u (then Pythagoras ties s and c). A C written
/// with sin(2q)/2 meets an Ḣ with sin q·cos q this way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DoubleAngle {
    /// sin 2u = 2·sin u·cos u.
    Sin,
    /// cos 2u = cos² u − sin² u.
    Cos,
}

/// Every double-angle identity.
pub const DOUBLE_ANGLE: [DoubleAngle; 2] = [DoubleAngle::Sin, DoubleAngle::Cos];

impl DoubleAngle {
    /// The identity for f(2u), if f has one.
    pub fn of(f: Fun) -> Option<DoubleAngle> {
        match f {
            Fun::Sin => Some(DoubleAngle::Sin),
            Fun::Cos => Some(DoubleAngle::Cos),
            _ => None,
        }
    }

    /// The function of 2u.
    pub fn fun(self) -> Fun {
        match self {
            DoubleAngle::Sin => Fun::Sin,
            DoubleAngle::Cos => Fun::Cos,
        }
    }

    /// f(2u) from s = sin u and c = cos u.
    pub fn expand<T: Arith>(self, s: &T, c: &T) -> T {
        match self {
            DoubleAngle::Sin => int::<T>(2).times(s).times(c),
            DoubleAngle::Cos => square(c).minus(&square(s)),
        }
    }

    /// The identity as a formula, for test reports.
    pub fn name(self) -> &'static str {
        match self {
            DoubleAngle::Sin => "sin 2u = 2·sin u·cos u",
            DoubleAngle::Cos => "cos 2u = cos² u − sin² u",
        }
    }
}

/// An identity the translator rewrites by for sin and cos of a sum: f(a + b) in terms of sin
/// and cos of a and b, so that H written with cos q₂ and C with sin(q₁ + q₂) − … meet (the
/// product-to-sum identities follow from these and Pythagoras).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AngleSum {
    /// sin(a + b) = sin a·cos b + cos a·sin b.
    Sin,
    /// cos(a + b) = cos a·cos b − sin a·sin b.
    Cos,
}

/// Every angle-sum identity.
pub const ANGLE_SUM: [AngleSum; 2] = [AngleSum::Sin, AngleSum::Cos];

impl AngleSum {
    /// The identity for f(a + b), if f has one.
    pub fn of(f: Fun) -> Option<AngleSum> {
        match f {
            Fun::Sin => Some(AngleSum::Sin),
            Fun::Cos => Some(AngleSum::Cos),
            _ => None,
        }
    }

    /// The function of a + b.
    pub fn fun(self) -> Fun {
        match self {
            AngleSum::Sin => Fun::Sin,
            AngleSum::Cos => Fun::Cos,
        }
    }

    /// f(a + b) from (sin a, cos a) and (sin b, cos b).
    pub fn expand<T: Arith>(self, (sa, ca): (&T, &T), (sb, cb): (&T, &T)) -> T {
        match self {
            AngleSum::Sin => sa.times(cb).plus(&ca.times(sb)),
            AngleSum::Cos => ca.times(cb).minus(&sa.times(sb)),
        }
    }

    /// The identity as a formula, for test reports.
    pub fn name(self) -> &'static str {
        match self {
            AngleSum::Sin => "sin(a + b) = sin a·cos b + cos a·sin b",
            AngleSum::Cos => "cos(a + b) = cos a·cos b − sin a·sin b",
        }
    }
}

/// Every pairwise schema.
pub const PAIRWISE: [Pairwise; 10] = [
    Pairwise::Monotone(Fun::Exp),
    Pairwise::Monotone(Fun::Tanh),
    Pairwise::Monotone(Fun::Sqrt),
    Pairwise::Monotone(Fun::Ln),
    Pairwise::ExpMeanValue,
    Pairwise::LnMeanValue,
    Pairwise::Lipschitz(Fun::Sin),
    Pairwise::Lipschitz(Fun::Cos),
    Pairwise::Lipschitz(Fun::Tanh),
    Pairwise::Pythagoras,
];

impl Pairwise {
    /// The functions of the first and second application.
    pub fn funs(self) -> (Fun, Fun) {
        match self {
            Pairwise::Monotone(f) | Pairwise::Lipschitz(f) => (f, f),
            Pairwise::ExpMeanValue => (Fun::Exp, Fun::Exp),
            Pairwise::LnMeanValue => (Fun::Ln, Fun::Ln),
            Pairwise::Pythagoras => (Fun::Sin, Fun::Cos),
        }
    }

    /// Whether the schema says something only when both arguments are the same term (the
    /// translator then skips other pairs; the schema itself holds for every pair).
    pub fn same_argument(self) -> bool {
        self == Pairwise::Pythagoras
    }

    /// The schema as a formula, for test reports.
    pub fn name(self) -> String {
        match self {
            Pairwise::Monotone(f) => format!("u₁ ≤ u₂ ⇒ {0} u₁ ≤ {0} u₂", f.name()),
            Pairwise::ExpMeanValue => {
                "u₁ ≤ u₂ ⇒ e^u₁(u₂ − u₁) ≤ e^u₂ − e^u₁ ≤ e^u₂(u₂ − u₁)".to_string()
            }
            Pairwise::LnMeanValue => {
                "0 < u₁ ≤ u₂ ⇒ u₁(ln u₂ − ln u₁) ≤ u₂ − u₁ ≤ u₂(ln u₂ − ln u₁)".to_string()
            }
            Pairwise::Lipschitz(f) => format!("u₁ ≤ u₂ ⇒ |{0} u₂ − {0} u₁| ≤ u₂ − u₁", f.name()),
            Pairwise::Pythagoras => "u₁ = u₂ ⇒ sin² u₁ + cos² u₂ = 1".to_string(),
        }
    }

    /// The schema for y₁ = f(u₁) and y₂ = g(u₂), `(f, g)` = [`Pairwise::funs`].
    pub fn holds<T: Arith>(self, (u1, y1): (&T, &T), (u2, y2): (&T, &T)) -> T::Bool {
        let du = u2.minus(u1);
        let dy = y2.minus(y1);
        match self {
            Pairwise::Monotone(f) => {
                let ordered = u1.at_most(u2);
                let premise = match domain(f, u1) {
                    Some(d) => T::all(vec![d, ordered]),
                    None => ordered,
                };
                T::imply(premise, y1.at_most(y2))
            }
            Pairwise::ExpMeanValue => T::imply(
                u1.at_most(u2),
                T::all(vec![y1.times(&du).at_most(&dy), dy.at_most(&y2.times(&du))]),
            ),
            Pairwise::LnMeanValue => T::imply(
                T::all(vec![int::<T>(0).below(u1), u1.at_most(u2)]),
                T::all(vec![u1.times(&dy).at_most(&du), du.at_most(&u2.times(&dy))]),
            ),
            Pairwise::Lipschitz(_) => T::imply(
                u1.at_most(u2),
                T::all(vec![dy.at_most(&du), y1.minus(y2).at_most(&du)]),
            ),
            Pairwise::Pythagoras => {
                T::imply(u1.same(u2), square(y1).plus(&square(y2)).same(&int(1)))
            }
        }
    }
}

impl Arith for Real {
    type Bool = Bool;

    fn ratio(num: i32, den: u32) -> Self {
        // Through `Z3_mk_numeral`: `Real::from_rational` needs `Z3_mk_real_int64`, which the
        // system libz3 4.8 lacks.
        Real::from_rational_str(&num.to_string(), &den.to_string()).expect("a numeral")
    }
    fn plus(&self, other: &Self) -> Self {
        Real::add(&[self, other])
    }
    fn minus(&self, other: &Self) -> Self {
        Real::sub(&[self, other])
    }
    fn times(&self, other: &Self) -> Self {
        Real::mul(&[self, other])
    }
    fn at_most(&self, other: &Self) -> Bool {
        self.le(other)
    }
    fn below(&self, other: &Self) -> Bool {
        self.lt(other)
    }
    fn same(&self, other: &Self) -> Bool {
        self.eq(other)
    }
    fn all(parts: Vec<Bool>) -> Bool {
        Bool::and(&parts)
    }
    fn imply(premise: Bool, conclusion: Bool) -> Bool {
        premise.implies(&conclusion)
    }
}

/// A three-valued truth: what a formula is at every point of some enclosures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Truth {
    /// True at every point.
    Certain,
    /// False at every point.
    Impossible,
    /// Not decided at this precision.
    Maybe,
}

/// An enclosure [lo, hi] of a real number, with outward rounding: every operation's result
/// contains every exact result of its operands' points (a NaN widens to the whole line).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Enclosure {
    /// Lower end (may be −∞).
    pub lo: f64,
    /// Upper end (may be +∞).
    pub hi: f64,
}

/// How many ulps a library function's value is widened by on each side. glibc documents
/// at most 1 ulp of error for exp, log, sin and cos on x86-64 and 2 for tanh; sqrt is
/// correctly rounded.
pub const LIBM_ULPS: u32 = 4;

impl Enclosure {
    /// The exact point x (the whole line for NaN).
    pub fn point(x: f64) -> Self {
        Self::new(x, x)
    }

    /// [lo, hi] (the whole line if either is NaN).
    pub fn new(lo: f64, hi: f64) -> Self {
        if lo.is_nan() || hi.is_nan() {
            Self::entire()
        } else {
            Enclosure { lo, hi }
        }
    }

    /// (−∞, ∞).
    pub fn entire() -> Self {
        Enclosure {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        }
    }

    /// [lo, hi] widened by `ulps` floating-point steps on each side.
    fn widened(lo: f64, hi: f64, ulps: u32) -> Self {
        let (mut lo, mut hi) = (lo, hi);
        for _ in 0..ulps {
            lo = lo.next_down();
            hi = hi.next_up();
        }
        Self::new(lo, hi)
    }

    /// f(u) for a point u, from the platform's libm widened by [`LIBM_ULPS`]; `None` where f
    /// is undefined (ln u, u ≤ 0; sqrt u, u < 0) or has no axioms (abs, sgn, sat).
    pub fn of(f: Fun, u: f64) -> Option<Self> {
        let y = match f {
            Fun::Exp => u.exp(),
            Fun::Ln if u > 0.0 => u.ln(),
            Fun::Sqrt if u >= 0.0 => u.sqrt(),
            Fun::Sin => u.sin(),
            Fun::Cos => u.cos(),
            Fun::Tanh => u.tanh(),
            _ => return None,
        };
        Some(Self::widened(y, y, LIBM_ULPS))
    }

    /// Whether x may be in the enclosure.
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }
}

impl Arith for Enclosure {
    type Bool = Truth;

    fn ratio(num: i32, den: u32) -> Self {
        let q = f64::from(num) / f64::from(den);
        if den.is_power_of_two() {
            Self::point(q) // exact: |num| < 2^53 and a power-of-two denominator
        } else {
            Self::widened(q, q, 1)
        }
    }
    fn plus(&self, other: &Self) -> Self {
        Self::widened(self.lo + other.lo, self.hi + other.hi, 1)
    }
    fn minus(&self, other: &Self) -> Self {
        Self::widened(self.lo - other.hi, self.hi - other.lo, 1)
    }
    fn times(&self, other: &Self) -> Self {
        let p = [
            self.lo * other.lo,
            self.lo * other.hi,
            self.hi * other.lo,
            self.hi * other.hi,
        ];
        if p.iter().any(|x| x.is_nan()) {
            return Self::entire();
        }
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self::widened(lo, hi, 1)
    }
    fn at_most(&self, other: &Self) -> Truth {
        if self.hi <= other.lo {
            Truth::Certain
        } else if self.lo > other.hi {
            Truth::Impossible
        } else {
            Truth::Maybe
        }
    }
    fn below(&self, other: &Self) -> Truth {
        if self.hi < other.lo {
            Truth::Certain
        } else if self.lo >= other.hi {
            Truth::Impossible
        } else {
            Truth::Maybe
        }
    }
    fn same(&self, other: &Self) -> Truth {
        if self.lo > other.hi || other.lo > self.hi {
            Truth::Impossible
        } else if self.lo == self.hi && other.lo == other.hi {
            Truth::Certain // both are the same point
        } else {
            Truth::Maybe
        }
    }
    fn all(parts: Vec<Truth>) -> Truth {
        if parts.contains(&Truth::Impossible) {
            Truth::Impossible
        } else if parts.iter().all(|t| *t == Truth::Certain) {
            Truth::Certain
        } else {
            Truth::Maybe
        }
    }
    fn imply(premise: Truth, conclusion: Truth) -> Truth {
        match (premise, conclusion) {
            (Truth::Impossible, _) | (_, Truth::Certain) => Truth::Certain,
            (Truth::Certain, c) => c,
            (Truth::Maybe, _) => Truth::Maybe,
        }
    }
}
