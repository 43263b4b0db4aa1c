//! Sound interval arithmetic over the IR: every operation rounds outward (one `next_down` /
//! `next_up` per result, two for the transcendental functions, whose libm results are within one
//! ulp), endpoints may be infinite (θ ∈ [0, ∞)), and an empty or undefined result widens to
//! [−∞, ∞]. This is the fallback prover when z3 cannot decide.

use lac_generator::ir::{Fun, Graph, Id, Node, Var};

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

fn down(x: f64) -> f64 {
    if x.is_finite() { x.next_down() } else { x }
}

fn up(x: f64) -> f64 {
    if x.is_finite() { x.next_up() } else { x }
}

impl Interval {
    /// [lo, hi]; NaN ends make the whole line.
    pub fn new(lo: f64, hi: f64) -> Self {
        if lo.is_nan() || hi.is_nan() || lo > hi {
            ENTIRE
        } else {
            Interval { lo, hi }
        }
    }

    /// The single point x.
    pub fn point(x: f64) -> Self {
        Interval::new(x, x)
    }

    /// The whole real line.
    pub fn entire() -> Self {
        ENTIRE
    }

    /// Rounded outward by one ulp at each finite end.
    fn widen(self) -> Self {
        Interval::new(down(self.lo), up(self.hi))
    }

    fn add(self, o: Self) -> Self {
        Interval::new(self.lo + o.lo, self.hi + o.hi).widen()
    }

    fn neg(self) -> Self {
        Interval::new(-self.hi, -self.lo)
    }

    fn mul(self, o: Self) -> Self {
        // 0·∞ counts as 0: the factor is exactly 0 there, the other merely unbounded.
        let m = |a: f64, b: f64| if a == 0.0 || b == 0.0 { 0.0 } else { a * b };
        let ps = [
            m(self.lo, o.lo),
            m(self.lo, o.hi),
            m(self.hi, o.lo),
            m(self.hi, o.hi),
        ];
        let lo = ps.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ps.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval::new(lo, hi).widen()
    }

    fn recip(self) -> Self {
        if self.lo > 0.0 || self.hi < 0.0 {
            Interval::new(1.0 / self.hi, 1.0 / self.lo).widen()
        } else {
            ENTIRE
        }
    }

    fn powi(self, n: i32) -> Self {
        if n < 0 {
            return self.powi(-n).recip();
        }
        let (a, b) = (self.lo.powi(n), self.hi.powi(n));
        if n % 2 == 1 || self.lo >= 0.0 {
            Interval::new(a, b).widen()
        } else if self.hi <= 0.0 {
            Interval::new(b, a).widen()
        } else {
            Interval::new(0.0, a.max(b)).widen()
        }
    }

    fn monotone(self, f: fn(f64) -> f64) -> Self {
        Interval::new(down(down(f(self.lo))), up(up(f(self.hi))))
    }

    fn abs(self) -> Self {
        if self.lo >= 0.0 {
            self
        } else if self.hi <= 0.0 {
            self.neg()
        } else {
            Interval::new(0.0, (-self.lo).max(self.hi))
        }
    }

    fn sgn(self) -> Self {
        let s = |x: f64| lac_runtime::sgn(x);
        Interval::new(s(self.lo), s(self.hi))
    }

    fn trig(self, f: fn(f64) -> f64, peak: f64) -> Self {
        // f is sin (peak π/2) or cos (peak 0): extrema at peak + kπ.
        use std::f64::consts::PI;
        let width = self.hi - self.lo;
        if width.is_nan() || width >= 2.0 * PI {
            return Interval::new(-1.0, 1.0);
        }
        let (a, b) = (f(self.lo), f(self.hi));
        let (mut lo, mut hi) = (a.min(b), a.max(b));
        let first = ((self.lo - peak) / PI).ceil();
        let mut k = first;
        while peak + k * PI <= self.hi {
            if (k as i64).rem_euclid(2) == 0 {
                hi = 1.0;
            } else {
                lo = -1.0;
            }
            k += 1.0;
        }
        Interval::new(down(down(lo)).max(-1.0), up(up(hi)).min(1.0))
    }

    fn call(self, f: Fun) -> Self {
        match f {
            Fun::Exp => {
                let r = self.monotone(f64::exp);
                Interval::new(r.lo.max(0.0), r.hi)
            }
            Fun::Ln if self.lo > 0.0 => self.monotone(f64::ln),
            Fun::Ln => ENTIRE,
            Fun::Sqrt if self.lo >= 0.0 => {
                let r = self.monotone(f64::sqrt);
                Interval::new(r.lo.max(0.0), r.hi)
            }
            Fun::Sqrt => ENTIRE,
            Fun::Tanh => {
                let r = self.monotone(f64::tanh);
                Interval::new(r.lo.max(-1.0), r.hi.min(1.0))
            }
            Fun::Sin => self.trig(f64::sin, std::f64::consts::FRAC_PI_2),
            Fun::Cos => self.trig(f64::cos, 0.0),
            Fun::Abs => self.abs(),
            Fun::Sgn => self.sgn(),
            Fun::Sat => Interval::new(self.lo.clamp(-1.0, 1.0), self.hi.clamp(-1.0, 1.0)),
        }
    }

    /// The midpoint, finite even for infinite ends (used for bisection).
    pub fn split_point(self) -> f64 {
        match (self.lo.is_finite(), self.hi.is_finite()) {
            (true, true) => 0.5 * (self.lo + self.hi),
            (false, false) => 0.0,
            (true, false) => {
                (2.0 * self.lo.abs()).max(1.0) * if self.lo >= 0.0 { 1.0 } else { 0.0 }
            }
            (false, true) => {
                -(2.0 * self.hi.abs()).max(1.0) * if self.hi <= 0.0 { 1.0 } else { 0.0 }
            }
        }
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
            Node::Add(a, c) => v(a).add(v(c)),
            Node::Mul(a, c) => v(a).mul(v(c)),
            Node::Div(a, c) => v(a).mul(v(c).recip()),
            Node::Neg(a) => v(a).neg(),
            Node::Powi(a, n) => v(a).powi(n),
            Node::Call(f, a) => v(a).call(f),
            Node::Min(a, c) => Interval::new(v(a).lo.min(v(c).lo), v(a).hi.min(v(c).hi)),
            Node::Max(a, c) => Interval::new(v(a).lo.max(v(c).lo), v(a).hi.max(v(c).hi)),
        };
        vals.push(r);
    }
    roots.iter().map(|r| vals[r.0 as usize]).collect()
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
        assert_eq!(z.mul(inf).hi, 0.0f64.next_up());
    }
}
