//! The "derive" stage: control law, update laws and Lyapunov function from the model, term by
//! term, exactly as in DESIGN.md's table (the paper's §2 with its errata corrected):
//!
//! u = −φ₀ − f(x, 0) − Σ θ̂ᵀφ − σ(e)·B, with B summed over the terms' bound·estimate products;
//! every estimate moves with γ·|ē|·(its bound), the linear ones with γ·ē·φ; and
//! V = ½ē² + Σ (target − estimate)²/(2γ).

pub mod readable;
pub mod warn;

use crate::ir::{Fun, Graph, Id, Var};
use crate::model::range::Range;
use crate::model::{Bound, EstimatorKind, LawKind, Model, Param, Reference, TermModel};

/// A product term g·h with per-component bounds: a controller's `product` (eq. 30) and a
/// joint's nonlinear friction f_N,i = g_i·h_i.
#[derive(Clone, Debug)]
pub struct Nonlinear {
    /// Components of g_i.
    pub g: Vec<Id>,
    /// Components of h_i.
    pub h: Vec<Id>,
    /// Bounds per component of g_i.
    pub g_bounds: Vec<Vec<Bound>>,
    /// Bounds per component of h_i.
    pub h_bounds: Vec<Vec<Bound>>,
    /// Remark 2's ḡ.
    pub gbar: Option<Id>,
    /// Remark 2's h̄.
    pub hbar: Option<Id>,
}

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
    /// Per estimate, the f64 box its target lies in when θ ranges over the declared Θ (ends
    /// rounded outward; `None`: unbounded), into which `step` projects it.
    pub projection: Vec<(Option<f64>, Option<f64>)>,
    /// Per estimate, its target: θ_j, |θ_j|, S = Σ_j θ*_j or S².
    pub targets: Vec<Id>,
}

/// Brings each estimate's `init` into its box, where `step`'s projection keeps it from the
/// first sample on: the emitted `new`, the t = 0 sample of a simulation and V(0) all see the
/// projected start (a robot's estimates start so too).
fn start_in_boxes(estimates: &mut [Estimate], boxes: &[(Option<f64>, Option<f64>)]) {
    for (est, &(lo, hi)) in estimates.iter_mut().zip(boxes) {
        est.init = est
            .init
            .clamp(lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY));
    }
}

