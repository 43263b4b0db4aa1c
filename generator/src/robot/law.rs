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
//! - `law layer` (beyond the paper, fact 4 below): s̄ = s − u with a state u_i per joint,
//!   σ = sgn(s̄), Y at (q̇_r + u, q̈_r + u̇), and either estimator.
//!
//! Y_ε needs ċ(s) = c′(s)·ṡ, an acceleration, inside the transition band
//! (√3−1)ε/2 < |s_i| < ε. The generated code of `law smooth` takes **ċ ≈ 0** there: Y_ε = Y(q, q̇, q̇_r + c(s)/√3,
//! q̈_r). `lac-verify` measures what that costs.
//!
//! # What ċ ≈ 0 leaves open, and the exact law with a dynamic layer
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
//! 4. **A dynamic boundary layer is exact.** Fact 1 extends to V(s, q, z) with controller states
//!    z: an exact q̈-free V needs s̄ = s − m(z). Take m = u, a state per joint with
//!    u̇ = γ(s − u) − γ_h·z(u), z(u) = u − c(u)/√3 (the s_ε map applied to u), and
//!    τ = −K_D s + Y(q, q̇, q̇_r + u, q̈_r + u̇)·â, â' = −Γ_a Yᵀ s̄. With
//!    V = ½ s̄ᵀHs̄ + (1/2γ)·uᵀK_D u + ½ ãᵀΓ⁻¹ã the skew property gives
//!    V′ = −s̄ᵀK_D s̄ − (γ_h/γ)·Σ k_i u_i z_i(u_i) ≤ −s̄ᵀK_D s̄ for any arm; on the 3-link arm with
//!    gravity the pointwise check gives ≤ 5e-6 inside the band (finite differences) against
//!    +267 for ċ ≈ 0 at the same states (an experiment outside the repository, friction off).
//!    This is `law layer`: u_i is Estimate(i) (first, before â), its rate u̇_i is Y's q̈_r slot,
//!    and its part of V is u_i²/(2γ'_i) with γ'_i = γ_i/k_i its gain, so V' stays exact whatever
//!    γ'_i is set to at run time (u̇_i = γ'_i k_i (s̄_i − (γ_h,i/γ_i) z_i)). What it costs: the
//!    nonlinear-friction term −Φβ̂ needs σ_i = sgn(s̄_i) for the inequality (sat(s_i/κ) no
//!    longer matches the sign of s̄_i), so with friction the law switches; noise faster than γ
//!    reaches s̄ and drives adaptation; and γ·‖H⁻¹(Ĥ − H)‖ must stay below the damping or the
//!    loop gets stiff. `verify/tests/robot.rs` checks it pointwise everywhere, the band
//!    included, and in closed loop on the 3-link arm with gravity.
//!
//! A robust term on the static layer is circular: its bound on ṡ depends on τ, itself, with gain
//! ≥ 1 when a joint is deep in its zone (on the 3-link arm the symmetric part of the coupling has
//! eigenvalue −13.5). So `law smooth` keeps ċ ≈ 0 and its gap stays measured, not covered;
//! `law layer` is the exact alternative.

// Matrices are indexed by joint and parameter, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use crate::ir::{Fun, Graph, Id, Var};
use crate::law::{
    Estimate, Estimates, Nonlinear, product_bound_names, product_weights_of, theta_star,
    theta_star_sum,
};
use crate::model::{EstimatorKind, Param};

use super::lower::{Layer, Robot, RobotLawKind};
use super::rnea::{self, GRAVITY, Kinematics, Rates};
use super::tuning::{Tuning, Width};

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
    /// Per estimate, the f64 box its target lies in when the parameters range over their
    /// declared ranges (`None`: unbounded), into which `step` projects it; a layer state has
    /// none.
    pub projection: Vec<(Option<f64>, Option<f64>)>,
    /// The paper's equations.
    pub cites: &'static str,
    /// Whether Λ, K_D and ε are folded into the law or read from the controller's fields.
    pub tuning: Tuning,
}

