//! The "derive" stage: control law, update laws and Lyapunov function from the model, term by
//! term, exactly as in DESIGN.md's table (the paper's §2 with its errata corrected):
//!
//! u = −φ₀ − f(x, 0) − Σ θ̂ᵀφ − σ(e)·B, with B summed over the terms' bound·estimate products;
//! every estimate moves with γ·|ē|·(its bound), the linear ones with γ·ē·φ; and
//! V = ½ē² + Σ (target − estimate)²/(2γ).

use crate::ir::{Fun, Graph, Id, Var};
use crate::model::{Bound, EstimatorKind, LawKind, Model, TermModel};

/// One adaptive estimate of the law.
#[derive(Clone, Debug)]
pub struct Estimate {
    /// Field name in the emitted struct.
    pub field: String,
    /// Readable symbol (θ̂, α̂, …) for printed laws.
    pub symbol: String,
    /// What it estimates, citing the paper.
    pub doc: String,
    /// Initial value.
    pub init: f64,
    /// Default adaptation gain γ.
    pub gain: f64,
    /// The term it belongs to.
    pub term: usize,
}

/// A declared bound, by a readable path like `stribeck.h[1].w`.
#[derive(Clone, Debug)]
pub struct NamedBound {
    /// `label.param` or `label.g[k].param`.
    pub name: String,
    /// L(x).
    pub expr: Id,
}

/// The coefficients of a product term's estimates, w = [L·ℓ, ‖h₀‖*·L + ‖g₀‖·ℓ] (eq. 70): what
/// Lemma 4/5's bound (62) is stated with, kept so verification checks the very coefficients the
/// controller uses.
#[derive(Clone, Copy, Debug)]
pub struct ProductWeights {
    /// The term's index.
    pub term: usize,
    /// w₁ = L·ℓ, the coefficient of α̂.
    pub w1: Id,
    /// w₂ = ‖h₀‖*·L + ‖g₀‖·ℓ, the coefficient of θ̂.
    pub w2: Id,
}

/// The derived law: every expression lives in the model's graph.
#[derive(Clone, Debug)]
pub struct Law {
    /// The estimates, in emission order.
    pub estimates: Vec<Estimate>,
    /// u(x, e, θ̂).
    pub control: Id,
    /// θ̂' per estimate.
    pub rates: Vec<Id>,
    /// V(e, θ̂; θ) of the law.
    pub lyapunov: Id,
    /// f(x, θ), the model itself.
    pub model: Id,
    /// φ₀(x, e).
    pub known: Id,
    /// Every declared or derived bound.
    pub bounds: Vec<NamedBound>,
    /// σ(e): sgn(e) or sat(e/ε).
    pub sigma: Id,
    /// ē: e or the dead-zone error e_ε of eq. (15).
    pub ebar: Id,
    /// |ē|.
    pub abs_ebar: Id,
    /// The paper's equations this law instantiates, for doc comments.
    pub cites: Vec<&'static str>,
    /// Per product term, its weights w₁, w₂.
    pub products: Vec<ProductWeights>,
    /// f_t(x, θ) per term, in spec order (f is their sum).
    pub terms: Vec<Id>,
}

/// Derives the law of a checked model.
pub fn derive(model: &mut Model) -> Law {
    let g = &mut model.graph;
    let e = g.var(Var::Error);
    let (sigma, ebar) = match model.law {
        LawKind::Sign => (g.call(Fun::Sgn, e), e),
        LawKind::Smooth { .. } => {
            let eps = g.var(Var::Eps);
            let r = g.div(e, eps);
            let s = g.call(Fun::Sat, r);
            let es = g.mul(eps, s);
            (s, g.sub(e, es))
        }
    };
    let abs_ebar = g.call(Fun::Abs, ebar);
    let mut b = Builder {
        estimates: Vec::new(),
        rates: Vec::new(),
        linear: Vec::new(),
        switched: Vec::new(),
        v: Vec::new(),
        bounds: Vec::new(),
        products: Vec::new(),
        gradient: Vec::new(),
    };
    let mut cites = vec![match model.law {
        LawKind::Sign => "(9)–(10)",
        LawKind::Smooth { .. } => "(12)–(15)",
    }];
    let mut terms = Vec::new();
    for t in 0..model.terms.len() {
        let f = model.term_f(t);
        terms.push(f);
        let f0 = model.graph.at_theta_zero(f);
        let nf0 = model.graph.neg(f0);
        b.linear.push(nf0);
        let cite = derive_term(model, t, &mut b, ebar, abs_ebar);
        if !cites.contains(&cite) {
            cites.push(cite);
        }
    }
    let g = &mut model.graph;
    let neg_known = g.neg(model.known);
    let lin = g.sum(std::iter::once(neg_known).chain(b.linear));
    let sw = g.sum(b.switched);
    let sw = g.mul(sigma, sw);
    let control = g.sub(lin, sw);
    let half = g.constant(0.5);
    let e2 = g.powi(ebar, 2);
    let ve = g.mul(half, e2);
    let lyapunov = g.sum(std::iter::once(ve).chain(b.v));
    let known = model.known;
    let f = model.f();
    Law {
        estimates: b.estimates,
        control,
        rates: b.rates,
        lyapunov,
        model: f,
        known,
        bounds: b.bounds,
        sigma,
        ebar,
        abs_ebar,
        cites,
        products: b.products,
        terms,
    }
}

