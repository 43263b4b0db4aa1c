//! The sound fallback prover: interval branch-and-bound of lhs ≤ rhs over the claim's domain
//! (signals over their declared domains or ℝ, e over ℝ, θ over [0, ∞) or ℝ), bisecting the
//! variables the claim uses in turn, with infinite ends split at finite points.
//!
//! **Soundness.** The boxes cover the domain (each split replaces a box by two whose union is
//! it), and a box is discharged only when the enclosures of [`crate::interval`] — which contain
//! the real values of both sides for every point of the box — satisfy [`discharged`]: lhs.hi and
//! rhs.lo finite and lhs.hi ≤ rhs.lo, so lhs ≤ lhs.hi ≤ rhs.lo ≤ rhs for the reals. Infinite
//! ends (unbounded or overflowed: [`f64::MAX`, ∞) is not a bound) and NaN never discharge a box.
//! A [`Claim::strict`] claim lhs < rhs needs [`discharged_strict`], lhs.hi < rhs.lo (finite),
//! so lhs ≤ lhs.hi < rhs.lo ≤ rhs. "Proved" is returned only when every box is discharged; the
//! depth (60 splits) and the box count bound the work, and running out of either is "not
//! shown". A strict proof also bounds the gap uniformly: finitely many boxes, each with
//! rhs − lhs ≥ rhs.lo − lhs.hi > 0, so inf (rhs − lhs) > 0 over the whole domain.

use lac_generator::ir::{Id, Var};

use crate::claim::{Claim, Problem};
use crate::interval::{Boxed, Interval, eval};

/// Whether enclosures of the two sides prove lhs ≤ rhs on their box: finite ends with
/// lhs.hi ≤ rhs.lo (NaN compares false).
pub fn discharged(lhs: Interval, rhs: Interval) -> bool {
    lhs.hi.is_finite() && rhs.lo.is_finite() && lhs.hi <= rhs.lo
}

/// Whether enclosures of the two sides prove lhs < rhs on their box: finite ends with
/// lhs.hi < rhs.lo (NaN compares false).
pub fn discharged_strict(lhs: Interval, rhs: Interval) -> bool {
    lhs.hi.is_finite() && rhs.lo.is_finite() && lhs.hi < rhs.lo
}

/// Whether lhs ≤ rhs was shown on every box within `max_boxes` evaluations.
pub fn prove(pb: &Problem, lhs: Id, rhs: Id, max_boxes: usize) -> bool {
    prove_relation(pb, lhs, rhs, false, max_boxes)
}

/// Whether the claim (lhs ≤ rhs, or lhs < rhs when [`Claim::strict`]) was shown on every box
/// within `max_boxes` evaluations.
pub fn prove_claim(pb: &Problem, claim: &Claim, max_boxes: usize) -> bool {
    prove_relation(pb, claim.lhs, claim.rhs, claim.strict, max_boxes)
}

/// [`prove`] of lhs ≤ rhs, or of lhs < rhs when `strict`.
fn prove_relation(pb: &Problem, lhs: Id, rhs: Id, strict: bool, max_boxes: usize) -> bool {
    let done = if strict {
        discharged_strict
    } else {
        discharged
    };
    let p = pb.params.len();
    let uses =
        |v: Var| pb.graph.depends_on(lhs, |w| w == v) || pb.graph.depends_on(rhs, |w| w == v);
    let whole = Interval::entire();
    let start = Boxed {
        signals: (0..pb.signals.len())
            .map(|i| {
                pb.domains_outer
                    .get(i)
                    .copied()
                    .flatten()
                    .map_or(whole, |(lo, hi)| Interval::new(lo, hi))
            })
            .collect(),
        error: Some(whole),
        params: (0..2 * p)
            .map(|j| {
                let (lo, hi) = pb.params[j % p].range.outer();
                Interval::new(lo, hi)
            })
            .collect(),
    };
    // Only the variables the claim mentions are split.
    let mut dims: Vec<Var> = (0..pb.signals.len() as u16).map(Var::Signal).collect();
    dims.push(Var::Error);
    dims.extend((0..2 * p as u16).map(Var::Param));
    dims.retain(|&v| uses(v));
    let mut stack = vec![(start, 0usize)];
    let mut evaluated = 0;
    while let Some((b, depth)) = stack.pop() {
        evaluated += 1;
        if evaluated > max_boxes {
            return false;
        }
        let r = eval(&pb.graph, &[lhs, rhs], &b);
        if done(r[0], r[1]) {
            continue;
        }
        if dims.is_empty() || depth > 60 {
            return false;
        }
        let v = dims[depth % dims.len()];
        let get = |b: &Boxed| match v {
            Var::Signal(i) => b.signals[usize::from(i)],
            Var::Error => b.error.unwrap_or(whole),
            Var::Param(j) => b.params[usize::from(j)],
            _ => whole,
        };
        let iv = get(&b);
        let m = iv.split_point();
        if !(iv.lo < m && m < iv.hi) {
            return false;
        }
        for part in [Interval::new(iv.lo, m), Interval::new(m, iv.hi)] {
            let mut nb = b.clone();
            match v {
                Var::Signal(i) => nb.signals[usize::from(i)] = part,
                Var::Error => nb.error = Some(part),
                Var::Param(j) => nb.params[usize::from(j)] = part,
                _ => {}
            }
            stack.push((nb, depth + 1));
        }
    }
    true
}
