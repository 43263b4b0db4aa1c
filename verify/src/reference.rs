//! An independent evaluation of the laws: DESIGN.md's table applied in plain f64 to the spec's
//! terms, evaluated pointwise (f(x, θ₀) by evaluating f at the reference point, 0 in the
//! paper's case; φ_j of a linear term as
//! f(x, e_j) − f(x, 0), norms and maxima in Rust; a parameter in two unlabeled linear terms is
//! one estimate). It shares only the parsed model with the generator, not the derived law or
//! the emitted code, so comparing the two checks both.

use lac_generator::ir::Id;
use lac_generator::ir::eval::{Env, eval};
use lac_generator::model::{Bound, EstimatorKind, LawKind, Model, TermModel};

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
    let (sigma, ebar) = match model.law {
        LawKind::Sign => (lac_runtime::sgn(e), e),
        LawKind::Smooth { .. } => (lac_runtime::sat(e / eps), lac_runtime::dead_zone(e, eps)),
    };
    let mut at = At {
        model,
        x,
        e,
        estimates,
        gains,
        sigma,
        ebar,
        zero: vec![0.0; model.params.len()],
        // θ₀: where the Lipschitz and product terms' laws compare f (0 in the paper's case).
        theta0: model.references.iter().map(|r| r.value).collect(),
        u: 0.0,
        rates: Vec::new(),
        gradient: Vec::new(),
    };
    at.u = -at.eval(model.known, &at.zero);
    for t in &model.terms {
        match &t.kind {
            TermModel::Linear { f, phi } => {
                let label = t.labeled.then_some(t.label.as_str());
                at.linear(*f, phi.iter().map(|&(j, _)| j), label);
            }
            TermModel::Lipschitz { f, bounds, .. } => {
                let ls: Vec<f64> = bounds.iter().map(|b| at.eval(b.expr, &at.zero)).collect();
                at.lipschitz(*f, &ls);
            }
            TermModel::Product {
                g,
                h,
                g_bounds,
                h_bounds,
                gbar,
                hbar,
                ..
            } => at.product(g, h, g_bounds, h_bounds, *gbar, *hbar),
        }
    }
    Point {
        control: at.u,
        rates: at.rates,
    }
}

/// The law being summed at one point: the point, σ and ē, and u and the rates so far.
struct At<'a> {
    model: &'a Model,
    x: &'a [f64],
    e: f64,
    estimates: &'a [f64],
    gains: &'a [f64],
    sigma: f64,
    ebar: f64,
    zero: Vec<f64>,
    theta0: Vec<f64>,
    u: f64,
    rates: Vec<f64>,
    /// The gradient estimates so far: parameter, label of a labeled term, index. θ_j met again
    /// in an unlabeled linear term is the same estimate (θᵀφ₁ + θᵀφ₂ = θᵀ(φ₁ + φ₂)): its rate
    /// gains γ·ē·φ₂ and u gains −θ̂_j·φ₂; a labeled term keeps estimates of its own.
    gradient: Vec<(u16, Option<&'a str>, usize)>,
}

impl<'a> At<'a> {
    /// `id` at the point's signals and error and at parameters `theta`.
    fn eval(&self, id: Id, theta: &[f64]) -> f64 {
        let env = Env {
            signals: self.x,
            error: self.e,
            params: theta,
            ..Env::default()
        };
        eval(&self.model.graph, id, &env)
    }

    /// A new estimate with rate γ·r: its value.
    fn next(&mut self, r: f64) -> f64 {
        let k = self.rates.len();
        self.rates.push(self.gains[k] * r);
        self.estimates[k]
    }

    /// A linear term f = f(x, 0) + Σ θ_j φ_j over its parameters `params`.
    fn linear(&mut self, f: Id, params: impl Iterator<Item = u16>, label: Option<&'a str>) {
        self.u -= self.eval(f, &self.zero);
        for j in params {
            let mut unit = self.zero.clone();
            unit[j as usize] = 1.0;
            let phi_j = self.eval(f, &unit) - self.eval(f, &self.zero);
            let r = self.ebar * phi_j;
            let hat = match self.gradient.iter().find(|g| g.0 == j && g.1 == label) {
                Some(&(_, _, k)) => {
                    self.rates[k] += self.gains[k] * r;
                    self.estimates[k]
                }
                None => {
                    self.gradient.push((j, label, self.rates.len()));
                    self.next(r)
                }
            };
            self.u -= hat * phi_j;
        }
    }

    /// A Lipschitz term with the bounds `ls` per parameter: one estimate each, or one of their
    /// largest for the scalar estimator.
    fn lipschitz(&mut self, f: Id, ls: &[f64]) {
        self.u -= self.eval(f, &self.theta0);
        let (sigma, ebar) = (self.sigma, self.ebar);
        match self.model.estimator {
            EstimatorKind::Full => {
                for &l in ls {
                    let hat = self.next(ebar.abs() * l);
                    self.u -= sigma * l * hat;
                }
            }
            EstimatorKind::Scalar => {
                let lbar = ls.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let hat = self.next(ebar.abs() * lbar);
                self.u -= sigma * lbar * hat;
            }
        }
    }

    /// A product term g·h: ℓ₁ aggregation for g (column sums), ℓ∞ for h.
    fn product(
        &mut self,
        g: &[Id],
        h: &[Id],
        g_bounds: &[Vec<Bound>],
        h_bounds: &[Vec<Bound>],
        gbar: Option<Id>,
        hbar: Option<Id>,
    ) {
        let zero = self.zero.clone();
        let g0: Vec<f64> = g.iter().map(|&c| self.eval(c, &self.theta0)).collect();
        let h0: Vec<f64> = h.iter().map(|&c| self.eval(c, &self.theta0)).collect();
        self.u -= g0.iter().zip(&h0).map(|(a, b)| a * b).sum::<f64>();
        let mut cols = vec![0.0; zero.len()];
        for m in g_bounds {
            for b in m {
                cols[b.param as usize] += self.eval(b.expr, &zero);
            }
        }
        let big_l = cols.iter().copied().fold(0.0, f64::max);
        let ell = h_bounds
            .iter()
            .flatten()
            .map(|b| self.eval(b.expr, &zero))
            .fold(0.0, f64::max);
        let h_norm = hbar.map_or_else(
            || h0.iter().map(|v| v.abs()).fold(0.0, f64::max),
            |id| self.eval(id, &zero),
        );
        let g_norm = gbar.map_or_else(
            || g0.iter().map(|v| v.abs()).sum(),
            |id| self.eval(id, &zero),
        );
        let w1 = big_l * ell;
        let w2 = h_norm * big_l + g_norm * ell;
        let ebar = self.ebar.abs();
        let alpha = self.next(ebar * w1);
        let theta = self.next(ebar * w2);
        self.u -= self.sigma * (w1 * alpha + w2 * theta);
    }
}
