//! Falsify first: a random search for a point where a claim's two-point form fails, maximising
//! lhs / rhs (lhs − rhs for a strict claim, which fails where lhs ≥ rhs). Signals and e are drawn over several decades of both signs, θ log-uniformly over
//! 10⁻⁴…10⁴ (signed where the sign is unknown, sometimes exactly 0), θ̄ near and far from θ;
//! the best points are then refined locally. A hit is re-evaluated before it is reported.

use lac_generator::ir::eval::{Env, Tape, eval_many};
use lac_generator::ir::{Id, Node, Var};

use crate::claim::side;
use crate::claim::{Claim, Problem};
use crate::interval::{self, Boxed, Interval};
use crate::rng::Rng;

/// A point of the claims' variables.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Signals x.
    pub signals: Vec<f64>,
    /// The error e.
    pub error: f64,
    /// θ then θ̄ (2P values).
    pub params: Vec<f64>,
}

/// lhs and rhs of `(lhs, rhs)` at a point.
pub fn sides(pb: &Problem, (lhs, rhs): (Id, Id), at: &Point) -> (f64, f64) {
    let v = eval_many(&pb.graph, &[lhs, rhs], &env(at));
    (v[0], v[1])
}

/// `at` with θ̄ = θ: its first P parameter values copied over the second P.
pub fn unmoved(at: &Point, p: usize) -> Point {
    let mut base = at.clone();
    base.params.truncate(p);
    base.params.extend_from_within(..);
    base
}

/// The θ̄_j to try near ξ, each decade on both sides, nearest last: ξ ± 10⁻ᵏ·max(|ξ|, 1) for
/// k in 0..decades.
pub fn steps_near(xi: f64, decades: i32) -> impl Iterator<Item = f64> {
    (0..decades).flat_map(move |k| {
        let h = 10f64.powi(-k) * xi.abs().max(1.0);
        [xi + h, xi - h]
    })
}

/// The point's values as an evaluation environment.
fn env(at: &Point) -> Env<'_> {
    Env {
        signals: &at.signals,
        error: at.error,
        params: &at.params,
        ..Env::default()
    }
}

/// Whether lhs > rhs beyond rounding: by a relative 10⁻⁷ and an absolute 10⁻¹².
pub fn violates(lhs: f64, rhs: f64) -> bool {
    lhs.is_finite() && rhs.is_finite() && lhs > rhs * (1.0 + 1e-7) + 1e-12
}

/// Whether f64 values show a strict claim lhs < rhs failing, lhs ≥ rhs: a candidate for
/// [`recheck`], which alone makes it certain.
///
/// A tolerance may only make a violation harder to flag, never easier: `lhs ≥ rhs − tol`
/// would flag points where lhs < rhs, which are no violation at all. Unlike [`violates`] no
/// margin is demanded above rhs either, since a strict claim typically fails exactly at a
/// touch (Δ(q) = 0, x² = 0 at x = 0), where any margin would discard the one violation there
/// is; rounding is ruled out by the enclosures instead (lhs.lo ≥ rhs.hi).
pub fn violates_strict(lhs: f64, rhs: f64) -> bool {
    lhs.is_finite() && rhs.is_finite() && lhs >= rhs
}

/// [`violates_strict`] for a strict claim, [`violates`] otherwise.
pub fn violated(claim: &Claim, lhs: f64, rhs: f64) -> bool {
    if claim.strict {
        violates_strict(lhs, rhs)
    } else {
        violates(lhs, rhs)
    }
}

/// How close a point comes to violating the claim, larger is closer: lhs / rhs, or for a
/// strict claim lhs − rhs (its sides are often 0 and Δ, where a ratio says nothing).
fn score(claim: &Claim, l: f64, r: f64) -> f64 {
    match (l.is_finite() && r.is_finite(), claim.strict) {
        (false, _) => 0.0,
        (true, true) => l - r,
        (true, false) => l / r.max(1e-300),
    }
}

fn signal(rng: &mut Rng) -> f64 {
    if rng.chance(0.05) {
        0.0
    } else {
        rng.sign() * rng.decades(-3.0, 2.0)
    }
}

/// θ_j in Θ⁰_j: 0 or an end at times, else spread over decades (or uniform between bounded
/// ends).
/// `(lo, hi)` the ends inside Θ_j ([`lac_generator::model::range::Range::inner`]).
fn theta(rng: &mut Rng, (lo, hi): (f64, f64)) -> f64 {
    match rng.unit() {
        u if u < 0.1 => return 0.0,
        u if u < 0.15 && lo.is_finite() => return lo,
        u if u < 0.2 && hi.is_finite() => return hi,
        _ => {}
    }
    if lo.is_finite() && hi.is_finite() && rng.chance(0.5) {
        return rng.uniform(lo, hi);
    }
    fold(rng.sign() * rng.decades(-4.0, 4.0), (lo, hi))
}