/// c_i(s)/√3 of eqs. (78)–(79), piece by piece with its sign: c(s) is √3·|s| up to
/// κ = (√3−1)ε/2, where the line meets the arc tangentially; ε from |s| = ε on, where the arc
/// ends; the arc b + √(r² − (|s| − ε)²) between. Each piece is divided by √3 here, exactly in
/// the reals: the line becomes |s| itself, the plateau the constant ε/√3 and the arc
/// b/√3 + √(r² − (|s| − ε)²)/√3, so the emitted code divides by nothing. The pieces are
/// [`Graph::select`]s, so it takes the square root only inside the transition band. The
/// constants κ, r², b/√3 and ε/√3 are `width`'s: folded, or computed from the field ε_i.
pub fn c_over_root3(g: &mut Graph, s: Id, width: Width) -> Id {
    let r3 = 3f64.sqrt();
    let a = g.call(Fun::Abs, s);
    let k = width.kappa(g);
    let e = width.eps(g);
    let d = g.sub(a, e);
    let d2 = g.powi(d, 2);
    let r2 = width.r2(g);
    let inside = g.sub(r2, d2);
    let root = g.call(Fun::Sqrt, inside);
    let inv_r3 = g.constant(1.0 / r3);
    let scaled = g.mul(inv_r3, root);
    let bb = width.b_over_root3(g);
    let arc = g.add(bb, scaled);
    // |s| ≥ ε ⇔ ε − |s| ≤ 0: the plateau; otherwise the arc.
    let past = g.sub(e, a);
    let plateau = width.plateau(g);
    let outer = g.select(past, plateau, arc);
    // |s| ≤ κ ⇔ |s| − κ ≤ 0: the line.
    let within = g.sub(a, k);
    let mag = g.select(within, a, outer);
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

/// (w₁, w₂) of a joint's product (eq. 70, through [`product_weights_of`]) and f_N(x, 0).
fn weights(g: &mut Graph, nl: &Nonlinear, params: &[u16]) -> (Id, Id, Id) {
    let (w1, w2) = product_weights_of(g, nl, params);
    let h0: Vec<Id> = nl.h.iter().map(|&h| g.at_theta_zero(h)).collect();
    let g0: Vec<Id> = nl.g.iter().map(|&c| g.at_theta_zero(c)).collect();
    let prods: Vec<Id> = g0.iter().zip(&h0).map(|(&x, &y)| g.mul(x, y)).collect();
    let f0 = g.sum(prods);
    (w1, w2, f0)
}

/// Derives the law of a lowered robot: s, q̇_r, q̈_r (eq. 66); s̄ and σ of the law; Y at the
/// reference velocity; each joint's nonlinear friction; τ = −K_D s (+ f_N(x, 0)); the estimates
/// of the full or the scalar estimator with their parts of τ; and V.
///
/// Λ, K_D and ε are the spec's numbers folded into constants ([`Tuning::Folded`]): the law the
/// provers, the checks and the simulations take. [`derive_with`] derives the one that reads them
/// from the controller's fields.
pub fn derive(robot: &mut Robot) -> RobotLaw {
    derive_with(robot, Tuning::Folded)
}

/// [`derive()`] with Λ, K_D and ε taken as `tuning` says.
pub fn derive_with(robot: &mut Robot, tuning: Tuning) -> RobotLaw {
    // The graph leaves the robot while the law grows in it, so every stage can read the robot's
    // matrices and parameters alongside; it is put back whole.
    let mut graph = std::mem::take(&mut robot.graph);
    let law = derive_in(&mut graph, robot, tuning);
    robot.graph = graph;
    law
}

/// [`derive()`]'s stages, in the order they build the graph (the order fixes the node ids, and so
/// the emitted code).
fn derive_in(g: &mut Graph, robot: &Robot, tuning: Tuning) -> RobotLaw {
    let sliding = Sliding::new(g, robot, tuning);
    let layer = BoundaryLayer::new(g, robot, &sliding, tuning);
    let operator = Operator::new(g, robot, &layer);
    // The entries of Y, for a law that needs them (written models, row maxima).
    let y = match operator {
        Some(_) => Vec::new(),
        None => regressor(g, robot, &layer.qrd_eps, &layer.qrdd_eps),
    };
    let friction = Friction::new(g, robot);
    let compensate = robot.law != RobotLawKind::Lp;
    let torque = pd_torque(
        g,
        robot,
        &sliding.s,
        compensate.then_some(friction.f_n0.as_slice()),
        tuning,
    );
    let abs_sbar: Vec<Id> = layer.s_bar.iter().map(|&x| g.call(Fun::Abs, x)).collect();
    let mut b = Builder {
        torque,
        est: Estimates::default(),
        s_bar: layer.s_bar,
        sigma: layer.sigma,
        abs_sbar,
        sides: Vec::new(),
    };
    b.layer_states(g, robot, &layer.states);
    let regressors = Regressors {
        robot,
        y,
        operator,
        friction,
        compensate,
    };
    match robot.estimator {
        EstimatorKind::Full => b.full_estimates(g, &regressors),
        EstimatorKind::Scalar => b.scalar_estimates(g, &regressors),
    }
    let quad = match &regressors.operator {
        Some(op) => op.inertia_quadratic(g, &b.s_bar),
        None => quadratic(g, &robot.inertia, &b.s_bar),
    };
    let friction = regressors.friction;
    let lyapunov = lyapunov(g, quad, b.est.v);
    let projection = projection(g, robot, &b.est.targets, &b.sides);
    // An estimate starts at its `init` brought into its box, where the projection keeps it.
    for (est, &(lo, hi)) in b.est.list.iter_mut().zip(&projection) {
        est.init = est
            .init
            .clamp(lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY));
    }
    RobotLaw {
        projection,
        estimates: b.est.list,
        torque: b.torque,
        rates: b.est.rates,
        lyapunov,
        s: sliding.s,
        s_bar: b.s_bar,
        f_n: friction.f_n,
        weights: friction.weights,
        bounds: friction.bounds,
        cites: cites(&robot.law, robot.estimator),
        tuning,
    }
}

