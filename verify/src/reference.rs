//! An independent evaluation of the laws: DESIGN.md's table applied in plain f64 to the spec's
//! terms, evaluated pointwise (f(x, θ₀) by evaluating f at the reference point, 0 in the
//! paper's case; φ_j of a linear term as
//! f(x, e_j) − f(x, 0), norms and maxima in Rust; a parameter in two unlabeled linear terms is
//! one estimate). It shares only the parsed model with the generator, not the derived law or
//! the emitted code, so comparing the two checks both.

use lac_generator::ir::Id;
use lac_generator::ir::eval::{Env, eval};
use lac_generator::model::{EstimatorKind, LawKind, Model, TermModel};

/// The law at one point: u and θ̂' (in the generator's estimate order).
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// u.
    pub control: f64,
    /// θ̂' per estimate.
    pub rates: Vec<f64>,
}

/// Evaluates the law of `model` at signals `x`, error `e`, estimates, gains and ε.
pub fn law(model: &Model, x: &[f64], e: f64, estimates: &[f64], gains: &[f64], eps: f64) -> Point {
    let np = model.params.len();
    let zero = vec![0.0; np];
    // θ₀: where the Lipschitz and product terms' laws compare f (0 in the paper's case).
    let theta0: Vec<f64> = model.references.iter().map(|r| r.value).collect();
    let at = |id: Id, theta: &[f64]| {
        eval(
            &model.graph,
            id,
            &Env {
                signals: x,
                error: e,
                params: theta,
                ..Env::default()
            },
        )
    };
    let (sigma, ebar) = match model.law {
        LawKind::Sign => (lac_runtime::sgn(e), e),
        LawKind::Smooth { .. } => (lac_runtime::sat(e / eps), lac_runtime::dead_zone(e, eps)),
    };
    let mut u = -at(model.known, &zero);
    let mut rates = Vec::new();
    // A new estimate with rate γ·r: its value.
    let next = |rates: &mut Vec<f64>, r: f64| {
        let k = rates.len();
        rates.push(gains[k] * r);
        estimates[k]
    };
    // The gradient estimates so far: parameter, label of a labeled term, index. θ_j met again in
    // an unlabeled linear term is the same estimate (θᵀφ₁ + θᵀφ₂ = θᵀ(φ₁ + φ₂)): its rate gains
    // γ·ē·φ₂ and u gains −θ̂_j·φ₂; a labeled term keeps estimates of its own.
    let mut gradient: Vec<(u16, Option<&str>, usize)> = Vec::new();
    for t in &model.terms {
        match &t.kind {
            TermModel::Linear { f, phi } => {
                u -= at(*f, &zero);
                let label = t.labeled.then_some(t.label.as_str());
                for &(j, _) in phi {
                    let mut unit = zero.clone();
                    unit[j as usize] = 1.0;
                    let phi_j = at(*f, &unit) - at(*f, &zero);
                    let hat = match gradient.iter().find(|g| g.0 == j && g.1 == label) {
                        Some(&(_, _, k)) => {
                            rates[k] += gains[k] * (ebar * phi_j);
                            estimates[k]
                        }
                        None => {
                            gradient.push((j, label, rates.len()));
                            next(&mut rates, ebar * phi_j)
                        }
                    };
                    u -= hat * phi_j;
                }
            }
            TermModel::Lipschitz { f, bounds, .. } => {
                u -= at(*f, &theta0);
                let ls: Vec<f64> = bounds.iter().map(|b| at(b.expr, &zero)).collect();
                match model.estimator {
                    EstimatorKind::Full => {
                        for l in ls {
                            let hat = next(&mut rates, ebar.abs() * l);
                            u -= sigma * l * hat;
                        }
                    }
                    EstimatorKind::Scalar => {
                        let lbar = ls.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                        let hat = next(&mut rates, ebar.abs() * lbar);
                        u -= sigma * lbar * hat;
                    }
                }
            }
            TermModel::Product {
                g,
                h,
                g_bounds,
                h_bounds,
                gbar,
                hbar,
                ..
            } => {
                let g0: Vec<f64> = g.iter().map(|&c| at(c, &theta0)).collect();
                let h0: Vec<f64> = h.iter().map(|&c| at(c, &theta0)).collect();
                u -= g0.iter().zip(&h0).map(|(a, b)| a * b).sum::<f64>();
                // ℓ₁ aggregation for g (column sums), ℓ∞ for h.
                let mut cols = vec![0.0; np];
                for m in g_bounds {
                    for b in m {
                        cols[b.param as usize] += at(b.expr, &zero);
                    }
                }
                let big_l = cols.iter().copied().fold(0.0, f64::max);
                let ell = h_bounds
                    .iter()
                    .flatten()
                    .map(|b| at(b.expr, &zero))
                    .fold(0.0, f64::max);
                let h_norm = hbar.map_or_else(
                    || h0.iter().map(|v| v.abs()).fold(0.0, f64::max),
                    |id| at(id, &zero),
                );
                let g_norm =
                    gbar.map_or_else(|| g0.iter().map(|v| v.abs()).sum(), |id| at(id, &zero));
                let w1 = big_l * ell;
                let w2 = h_norm * big_l + g_norm * ell;
                let alpha = next(&mut rates, ebar.abs() * w1);
                let theta = next(&mut rates, ebar.abs() * w2);
                u -= sigma * (w1 * alpha + w2 * theta);
            }
        }
    }
    Point { control: u, rates }
}
