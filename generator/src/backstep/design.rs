//! The "derive" stage of §3: the tuning-function backstepping design of docs/backstepping.md,
//! built in the chain's IR graph level by level. Every partial ∂αᵢ₋₁/∂xₖ, ∂αᵢ₋₁/∂β̂ⱼ and
//! ∂αᵢ₋₁/∂t is the IR's symbolic derivative of the virtual control before it, so what is
//! emitted and what is checked are one expression.
//!
//! In the IR: xₖ is `Signal(k)`, β̂ⱼ is `Estimate(j)`, t is `Time`; the gains, rates, ε and σ
//! are the spec's numbers.

use crate::backstep::model::Chain;
use crate::ir::diff::{NotSmooth, derivative};
use crate::ir::{Fun, Graph, Id, Var};

/// η of the smooth majorant ⌈g⌉ = √(g² + η²) ≥ |g| that replaces |∂αᵢ₋₁/∂xₖ| in Mᵢⱼ (our
/// choice: it keeps every αᵢ C¹ where the partial vanishes, and adds at most η·Lₖⱼ).
pub const ETA: f64 = 0.01;

/// κ of |s|·m ≤ s·m·tanh(s·m/ε) + κ·ε (Polycarpou and Ioannou): κ = e^−(κ+1).
pub const KAPPA: f64 = 0.2785;

/// The design of one chain, every expression a node of the chain's graph.
pub struct Design {
    /// zᵢ(x, β̂, t) = xᵢ − y_d⁽ⁱ⁻¹⁾ − αᵢ₋₁.
    pub z: Vec<Id>,
    /// αᵢ(x̄ᵢ, β̂, t); the last is the bracket of u = (αₙ + y_d⁽ⁿ⁾)/b.
    pub alpha: Vec<Id>,
    /// Mᵢⱼ = Lᵢⱼ + Σₖ<ᵢ ⌈∂αᵢ₋₁/∂xₖ⌉·Lₖⱼ: the bound per unit of βⱼ of what level i meets.
    pub m: Vec<Vec<Id>>,
    /// The control u.
    pub u: Id,
    /// β̂̇ⱼ = γⱼ·(τₙⱼ − σ·β̂ⱼ).
    pub rates: Vec<Id>,
    /// y_d and its derivatives up to y_d⁽ⁿ⁾.
    pub reference: Vec<Id>,
}

/// A deliberate error in the design, for the tests that show the checks catch one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mutation {
    /// The design of docs/backstepping.md.
    #[default]
    None,
    /// ∂α_{level−1}/∂x_state with the wrong sign in α_level's α̇ term (0-based).
    FlipPartial {
        /// The level whose α is built wrong.
        level: usize,
        /// The state of the partial.
        state: usize,
    },
    /// α_level without the ∂α_{level−1}/∂t term of α̇.
    DropTimeTerm {
        /// The level whose α is built wrong.
        level: usize,
    },
    /// α_level without the ∂α_{level−1}/∂β̂·β̂̇ term of α̇.
    DropEstimateTerm {
        /// The level whose α is built wrong.
        level: usize,
    },
}

/// Where a virtual control is not differentiable: a bound or fᵢ(·, θ₀) with |·|, sgn, min or
/// max of a state, at level `level`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NotC1 {
    /// The level (0-based) whose virtual control could not be differentiated.
    pub level: usize,
    /// The node where the derivative does not exist (the |·|, sgn, min or max), if known.
    pub node: Option<Id>,
}

impl NotC1 {
    /// The level whose bounds or fᵢ hold the offending node (the first), else [`NotC1::level`].
    pub fn culprit(&self, chain: &Chain) -> usize {
        let Some(node) = self.node else {
            return self.level;
        };
        chain
            .levels
            .iter()
            .position(|l| {
                let roots: Vec<Id> = l.bounds.iter().map(|b| b.expr).chain([l.f]).collect();
                chain.graph.reachable_from(&roots).get(node.0 as usize) == Some(&true)
            })
            .unwrap_or(self.level)
    }
}

/// The design of docs/backstepping.md for `chain`.
pub fn derive(chain: &mut Chain) -> Result<Design, NotC1> {
    derive_with(chain, Mutation::None)
}