/// Per joint, s = q̃' + Λq̃, q̇_r = q̇_d − Λq̃ and q̈_r = q̈_d − Λq̃' (eq. 66), q̃ = q − q_d.
#[derive(Default)]
struct Sliding {
    s: Vec<Id>,
    qrd: Vec<Id>,
    qrdd: Vec<Id>,
}

impl Sliding {
    fn new(g: &mut Graph, robot: &Robot, tuning: Tuning) -> Sliding {
        let mut out = Sliding::default();
        for i in 0..robot.n {
            let [q, dq, qd, dqd, ddqd] = [
                robot.q(i),
                robot.dq(i),
                robot.desired_var(0, i),
                robot.desired_var(1, i),
                robot.desired_var(2, i),
            ]
            .map(|v| g.var(v));
            let lam = tuning.lambda(g, robot, i);
            let qt = g.sub(q, qd);
            let dqt = g.sub(dq, dqd);
            let lq = g.mul(lam, qt);
            let ldq = g.mul(lam, dqt);
            out.s.push(g.add(dqt, lq));
            out.qrd.push(g.sub(dqd, lq));
            out.qrdd.push(g.sub(ddqd, ldq));
        }
        out
    }
}

/// Per joint, s̄ and σ of the law, and the q̇_r, q̈_r that Y is taken at: s̄ = s, σ = sgn(s) for
/// (72), (87) and (97); for the smooth laws s_ε = s − c(s)/√3 (78)–(79), σ = sat(s/κ) (84) and
/// q̇_r + c(s)/√3 for Y_ε (ċ ≈ 0, see the module docs); for the layer (fact 4 of the module
/// docs) s̄ = s − u, σ = sgn(s̄) and Y at (q̇_r + u, q̈_r + u̇).
struct BoundaryLayer {
    s_bar: Vec<Id>,
    sigma: Vec<Id>,
    qrd_eps: Vec<Id>,
    qrdd_eps: Vec<Id>,
    /// The layer's states (u_i, u̇_i), Estimate(i) and their rates; empty for the paper's laws.
    states: Vec<(Id, Id)>,
}

impl BoundaryLayer {
    fn new(g: &mut Graph, robot: &Robot, sliding: &Sliding, tuning: Tuning) -> BoundaryLayer {
        let s = &sliding.s;
        let mut out = BoundaryLayer {
            s_bar: s.clone(),
            sigma: Vec::new(),
            qrd_eps: sliding.qrd.clone(),
            qrdd_eps: sliding.qrdd.clone(),
            states: Vec::new(),
        };
        for i in 0..s.len() {
            match &robot.law {
                RobotLawKind::Lp | RobotLawKind::Sign => out.sigma.push(g.call(Fun::Sgn, s[i])),
                RobotLawKind::Smooth(eps) => {
                    let width = tuning.width(eps[i], i);
                    let shift = c_over_root3(g, s[i], width);
                    out.s_bar[i] = g.sub(s[i], shift);
                    out.qrd_eps[i] = g.add(sliding.qrd[i], shift);
                    let kappa = width.kappa(g);
                    let ratio = g.div(s[i], kappa);
                    out.sigma.push(g.call(Fun::Sat, ratio));
                }
                RobotLawKind::Layer(layer) => {
                    let (u, u_dot) = layer_state(g, (robot, layer, tuning), i, s[i]);
                    out.s_bar[i] = g.sub(s[i], u);
                    out.qrd_eps[i] = g.add(sliding.qrd[i], u);
                    out.qrdd_eps[i] = g.add(sliding.qrdd[i], u_dot);
                    out.sigma.push(g.call(Fun::Sgn, out.s_bar[i]));
                    out.states.push((u, u_dot));
                }
            }
        }
        out
    }
}

