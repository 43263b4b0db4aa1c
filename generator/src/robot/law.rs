//! The robot laws, derived from the lowered model in the IR (DESIGN.md's "Robot manipulator",
//! with the seed's sign of f_N(x, 0) corrected to **+f_N(x, 0)**):
//!
//! - s = q̃' + Λq̃, q̇_r = q̇_d − Λq̃, q̈_r = q̈_d − Λq̃' (eq. 66);
//! - (97): τ = −K_D s + Yâ + Zα̂, â' = −Γ_a Yᵀs, α̂' = −Γ_α Zᵀs;
//! - (72)/(76): τ = −K_D s + Yâ + Zα̂ + f_N(x, 0) − Φβ̂, β̂' = Γ_β Wᵀ|s|;
//! - (85)/(86) and (95): s_ε = s − c(s)/√3 (78)–(79), sat_ε (84), τ = −K_D s + Y_ε â + Zα̂ +
//!   f_N(x, 0) − Φ_ε β̂, â' = −Γ_a Y_εᵀ s_ε, α̂' = −Γ_α Zᵀ s_ε, β̂' = Γ_β Wᵀ|s_ε|;
//! - (87)/(89): τ_i = −k_i s_i + f_N,i(x, 0) − σ_i·(y_max,i â + z_max,i α̂ + w_max,i β̂) with
//!   scalar updates γ·Σ_i (·)_i |s̄_i|.
//!
//! Y_ε needs ċ(s) = c′(s)·ṡ, an acceleration, inside the transition band
//! (√3−1)ε/2 < |s_i| < ε. The generated code takes **ċ ≈ 0** there: Y_ε = Y(q, q̇, q̇_r + c(s)/√3,
//! q̈_r). `lac-verify` measures what that costs.
//!
//! # What ċ ≈ 0 leaves open, and why no exact law is emitted
//!
//! With u = c(s)/√3, D = diag(u′_i(s_i)) (1 for |s_i| ≤ κ_i = (√3−1)ε_i/2, 0 for |s_i| ≥ ε_i) and
//! ṡ = q̈ − q̈_r, (78) gives ṡ_ε = (I − D)ṡ, and V = ½ s_εᵀHs_ε (81) with (58) and Ḣ − 2C skew has
//!
//! > V′ = s_εᵀ(τ − Y⁰_ε a − Zα − f_N) − s_εᵀ H D ṡ,  Y⁰_ε a = H q̈_r + C(q̇_r + u) + g,      (i)
//!
//! so the law above leaves −Σ_i Σ_k s_ε,i H_ik D_k ṡ_k: nonzero where some |s_i| > κ_i and some
//! |s_k| < ε_k — a joint in its band, or, through H_ik, one joint outside its inner zone while
//! another is within ε. Measured over 4000 states it is ≤ 4.7e-7 on the 2-DOF arm and 12 on a
//! 3-link arm with gravity (`verify/tests/robot.rs`). Three facts, worked out for issue 7:
//!
//! 1. **No dead zone is exact without q̈.** A V(s, q) whose V′ the dynamics give needs
//!    ∇_s V = H(q, a)·w(s, q) with w free of a; for each a, Hw must then be a gradient in s, i.e.
//!    H·∂w/∂s symmetric for every admissible H. Where the H(q, a) span the symmetric matrices
//!    (the 2-DOF arm's three parameters do wherever cos q₂ ≠ 0) this forces ∂w/∂s = μI with μ
//!    constant: w = μ(s − s₀), no dead zone. The same holds for a dead zone coupled across
//!    joints (u = u(s)): s_εᵀH·∂u/∂s = 0 for all H forces ∂u/∂s = 0 off the zone.
//! 2. **The diagonal needs no q̈.** Row i's self term is a derivative up to a q̇-term: with
//!    G_i(s_i) = ∫₀^{s_i} s_ε,i D_i ds_i ≥ 0, V = ½ s_εᵀHs_ε + Σ_i H_ii G_i has (i) without the
//!    k = i terms, plus Σ_i Ḣ_ii G_i = Σ_i 2C_ii ρ_i s_ε,i (ρ = G/s_ε, Ḣ_ii = 2C_ii by the skew
//!    property), which a regressor slot q̇_r + u − 2ρ_i e_i in row i absorbs. G of (79)'s circle
//!    needs arcsin (not in the IR); the cubic u = κ + (ε − κ)(1 − y³)/3, y = (ε − |s|)/(ε − κ),
//!    keeps (79)'s κ, plateau ε/√3 and C¹ joins (D = y²) and makes G a polynomial. Measured, the
//!    diagonal is not what costs: without the off-diagonal terms the excess is still 12.0 on the
//!    3-link arm.
//! 3. **The off-diagonal terms through a measured q̈ make the closed loop singular.** Feeding
//!    Σ_{k≠i} Ĥ_ik D_k (q̈_k − q̈_r,k) back (Ĥ = H(â)) makes the pointwise check pass inside the band
//!    (2-DOF and 3-link, (95)), and at Ĥ = H the loop M q̈ = …, M = H − Ĥ_off D, is regular
//!    (M = (H + diag(H)D(I − D)⁻¹)(I − D) on the joints with D_k < 1). But â does not converge to
//!    a: on the paper's 2-DOF run Ĥ₁₂ reaches 0.76 against H₁₂ = 0.023 by t = 0.3 s, and
//!    det M = H₁₁H₂₂ − (H₁₂ − Ĥ₁₂D₂)(H₂₁ − Ĥ₂₁D₁) < 0 once |Ĥ₁₂| ≳ H₁₂ + √(H₁₁H₂₂) ≈ 0.1: with
//!    joint 2 in its inner zone (D₂ = 1), det M/det H falls from 4.6 to −7.6 as joint 1 enters its
//!    band, and τ₁ jumps to 236 N·m, then the run diverges (t = 0.318 s). For (89), whose â
//!    bounds Σ|a_j|, y_max is piecewise affine in q̈ with a gain â/H ≫ 1 and the loop has no
//!    solution at 33–45% of sampled states. Feeding the diagonal back too (the paper's exact Y_ε)
//!    is worse: M = H(I − D) at Ĥ = H, singular at the band's inner edge.
//!
//! A robust term would need a declared bound on |ṡ| (or on H), which specs cannot state; so the
//! law keeps ċ ≈ 0 and the gap stays measured, not covered.

