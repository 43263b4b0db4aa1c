//! Sound interval arithmetic over the IR, the fallback prover's and the counterexample re-check's
//! evaluator.
//!
//! **What an interval means.** `[lo, hi]` is a set of *reals* containing the true value; an
//! infinite end means "unbounded on that side" and is never attained (θ ∈ [0, ∞)). Invariants
//! kept by [`Interval::new`]: lo ≤ hi, no NaN, lo < +∞ and hi > −∞.
//!
//! **How it stays sound.**
//! - Every rounded operation rounds outward: sums and products are checked for exactness with
//!   error-free transformations (TwoSum, an FMA residual) and moved one ulp outward only when
//!   inexact, so exact results (0 + 0, 2·x, 1/4) stay points.
//! - *Overflow is not a bound*: a finite operation whose rounded result overflows gives an end of
//!   ±∞ on its side and ±`f64::MAX` on the other (a positive overflow is [`f64::MAX`, ∞)); an
//!   end at the wrong infinity (lo = +∞, e.g. an overflowed constant) is clamped to ±`f64::MAX`.
//! - libm's `exp`, `ln`, `sin`, `cos`, `tanh` are assumed within [`LIBM_ULPS`]/2 ulps (glibc
//!   documents at most 2) and widened by `LIBM_ULPS`; `sqrt` is correctly rounded (IEEE 754).
//! - NaN anywhere (an end, `∞ − ∞`) and a function applied outside its domain (`ln` or `sqrt` of
//!   an interval reaching below 0) give the whole line, which no proof can use.
//! - At a pole the expression has no real value: `1/[0, b]` is [1/b, ∞), the values for
//!   x ∈ (0, b] (and `ln [0, b]` is [−∞, ln b]); definedness there is a side condition of the
//!   claim, not something an enclosure can state. Because ∞ is never attained, the product's
//!   corner rule 0·(±∞) = 0 is exact: a 0 end is a true bound of reals, the corner contributes
//!   the product 0·y of finite y, and the other corners carry the unboundedness ([0, 1]·[1, ∞)
//!   is [0, ∞), {0}·(−∞, ∞) is {0}). It would be wrong only if ∞ were an attained value.
//!
//! A proof from enclosures needs *finite* ends: lhs.hi finite, rhs.lo finite and
//! lhs.hi ≤ rhs.lo (≤ of enclosures is ≤ of the reals; see [`crate::prove::branch`]).

use std::ops::{Add, Div, Mul, Neg};

use lac_generator::ir::{Fun, Graph, Id, Node, Var};

/// How many ulps the results of libm's transcendental functions are widened by on each side.
pub const LIBM_ULPS: u32 = 4;

/// Magnitude beyond which sine and cosine give [−1, 1] without range reduction.
pub const TRIG_MAX: f64 = (1u64 << 50) as f64;

/// Products and quotients at least this large in magnitude have exact FMA residuals (no
/// underflow in the error term).
const EFT_MIN: f64 = 1.0e-280;

/// A closed interval [lo, hi] of reals, lo ≤ hi (possibly infinite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

const ENTIRE: Interval = Interval {
    lo: f64::NEG_INFINITY,
    hi: f64::INFINITY,
};

const UNIT: Interval = Interval { lo: -1.0, hi: 1.0 };

/// A lower bound of the real r whose round-to-nearest is `x`: one ulp down; +∞ (a finite
/// overflow) becomes `f64::MAX`, below which r cannot lie.
fn down(x: f64) -> f64 {
    if x.is_finite() {
        x.next_down()
    } else if x == f64::INFINITY {
        f64::MAX
    } else {
        x
    }
}

/// An upper bound of the real r whose round-to-nearest is `x` (mirror of [`down`]).
fn up(x: f64) -> f64 {
    -down(-x)
}

/// [`down`] `n` times: a lower bound of r when `x` is within n − 1 ulps of it.
fn down_n(x: f64, n: u32) -> f64 {
    (0..n).fold(x, |y, _| down(y))
}

/// [`up`] `n` times.
fn up_n(x: f64, n: u32) -> f64 {
    -down_n(-x, n)
}

/// The exact error of `s = a + b` (Knuth's TwoSum; exact whenever s is finite).
fn two_sum_err(a: f64, b: f64, s: f64) -> f64 {
    let bb = s - a;
    (a - (s - bb)) + (b - bb)
}