/// Joint i's layer state u_i = Estimate(i) and its rate
/// u̇_i = γ'_i·k_i·(s̄_i − ρ_i·z_i(u_i)), z_i(u) = u − c(u)/√3, ρ_i = γ_h,i/γ_i, with γ'_i =
/// Gain(i) (γ_i/k_i by default): u̇ = γ(s − u) − γ_h·z(u) at the default, and whatever γ'_i is
/// set to at run time, u_i²/(2γ'_i) in V keeps V' ≤ −s̄ᵀK_D s̄ (the module docs' fact 4).
fn layer_state(
    g: &mut Graph,
    (robot, layer, tuning): (&Robot, &Layer, Tuning),
    i: usize,
    s: Id,
) -> (Id, Id) {
    let u = g.var(Var::Estimate(i as u16));
    let s_bar = g.sub(s, u);
    let shift = c_over_root3(g, u, tuning.width(layer.eps[i], i));
    let z = g.sub(u, shift);
    let rho = g.constant(layer.gamma_h[i] / layer.gamma[i]);
    let rz = g.mul(rho, z);
    let pull = g.sub(s_bar, rz);
    let gain = g.var(Var::Gain(i as u16));
    let k = tuning.kd(g, robot, i);
    let gk = g.mul(gain, k);
    (u, g.mul(gk, pull))
}

/// Y with its placeholders replaced: the law's q̇_r (q̇_r, q̇_r + c(s)/√3 or q̇_r + u) for
/// Signal(5n + i), its q̈_r (q̈_r or q̈_r + u̇) for Signal(6n + i).
fn regressor(g: &mut Graph, robot: &Robot, qrd: &[Id], qrdd: &[Id]) -> Vec<Vec<Id>> {
    let n = robot.n;
    let mut place = |_: &mut Graph, v: Var| match v {
        Var::Signal(k) if usize::from(k) >= 5 * n && usize::from(k) < 6 * n => {
            Some(qrd[usize::from(k) - 5 * n])
        }
        Var::Signal(k) if usize::from(k) >= 6 * n => Some(qrdd[usize::from(k) - 6 * n]),
        _ => None,
    };
    robot
        .regressor
        .iter()
        .map(|row| {
            row.iter()
                .map(|&yij| g.substitute(yij, &mut place))
                .collect()
        })
        .collect()
}

/// The joints' nonlinear friction f_N,i = g_i·h_i: per joint its parameters, (w_i1, w_i2)
/// (eq. 70), f_N,i(x, 0) and f_N,i(x, θ), 0 and none for a joint without; and the bounds by name.
#[derive(Default)]
struct Friction {
    weights: Vec<Option<(Id, Id)>>,
    f_n: Vec<Id>,
    f_n0: Vec<Id>,
    params: Vec<Vec<u16>>,
    bounds: Vec<(String, Id)>,
}

impl Friction {
    fn new(g: &mut Graph, robot: &Robot) -> Friction {
        let mut out = Friction::default();
        for (i, nl) in robot.nonlinear.iter().enumerate() {
            let Some(nl) = nl else {
                let z0 = g.constant(0.0);
                out.f_n.push(z0);
                out.f_n0.push(z0);
                out.weights.push(None);
                out.params.push(Vec::new());
                continue;
            };
            let ps = friction_params(nl);
            let owner = format!("joint{}", i + 1);
            out.bounds.extend(product_bound_names(
                &owner,
                &nl.g_bounds,
                &nl.h_bounds,
                |j| robot.params[j as usize].name.to_string(),
            ));
            let (w1, w2, f0) = weights(g, nl, &ps);
            let prods: Vec<Id> = nl.g.iter().zip(&nl.h).map(|(&a, &b)| g.mul(a, b)).collect();
            out.f_n.push(g.sum(prods));
            out.f_n0.push(f0);
            out.weights.push(Some((w1, w2)));
            out.params.push(ps);
        }
        out
    }
}

/// The parameters a joint's friction bounds name, sorted, each once.
fn friction_params(nl: &Nonlinear) -> Vec<u16> {
    let mut ps: Vec<u16> = nl
        .g_bounds
        .iter()
        .chain(&nl.h_bounds)
        .flatten()
        .map(|b| b.param)
        .collect();
    ps.sort_unstable();
    ps.dedup();
    ps
}

