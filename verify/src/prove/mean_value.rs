//! A derivative bound |∂f/∂θ_j| ≤ L refuted by the mean value theorem, where no two-point
//! counterexample can be shown in f64: x·a² with a ∈ [−2, −1] and L = 3.9999999999·|x| fails
//! only for θ̄ within 10⁻¹⁰ of θ = −2, where f64 cannot resolve |Δf| against L·|Δθ|.
//!
//! The certificate: a segment S = [ξ, ξ̄] of θ_j inside Θ⁰_j (every other variable at a point)
//! over which the outward-rounded enclosure of ∂f/∂θ_j lies wholly above L's, |∂f/∂θ_j|.lo >
//! L.hi. An enclosure is an interval, so ∂f/∂θ_j keeps one sign on S; the claim reaches this
//! test only in its derivative form, whose side conditions (f continuous in θ_j) are proved
//! ([`crate::prove`]), so f(ξ̄) − f(ξ) is the integral of ∂f/∂θ_j over S and
//! |f(ξ̄) − f(ξ)| > L.hi·|ξ̄ − ξ| ≥ L(ξ)·|ξ̄ − ξ|: the two-point claim fails at θ = ξ, θ̄ = ξ̄
//! for the exact reals.

use lac_generator::ir::eval::{Env, Tape};

use crate::claim::{Claim, Form, ParamDomain, Problem};
use crate::interval::{self, Boxed, Interval};
use crate::prove::falsify::{Point, in_domain, sides, steps_near, unmoved};

/// Corners tried at most: parameters at the ends of Θ⁰_j and 0, signals at their domain ends.
const CORNERS: usize = 512;

/// A refutation of a derivative-form claim near `at` (θ_j = ξ there): the point θ = ξ,
/// θ̄_j = ξ̄ with the derivative and the bound at ξ, or `None`.
pub fn refute_at(pb: &Problem, claim: &Claim, at: &Point) -> Option<(Point, f64, f64)> {
    if claim.form != Form::Derivative || claim.strict {
        return None;
    }
    let j = usize::from(claim.param?);
    let p = pb.params.len();
    let base = unmoved(at, p);
    let xi = base.params[j];
    let (l, r) = sides(pb, (claim.lhs, claim.rhs), &base);
    if !(l.is_finite() && r.is_finite() && l > r) {
        return None;
    }
    for bar in steps_near(xi, 15) {
        if bar == xi || !pb.params[j].range.admits(bar) {
            continue;
        }
        let mut q = base.clone();
        q.params[p + j] = bar;
        if in_domain(pb, &q) && above_on_segment(pb, claim, &q, j, xi.min(bar), xi.max(bar)) {
            return Some((q, l, r));
        }
    }
    None
}

/// Whether a counterexample of [`refute_at`] holds: a derivative-form claim, the point in the
/// domain, and the enclosures above the bound along the segment from θ_j to θ̄_j.
pub fn certifies(pb: &Problem, claim: &Claim, pt: &Point) -> bool {
    let (Some(j), Form::Derivative, false) = (claim.param, claim.form, claim.strict) else {
        return false;
    };
    let (j, p) = (usize::from(j), pb.params.len());
    let (Some(&xi), Some(&bar)) = (pt.params.get(j), pt.params.get(p + j)) else {
        return false;
    };
    xi != bar && in_domain(pb, pt) && above_on_segment(pb, claim, pt, j, xi.min(bar), xi.max(bar))
}

/// Whether |∂f/∂θ_j|.lo > L.hi with θ_j over [lo, hi] and everything else at `pt`.
fn above_on_segment(pb: &Problem, claim: &Claim, pt: &Point, j: usize, lo: f64, hi: f64) -> bool {
    let point = Interval::point;
    let mut params: Vec<Interval> = pt.params.iter().copied().map(point).collect();
    params[j] = Interval::new(lo, hi);
    let b = Boxed {
        signals: pt.signals.iter().copied().map(point).collect(),
        error: Some(point(pt.error)),
        params,
    };
    let top = claim.lhs.0.max(claim.rhs.0) as usize + 1;
    let vals = interval::eval_nodes(&pb.graph, top, &b);
    let (d, bound) = (vals[claim.lhs.0 as usize], vals[claim.rhs.0 as usize]);
    d.lo.is_finite() && bound.hi.is_finite() && d.lo > bound.hi
}

/// The corners of the claim's domain tried before z3: every parameter at an end of Θ⁰_j or at
/// 0, the signals at their domain ends (or ±1, 10 where unbounded), e at 1; at most
/// [`CORNERS`] of them. The first where the derivative exceeds the bound in f64 (with no
/// margin: the certificate decides) and [`refute_at`] certifies it is returned.
pub fn corners(pb: &Problem, claim: &Claim) -> Option<(Point, f64, f64)> {
    if claim.form != Form::Derivative || claim.strict {
        return None;
    }
    let theta: Vec<Vec<f64>> = pb.params.iter().map(ends).collect();
    let signals: Vec<Vec<f64>> = (0..pb.signals.len())
        .map(|i| match pb.domains.get(i).copied().flatten() {
            Some((lo, hi)) => dedup(vec![lo, hi, 0.5 * (lo + hi)]),
            None => vec![1.0, -1.0, 10.0],
        })
        .collect();
    let axes: Vec<&Vec<f64>> = theta.iter().chain(&signals).collect();
    let tape = Tape::new(&pb.graph, &[claim.lhs, claim.rhs]);
    let mut scratch = Vec::new();
    let p = pb.params.len();
    for n in 0..CORNERS {
        let Some(pick) = corner(&axes, n) else {
            break;
        };
        let mut params: Vec<f64> = pick[..p].to_vec();
        params.extend_from_within(..);
        let pt = Point {
            signals: pick[p..].to_vec(),
            error: 1.0,
            params,
        };
        let env = Env {
            signals: &pt.signals,
            error: pt.error,
            params: &pt.params,
            ..Env::default()
        };
        let v = tape.eval(&pb.graph, &env, &mut scratch);
        if v[0].is_finite()
            && v[1].is_finite()
            && v[0] > v[1]
            && let Some(hit) = refute_at(pb, claim, &pt)
        {
            return Some(hit);
        }
    }
    None
}

/// The n-th combination of one value per axis (mixed radix), `None` past the last.
fn corner(axes: &[&Vec<f64>], mut n: usize) -> Option<Vec<f64>> {
    let mut out = Vec::with_capacity(axes.len());
    for axis in axes {
        out.push(axis[n % axis.len()]);
        n /= axis.len();
    }
    (n == 0).then_some(out)
}

/// θ_j's ends in Θ⁰_j (its f64 ends inside) and 0 where Θ⁰_j holds it.
fn ends(d: &ParamDomain) -> Vec<f64> {
    let (lo, hi) = d.range.inner();
    let mut v = vec![lo, hi, 0.0, 1.0, -1.0];
    v.retain(|&t| t.is_finite() && d.range.admits(t));
    dedup(v)
}

fn dedup(mut v: Vec<f64>) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(v.len());
    for x in v.drain(..) {
        if !out.contains(&x) {
            out.push(x);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::corner;

    #[test]
    fn corners_enumerate_every_combination_once() {
        let (a, b) = (vec![1.0, 2.0], vec![3.0, 4.0, 5.0]);
        let axes = [&a, &b];
        let all: Vec<Vec<f64>> = (0..).map_while(|n| corner(&axes, n)).collect();
        assert_eq!(all.len(), 6);
        for x in &a {
            for y in &b {
                assert!(all.contains(&vec![*x, *y]), "{x} {y}");
            }
        }
    }
}
