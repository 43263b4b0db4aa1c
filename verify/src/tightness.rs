//! How tight a bound is: L_j(x) against the sampled supremum over Θ⁰ of |∂f/∂θ_j(x, θ)| (or
//! of the difference quotient where f is not smooth in θ_j), at a spread of x. A ratio of 1.0
//! is tight; the median and the largest ratio over the x samples are reported.

use lac_generator::ir::diff::derivative;
use lac_generator::ir::eval::{Env, eval};
use lac_generator::ir::{Graph, Id, Var};
use lac_generator::model::range::Range;

use crate::rng::Rng;

/// L(x) / sup_θ |∂f/∂θ_j| over the sampled x where the supremum is positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tightness {
    /// The median ratio.
    pub median: f64,
    /// The largest ratio: where the bound is loosest.
    pub worst: f64,
    /// The smallest ratio (below 1: the bound fails there).
    pub best: f64,
    /// How many x samples had a positive supremum.
    pub points: usize,
}

/// What a tightness measurement needs: the graph, f, L_j and θ_j, with Θ⁰ and the domains.
pub struct Measure<'a> {
    /// The spec's graph.
    pub graph: &'a Graph,
    /// The function bounded (a term's f, or a product's component).
    pub f: Id,
    /// The bound L_j(x).
    pub bound: Id,
    /// θ_j.
    pub param: u16,
    /// Θ⁰ per parameter.
    pub ranges: &'a [Range],
    /// Signal domains (inner f64 ends; `None`: sampled over decades of both signs).
    pub domains: &'a [Option<(f64, f64)>],
}

const X_SAMPLES: usize = 64;
const THETA_SAMPLES: usize = 256;

/// Measures the bound's tightness; `None` when no x sample has a positive supremum.
pub fn measure(m: &Measure) -> Option<Tightness> {
    let mut g = m.graph.clone();
    let d = derivative(&mut g, m.f, Var::Param(m.param)).ok();
    let mut rng = Rng::new(0x7167);
    let mut ratios = Vec::new();
    for _ in 0..X_SAMPLES {
        let x: Vec<f64> = m
            .domains
            .iter()
            .map(|dom| match dom {
                Some((lo, hi)) => rng.uniform(*lo, *hi),
                None => rng.sign() * rng.decades(-2.0, 1.0),
            })
            .collect();
        let mut sup: f64 = 0.0;
        let mut theta: Vec<f64> = vec![0.0; m.ranges.len()];
        for _ in 0..THETA_SAMPLES {
            for (t, r) in theta.iter_mut().zip(m.ranges) {
                // The ends and 0 at times: suprema over Θ⁰ often lie there.
                let (lo, hi) = r.inner();
                *t = match rng.unit() {
                    u if u < 0.1 => 0.0,
                    u if u < 0.2 && lo.is_finite() => lo,
                    u if u < 0.3 && hi.is_finite() => hi,
                    _ => r.fold(rng.sign() * rng.decades(-3.0, 2.0)),
                };
            }
            let slope = match d {
                Some(d) => at(&g, d, &x, &theta).abs(),
                None => quotient(&g, m, &x, &theta),
            };
            if slope.is_finite() {
                sup = sup.max(slope);
            }
        }
        let l = at(&g, m.bound, &x, &theta);
        if sup > 1e-300 && l.is_finite() {
            ratios.push(l / sup);
        }
    }
    if ratios.is_empty() {
        return None;
    }
    ratios.sort_by(f64::total_cmp);
    Some(Tightness {
        median: ratios[ratios.len() / 2],
        worst: ratios[ratios.len() - 1],
        best: ratios[0],
        points: ratios.len(),
    })
}

fn at(g: &Graph, id: Id, x: &[f64], theta: &[f64]) -> f64 {
    let env = Env {
        signals: x,
        params: theta,
        ..Env::default()
    };
    eval(g, id, &env)
}

/// |f(θ + h e_j) − f(θ)| / h for a small h inside Θ⁰_j.
fn quotient(g: &Graph, m: &Measure, x: &[f64], theta: &[f64]) -> f64 {
    let j = usize::from(m.param);
    let h = 1e-6 * theta[j].abs().max(1.0);
    let mut moved = theta.to_vec();
    moved[j] = m.ranges[j].fold(theta[j] + h);
    let step = moved[j] - theta[j];
    if step == 0.0 {
        return 0.0;
    }
    ((at(g, m.f, x, &moved) - at(g, m.f, x, theta)) / step).abs()
}