/// `t` reflected into [lo, hi] ([`lac_generator::model::range::Range::fold`], its ends given).
fn fold(t: f64, (lo, hi): (f64, f64)) -> f64 {
    let mut v = t;
    if v < lo {
        v = lo + (lo - v);
    }
    if v > hi {
        v = hi - (v - hi);
    }
    v.clamp(lo, hi)
}

/// Each parameter's ends inside Θ_j, computed once per search.
fn ends(pb: &Problem) -> Vec<(f64, f64)> {
    pb.params.iter().map(|d| d.range.inner()).collect()
}

/// Which signals and parameters a claim's sides read (θ_j where θ_j or θ̄_j is read): the
/// others a sample draws for, to keep the random stream, without computing them.
struct Needed {
    signals: Vec<bool>,
    /// θ_j, then θ̄_j (2P).
    params: Vec<bool>,
    /// Each parameter's ends inside Θ_j.
    ends: Vec<(f64, f64)>,
}

impl Needed {
    fn of(pb: &Problem, claim: &Claim) -> Needed {
        let live = pb.graph.reachable_from(&[claim.falsify.0, claim.falsify.1]);
        let p = pb.params.len();
        let (mut signals, mut params) = (vec![false; pb.signals.len()], vec![false; 2 * p]);
        for (node, _) in pb.graph.nodes().iter().zip(&live).filter(|(_, l)| **l) {
            match *node {
                Node::Var(Var::Signal(i)) => signals[usize::from(i)] = true,
                Node::Var(Var::Param(j)) => params[usize::from(j)] = true,
                _ => {}
            }
        }
        for j in 0..p {
            params[j] |= params[p + j];
        }
        Needed {
            signals,
            params,
            ends: ends(pb),
        }
    }

    /// Every variable, as a reported point holds them.
    fn all(pb: &Problem) -> Needed {
        Needed {
            signals: vec![true; pb.signals.len()],
            params: vec![true; 2 * pb.params.len()],
            ends: ends(pb),
        }
    }
}

/// [`signal`]'s draws without its value (NaN).
fn skip_signal(rng: &mut Rng) -> f64 {
    if !rng.chance(0.05) {
        rng.sign();
        rng.unit();
    }
    f64::NAN
}

/// [`theta`]'s draws without its value (NaN).
fn skip_theta(rng: &mut Rng, (lo, hi): (f64, f64)) -> f64 {
    match rng.unit() {
        u if u < 0.1 => return f64::NAN,
        u if u < 0.15 && lo.is_finite() => return f64::NAN,
        u if u < 0.2 && hi.is_finite() => return f64::NAN,
        _ => {}
    }
    if lo.is_finite() && hi.is_finite() && rng.chance(0.5) {
        rng.unit();
        return f64::NAN;
    }
    rng.sign();
    rng.unit();
    f64::NAN
}

/// A random point, the variables the claim does not read left NaN (`need`), with the same draws
/// as the whole point takes: [`Needed::all`] gives the whole point from the same state.
fn sample(pb: &Problem, claim: &Claim, need: &Needed, rng: &mut Rng) -> Point {
    let p = pb.params.len();
    let signals = (0..pb.signals.len())
        .map(|i| match pb.domains.get(i).copied().flatten() {
            Some((lo, hi)) => match rng.unit() {
                u if u < 0.05 => lo,
                u if u < 0.1 => hi,
                _ => rng.uniform(lo, hi),
            },
            None if need.signals[i] => signal(rng),
            None => skip_signal(rng),
        })
        .collect();
    let error = signal(rng);
    let mut params: Vec<f64> = (0..p)
        .map(|j| {
            if need.params[j] {
                theta(rng, need.ends[j])
            } else {
                skip_theta(rng, need.ends[j])
            }
        })
        .collect();
    params.extend_from_within(..);
    for &j in &claim.moved {
        let j = j as usize;
        let (needed, ends) = (need.params[p + j], need.ends[j]);
        params[p + j] = if rng.chance(0.5) {
            if needed {
                theta(rng, ends)
            } else {
                skip_theta(rng, ends)
            }
        } else if needed {
            let step = rng.sign() * rng.decades(-6.0, 1.0) * params[j].abs().max(1e-3);
            fold(params[j] + step, ends)
        } else {
            rng.sign();
            rng.unit();
            f64::NAN
        };
    }
    Point {
        signals,
        error,
        params,
    }
}

fn perturb(pb: &Problem, ends: &[(f64, f64)], at: &Point, rng: &mut Rng) -> Point {
    let mut q = at.clone();
    let scale = rng.decades(-4.0, 0.0);
    let mut jiggle = |x: &mut f64| {
        *x = *x * (1.0 + scale * rng.uniform(-1.0, 1.0)) + scale * 1e-3 * rng.uniform(-1.0, 1.0);
    };
    for (i, x) in q.signals.iter_mut().enumerate() {
        jiggle(x);
        if let Some((lo, hi)) = pb.domains.get(i).copied().flatten() {
            *x = x.clamp(lo, hi);
        }
    }
    jiggle(&mut q.error);
    let p = pb.params.len();
    for (j, x) in q.params.iter_mut().enumerate() {
        jiggle(x);
        *x = fold(*x, ends[j % p]);
    }
    q
}