/// τ_i = −k_i s_i, plus f_N,i(x, 0) where the law compensates friction (all but (97)).
fn pd_torque(
    g: &mut Graph,
    robot: &Robot,
    s: &[Id],
    f_n0: Option<&[Id]>,
    tuning: Tuning,
) -> Vec<Id> {
    (0..robot.n)
        .map(|i| {
            let k = tuning.minus_kd(g, robot, i);
            let ks = g.mul(k, s[i]);
            match f_n0 {
                Some(f0) => g.add(ks, f0[i]),
                None => ks,
            }
        })
        .collect()
}

/// What the estimators multiply s̄ and |s̄| with: Y at the reference velocity, the robot's Z, the
/// joints' friction weights, and whether the law compensates the friction at all.
struct Regressors<'a> {
    robot: &'a Robot,
    /// Y's entries, or none where `operator` gives Y·â and Yᵀs̄.
    y: Vec<Vec<Id>>,
    operator: Option<Operator>,
    friction: Friction,
    compensate: bool,
}

/// The law as the estimates are added: τ per joint, the estimates, and the s̄, σ, |s̄| they
/// move with.
struct Builder {
    torque: Vec<Id>,
    est: Estimates,
    s_bar: Vec<Id>,
    sigma: Vec<Id>,
    abs_sbar: Vec<Id>,
    /// Per estimate, which ends of its target's box `step` projects onto.
    sides: Vec<Sides>,
}

/// Which ends of an estimate's box bind: both for a gradient estimate (â, α̂: its rate has
/// either sign), the upper for the others (β̂ and the scalar estimates: rate γ·(·)·|s̄| ≥ 0, so
/// the lower end never binds), none for a layer state (its target 0 is no box for u).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Sides {
    Both,
    Upper,
    None,
}

/// Each estimate's box: its target's range over the parameters' declared ranges
/// ([`crate::model::auto::value_range`], ends rounded outward), the ends `sides` allows.
fn projection(
    g: &mut Graph,
    robot: &Robot,
    targets: &[Id],
    sides: &[Sides],
) -> Vec<(Option<f64>, Option<f64>)> {
    let ranges: Vec<crate::model::range::Range> = robot.params.iter().map(|p| p.range).collect();
    targets
        .iter()
        .zip(sides)
        .map(|(&t, side)| match side {
            Sides::None => (None, None),
            Sides::Upper => (None, crate::model::auto::value_range(g, t, &ranges).1),
            Sides::Both => crate::model::auto::value_range(g, t, &ranges),
        })
        .collect()
}

impl Builder {
    /// The layer's states first, as Estimate(0…n−1), each with its rate u̇_i and target 0, so V
    /// gets u_i²/(2γ'_i) = k_i·u_i²/(2γ_i) at the default gain.
    fn layer_states(&mut self, g: &mut Graph, robot: &Robot, states: &[(Id, Id)]) {
        let RobotLawKind::Layer(layer) = &robot.law else {
            return;
        };
        for (i, &(u, u_dot)) in states.iter().enumerate() {
            let i1 = i + 1;
            let est = estimate(
                format!("layer_u{i1}"),
                format!("u{i1}"),
                format!(
                    "Boundary-layer state u_{i1}: s̄_{i1} = s_{i1} − u_{i1} (a controller state, not an estimate; its target is 0)."
                ),
                0.0,
                layer.gamma[i] / robot.kd[i],
            );
            let zero = g.constant(0.0);
            let hat = self.est.add(g, est, |_, _| u_dot, zero);
            self.sides.push(Sides::None);
            debug_assert_eq!(hat, u, "the layer's states come first");
        }
    }