/// Derives the law of a checked model: σ and ē of the law, each term's part in turn (by its
/// kind, `derive_term`), then u and V assembled from the parts.
pub fn derive(model: &mut Model) -> Law {
    let (sigma, ebar) = switching(&mut model.graph, model.law);
    let abs_ebar = model.graph.call(Fun::Abs, ebar);
    let mut b = Builder::default();
    let mut cites = vec![match model.law {
        LawKind::Sign => "(9)–(10)",
        LawKind::Smooth { .. } => "(12)–(15)",
    }];
    let mut terms = Vec::new();
    for t in 0..model.terms.len() {
        let f = model.term_f(t);
        terms.push(f);
        // A linear term's gradient law estimates θ itself (f(x, 0) = 0); the others compare
        // f(x, θ) with f(x, θ₀).
        let f0 = match model.terms[t].kind {
            TermModel::Linear { .. } => model.graph.at_theta_zero(f),
            _ => crate::model::at_reference(&mut model.graph, f, &model.references),
        };
        let nf0 = model.graph.neg(f0);
        b.linear.push(nf0);
        let cite = derive_term(model, t, &mut b, ebar, abs_ebar);
        if !cites.contains(&cite) {
            cites.push(cite);
        }
    }
    let mut control = control_law(&mut model.graph, model.known, sigma, b.linear, b.switched);
    if let Some((gain, _)) = model.input {
        // ė = … + b(x)·u: the law's u divided by the known gain.
        control = model.graph.div(control, gain);
    }
    let lyapunov = lyapunov(&mut model.graph, ebar, b.est.v);
    let known = model.known;
    let f = model.f();
    let ranges: Vec<Range> = model.params.iter().map(|p| p.range).collect();
    // Only gradient estimates (linear terms) can decrease; the others' rates are γ·|ē|·(bounds
    // ≥ 0), so a lower end never binds for them and is left out.
    let projection: Vec<_> = b
        .est
        .targets
        .iter()
        .zip(&b.est.list)
        .map(|(&t, est)| {
            let (lo, hi) = crate::model::auto::value_range(&mut model.graph, t, &ranges);
            let gradient = matches!(model.terms[est.term].kind, TermModel::Linear { .. });
            (lo.filter(|_| gradient), hi)
        })
        .collect();
    start_in_boxes(&mut b.est.list, &projection);
    Law {
        projection,
        targets: b.est.targets,
        estimates: b.est.list,
        control,
        rates: b.est.rates,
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

/// σ(e) and ē: sgn(e) and e for the sign law (9)–(10); sat(e/ε) and the dead-zone error
/// e_ε = e − ε·sat(e/ε) for the smooth law (12)–(15).
fn switching(g: &mut Graph, law: LawKind) -> (Id, Id) {
    let e = g.var(Var::Error);
    match law {
        LawKind::Sign => (g.call(Fun::Sgn, e), e),
        LawKind::Smooth { .. } => {
            let eps = g.var(Var::Eps);
            let r = g.div(e, eps);
            let s = g.call(Fun::Sat, r);
            let es = g.mul(eps, s);
            (s, g.sub(e, es))
        }
    }
}

/// u = −φ₀ − f(x, 0) − Σ θ̂ᵀφ − σ(e)·B, as in (9)–(10) and (12)–(15): `linear` holds the terms
/// outside σ(e)·B, `switched` those of B.
fn control_law(g: &mut Graph, known: Id, sigma: Id, linear: Vec<Id>, switched: Vec<Id>) -> Id {
    let neg_known = g.neg(known);
    let lin = g.sum(std::iter::once(neg_known).chain(linear));
    let sw = g.sum(switched);
    let sw = g.mul(sigma, sw);
    g.sub(lin, sw)
}

/// V = ½ē² + Σ (target − estimate)²/(2γ), the parts `v` of the estimates.
fn lyapunov(g: &mut Graph, ebar: Id, v: Vec<Id>) -> Id {
    let half = g.constant(0.5);
    let e2 = g.powi(ebar, 2);
    let ve = g.mul(half, e2);
    g.sum(std::iter::once(ve).chain(v))
}

/// The estimates of a law as they are added, each with its update law θ̂' and its part of V,
/// (target − θ̂)²/(2γ). Controllers and robots ([`crate::robot::law`]) build theirs alike.
#[derive(Default)]
pub(crate) struct Estimates {
    /// The estimates, in emission order.
    pub(crate) list: Vec<Estimate>,
    /// θ̂' per estimate.
    pub(crate) rates: Vec<Id>,
    /// (target − θ̂)²/(2γ) per estimate: the terms of V besides the error's.
    pub(crate) v: Vec<Id>,
    /// What each estimate estimates: θ_j, |θ_j|, S or S².
    pub(crate) targets: Vec<Id>,
}

impl Estimates {
    /// Adds an estimate of `target` whose rate is `rate(γ)`; returns θ̂.
    pub(crate) fn add(
        &mut self,
        g: &mut Graph,
        est: Estimate,
        rate: impl FnOnce(&mut Graph, Id) -> Id,
        target: Id,
    ) -> Id {
        let k = self.list.len() as u16;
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
        self.targets.push(target);
        self.list.push(est);
        hat
    }
}

/// The parts of the law the terms contribute, as they are derived.
#[derive(Default)]
struct Builder {
    est: Estimates,
    /// Terms of u outside σ(e)·(…).
    linear: Vec<Id>,
    /// Terms of B in u = … − σ(e)·B.
    switched: Vec<Id>,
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
    /// Adds φ to the regressor of gradient estimate `i`: its rate becomes γ·ē·(φ_old + φ) and
    /// its part of u −θ̂·(φ_old + φ), one estimate for the parameter as DESIGN.md's table has it.
    fn join_gradient(&mut self, g: &mut Graph, i: usize, phi: Id, ebar: Id) {
        let gr = &mut self.gradient[i];
        gr.phi = g.add(gr.phi, phi);
        let (hat, gamma) = (g.var(Var::Estimate(gr.k)), g.var(Var::Gain(gr.k)));
        self.est.rates[usize::from(gr.k)] = gradient_rate(g, gamma, ebar, gr.phi);
        let u = g.mul(hat, gr.phi);
        self.linear[gr.in_u] = g.neg(u);
    }

    /// Adds an estimate of `target` that moves with γ·|ē|·w and enters B as w·θ̂: the estimates
    /// of Lipschitz terms (Theorems 1–4, w = L) and of products (Theorem 5, w = w₁ or w₂).
    fn switched_estimate(&mut self, g: &mut Graph, est: Estimate, w: Id, target: Id, abs_ebar: Id) {
        let hat = self.est.add(
            g,
            est,
            |g, gamma| {
                let aw = g.mul(abs_ebar, w);
                g.mul(gamma, aw)
            },
            target,
        );
        let wh = g.mul(w, hat);
        self.switched.push(wh);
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
    let at_zero = &mut |g: &mut Graph, c: Id| g.at_theta_zero(c);
    weights(g, gs, hs, g_bounds, h_bounds, gbar, hbar, params, at_zero)
}

/// [`product_weights`] with h₀, g₀ taken at the reference point: `at(g, c)` is c(x, θ₀).
#[allow(clippy::too_many_arguments)]
fn weights(
    g: &mut Graph,
    gs: &[Id],
    hs: &[Id],
    g_bounds: &[Vec<Bound>],
    h_bounds: &[Vec<Bound>],
    gbar: Option<Id>,
    hbar: Option<Id>,
    params: &[u16],
    at: &mut dyn FnMut(&mut Graph, Id) -> Id,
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
            let h0: Vec<Id> = hs.iter().map(|&h| at(g, h)).collect();
            let abs: Vec<Id> = h0.into_iter().map(|h| g.call(Fun::Abs, h)).collect();
            g.max_of(abs)
        }
    };
    let g0_norm = match gbar {
        Some(gb) => gb,
        None => {
            let g0: Vec<Id> = gs.iter().map(|&c| at(g, c)).collect();
            let abs: Vec<Id> = g0.into_iter().map(|c| g.call(Fun::Abs, c)).collect();
            g.sum(abs)
        }
    };
    let w1 = g.mul(big_l, ell);
    let a = g.mul(h0_norm, big_l);
    let c = g.mul(g0_norm, ell);
    (w1, g.add(a, c))
}

/// [`product_weights`] of a product g·h with its bounds: a controller's product term or a
/// robot joint's friction.
pub(crate) fn product_weights_of(g: &mut Graph, p: &Nonlinear, params: &[u16]) -> (Id, Id) {
    product_weights(
        g,
        &p.g,
        &p.h,
        &p.g_bounds,
        &p.h_bounds,
        p.gbar,
        p.hbar,
        params,
    )
}

/// A product's per-component bounds by name, `{owner}.g[k].{param}` then `{owner}.h[k].{param}`
/// (a controller's term label, a robot's `joint{i}`), as verification reports them.
pub(crate) fn product_bound_names(
    owner: &str,
    g_bounds: &[Vec<Bound>],
    h_bounds: &[Vec<Bound>],
    param_name: impl Fn(u16) -> String,
) -> Vec<(String, Id)> {
    let mut out = Vec::new();
    for (which, maps) in [("g", g_bounds), ("h", h_bounds)] {
        for (k, m) in maps.iter().enumerate() {
            for bd in m {
                let name = format!("{owner}.{which}[{k}].{}", param_name(bd.param));
                out.push((name, bd.expr));
            }
        }
    }
    out
}

/// θ*_j: θ_j for θ_j ≥ 0, |θ_j| for a parameter of unknown sign (Theorem 3).
pub(crate) fn theta_star(g: &mut Graph, j: u16, nonneg: bool) -> Id {
    let th = g.var(Var::Param(j));
    if nonneg { th } else { g.call(Fun::Abs, th) }
}

/// S = Σ_j θ*_j over `params`, what scalar and product estimates estimate (Theorems 2, 4, 5;
/// a robot's β̂ and its scalar estimates alike).
pub(crate) fn theta_star_sum(g: &mut Graph, params: &[u16], all: &[Param]) -> Id {
    let stars: Vec<Id> = params
        .iter()
        .map(|&j| theta_star(g, j, all[j as usize].nonneg()))
        .collect();
    g.sum(stars)
}

/// δ*_j of a controller's parameter: θ*_j where θ₀_j = 0 ([`theta_star`]), else
/// δ_j = θ_j − θ₀_j where δ_j ≥ 0 throughout Θ_j (Theorem 1) and |δ_j| otherwise (Theorem 3).
pub(crate) fn delta_star(g: &mut Graph, j: u16, r: &Reference) -> Id {
    if r.zero {
        return theta_star(g, j, r.nonneg);
    }
    let th = g.var(Var::Param(j));
    let d = g.sub(th, r.id);
    if r.nonneg { d } else { g.call(Fun::Abs, d) }
}

/// S = Σ_j δ*_j over `params` ([`delta_star`]): what a controller's scalar and product
/// estimates estimate (Theorems 2, 4, 5).
pub(crate) fn delta_star_sum(g: &mut Graph, params: &[u16], refs: &[Reference]) -> Id {
    let stars: Vec<Id> = params
        .iter()
        .map(|&j| delta_star(g, j, &refs[j as usize]))
        .collect();
    g.sum(stars)
}

/// The name of parameter θ_j.
fn param_name(model: &Model, j: u16) -> String {
    model.params[j as usize].name.to_string()
}

/// What one term's estimates are named and built from.
struct TermInfo {
    /// The term's index.
    t: usize,
    label: String,
    /// Whether the label was written in the spec (gradient estimates then carry it).
    labeled: bool,
    /// The term's adaptation gain, for its scalar and product estimates.
    gain: f64,
    /// The parameters the term depends on.
    params: Vec<u16>,
    /// S = Σ_j θ*_j over them: what a scalar estimate estimates (Theorems 2, 4 and 5).
    s: Id,
    /// For the estimates' docs: empty in the paper's case, else how θ* is taken about θ₀.
    about: String,
}

impl TermInfo {
    fn new(model: &mut Model, t: usize) -> TermInfo {
        let params = model.term_params(t);
        let s = delta_star_sum(&mut model.graph, &params, &model.references);
        let shifted: Vec<String> = params
            .iter()
            .filter(|&&j| !model.references[j as usize].zero)
            .map(|&j| {
                let name = param_name(model, j);
                format!("{name}₀ = {}", model.references[j as usize].value)
            })
            .collect();
        let about = if shifted.is_empty() {
            String::new()
        } else {
            format!(
                " (θ*_j = |θ_j − θ₀_j| about the reference point {})",
                shifted.join(", ")
            )
        };
        let term = &model.terms[t];
        TermInfo {
            t,
            label: term.label.clone(),
            labeled: term.labeled,
            gain: term.gain,
            params,
            s,
            about,
        }
    }

    /// One of a product term's estimates: `{label}_{field}_hat`, initially 0.
    fn product_estimate(&self, field: &str, symbol: &str, doc: String) -> Estimate {
        Estimate {
            field: format!("{}_{field}_hat", self.label),
            symbol: format!("{symbol}_{}", self.label),
            doc,
            init: 0.0,
            gain: self.gain,
            term: self.t,
        }
    }
}

/// Derives term `t`'s part of u, its estimates and its bounds, by the term's kind; returns the
/// theorem it instantiates, for the docs.
fn derive_term(
    model: &mut Model,
    t: usize,
    b: &mut Builder,
    ebar: Id,
    abs_ebar: Id,
) -> &'static str {
    let term = TermInfo::new(model, t);
    let mut d = TermDerivation {
        model,
        b,
        term,
        ebar,
        abs_ebar,
    };
    match &d.model.terms[t].kind {
        TermModel::Linear { phi, .. } => {
            for (j, phi_j) in phi.clone() {
                d.linear_estimate(j, phi_j);
            }
            "gradient law θ̂' = γ·ē·φ"
        }
        TermModel::Lipschitz {
            bounds, derived, ..
        } => {
            let (bounds, derived) = (bounds.clone(), *derived);
            d.lipschitz_term(&bounds, derived)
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
            // The robot's joint friction is the same g·h with the same bounds.
            let product = Nonlinear {
                g: g.clone(),
                h: h.clone(),
                g_bounds: g_bounds.clone(),
                h_bounds: h_bounds.clone(),
                gbar: *gbar,
                hbar: *hbar,
            };
            d.product_term(&product)
        }
    }
}