struct Builder {
    estimates: Vec<Estimate>,
    rates: Vec<Id>,
    /// Terms of u outside σ(e)·(…).
    linear: Vec<Id>,
    /// Terms of B in u = … − σ(e)·B.
    switched: Vec<Id>,
    /// Terms of V besides ½ē².
    v: Vec<Id>,
    bounds: Vec<NamedBound>,
    products: Vec<ProductWeights>,
    /// The gradient-law estimates so far, so a parameter met again in another `linear` term
    /// joins its estimate (θᵀφ₁ + θᵀφ₂ is the one term θᵀ(φ₁ + φ₂)).
    gradient: Vec<Gradient>,
}

/// A gradient-law estimate θ̂_j of a linear term: its parameter j, its field, its index, its
/// regressor φ_j so far and where −θ̂_j·φ_j sits in u. Another term's θ_j joins it when it would
/// get the same field (both terms unlabeled); a labeled term keeps estimates of its own.
struct Gradient {
    param: u16,
    field: String,
    k: u16,
    phi: Id,
    in_u: usize,
}

impl Builder {
    /// Adds an estimate with its rate and its part of V, (target − θ̂)²/(2γ); returns θ̂.
    fn estimate(
        &mut self,
        g: &mut Graph,
        est: Estimate,
        rate: impl FnOnce(&mut Graph, Id) -> Id,
        target: Id,
    ) -> Id {
        let k = self.estimates.len() as u16;
        let hat = g.var(Var::Estimate(k));
        let gamma = g.var(Var::Gain(k));
        let r = rate(g, gamma);
        self.rates.push(r);
        let d = g.sub(target, hat);
        let d2 = g.powi(d, 2);
        let two = g.constant(2.0);
        let den = g.mul(two, gamma);
        let v = g.div(d2, den);
        self.v.push(v);
        self.estimates.push(est);
        hat
    }
}

impl Builder {
    /// Adds φ to the regressor of gradient estimate `i`: its rate becomes γ·ē·(φ_old + φ) and
    /// its part of u −θ̂·(φ_old + φ), one estimate for the parameter as DESIGN.md's table has it.
    fn join_gradient(&mut self, g: &mut Graph, i: usize, phi: Id, ebar: Id) {
        let gr = &mut self.gradient[i];
        gr.phi = g.add(gr.phi, phi);
        let (hat, gamma) = (g.var(Var::Estimate(gr.k)), g.var(Var::Gain(gr.k)));
        self.rates[usize::from(gr.k)] = gradient_rate(g, gamma, ebar, gr.phi);
        let u = g.mul(hat, gr.phi);
        self.linear[gr.in_u] = g.neg(u);
    }
}

/// The gradient law's rate γ·(ē·φ).
fn gradient_rate(g: &mut Graph, gamma: Id, ebar: Id, phi: Id) -> Id {
    let ep = g.mul(ebar, phi);
    g.mul(gamma, ep)
}