/// [`derive`] with a deliberate error (tests only use anything but [`Mutation::None`]).
pub fn derive_with(chain: &mut Chain, mutation: Mutation) -> Result<Design, NotC1> {
    let n = chain.states.len();
    let reference = reference_derivatives(&mut chain.graph, chain.track, n)?;
    let mut d = Design {
        z: Vec::new(),
        alpha: Vec::new(),
        m: Vec::new(),
        u: reference[0],
        rates: Vec::new(),
        reference,
    };
    let mut tau: Vec<Id> = vec![chain.graph.constant(0.0); chain.params.len()];
    for i in 0..n {
        let z = level_error(chain, &d, i);
        d.z.push(z);
        let m = weights_bound(chain, &d, i)?;
        let w: Vec<Id> = m.iter().map(|&mij| weight(chain, z, mij)).collect();
        for (t, &wij) in tau.iter_mut().zip(&w) {
            let zw = chain.graph.mul(z, wij);
            *t = chain.graph.add(*t, zw);
        }
        d.m.push(m);
        let alpha = virtual_control(chain, &d, i, &w, &tau, mutation)?;
        d.alpha.push(alpha);
    }
    let g = &mut chain.graph;
    let top = g.add(d.alpha[n - 1], d.reference[n]);
    d.u = g.div(top, chain.input_gain);
    d.rates = update(chain, &tau);
    Ok(d)
}

/// y_d, ẏ_d, …, y_d⁽ⁿ⁾.
fn reference_derivatives(g: &mut Graph, track: Id, n: usize) -> Result<Vec<Id>, NotC1> {
    let mut out = vec![track];
    for _ in 0..n {
        let last = *out.last().expect("y_d itself");
        out.push(derivative(g, last, Var::Time).map_err(|_| NotC1 {
            level: 0,
            node: None,
        })?);
    }
    Ok(out)
}

/// zᵢ = xᵢ − y_d⁽ⁱ⁻¹⁾ − αᵢ₋₁ (z₁ = x₁ − y_d).
fn level_error(chain: &mut Chain, d: &Design, i: usize) -> Id {
    let g = &mut chain.graph;
    let x = g.var(Var::Signal(i as u16));
    let e = g.sub(x, d.reference[i]);
    match i.checked_sub(1) {
        Some(prev) => g.sub(e, d.alpha[prev]),
        None => e,
    }
}

/// Mᵢⱼ per parameter.
fn weights_bound(chain: &mut Chain, d: &Design, i: usize) -> Result<Vec<Id>, NotC1> {
    let mut out = Vec::new();
    for j in 0..chain.params.len() as u16 {
        let mut terms = vec![chain.bound(i, j)];
        for k in 0..i {
            let lkj = chain.bound(k, j);
            if chain.graph.is_zero(lkj) {
                continue;
            }
            let p = partial(&mut chain.graph, d.alpha[i - 1], Var::Signal(k as u16), i)?;
            let maj = majorant(&mut chain.graph, p);
            terms.push(chain.graph.mul(maj, lkj));
        }
        out.push(chain.graph.sum(terms));
    }
    Ok(out)
}

/// ⌈g⌉ = √(g² + η²).
fn majorant(g: &mut Graph, p: Id) -> Id {
    let sq = g.powi(p, 2);
    let eta2 = g.constant(ETA * ETA);
    let s = g.add(sq, eta2);
    g.call(Fun::Sqrt, s)
}

/// Wᵢⱼ = Mᵢⱼ·tanh(zᵢ·Mᵢⱼ/ε).
fn weight(chain: &mut Chain, z: Id, m: Id) -> Id {
    let g = &mut chain.graph;
    let eps = g.constant(chain.eps);
    let zm = g.mul(z, m);
    let arg = g.div(zm, eps);
    let th = g.call(Fun::Tanh, arg);
    g.mul(m, th)
}

fn partial(g: &mut Graph, alpha: Id, var: Var, level: usize) -> Result<Id, NotC1> {
    derivative(g, alpha, var).map_err(|e| NotC1 {
        level,
        node: Some(match e {
            NotSmooth::Jump(id) | NotSmooth::Kink(id) => id,
        }),
    })
}

/// β̂̇ⱼ = γⱼ·(τⱼ − σ·β̂ⱼ) for the tuning functions `tau` of the levels so far.
fn update(chain: &mut Chain, tau: &[Id]) -> Vec<Id> {
    let sigma = chain.leakage;
    let gains: Vec<f64> = chain.params.iter().map(|p| p.gain).collect();
    let g = &mut chain.graph;
    tau.iter()
        .zip(gains)
        .enumerate()
        .map(|(j, (&t, gamma))| {
            let b = g.var(Var::Estimate(j as u16));
            let s = g.constant(sigma);
            let leak = g.mul(s, b);
            let r = g.sub(t, leak);
            let gm = g.constant(gamma);
            g.mul(gm, r)
        })
        .collect()
}