/// A lower bound of a + b for ends a, b: exact when the sum is, else one ulp below; a finite
/// overflow to +∞ is `f64::MAX` (the true sum is larger).
fn add_down(a: f64, b: f64) -> f64 {
    let s = a + b;
    if s.is_finite() {
        if two_sum_err(a, b, s) < 0.0 {
            s.next_down()
        } else {
            s
        }
    } else if s == f64::INFINITY && a.is_finite() && b.is_finite() {
        f64::MAX
    } else {
        s
    }
}

/// An upper bound of a + b (mirror of [`add_down`]).
fn add_up(a: f64, b: f64) -> f64 {
    -add_down(-a, -b)
}

/// A lower bound of a·b for ends a, b with the corner rule 0·(±∞) = 0 (see the module doc):
/// exact products stay, inexact ones go one ulp down, a finite overflow to +∞ is `f64::MAX`.
fn mul_down(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    let p = a * b;
    if p.is_finite() {
        let inexact_low = if p.abs() >= EFT_MIN {
            a.mul_add(b, -p) < 0.0
        } else {
            true
        };
        if inexact_low { p.next_down() } else { p }
    } else if p == f64::INFINITY && a.is_finite() && b.is_finite() {
        f64::MAX
    } else {
        p
    }
}

/// An upper bound of a·b (mirror of [`mul_down`]).
fn mul_up(a: f64, b: f64) -> f64 {
    -mul_down(-a, b)
}

/// A lower bound of 1/y for an end y ≠ 0: 1/±∞ is 0 (the limit, not attained), exact quotients
/// stay (FMA residual 1 − r·y), a finite overflow to +∞ is `f64::MAX`.
fn recip_down(y: f64) -> f64 {
    if y.is_infinite() {
        return 0.0;
    }
    let r = 1.0 / y;
    if r.is_infinite() {
        return if r > 0.0 { f64::MAX } else { r };
    }
    if r.abs() < EFT_MIN {
        return r.next_down();
    }
    // 1/y − r = (1 − r·y)/y.
    let rem = -r.mul_add(y, -1.0);
    if rem != 0.0 && (rem < 0.0) != (y < 0.0) {
        r.next_down()
    } else {
        r
    }
}

/// An upper bound of 1/y (mirror of [`recip_down`]).
fn recip_up(y: f64) -> f64 {
    -recip_down(-y)
}

/// A lower bound of aⁿ for a ≥ 0 (an end, finite or +∞): square-and-multiply with every
/// product rounded down, at most 64 products for any n.
fn pow_down(a: f64, n: u32) -> f64 {
    // Clamped at 0: a lower bound of a nonnegative product may be taken as 0, and negative
    // factors would break the monotonicity the next product relies on.
    pow_by_squaring(a, n, |x, y| mul_down(x, y).max(0.0))
}

/// An upper bound of aⁿ for a ≥ 0 (every product rounded up).
fn pow_up(a: f64, n: u32) -> f64 {
    pow_by_squaring(a, n, mul_up)
}

/// aⁿ by squaring with the directed product `mul`: each partial product bounds the exact one on
/// the same side, and products of nonnegative bounds are monotone, so the result does too.
fn pow_by_squaring(a: f64, mut n: u32, mul: fn(f64, f64) -> f64) -> f64 {
    let (mut acc, mut base) = (1.0, a);
    while n > 0 {
        if n & 1 == 1 {
            acc = mul(acc, base);
        }
        n >>= 1;
        if n > 0 {
            base = mul(base, base);
        }
    }
    acc.max(0.0)
}

/// f at x with libm's error bounded: [`LIBM_ULPS`] down.
fn libm_down(f: fn(f64) -> f64, x: f64) -> f64 {
    down_n(f(x), LIBM_ULPS)
}

/// f at x, [`LIBM_ULPS`] up.
fn libm_up(f: fn(f64) -> f64, x: f64) -> f64 {
    up_n(f(x), LIBM_ULPS)
}

/// Bounds of sin or cos at an end x: exact at x = 0 (sin 0 = 0, cos 0 = 1), else libm's value
/// widened by [`LIBM_ULPS`].
fn trig_end(f: fn(f64) -> f64, x: f64) -> (f64, f64) {
    if x == 0.0 {
        (f(0.0), f(0.0))
    } else {
        (libm_down(f, x), libm_up(f, x))
    }
}