// Matrices are indexed by joint and parameter, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use crate::ir::{Fun, Graph, Id, Var};
use crate::law::{Estimate, product_weights};
use crate::model::EstimatorKind;

use super::lower::{Nonlinear, Robot, RobotLawKind};

/// The derived robot law.
#[derive(Clone, Debug)]
pub struct RobotLaw {
    /// Estimates in order: â, α̂, β̂ (full) or the three scalars (scalar).
    pub estimates: Vec<Estimate>,
    /// τ_i.
    pub torque: Vec<Id>,
    /// Estimate rates.
    pub rates: Vec<Id>,
    /// V of the law at the true parameters.
    pub lyapunov: Id,
    /// s_i.
    pub s: Vec<Id>,
    /// s̄_i: s_i, or s_ε,i for the smooth law.
    pub s_bar: Vec<Id>,
    /// f_N,i(x, θ) per joint (0 without nonlinear friction).
    pub f_n: Vec<Id>,
    /// (w_i1, w_i2) per joint with nonlinear friction.
    pub weights: Vec<Option<(Id, Id)>>,
    /// Every declared bound by name (`joint1.h[0].w1`).
    pub bounds: Vec<(String, Id)>,
    /// The paper's equations.
    pub cites: &'static str,
}

/// c_i(s) of eq. (79) written as min(√3·|s|, b + √(r² − (clamp(|s|, κ, ε) − ε)²)) with its sign:
/// the two pieces meet tangentially at κ = (√3−1)ε/2, and the arc reaches ε at |s| = ε.
pub fn c_of_s(g: &mut Graph, s: Id, eps: f64) -> Id {
    let r3 = 3f64.sqrt();
    let kappa = (r3 - 1.0) * eps / 2.0;
    let (r, b) = ((r3 - 1.0) * eps, (2.0 - r3) * eps);
    let a = g.call(Fun::Abs, s);
    let k = g.constant(kappa);
    let e = g.constant(eps);
    let lo = g.max(a, k);
    let cl = g.min(lo, e);
    let d = g.sub(cl, e);
    let d2 = g.powi(d, 2);
    let r2 = g.constant(r * r);
    let inside = g.sub(r2, d2);
    let root = g.call(Fun::Sqrt, inside);
    let bb = g.constant(b);
    let arc = g.add(bb, root);
    let c3 = g.constant(r3);
    let line = g.mul(c3, a);
    let mag = g.min(line, arc);
    let sg = g.call(Fun::Sgn, s);
    g.mul(sg, mag)
}

fn estimate(field: String, symbol: String, doc: String, init: f64, gain: f64) -> Estimate {
    Estimate {
        field,
        symbol,
        doc,
        init,
        gain,
        term: 0,
    }
}