/// The weights (w₁, w₂) = (L·ℓ, ‖h₀‖*·L + ‖g₀‖·ℓ) of a product g·h (Theorem 5, eq. 70) from its
/// per-component bounds, aggregated with DESIGN.md's dual pair: L = max_j Σ_k L_kj (ℓ₁ for g),
/// ℓ = max_j max_k ℓ_kj (ℓ∞ for h), ‖h₀‖* = max_k |h_k(x, 0)| (or h̄), ‖g₀‖ = Σ_k |g_k(x, 0)|
/// (or ḡ). Controllers' product terms and robots' joint frictions both use it.
#[allow(clippy::too_many_arguments)]
pub fn product_weights(
    g: &mut Graph,
    gs: &[Id],
    hs: &[Id],
    g_bounds: &[Vec<Bound>],
    h_bounds: &[Vec<Bound>],
    gbar: Option<Id>,
    hbar: Option<Id>,
    params: &[u16],
) -> (Id, Id) {
    let cols: Vec<Id> = params
        .iter()
        .map(|&j| {
            let col: Vec<Id> = g_bounds
                .iter()
                .flat_map(|m| m.iter().filter(|bd| bd.param == j).map(|bd| bd.expr))
                .collect();
            g.sum(col)
        })
        .collect();
    let big_l = g.max_of(cols);
    let ell = g.max_of(
        h_bounds
            .iter()
            .flat_map(|m| m.iter().map(|bd| bd.expr))
            .collect::<Vec<_>>(),
    );
    let h0_norm = match hbar {
        Some(hb) => hb,
        None => {
            let h0: Vec<Id> = hs.iter().map(|&h| g.at_theta_zero(h)).collect();
            let abs: Vec<Id> = h0.into_iter().map(|h| g.call(Fun::Abs, h)).collect();
            g.max_of(abs)
        }
    };
    let g0_norm = match gbar {
        Some(gb) => gb,
        None => {
            let g0: Vec<Id> = gs.iter().map(|&c| g.at_theta_zero(c)).collect();
            let abs: Vec<Id> = g0.into_iter().map(|c| g.call(Fun::Abs, c)).collect();
            g.sum(abs)
        }
    };
    let w1 = g.mul(big_l, ell);
    let a = g.mul(h0_norm, big_l);
    let c = g.mul(g0_norm, ell);
    (w1, g.add(a, c))
}

/// θ*_j: θ_j for θ_j ≥ 0, |θ_j| for a parameter of unknown sign (Theorem 3).
fn theta_star(model: &mut Model, j: u16) -> Id {
    let th = model.graph.var(Var::Param(j));
    if model.params[j as usize].nonneg() {
        th
    } else {
        model.graph.call(Fun::Abs, th)
    }
}