/// αᵢ of docs/backstepping.md: the stabilising part, the known part of α̇ᵢ₋₁, the
/// tuning-function term, its correction and the robust term.
fn virtual_control(
    chain: &mut Chain,
    d: &Design,
    i: usize,
    w: &[Id],
    tau: &[Id],
    mutation: Mutation,
) -> Result<Id, NotC1> {
    let z = d.z[i];
    let f0 = crate::model::at_reference(&mut chain.graph, chain.levels[i].f, &chain.references);
    let g = &mut chain.graph;
    let k = g.constant(-chain.rates[i]);
    let mut terms = vec![g.mul(k, z), g.neg(f0)];
    if i > 0 {
        terms.push(g.neg(d.z[i - 1]));
        terms.extend(known_alpha_dot(chain, d, i, mutation)?);
        if mutation != (Mutation::DropEstimateTerm { level: i }) {
            let rates = update(chain, tau);
            terms.extend(estimate_terms(chain, d.alpha[i - 1], &rates, i)?);
        }
        terms.extend(tuning_correction(chain, d, i, w)?);
    }
    let g = &mut chain.graph;
    for (j, &wij) in w.iter().enumerate() {
        let b = g.var(Var::Estimate(j as u16));
        let bw = g.mul(b, wij);
        terms.push(g.neg(bw));
    }
    Ok(g.sum(terms))
}

/// Σₖ<ᵢ ∂αᵢ₋₁/∂xₖ·(xₖ₊₁ + fₖ(x̄ₖ, θ₀)) + ∂αᵢ₋₁/∂t.
fn known_alpha_dot(
    chain: &mut Chain,
    d: &Design,
    i: usize,
    mutation: Mutation,
) -> Result<Vec<Id>, NotC1> {
    let prev = d.alpha[i - 1];
    let mut out = Vec::new();
    for k in 0..i {
        let f0 = crate::model::at_reference(&mut chain.graph, chain.levels[k].f, &chain.references);
        let g = &mut chain.graph;
        let mut p = partial(g, prev, Var::Signal(k as u16), i)?;
        if mutation == (Mutation::FlipPartial { level: i, state: k }) {
            p = g.neg(p);
        }
        let next = g.var(Var::Signal(k as u16 + 1));
        let drift = g.add(next, f0);
        out.push(g.mul(p, drift));
    }
    if mutation != (Mutation::DropTimeTerm { level: i }) {
        out.push(partial(&mut chain.graph, prev, Var::Time, i)?);
    }
    Ok(out)
}

/// Σⱼ ∂αᵢ₋₁/∂β̂ⱼ·rateⱼ, with the rates of the tuning functions up to level i.
fn estimate_terms(chain: &mut Chain, prev: Id, rates: &[Id], i: usize) -> Result<Vec<Id>, NotC1> {
    let g = &mut chain.graph;
    let mut out = Vec::new();
    for (j, &r) in rates.iter().enumerate() {
        let p = partial(g, prev, Var::Estimate(j as u16), i)?;
        out.push(g.mul(p, r));
    }
    Ok(out)
}

/// Σₘ₌₂…ᵢ₋₁ zₘ·Σⱼ ∂αₘ₋₁/∂β̂ⱼ·γⱼ·Wᵢⱼ (1-based), which cancels what using τᵢ in place of τₙ
/// leaves in the levels before.
fn tuning_correction(chain: &mut Chain, d: &Design, i: usize, w: &[Id]) -> Result<Vec<Id>, NotC1> {
    let gains: Vec<f64> = chain.params.iter().map(|p| p.gain).collect();
    let g = &mut chain.graph;
    let mut out = Vec::new();
    for m in 1..i {
        for (j, (&wij, &gamma)) in w.iter().zip(&gains).enumerate() {
            let p = partial(g, d.alpha[m - 1], Var::Estimate(j as u16), i)?;
            let gm = g.constant(gamma);
            let gw = g.mul(gm, wij);
            let pw = g.mul(p, gw);
            out.push(g.mul(d.z[m], pw));
        }
    }
    Ok(out)
}

/// The allowance of V̇ ≤ −Σkᵢzᵢ² − σ·Σⱼ β̃ⱼβ̂ⱼ + κ·(Σᵢεᵢ)·(Σⱼβⱼ) for the true βⱼ: κ·n·ε·Σβⱼ.
pub fn allowance(chain: &Chain, beta: &[f64]) -> f64 {
    KAPPA * chain.eps * chain.states.len() as f64 * beta.iter().sum::<f64>()
}