    /// The full estimator ((72)/(76), (85)/(86) with (95), (97)): â_j for each column of Y, α̂_j
    /// for each column of Z, and where friction is compensated β̂_i1, β̂_i2 per joint.
    fn full_estimates(&mut self, g: &mut Graph, m: &Regressors) {
        let (robot, friction) = (m.robot, &m.friction);
        let gain = |set: usize, j: usize| robot.gains[set].get(j).copied().unwrap_or(1.0);
        let a_estimate = |j: usize| {
            let p = &robot.params[j];
            let doc = format!(
                "Estimate of the dynamic parameter `{}` (â, eq. 76/86).",
                p.name
            );
            param_estimate(p, doc, gain(0, j))
        };
        match &m.operator {
            Some(op) => {
                let ys = op.transpose_times(g, &self.s_bar);
                let hats: Vec<Id> = (0..robot.n_a)
                    .map(|j| self.parameter_estimate(g, ys[j], j, a_estimate(j)))
                    .collect();
                let ya = op.times(g, &hats);
                for (tau, y) in self.torque.iter_mut().zip(ya) {
                    *tau = g.add(*tau, y);
                }
            }
            None => {
                for j in 0..robot.n_a {
                    self.column_estimate(g, &m.y, j, j, a_estimate(j));
                }
            }
        }
        for j in 0..robot.n_alpha {
            let pj = robot.n_a + j;
            let p = &robot.params[pj];
            let doc = format!(
                "Estimate of the linear friction parameter `{}` (α̂, eq. 95/97).",
                p.name
            );
            self.column_estimate(g, &robot.z, j, pj, param_estimate(p, doc, gain(1, j)));
        }
        if m.compensate {
            for i in 0..robot.n {
                if let Some(w) = friction.weights[i] {
                    let (s, s2) = star_sums(g, &friction.params[i], &robot.params);
                    self.beta_estimates(g, i, w, [s2, s], |k| gain(2, 2 * i + k));
                }
            }
        }
    }

    /// The gradient estimate of parameter `param` with column `col` of M = Y or Z:
    /// θ̂' = −γ·Σ_i M_i,col·s̄_i, and τ_i += M_i,col·θ̂.
    fn column_estimate(
        &mut self,
        g: &mut Graph,
        m: &[Vec<Id>],
        col: usize,
        param: usize,
        est: Estimate,
    ) {
        let n = self.torque.len();
        let terms: Vec<Id> = (0..n).map(|i| g.mul(m[i][col], self.s_bar[i])).collect();
        let sum = g.sum(terms);
        let hat = self.parameter_estimate(g, sum, param, est);
        for i in 0..n {
            let t = g.mul(m[i][col], hat);
            self.torque[i] = g.add(self.torque[i], t);
        }
    }

    /// The gradient estimate of parameter `param` whose column of Yᵀs̄ (or Zᵀs̄) is `mts`:
    /// θ̂' = −γ·mts, projected onto the parameter's range; returns θ̂.
    fn parameter_estimate(&mut self, g: &mut Graph, mts: Id, param: usize, est: Estimate) -> Id {
        let rate = g.neg(mts);
        let target = g.var(Var::Param(param as u16));
        let hat = self.add(g, est, rate, target);
        self.sides.push(Sides::Both);
        hat
    }

    /// Joint i's friction estimates β̂_i1 of S² and β̂_i2 of S (`targets`), β̂_ik' = γ·w_ik·|s̄_i|,
    /// and τ_i −= σ_i·(w_i1·β̂_i1 + w_i2·β̂_i2) (eq. 70, 76/86).
    fn beta_estimates(
        &mut self,
        g: &mut Graph,
        i: usize,
        (w1, w2): (Id, Id),
        targets: [Id; 2],
        gain: impl Fn(usize) -> f64,
    ) {
        let mut switched = Vec::new();
        for (k, (w, target)) in [(w1, targets[0]), (w2, targets[1])].into_iter().enumerate() {
            let rate = g.mul(w, self.abs_sbar[i]);
            let (i1, k1) = (i + 1, k + 1);
            let est = estimate(
                format!("beta{i1}_{k1}_hat"),
                format!("β̂{i1}{k1}"),
                format!("Estimate of β_{i1}{k1} (eq. 70, 76/86)."),
                0.0,
                gain(k),
            );
            let hat = self.add(g, est, rate, target);
            self.sides.push(Sides::Upper);
            switched.push(g.mul(w, hat));
        }
        let b = g.sum(switched);
        let sb = g.mul(self.sigma[i], b);
        self.torque[i] = g.sub(self.torque[i], sb);
    }