fn derive_term(
    model: &mut Model,
    t: usize,
    b: &mut Builder,
    ebar: Id,
    abs_ebar: Id,
) -> &'static str {
    let label = model.terms[t].label.clone();
    let labeled = model.terms[t].labeled;
    let term_gain = model.terms[t].gain;
    let params = model.term_params(t);
    let pname = |m: &Model, j: u16| m.params[j as usize].name.to_string();
    let stars: Vec<Id> = params.iter().map(|&j| theta_star(model, j)).collect();
    let s = model.graph.sum(stars.iter().copied());
    match &model.terms[t].kind {
        TermModel::Linear { phi, .. } => {
            for (j, phi_j) in phi.clone() {
                let name = pname(model, j);
                let field = if labeled {
                    format!("{label}_{name}_hat")
                } else {
                    format!("{name}_hat")
                };
                if let Some(i) = b
                    .gradient
                    .iter()
                    .position(|gr| gr.param == j && gr.field == field)
                {
                    b.join_gradient(&mut model.graph, i, phi_j, ebar);
                    continue;
                }
                let p = &model.params[j as usize];
                let est = Estimate {
                    symbol: format!("{name}̂"),
                    doc: format!("Estimate of `{name}` in the linear term θᵀφ (gradient law)."),
                    field: field.clone(),
                    init: p.init,
                    gain: p.gain,
                    term: t,
                };
                let g = &mut model.graph;
                let th = g.var(Var::Param(j));
                let k = b.estimates.len() as u16;
                let hat = b.estimate(g, est, |g, gamma| gradient_rate(g, gamma, ebar, phi_j), th);
                let u = g.mul(hat, phi_j);
                let nu = g.neg(u);
                b.gradient.push(Gradient {
                    param: j,
                    field,
                    k,
                    phi: phi_j,
                    in_u: b.linear.len(),
                });
                b.linear.push(nu);
            }
            "gradient law θ̂' = γ·ē·φ"
        }
        TermModel::Lipschitz {
            bounds, derived, ..
        } => {
            let bounds = bounds.clone();
            let derived = *derived;
            for bd in &bounds {
                b.bounds.push(NamedBound {
                    name: format!("{label}.{}", pname(model, bd.param)),
                    expr: bd.expr,
                });
            }
            match model.estimator {
                EstimatorKind::Full => {
                    for bd in &bounds {
                        let name = pname(model, bd.param);
                        let p = &model.params[bd.param as usize];
                        let est = Estimate {
                            field: format!("{label}_{name}_hat"),
                            symbol: format!("θ̂[{name}]"),
                            doc: format!(
                                "Estimate of θ*_{name} = |{name}| in term `{label}`, Theorem 1 eq. (10)/(13)."
                            ),
                            init: p.init,
                            gain: p.gain,
                            term: t,
                        };
                        let target = theta_star(model, bd.param);
                        let g = &mut model.graph;
                        let l = bd.expr;
                        let hat = b.estimate(
                            g,
                            est,
                            |g, gamma| {
                                let al = g.mul(abs_ebar, l);
                                g.mul(gamma, al)
                            },
                            target,
                        );
                        let lh = g.mul(l, hat);
                        b.switched.push(lh);
                    }
                    if params.iter().any(|&j| !model.params[j as usize].nonneg()) {
                        "Theorem 3 (28)"
                    } else {
                        "Theorem 1 (9)–(13)"
                    }
                }
                EstimatorKind::Scalar => {
                    let g = &mut model.graph;
                    let lbar = g.max_of(bounds.iter().map(|bd| bd.expr));
                    let est = Estimate {
                        field: format!("{label}_hat"),
                        symbol: format!("θ̂_{label}"),
                        doc: format!(
                            "Scalar estimate of Σ_j θ*_j over term `{label}`, Theorem 2 eq. (22)/(23)."
                        ),
                        init: 0.0,
                        gain: term_gain,
                        term: t,
                    };
                    let hat = b.estimate(
                        g,
                        est,
                        |g, gamma| {
                            let al = g.mul(abs_ebar, lbar);
                            g.mul(gamma, al)
                        },
                        s,
                    );
                    let lh = g.mul(lbar, hat);
                    b.switched.push(lh);
                    if derived {
                        "Theorem 4 (34)–(35)"
                    } else {
                        "Theorem 2 (19)–(23)"
                    }
                }
            }
        }
        TermModel::Product {
            g: gs,
            h: hs,
            g_bounds,
            h_bounds,
            gbar,
            hbar,
        } => {
            let (gs, hs, gb, hb, gbar, hbar) = (
                gs.clone(),
                hs.clone(),
                g_bounds.clone(),
                h_bounds.clone(),
                *gbar,
                *hbar,
            );
            for (which, maps) in [("g", &gb), ("h", &hb)] {
                for (k, m) in maps.iter().enumerate() {
                    for bd in m {
                        b.bounds.push(NamedBound {
                            name: format!("{label}.{which}[{k}].{}", pname(model, bd.param)),
                            expr: bd.expr,
                        });
                    }
                }
            }
            let g = &mut model.graph;
            let (w1, w2) = product_weights(g, &gs, &hs, &gb, &hb, gbar, hbar, &params);
            b.products.push(ProductWeights { term: t, w1, w2 });
            let s2 = g.powi(s, 2);
            let mk = |field: &str, symbol: &str, doc: String| Estimate {
                field: format!("{label}_{field}_hat"),
                symbol: format!("{symbol}_{label}"),
                doc,
                init: 0.0,
                gain: term_gain,
                term: t,
            };
            for (w, target, est) in [
                (
                    w1,
                    s2,
                    mk(
                        "alpha",
                        "α̂",
                        format!(
                            "Estimate of (Σ_j θ*_j)² over term `{label}`, Theorem 5 eq. (41)/(44)."
                        ),
                    ),
                ),
                (
                    w2,
                    s,
                    mk(
                        "theta",
                        "θ̂",
                        format!(
                            "Estimate of Σ_j θ*_j over term `{label}`, Theorem 5 eq. (42)/(45)."
                        ),
                    ),
                ),
            ] {
                let hat = b.estimate(
                    g,
                    est,
                    |g, gamma| {
                        let aw = g.mul(abs_ebar, w);
                        g.mul(gamma, aw)
                    },
                    target,
                );
                let wh = g.mul(w, hat);
                b.switched.push(wh);
            }
            "Theorem 5 (40)–(45)"
        }
    }
}