/// Searches `samples` random points then refines the best; returns a re-checked violation.
pub fn search(pb: &Problem, claim: &Claim, samples: usize, seed: u64) -> Option<(Point, f64, f64)> {
    let mut rng = Rng::new(seed);
    // The claim's own nodes only: a robot's arena holds its whole law besides.
    let tape = Tape::new(&pb.graph, &[claim.falsify.0, claim.falsify.1]);
    let mut scratch = Vec::new();
    let mut claim_sides = |at: &Point| {
        let v = tape.eval(&pb.graph, &env(at), &mut scratch);
        (v[0], v[1])
    };
    let score = |l: f64, r: f64| score(claim, l, r);
    // Points are drawn with only what the claim reads computed (a robot's claim reads a few of
    // its 100 parameters), and drawn again whole, from the same state, where one is kept.
    let (need, all) = (Needed::of(pb, claim), Needed::all(pb));
    let whole = |state: &Rng| sample(pb, claim, &all, &mut state.clone());
    let mut best: Vec<(f64, Rng)> = Vec::new();
    for _ in 0..samples {
        let state = rng.clone();
        let pt = sample(pb, claim, &need, &mut rng);
        let (l, r) = claim_sides(&pt);
        if violated(claim, l, r)
            && let Some(hit) = recheck(pb, claim, whole(&state))
        {
            return Some(hit);
        }
        best.push((score(l, r), state));
        if best.len() > 64 {
            best.sort_by(|a, b| b.0.total_cmp(&a.0));
            best.truncate(8);
        }
    }
    best.sort_by(|a, b| b.0.total_cmp(&a.0));
    best.truncate(8);
    let best: Vec<(f64, Point)> = best.iter().map(|(s, st)| (*s, whole(st))).collect();
    for (mut s, mut pt) in best {
        for _ in 0..samples / 16 {
            let q = perturb(pb, &need.ends, &pt, &mut rng);
            let (l, r) = claim_sides(&q);
            if violated(claim, l, r)
                && let Some(hit) = recheck(pb, claim, q.clone())
            {
                return Some(hit);
            }
            let sq = score(l, r);
            if sq > s {
                (s, pt) = (sq, q);
            }
        }
    }
    None
}

/// Re-evaluates a hit with outward-rounded intervals at the point and keeps it only if the
/// violation is certain, lhs > rhs (lhs ≥ rhs for a strict claim) for the exact reals, not an
/// artefact of rounding (for f64 arithmetic and libm's functions within one ulp): see
/// [`certainly_violated`].
pub fn recheck(pb: &Problem, claim: &Claim, pt: Point) -> Option<(Point, f64, f64)> {
    let (l, r) = sides(pb, claim.falsify, &pt);
    if !violated(claim, l, r) {
        return None;
    }
    let point = |x: f64| Interval::point(x);
    let b = Boxed {
        signals: pt.signals.iter().copied().map(point).collect(),
        error: Some(point(pt.error)),
        params: pt.params.iter().copied().map(point).collect(),
    };
    let (lhs, rhs) = claim.falsify;
    let vals = interval::eval_nodes(&pb.graph, lhs.0.max(rhs.0) as usize + 1, &b);
    let certain = certainly_violated(claim, vals[lhs.0 as usize], vals[rhs.0 as usize]);
    let meaningful = in_domain(pb, &pt) && side::defined_at(&pb.graph, &[lhs, rhs], &vals);
    (certain && meaningful).then_some((pt, l, r))
}

/// Whether enclosures of the two sides at a point show the claim failing for the exact reals:
/// lhs.lo > rhs.hi, or lhs.lo ≥ rhs.hi for a strict claim (NaN compares false).
pub fn certainly_violated(claim: &Claim, lhs: Interval, rhs: Interval) -> bool {
    if claim.strict {
        lhs.lo >= rhs.hi
    } else {
        lhs.lo > rhs.hi
    }
}

/// Whether a point lies in the claim's domain: signals within their declared domains,
/// parameters declared ≥ 0 (both copies) not negative.
pub fn in_domain(pb: &Problem, pt: &Point) -> bool {
    let p = pb.params.len();
    let signals_in =
        pt.signals
            .iter()
            .enumerate()
            .all(|(i, &x)| match pb.domains.get(i).copied().flatten() {
                Some((lo, hi)) => lo <= x && x <= hi,
                None => x.is_finite(),
            });
    let params_in = pt
        .params
        .iter()
        .enumerate()
        .all(|(j, &t)| pb.params[j % p].admits(t));
    signals_in && params_in && pt.error.is_finite()
}