    /// The scalar estimator ((87)/(89)): one estimate each of Σ|a|, Σ|α| and, where friction is
    /// compensated, Σ_i (S_i² + S_i), with the row maxima y_max, z_max, w_max as coefficients.
    fn scalar_estimates(&mut self, g: &mut Graph, m: &Regressors) {
        let (robot, friction) = (m.robot, &m.friction);
        let ymax: Vec<Id> = m.y.iter().map(|row| max_abs(g, row)).collect();
        let zmax: Vec<Id> = robot.z.iter().map(|row| max_abs(g, row)).collect();
        let wmax: Vec<Id> = friction
            .weights
            .iter()
            .map(|w| match w {
                Some((w1, w2)) => max_abs(g, &[*w1, *w2]),
                None => g.constant(0.0),
            })
            .collect();
        let targets = scalar_targets(g, robot, &friction.params);
        let mut groups = vec![("a", ymax, 0usize), ("alpha", zmax, 1)];
        if m.compensate {
            groups.push(("beta", wmax, 2));
        }
        for (name, coef, k) in groups {
            let est = estimate(
                format!("{name}_hat"),
                format!("{name}̂"),
                format!("Scalar estimate of Σ|{name}| (eq. 87/89)."),
                0.0,
                robot.gains[k].first().copied().unwrap_or(1.0),
            );
            self.scalar_estimate(g, &coef, est, targets[k]);
        }
    }

    /// One scalar estimate with coefficients c_i: θ̂' = γ·Σ_i c_i·|s̄_i|, τ_i −= σ_i·c_i·θ̂.
    fn scalar_estimate(&mut self, g: &mut Graph, coef: &[Id], est: Estimate, target: Id) {
        let n = self.torque.len();
        let parts: Vec<Id> = (0..n).map(|i| g.mul(coef[i], self.abs_sbar[i])).collect();
        let rate = g.sum(parts);
        let hat = self.add(g, est, rate, target);
        self.sides.push(Sides::Upper);
        for i in 0..n {
            let ch = g.mul(coef[i], hat);
            let sc = g.mul(self.sigma[i], ch);
            self.torque[i] = g.sub(self.torque[i], sc);
        }
    }

    /// Adds an estimate whose rate is γ·`rate`; returns it.
    fn add(&mut self, g: &mut Graph, est: Estimate, rate: Id, target: Id) -> Id {
        self.est.add(g, est, |g, gamma| g.mul(gamma, rate), target)
    }
}

/// An estimate of parameter `p` itself (â_j, α̂_j): `{name}_hat` from the parameter's initial value.
fn param_estimate(p: &Param, doc: String, gain: f64) -> Estimate {
    estimate(
        format!("{}_hat", p.name),
        format!("{}̂", p.name),
        doc,
        p.init,
        gain,
    )
}

/// S = Σ_j θ*_j over a joint's friction parameters, and S².
fn star_sums(g: &mut Graph, params: &[u16], all: &[Param]) -> (Id, Id) {
    let s = theta_star_sum(g, params, all);
    (s, g.powi(s, 2))
}

/// max_k |x_k|.
fn max_abs(g: &mut Graph, row: &[Id]) -> Id {
    let abs: Vec<Id> = row.iter().map(|&x| g.call(Fun::Abs, x)).collect();
    g.max_of(abs)
}

/// What the scalar estimates estimate: Σ_j |a_j|, Σ_j |α_j| and Σ_i (S_i² + S_i) over the
/// joints with friction.
fn scalar_targets(g: &mut Graph, robot: &Robot, joint_params: &[Vec<u16>]) -> [Id; 3] {
    let (n_a, n_alpha) = (robot.n_a, robot.n_alpha);
    let a_star: Vec<Id> = (0..n_a).map(|j| theta_star(g, j as u16, false)).collect();
    let alpha_star: Vec<Id> = (n_a..n_a + n_alpha)
        .map(|j| theta_star(g, j as u16, false))
        .collect();
    let mut beta_parts = Vec::new();
    for ps in joint_params.iter().filter(|ps| !ps.is_empty()) {
        let (s, s2) = star_sums(g, ps, &robot.params);
        beta_parts.push(g.add(s2, s));
    }
    [g.sum(a_star), g.sum(alpha_star), g.sum(beta_parts)]
}

/// s̄ᵀ H(q, a) s̄ from H's entries.
fn quadratic(g: &mut Graph, inertia: &[Vec<Id>], s_bar: &[Id]) -> Id {
    let n = s_bar.len();
    let mut quad = Vec::new();
    for i in 0..n {
        for k in 0..n {
            let a = g.mul(s_bar[i], inertia[i][k]);
            quad.push(g.mul(a, s_bar[k]));
        }
    }
    g.sum(quad)
}

/// V = ½ s̄ᵀ H(q, a) s̄ + Σ (target − estimate)²/(2γ) from the quadratic form `quad` and the
/// parts `v` of the estimates.
fn lyapunov(g: &mut Graph, quad: Id, v: Vec<Id>) -> Id {
    let half = g.constant(0.5);
    let hq = g.mul(half, quad);
    g.sum(std::iter::once(hq).chain(v))
}