/// One term's derivation: the model (whose graph grows), the parts of the law so far, the term,
/// and ē, |ē| of the law.
struct TermDerivation<'a> {
    model: &'a mut Model,
    b: &'a mut Builder,
    term: TermInfo,
    ebar: Id,
    abs_ebar: Id,
}

impl TermDerivation<'_> {
    /// θ_j of a linear term θᵀφ (gradient law): θ̂_j' = γ·ē·φ_j and −θ̂_j·φ_j in u; or, when an
    /// earlier term's θ_j has an estimate of the same field, φ_j joins that one.
    fn linear_estimate(&mut self, j: u16, phi_j: Id) {
        let (term, b, ebar) = (&self.term, &mut *self.b, self.ebar);
        let name = param_name(self.model, j);
        let field = if term.labeled {
            format!("{}_{name}_hat", term.label)
        } else {
            format!("{name}_hat")
        };
        if let Some(i) = b
            .gradient
            .iter()
            .position(|gr| gr.param == j && gr.field == field)
        {
            b.join_gradient(&mut self.model.graph, i, phi_j, ebar);
            return;
        }
        let p = &self.model.params[j as usize];
        let est = Estimate {
            symbol: format!("{name}̂"),
            doc: format!("Estimate of `{name}` in the linear term θᵀφ (gradient law)."),
            field: field.clone(),
            init: p.init,
            gain: p.gain,
            term: term.t,
        };
        let g = &mut self.model.graph;
        let th = g.var(Var::Param(j));
        let k = b.est.list.len() as u16;
        let hat = b
            .est
            .add(g, est, |g, gamma| gradient_rate(g, gamma, ebar, phi_j), th);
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

    /// A Lipschitz term, |f(x, θ̄) − f(x, θ)| ≤ Σ L_j·|θ̄_j − θ_j| (eq. 3): its bounds, named
    /// `label.param`, and the estimator the spec asks for.
    fn lipschitz_term(&mut self, bounds: &[Bound], derived: bool) -> &'static str {
        for bd in bounds {
            self.b.bounds.push(NamedBound {
                name: format!("{}.{}", self.term.label, param_name(self.model, bd.param)),
                expr: bd.expr,
            });
        }
        match self.model.estimator {
            EstimatorKind::Full => self.full_estimates(bounds),
            EstimatorKind::Scalar => self.scalar_estimate(bounds, derived),
        }
    }

    /// The full estimator (Theorem 1, eq. 9–13; Theorem 3, eq. 28, for a parameter of unknown
    /// sign): one estimate of θ*_j per bound, θ̂_j' = γ·|ē|·L_j, with L_j·θ̂_j in B.
    fn full_estimates(&mut self, bounds: &[Bound]) -> &'static str {
        let (model, label) = (&mut *self.model, &self.term.label);
        for bd in bounds {
            let name = param_name(model, bd.param);
            let p = &model.params[bd.param as usize];
            let r = model.references[bd.param as usize];
            let doc = if r.zero {
                format!(
                    "Estimate of θ*_{name} = |{name}| in term `{label}`, Theorem 1 eq. (10)/(13)."
                )
            } else {
                format!(
                    "Estimate of |{name} − {name}₀| about the reference point {name}₀ = {} in term `{label}`, Theorem 1 eq. (10)/(13).",
                    r.value
                )
            };
            let est = Estimate {
                field: format!("{label}_{name}_hat"),
                symbol: format!("θ̂[{name}]"),
                doc,
                init: p.init,
                gain: p.gain,
                term: self.term.t,
            };
            let target = delta_star(&mut model.graph, bd.param, &r);
            self.b
                .switched_estimate(&mut model.graph, est, bd.expr, target, self.abs_ebar);
        }
        let params = &self.term.params;
        if params.iter().any(|&j| !model.references[j as usize].nonneg) {
            "Theorem 3 (28)"
        } else {
            "Theorem 1 (9)–(13)"
        }
    }

    /// The scalar estimator (Theorem 2, eq. 19–23; Theorem 4, eq. 34–35, when the bounds were
    /// derived): one estimate of S = Σ_j θ*_j, θ̂' = γ·|ē|·L̄ with L̄ = max_j L_j, and L̄·θ̂ in B.
    fn scalar_estimate(&mut self, bounds: &[Bound], derived: bool) -> &'static str {
        let (g, term) = (&mut self.model.graph, &self.term);
        let label = &term.label;
        let lbar = g.max_of(bounds.iter().map(|bd| bd.expr));
        let est = Estimate {
            field: format!("{label}_hat"),
            symbol: format!("θ̂_{label}"),
            doc: format!(
                "Scalar estimate of Σ_j θ*_j over term `{label}`{}, Theorem 2 eq. (22)/(23).",
                term.about
            ),
            init: 0.0,
            gain: term.gain,
            term: term.t,
        };
        self.b
            .switched_estimate(g, est, lbar, term.s, self.abs_ebar);
        if derived {
            "Theorem 4 (34)–(35)"
        } else {
            "Theorem 2 (19)–(23)"
        }
    }

    /// A product g·h (Theorem 5, eq. 40–45): its bounds, named `label.g[k].param` and
    /// `label.h[k].param`, its weights w₁, w₂ (eq. 70), and two estimates moving with γ·|ē|·w:
    /// α̂ of S² with w₁, θ̂ of S with w₂.
    fn product_term(&mut self, p: &Nonlinear) -> &'static str {
        let (model, term, b) = (&mut *self.model, &self.term, &mut *self.b);
        let named = product_bound_names(&term.label, &p.g_bounds, &p.h_bounds, |j| {
            param_name(model, j)
        });
        b.bounds.extend(
            named
                .into_iter()
                .map(|(name, expr)| NamedBound { name, expr }),
        );
        let (g, refs) = (&mut model.graph, &model.references);
        let at = &mut |g: &mut Graph, c: Id| crate::model::at_reference(g, c, refs);
        let (w1, w2) = weights(
            g,
            &p.g,
            &p.h,
            &p.g_bounds,
            &p.h_bounds,
            p.gbar,
            p.hbar,
            &term.params,
            at,
        );
        b.products.push(ProductWeights {
            term: term.t,
            w1,
            w2,
        });
        let s2 = g.powi(term.s, 2);
        let label = &term.label;
        let alpha = term.product_estimate(
            "alpha",
            "α̂",
            format!(
                "Estimate of (Σ_j θ*_j)² over term `{label}`{}, Theorem 5 eq. (41)/(44).",
                term.about
            ),
        );
        let theta = term.product_estimate(
            "theta",
            "θ̂",
            format!(
                "Estimate of Σ_j θ*_j over term `{label}`{}, Theorem 5 eq. (42)/(45).",
                term.about
            ),
        );
        b.switched_estimate(g, alpha, w1, s2, self.abs_ebar);
        b.switched_estimate(g, theta, w2, term.s, self.abs_ebar);
        "Theorem 5 (40)–(45)"
    }
}