/// (w₁, w₂) of a joint's product (eq. 70, through [`product_weights`]) and f_N(x, 0).
fn weights(g: &mut Graph, nl: &Nonlinear, params: &[u16]) -> (Id, Id, Id) {
    let (w1, w2) = product_weights(
        g,
        &nl.g,
        &nl.h,
        &nl.g_bounds,
        &nl.h_bounds,
        nl.gbar,
        nl.hbar,
        params,
    );
    let h0: Vec<Id> = nl.h.iter().map(|&h| g.at_theta_zero(h)).collect();
    let g0: Vec<Id> = nl.g.iter().map(|&c| g.at_theta_zero(c)).collect();
    let prods: Vec<Id> = g0.iter().zip(&h0).map(|(&x, &y)| g.mul(x, y)).collect();
    let f0 = g.sum(prods);
    (w1, w2, f0)
}

/// Derives the law of a lowered robot.
pub fn derive(robot: &mut Robot) -> RobotLaw {
    let n = robot.n;
    let (n_a, n_alpha) = (robot.n_a, robot.n_alpha);
    let vars: Vec<[Var; 5]> = (0..n)
        .map(|i| {
            [
                robot.q(i),
                robot.dq(i),
                robot.desired_var(0, i),
                robot.desired_var(1, i),
                robot.desired_var(2, i),
            ]
        })
        .collect();
    let law = robot.law.clone();
    let g = &mut robot.graph;
    // s, q̇_r, q̈_r (eq. 66)
    let mut s = Vec::new();
    let mut qrd = Vec::new();
    let mut qrdd = Vec::new();
    for (i, [q, dq, qd, dqd, ddqd]) in vars.iter().enumerate() {
        let (q, dq, qd, dqd, ddqd) = (g.var(*q), g.var(*dq), g.var(*qd), g.var(*dqd), g.var(*ddqd));
        let lam = g.constant(robot.lambda[i]);
        let qt = g.sub(q, qd);
        let dqt = g.sub(dq, dqd);
        let lq = g.mul(lam, qt);
        let ldq = g.mul(lam, dqt);
        s.push(g.add(dqt, lq));
        qrd.push(g.sub(dqd, lq));
        qrdd.push(g.sub(ddqd, ldq));
    }
    // s̄ and σ per joint; q̇_r shifted by c(s)/√3 for Y_ε.
    let mut s_bar = s.clone();
    let mut sigma = Vec::new();
    let mut qrd_eps = qrd.clone();
    for i in 0..n {
        match &law {
            RobotLawKind::Lp | RobotLawKind::Sign => sigma.push(g.call(Fun::Sgn, s[i])),
            RobotLawKind::Smooth(eps) => {
                let c = c_of_s(g, s[i], eps[i]);
                let r3 = g.constant(3f64.sqrt());
                let shift = g.div(c, r3);
                s_bar[i] = g.sub(s[i], shift);
                qrd_eps[i] = g.add(qrd[i], shift);
                let kappa = g.constant((3f64.sqrt() - 1.0) * eps[i] / 2.0);
                let ratio = g.div(s[i], kappa);
                sigma.push(g.call(Fun::Sat, ratio));
            }
        }
    }
    // Y with the placeholders replaced: q̇_r (or q̇_r + c/√3) and q̈_r.
    let y: Vec<Vec<Id>> = robot
        .regressor
        .iter()
        .map(|row| {
            row.iter()
                .map(|&yij| {
                    g.substitute(yij, &mut |_, v| match v {
                        Var::Signal(k) if usize::from(k) >= 5 * n && usize::from(k) < 6 * n => {
                            Some(qrd_eps[usize::from(k) - 5 * n])
                        }
                        Var::Signal(k) if usize::from(k) >= 6 * n => {
                            Some(qrdd[usize::from(k) - 6 * n])
                        }
                        _ => None,
                    })
                })
                .collect()
        })
        .collect();
    let z = robot.z.clone();
    // Nonlinear friction per joint: parameters, weights, f_N(x, 0), f_N(x, θ).
    let mut weights_out = Vec::new();
    let mut f_n = Vec::new();
    let mut f_n0 = Vec::new();
    let mut joint_params: Vec<Vec<u16>> = Vec::new();
    let mut bounds = Vec::new();
    for (i, nl) in robot.nonlinear.iter().enumerate() {
        match nl {
            Some(nl) => {
                let mut ps: Vec<u16> = nl
                    .g_bounds
                    .iter()
                    .chain(&nl.h_bounds)
                    .flatten()
                    .map(|b| b.param)
                    .collect();
                ps.sort_unstable();
                ps.dedup();
                for (which, maps) in [("g", &nl.g_bounds), ("h", &nl.h_bounds)] {
                    for (k, m) in maps.iter().enumerate() {
                        for b in m {
                            bounds.push((
                                format!(
                                    "joint{}.{which}[{k}].{}",
                                    i + 1,
                                    robot.params[b.param as usize].name
                                ),
                                b.expr,
                            ));
                        }
                    }
                }
                let (w1, w2, f0) = weights(g, nl, &ps);
                let prods: Vec<Id> = nl.g.iter().zip(&nl.h).map(|(&a, &b)| g.mul(a, b)).collect();
                f_n.push(g.sum(prods));
                f_n0.push(f0);
                weights_out.push(Some((w1, w2)));
                joint_params.push(ps);
            }
            None => {
                let z0 = g.constant(0.0);
                f_n.push(z0);
                f_n0.push(z0);
                weights_out.push(None);
                joint_params.push(Vec::new());
            }
        }
    }
    let compensate = law != RobotLawKind::Lp;
    let mut torque: Vec<Id> = (0..n)
        .map(|i| {
            let k = g.constant(-robot.kd[i]);
            let ks = g.mul(k, s[i]);
            if compensate { g.add(ks, f_n0[i]) } else { ks }
        })
        .collect();
    let mut estimates = Vec::new();
    let mut rates = Vec::new();
    let mut v_terms = Vec::new();
    let mut add_estimate = |g: &mut Graph,
                            est: Estimate,
                            rate: Id,
                            target: Id,
                            rates: &mut Vec<Id>,
                            v_terms: &mut Vec<Id>|
     -> Id {
        let k = estimates.len() as u16;
        let hat = g.var(Var::Estimate(k));
        let gamma = g.var(Var::Gain(k));
        rates.push(g.mul(gamma, rate));
        let d = g.sub(target, hat);
        let d2 = g.powi(d, 2);
        let two = g.constant(2.0);
        let den = g.mul(two, gamma);
        v_terms.push(g.div(d2, den));
        estimates.push(est);
        hat
    };
    let abs_sbar: Vec<Id> = s_bar.iter().map(|&x| g.call(Fun::Abs, x)).collect();
    let star = |g: &mut Graph, j: u16, nonneg: bool| {
        let th = g.var(Var::Param(j));
        if nonneg { th } else { g.call(Fun::Abs, th) }
    };
    let nonneg: Vec<bool> = robot.params.iter().map(|p| p.nonneg()).collect();
    let pname = |j: usize| robot.params[j].name.to_string();
    match robot.estimator {
        EstimatorKind::Full => {
            // â_j' = −γ Σ_i Y_ij s̄_i; τ_i += Y_ij â_j
            for j in 0..n_a {
                let col: Vec<Id> = (0..n).map(|i| g.mul(y[i][j], s_bar[i])).collect();
                let sum = g.sum(col);
                let rate = g.neg(sum);
                let target = g.var(Var::Param(j as u16));
                let p = &robot.params[j];
                let est = estimate(
                    format!("{}_hat", pname(j)),
                    format!("{}̂", pname(j)),
                    format!(
                        "Estimate of the dynamic parameter `{}` (â, eq. 76/86).",
                        pname(j)
                    ),
                    p.init,
                    robot.gains[0].get(j).copied().unwrap_or(1.0),
                );
                let hat = add_estimate(g, est, rate, target, &mut rates, &mut v_terms);
                for i in 0..n {
                    let t = g.mul(y[i][j], hat);
                    torque[i] = g.add(torque[i], t);
                }
            }
            for j in 0..n_alpha {
                let pj = n_a + j;
                let col: Vec<Id> = (0..n).map(|i| g.mul(z[i][j], s_bar[i])).collect();
                let sum = g.sum(col);
                let rate = g.neg(sum);
                let target = g.var(Var::Param(pj as u16));
                let p = &robot.params[pj];
                let est = estimate(
                    format!("{}_hat", pname(pj)),
                    format!("{}̂", pname(pj)),
                    format!(
                        "Estimate of the linear friction parameter `{}` (α̂, eq. 95/97).",
                        pname(pj)
                    ),
                    p.init,
                    robot.gains[1].get(j).copied().unwrap_or(1.0),
                );
                let hat = add_estimate(g, est, rate, target, &mut rates, &mut v_terms);
                for i in 0..n {
                    let t = g.mul(z[i][j], hat);
                    torque[i] = g.add(torque[i], t);
                }
            }
            if compensate {
                for i in 0..n {
                    let Some((w1, w2)) = weights_out[i] else {
                        continue;
                    };
                    let stars: Vec<Id> = joint_params[i]
                        .iter()
                        .map(|&j| star(g, j, nonneg[j as usize]))
                        .collect();
                    let sum = g.sum(stars);
                    let sum2 = g.powi(sum, 2);
                    let mut switched = Vec::new();
                    for (k, (w, target)) in [(w1, sum2), (w2, sum)].into_iter().enumerate() {
                        let rate = g.mul(w, abs_sbar[i]);
                        let est = estimate(
                            format!("beta{}_{}_hat", i + 1, k + 1),
                            format!("β̂{}{}", i + 1, k + 1),
                            format!("Estimate of β_{}{} (eq. 70, 76/86).", i + 1, k + 1),
                            0.0,
                            robot.gains[2].get(2 * i + k).copied().unwrap_or(1.0),
                        );
                        let hat = add_estimate(g, est, rate, target, &mut rates, &mut v_terms);
                        switched.push(g.mul(w, hat));
                    }
                    let b = g.sum(switched);
                    let sb = g.mul(sigma[i], b);
                    torque[i] = g.sub(torque[i], sb);
                }
            }
        }
        EstimatorKind::Scalar => {
            let maxabs = |g: &mut Graph, row: &[Id]| {
                let abs: Vec<Id> = row.iter().map(|&x| g.call(Fun::Abs, x)).collect();
                g.max_of(abs)
            };
            let ymax: Vec<Id> = y.iter().map(|row| maxabs(g, row)).collect();
            let zmax: Vec<Id> = z.iter().map(|row| maxabs(g, row)).collect();
            let wmax: Vec<Id> = weights_out
                .iter()
                .map(|w| match w {
                    Some((w1, w2)) => maxabs(g, &[*w1, *w2]),
                    None => g.constant(0.0),
                })
                .collect();
            let a_star: Vec<Id> = (0..n_a).map(|j| star(g, j as u16, false)).collect();
            let alpha_star: Vec<Id> = (n_a..n_a + n_alpha)
                .map(|j| star(g, j as u16, false))
                .collect();
            let mut beta_parts = Vec::new();
            for ps in &joint_params {
                if ps.is_empty() {
                    continue;
                }
                let stars: Vec<Id> = ps.iter().map(|&j| star(g, j, nonneg[j as usize])).collect();
                let sm = g.sum(stars);
                let sm2 = g.powi(sm, 2);
                beta_parts.push(g.add(sm2, sm));
            }
            let targets = [g.sum(a_star), g.sum(alpha_star), g.sum(beta_parts)];
            let mut groups = vec![("a", ymax, 0usize), ("alpha", zmax, 1)];
            if compensate {
                groups.push(("beta", wmax, 2));
            }
            for (name, coef, k) in groups {
                let parts: Vec<Id> = (0..n).map(|i| g.mul(coef[i], abs_sbar[i])).collect();
                let rate = g.sum(parts);
                let est = estimate(
                    format!("{name}_hat"),
                    format!("{name}̂"),
                    format!("Scalar estimate of Σ|{name}| (eq. 87/89)."),
                    0.0,
                    robot.gains[k].first().copied().unwrap_or(1.0),
                );
                let hat = add_estimate(g, est, rate, targets[k], &mut rates, &mut v_terms);
                for i in 0..n {
                    let ch = g.mul(coef[i], hat);
                    let sc = g.mul(sigma[i], ch);
                    torque[i] = g.sub(torque[i], sc);
                }
            }
        }
    }
    // V = ½ s̄ᵀ H(q, a) s̄ + Σ (target − estimate)²/(2γ)
    let mut quad = Vec::new();
    for i in 0..n {
        for k in 0..n {
            let h = robot.inertia[i][k];
            let a = g.mul(s_bar[i], h);
            quad.push(g.mul(a, s_bar[k]));
        }
    }
    let q = g.sum(quad);
    let half = g.constant(0.5);
    let hq = g.mul(half, q);
    let lyapunov = g.sum(std::iter::once(hq).chain(v_terms));
    let cites = match (&law, robot.estimator) {
        (RobotLawKind::Lp, _) => "(97)",
        (RobotLawKind::Sign, EstimatorKind::Full) => "(72)/(76)",
        (RobotLawKind::Sign, EstimatorKind::Scalar) => "(87)",
        (RobotLawKind::Smooth(_), EstimatorKind::Full) => "(85)/(86), with friction (95)",
        (RobotLawKind::Smooth(_), EstimatorKind::Scalar) => "(89)",
    };
    RobotLaw {
        estimates,
        torque,
        rates,
        lyapunov,
        s,
        s_bar,
        f_n,
        weights: weights_out,
        bounds,
        cites,
    }
}