impl Interval {
    /// [lo, hi]; NaN ends or lo > hi make the whole line; lo = +∞ or hi = −∞ (no real there: an
    /// overflowed value) is clamped to ±`f64::MAX`.
    pub fn new(lo: f64, hi: f64) -> Self {
        if lo.is_nan() || hi.is_nan() || lo > hi {
            ENTIRE
        } else {
            Interval {
                lo: lo.min(f64::MAX),
                hi: hi.max(-f64::MAX),
            }
        }
    }

    /// The single point x (an infinite x is the overflow enclosure [`f64::MAX`, ∞) or its mirror).
    pub fn point(x: f64) -> Self {
        Interval::new(x, x)
    }

    /// The whole real line.
    pub fn entire() -> Self {
        ENTIRE
    }

    /// Whether both ends are finite.
    pub fn is_bounded(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// Whether x lies in the interval.
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// The reciprocal: 1/y is decreasing on each side of 0, so [1/hi, 1/lo] rounded outward
    /// when 0 ∉ [lo, hi]; [1/hi, ∞) for [0, hi] and (−∞, 1/lo] for [lo, 0] (the values where
    /// y ≠ 0); the whole line when 0 is interior or the interval is the point 0.
    pub fn recip(self) -> Self {
        let (lo, hi) = (self.lo, self.hi);
        if lo > 0.0 {
            Interval::new(recip_down(hi).max(0.0), recip_up(lo))
        } else if hi < 0.0 {
            Interval::new(recip_down(hi), recip_up(lo).min(0.0))
        } else if lo == 0.0 && hi > 0.0 {
            Interval::new(recip_down(hi).max(0.0), f64::INFINITY)
        } else if hi == 0.0 && lo < 0.0 {
            Interval::new(f64::NEG_INFINITY, recip_up(lo).min(0.0))
        } else {
            ENTIRE
        }
    }

    /// xⁿ for any i32 n: square-and-multiply on the ends' magnitudes with every product rounded
    /// outward (at most 64 products, so no overflow panic or long loop, i32::MIN included),
    /// using the monotonicity of |x|ⁿ and the parity of n; x⁰ = 1; a negative n is the
    /// [`recip`](Interval::recip) of x^|n|.
    pub fn powi(self, n: i32) -> Self {
        let m = n.unsigned_abs();
        let pos = self.powu(m);
        if n < 0 { pos.recip() } else { pos }
    }

    /// xᵐ for m ≥ 0.
    fn powu(self, m: u32) -> Self {
        let (lo, hi) = (self.lo, self.hi);
        if m == 0 {
            return Interval::point(1.0);
        }
        let even = m.is_multiple_of(2);
        if lo >= 0.0 {
            Interval::new(pow_down(lo, m), pow_up(hi, m))
        } else if hi <= 0.0 && even {
            Interval::new(pow_down(-hi, m), pow_up(-lo, m))
        } else if hi <= 0.0 {
            Interval::new(-pow_up(-lo, m), -pow_down(-hi, m))
        } else if even {
            Interval::new(0.0, pow_up((-lo).max(hi), m))
        } else {
            Interval::new(-pow_up(-lo, m), pow_up(hi, m))
        }
    }

    /// A nondecreasing libm function: [f(lo), f(hi)] widened by [`LIBM_ULPS`] (a finite
    /// overflow of f(lo) gives `f64::MAX`); f(0) = 0 or 1 is exact for exp, sin, tanh.
    fn monotone(self, f: fn(f64) -> f64) -> Self {
        let exact0 = |x: f64| x == 0.0 && (f(0.0) == 0.0 || f(0.0) == 1.0);
        let lo = if exact0(self.lo) {
            f(0.0)
        } else {
            libm_down(f, self.lo)
        };
        let hi = if exact0(self.hi) {
            f(0.0)
        } else {
            libm_up(f, self.hi)
        };
        Interval::new(lo, hi)
    }

    /// |x|, exact: the ends' magnitudes, and 0 when 0 is inside.
    pub fn abs(self) -> Self {
        if self.lo >= 0.0 {
            self
        } else if self.hi <= 0.0 {
            -self
        } else {
            Interval::new(0.0, (-self.lo).max(self.hi))
        }
    }

    /// sgn x, exact: sgn is nondecreasing, so [sgn lo, sgn hi].
    pub fn sgn(self) -> Self {
        let s = |x: f64| lac_runtime::sgn(x);
        Interval::new(s(self.lo), s(self.hi))
    }

    /// sat x = clamp(x, −1, 1), exact: nondecreasing.
    pub fn sat(self) -> Self {
        Interval::new(self.lo.clamp(-1.0, 1.0), self.hi.clamp(-1.0, 1.0))
    }

    /// `if c ≤ 0 { a } else { b }` over c = `self`: the branch c's enclosure decides, the hull
    /// of both where it straddles 0 (the live branches).
    pub fn select(self, a: Self, b: Self) -> Self {
        if self.hi <= 0.0 {
            a
        } else if self.lo > 0.0 {
            b
        } else {
            Interval::new(a.lo.min(b.lo), a.hi.max(b.hi))
        }
    }

    /// min(x, y), exact: nondecreasing in each argument.
    pub fn min(self, o: Self) -> Self {
        Interval::new(self.lo.min(o.lo), self.hi.min(o.hi))
    }

    /// max(x, y), exact: nondecreasing in each argument.
    pub fn max(self, o: Self) -> Self {
        Interval::new(self.lo.max(o.lo), self.hi.max(o.hi))
    }

    /// sin x (`sine`) or cos x: the hull of the ends' values (libm, widened) and of every
    /// extremum (−1)ᵏ at cₖ·π, cₖ = k + ½ (sin) or k (cos), that *might* lie in [lo, hi]:
    /// cₖ·π is enclosed with π ∈ (`PI`, next_up(`PI`)) and every product rounded outward, so a
    /// possible extremum is never missed. [−1, 1] when an end is infinite, |x| > [`TRIG_MAX`],
    /// or the width reaches 2π (at most 9 candidates k otherwise, so the loop is bounded).
    fn trig(self, sine: bool) -> Self {
        use std::f64::consts::PI;
        let (lo, hi) = (self.lo, self.hi);
        let big = lo.abs().max(hi.abs());
        if !self.is_bounded() || big > TRIG_MAX || hi - lo >= 2.0 * PI {
            return UNIT;
        }
        let f: fn(f64) -> f64 = if sine { f64::sin } else { f64::cos };
        let (a_lo, a_hi) = trig_end(f, lo);
        let (b_lo, b_hi) = trig_end(f, hi);
        let (mut out_lo, mut out_hi) = (a_lo.min(b_lo), a_hi.max(b_hi));
        let half = if sine { 0.5 } else { 0.0 };
        // |lo/PI − lo/π| < 1 for |lo| ≤ 2⁵⁰, so ±2 around the rounded quotients covers every k.
        let k0 = (lo / PI).floor() as i64 - 2;
        let k1 = (hi / PI).ceil() as i64 + 2;
        for k in k0..=k1 {
            let c = k as f64 + half;
            // True π lies in (PI, next_up(PI)).
            let (t_lo, t_hi) = if c >= 0.0 {
                (mul_down(c, PI), mul_up(c, PI.next_up()))
            } else {
                (mul_down(c, PI.next_up()), mul_up(c, PI))
            };
            if t_hi >= lo && t_lo <= hi {
                if k.rem_euclid(2) == 0 {
                    out_hi = 1.0;
                } else {
                    out_lo = -1.0;
                }
            }
        }
        Interval::new(out_lo.max(-1.0), out_hi.min(1.0))
    }

    /// √x on x ≥ 0 (correctly rounded, so one ulp outward unless the FMA residual shows it
    /// exact); the whole line when x may be negative.
    fn sqrt(self) -> Self {
        // (Ends are never NaN.)
        if self.lo < 0.0 {
            return ENTIRE;
        }
        let s_lo = self.lo.sqrt();
        let s_hi = self.hi.sqrt();
        let exact = |s: f64, x: f64| x == 0.0 || (x >= EFT_MIN && s.mul_add(s, -x) == 0.0);
        let lo = if exact(s_lo, self.lo) {
            s_lo
        } else {
            down(s_lo)
        };
        let hi = if exact(s_hi, self.hi) || s_hi.is_infinite() {
            s_hi
        } else {
            up(s_hi)
        };
        Interval::new(lo.max(0.0), hi)
    }

    /// ln x: nondecreasing on x > 0, [−∞, ln hi] for [0, hi] (the values where x > 0), the whole
    /// line when x may be negative; ln 1 = 0 exact.
    fn ln(self) -> Self {
        if self.lo < 0.0 || self.hi <= 0.0 {
            return ENTIRE;
        }
        let end = |x: f64, down_side: bool| {
            if x == 1.0 {
                0.0
            } else if down_side {
                libm_down(f64::ln, x)
            } else {
                libm_up(f64::ln, x)
            }
        };
        let lo = if self.lo == 0.0 {
            f64::NEG_INFINITY
        } else {
            end(self.lo, true)
        };
        Interval::new(lo, end(self.hi, false))
    }

    /// A function of the IR applied to the interval (each rule argued at its method).
    pub fn call(self, f: Fun) -> Self {
        match f {
            // exp > 0: the lower end may be raised to 0.
            Fun::Exp => {
                let r = self.monotone(f64::exp);
                Interval::new(r.lo.max(0.0), r.hi)
            }
            Fun::Ln => self.ln(),
            Fun::Sqrt => self.sqrt(),
            // |tanh| ≤ 1.
            Fun::Tanh => {
                let r = self.monotone(f64::tanh);
                Interval::new(r.lo.max(-1.0), r.hi.min(1.0))
            }
            Fun::Sin => self.trig(true),
            Fun::Cos => self.trig(false),
            Fun::Abs => self.abs(),
            Fun::Sgn => self.sgn(),
            Fun::Sat => self.sat(),
        }
    }

    /// A point strictly inside for bisection, finite even for infinite ends (the ends' midpoint
    /// computed without overflow; 0 or twice the finite end's magnitude otherwise).
    pub fn split_point(self) -> f64 {
        match (self.lo.is_finite(), self.hi.is_finite()) {
            (true, true) => 0.5 * self.lo + 0.5 * self.hi,
            (false, false) => 0.0,
            (true, false) if self.lo < 0.0 => 0.0,
            (true, false) => (2.0 * self.lo).max(1.0),
            (false, true) if self.hi > 0.0 => 0.0,
            (false, true) => (2.0 * self.hi).min(-1.0),
        }
    }
}

impl Add for Interval {
    type Output = Interval;