/// Y·x and Yᵀy of a URDF chain at the law's q̇_r and q̈_r, by the O(n) recursions of
/// [`rnea::times`] and [`rnea::transpose_times`] instead of Y's O(n²) entries.
/// With base parameters, β_j stands at π's leading parameter `kept[j]` and 0 at the others
/// (docs/urdf.md §6): Y_b β = Y·π(β), (Y_bᵀy)_j = (Yᵀy)_{kept j}.
struct Operator {
    kinematics: Kinematics,
    dq: Vec<Id>,
    dqr: Vec<Id>,
    ddqr: Vec<Id>,
    /// The standard parameter of each a_j (itself without base parameters).
    kept: Vec<usize>,
}

impl Operator {
    /// The operator of a URDF robot with the full estimator; `None` for a written robot or the
    /// scalar estimator, whose law takes Y's entries.
    fn new(g: &mut Graph, robot: &Robot, layer: &BoundaryLayer) -> Option<Operator> {
        let chain = robot.chain.as_ref()?;
        if robot.estimator != EstimatorKind::Full {
            return None;
        }
        let n = chain.joints.len();
        let q = rnea::signals(g, n, 0);
        let dq = rnea::signals(g, n, 1);
        Some(Operator {
            kinematics: Kinematics::new(g, chain, &q),
            dq,
            dqr: layer.qrd_eps.clone(),
            ddqr: layer.qrdd_eps.clone(),
            kept: match &robot.base {
                Some(b) => b.kept.clone(),
                None => (0..rnea::PER_BODY * n).collect(),
            },
        })
    }

    /// π with a_j = `x[j]` at its standard parameter and 0 elsewhere.
    fn standard(&self, g: &mut Graph, x: &[Id]) -> Vec<Id> {
        let mut pi = vec![g.constant(0.0); rnea::PER_BODY * self.kinematics.n()];
        for (&c, &xj) in self.kept.iter().zip(x) {
            pi[c] = xj;
        }
        pi
    }

    fn rates(&self) -> Rates<'_> {
        Rates {
            dq: &self.dq,
            dqr: &self.dqr,
            ddqr: &self.ddqr,
            gravity: GRAVITY,
        }
    }

    /// Y·x.
    fn times(&self, g: &mut Graph, x: &[Id]) -> Vec<Id> {
        let pi = self.standard(g, x);
        rnea::times(g, &self.kinematics, &self.rates(), &pi)
    }

    /// Yᵀy.
    fn transpose_times(&self, g: &mut Graph, y: &[Id]) -> Vec<Id> {
        let all = rnea::transpose_times(g, &self.kinematics, &self.rates(), y);
        self.kept.iter().map(|&c| all[c]).collect()
    }

    /// s̄ᵀ H(q, a) s̄ with H s̄ by one recursion (q̈_r = s̄, nothing moving, no gravity).
    fn inertia_quadratic(&self, g: &mut Graph, s_bar: &[Id]) -> Id {
        let zeros = vec![g.constant(0.0); s_bar.len()];
        let a: Vec<Id> = (0..self.kept.len())
            .map(|j| g.var(Var::Param(j as u16)))
            .collect();
        let pi = self.standard(g, &a);
        let rates = Rates {
            dq: &zeros,
            dqr: &zeros,
            ddqr: s_bar,
            gravity: [0.0; 3],
        };
        let h_s = rnea::times(g, &self.kinematics, &rates, &pi);
        let parts: Vec<Id> = s_bar.iter().zip(h_s).map(|(&s, hs)| g.mul(s, hs)).collect();
        g.sum(parts)
    }
}

/// The paper's equations a law and estimator instantiate.
fn cites(law: &RobotLawKind, estimator: EstimatorKind) -> &'static str {
    match (law, estimator) {
        (RobotLawKind::Lp, _) => "(97)",
        (RobotLawKind::Sign, EstimatorKind::Full) => "(72)/(76)",
        (RobotLawKind::Sign, EstimatorKind::Scalar) => "(87)",
        (RobotLawKind::Smooth(_), EstimatorKind::Full) => "(85)/(86), with friction (95)",
        (RobotLawKind::Smooth(_), EstimatorKind::Scalar) => "(89)",
        (RobotLawKind::Layer(_), EstimatorKind::Full) => {
            "(76) with a dynamic boundary layer (beyond the paper)"
        }
        (RobotLawKind::Layer(_), EstimatorKind::Scalar) => {
            "(87) with a dynamic boundary layer (beyond the paper)"
        }
    }
}