    /// The sum: each end by `add_down`/`add_up`, which bound the exact sum of the ends.
    fn add(self, o: Self) -> Self {
        Interval::new(add_down(self.lo, o.lo), add_up(self.hi, o.hi))
    }
}

impl Neg for Interval {
    type Output = Interval;

    /// The negation, exact.
    fn neg(self) -> Self {
        Interval::new(-self.hi, -self.lo)
    }
}

impl Mul for Interval {
    type Output = Interval;

    /// The product: the exact hull is spanned by the four corner products (0·∞ = 0, see the
    /// module doc), each rounded outward.
    fn mul(self, o: Self) -> Self {
        let corners = [
            (self.lo, o.lo),
            (self.lo, o.hi),
            (self.hi, o.lo),
            (self.hi, o.hi),
        ];
        let lo = corners
            .iter()
            .map(|&(a, b)| mul_down(a, b))
            .fold(f64::INFINITY, f64::min);
        let hi = corners
            .iter()
            .map(|&(a, b)| mul_up(a, b))
            .fold(f64::NEG_INFINITY, f64::max);
        Interval::new(lo, hi)
    }
}

impl Div for Interval {
    type Output = Interval;

    /// The quotient x/y as x·(1/y): both steps enclose, so their composition does.
    fn div(self, o: Self) -> Self {
        Mul::mul(self, o.recip())
    }
}

/// The values of variables for an interval evaluation.
#[derive(Clone, Debug, Default)]
pub struct Boxed {
    /// Signals x.
    pub signals: Vec<Interval>,
    /// The error e.
    pub error: Option<Interval>,
    /// Parameters θ (first copy).
    pub params: Vec<Interval>,
}

/// Evaluates the given roots over a box, sharing subexpressions.
pub fn eval(graph: &Graph, roots: &[Id], b: &Boxed) -> Vec<Interval> {
    let top = roots.iter().map(|r| r.0 as usize + 1).max().unwrap_or(0);
    let vals = eval_nodes(graph, top, b);
    roots.iter().map(|r| vals[r.0 as usize]).collect()
}

/// The enclosures of the first `top` nodes over a box, indexed like [`Graph::nodes`].
pub fn eval_nodes(graph: &Graph, top: usize, b: &Boxed) -> Vec<Interval> {
    let mut vals: Vec<Interval> = Vec::with_capacity(top);
    for node in &graph.nodes()[..top] {
        let v = |id: Id| vals[id.0 as usize];
        let r = match *node {
            Node::Const(k) => {
                let c = graph.constant_at(k);
                Interval::new(c.lo, c.hi)
            }
            Node::Var(Var::Signal(i)) => b.signals.get(usize::from(i)).copied().unwrap_or(ENTIRE),
            Node::Var(Var::Error) => b.error.unwrap_or(ENTIRE),
            Node::Var(Var::Param(j)) => b.params.get(usize::from(j)).copied().unwrap_or(ENTIRE),
            Node::Var(_) => ENTIRE,
            Node::Add(a, c) => v(a) + v(c),
            Node::Mul(a, c) => v(a) * v(c),
            Node::Div(a, c) => v(a) / v(c),
            Node::Neg(a) => -v(a),
            Node::Powi(a, n) => v(a).powi(n),
            Node::Call(f, a) => v(a).call(f),
            Node::Min(a, c) => v(a).min(v(c)),
            Node::Max(a, c) => v(a).max(v(c)),
            Node::Select(c, a, e) => v(c).select(v(a), v(e)),
        };
        vals.push(r);
    }
    vals
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enclosures_contain_point_values() {
        let x = Interval::new(-1.5, 2.0);
        for p in [-1.5, -0.3, 0.0, 1.0, 2.0] {
            for (i, f) in [Fun::Exp, Fun::Sin, Fun::Cos, Fun::Tanh, Fun::Abs, Fun::Sgn]
                .into_iter()
                .enumerate()
            {
                let r = x.call(f);
                let y = f.apply(p);
                assert!(r.lo <= y && y <= r.hi, "case {i}: {y} not in {r:?}");
            }
            let sq = x.powi(2);
            assert!(sq.lo <= p * p && p * p <= sq.hi);
        }
        assert_eq!(
            Interval::new(0.0, f64::INFINITY).call(Fun::Exp).hi,
            f64::INFINITY
        );
        let e = Interval::new(f64::NEG_INFINITY, 0.0).call(Fun::Exp);
        assert!(e.lo == 0.0 && e.hi >= 1.0 && e.hi < 1.0 + 1e-15);
    }

    #[test]
    fn zero_times_infinity_is_zero() {
        let z = Interval::point(0.0);
        let inf = Interval::new(0.0, f64::INFINITY);
        assert_eq!(z * inf, z);
        assert_eq!(
            Interval::new(0.0, 1.0) * Interval::new(1.0, f64::INFINITY),
            inf
        );
    }

    #[test]
    fn directed_helpers_bound_the_exact_result() {
        // Exact results stay; inexact ones move outward; overflow is [MAX, ∞).
        assert_eq!(
            (add_down(0.1, 0.2), add_up(0.5, 0.25)),
            (0.30000000000000004f64.next_down(), 0.75)
        );
        assert_eq!(
            (add_down(f64::MAX, f64::MAX), add_up(f64::MAX, f64::MAX)),
            (f64::MAX, f64::INFINITY)
        );
        assert_eq!(
            (mul_down(1e200, 1e200), mul_up(-1e200, 1e200)),
            (f64::MAX, -f64::MAX)
        );
        assert_eq!((mul_down(3.0, 0.5), mul_up(3.0, 0.5)), (1.5, 1.5));
        assert!(mul_down(0.1, 0.1) < mul_up(0.1, 0.1));
        assert_eq!((recip_down(4.0), recip_up(4.0)), (0.25, 0.25));
        assert!(recip_down(3.0) < recip_up(3.0));
        assert_eq!(recip_down(1e-320), f64::MAX);
        assert_eq!(pow_down(2.0, 10), 1024.0);
        assert_eq!(pow_up(2.0, u32::MAX), f64::INFINITY);
        assert_eq!(pow_down(2.0, u32::MAX), f64::MAX);
    }
}
