//! The claims of a manipulator spec (paper §4): everything the Lyapunov argument of the robot
//! laws (72)/(76), (85)/(86), (87)/(89) and (95) rests on, each a [`Claim`] of one [`Problem`].
//!
//! - Assumption 3 per joint, component and parameter of the nonlinear friction f_N,i = g_i·h_i
//!   (as in controllers' products, [`coordinate`]);
//! - Remark 2's ‖h_i(x, 0)‖∞ ≤ h̄_i(x) and ‖g_i(x, 0)‖₁ ≤ ḡ_i(x) where declared ([`remark2`]);
//! - Lemma 5's (62) per joint with the law's own weights w_i = [L_iℓ_i, ‖h_i(0)‖L_i +
//!   ‖g_i(0)‖ℓ_i] ([`lemma5`]), for the laws that compensate f_N;
//! - Property 2.1: H(q) symmetric, H_ij − H_ji = 0, and positive definite at the true a, by
//!   Sylvester's criterion: every leading principal minor strictly positive, 0 < Δ_k(q), a
//!   strict claim ([`Claim::strict`]) with no margin ([`positive_definite`]);
//! - Property 2.1 uniformly: m·I ≺ H(q) ≺ M·I for every q, with explicit 0 < m and M
//!   ([`uniform_bounds`]);
//! - Property 2.2: Ḣ − 2C skew-symmetric, (N + Nᵀ)_ij = 0 for N = Ḣ − 2C with
//!   Ḣ = Σ_k ∂H/∂q_k·q̇_k built symbolically (a refusal where H is not differentiable).
//!
//! Signals are the controller's inputs q, q̇, q_d, q̇_d, q̈_d (5n, see [`Robot::input_names`])
//! followed by n copies of q reduced modulo 2π (`q1 mod 2π`, …, on [−3.2, 3.2], a whole
//! period): the claims on H use the reduced copy of each joint in which H is 2π-periodic (q_i
//! only inside sin and cos of arguments whose coefficient of q_i is an exact integer, decided
//! on the exact rational, [`periodic`]), so that intervals and z3 work on a bounded box; the
//! other joints range over ℝ and the claims say why they were not reduced. (The graph's q̇_r
//! placeholders of the regressor share those indices; no claim mentions the regressor.)
//!
//! **Why 0 < Δ_k(q) with no margin, and the uniform bounds beside it.** A refutation must be
//! as true as a proof: 0 < Δ_k(q) is refuted only at a state where H is not positive
//! definite. The Lyapunov argument of §4 needs more than pointwise positivity, λ_min(H(q)) ≥
//! m > 0 and λ_max(H(q)) ≤ M for every q: 1/(1 + q²) > 0 has infimum 0. That is the separate
//! claim H − m·I ≻ 0 and M·I − H ≻ 0 with the numbers stated in the claim, derived from
//! samples with a factor 2 of room and then proved (or refuted at a q where the stated number
//! fails, with the pointwise claims telling whether H itself is positive definite there).

// Matrices are indexed by joint, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use std::collections::HashMap;

use lac_generator::ir::diff::derivative;
use lac_generator::ir::eval::{Env, eval_many};
use lac_generator::ir::{Fun, Graph, Id, Node, Var};
use lac_generator::robot::CompiledRobot;
use lac_generator::robot::lower::{Robot, RobotLawKind};
use lac_generator::robot::urdf::{Chain, JointKind};

use crate::claim::{
    Claim, Location, ParamDomain, Problem, coordinate, lemma5, plain, plain_strict,
};
use crate::number::real;

/// Half-width of the box on which a joint angle reduced modulo 2π is claimed: more than π, so
/// the box holds a whole period whatever the rounding of π.
pub const PERIOD_BOX: f64 = 3.2;

/// Builds every claim of a manipulator spec: Assumption 3 per bound, Remark 2's h̄ and ḡ, (62)
/// per joint, then H = Hᵀ, H ≻ 0, m·I ≺ H ≺ M·I and the skew-symmetry of Ḣ − 2C (Properties
/// 2.1–2.2); for an arm from a URDF, each body's spatial inertia ≻ 0, each link's physical
/// consistency and the chain's m and M instead.
pub fn robot_claims(c: &CompiledRobot) -> Problem {
    let r = &c.robot;
    let mut signals = r.input_names();
    signals.extend((1..=r.n).map(|i| format!("q{i} mod 2π")));
    let mut domains = vec![None; 5 * r.n];
    domains.extend(vec![Some((-PERIOD_BOX, PERIOD_BOX)); r.n]);
    let mut graph = r.graph.clone();
    let params = ParamDomain::of(&r.params, &mut graph);
    let mut pb = Problem {
        graph,
        signals,
        domains_outer: domains.clone(),
        domain_ends: Vec::new(),
        domains,
        error: "s".into(),
        params,
        claims: Vec::new(),
    };
    friction_claims(&mut pb, c);
    if r.urdf.is_some() {
        let chain = r.chain.as_ref().expect("an arm from a URDF has its chain");
        let bodies = body_inertias(&mut pb, r);
        pb.claims.extend(bodies);
        let physical = physical_consistency(&mut pb, r, chain);
        pb.claims.extend(physical);
        let uniform = chain_uniform_bounds(&mut pb, r, chain);
        pb.claims.extend(uniform);
        return pb;
    }
    let sym = symmetry(&mut pb, r);
    pb.claims.extend(sym);
    let pd = positive_definite(&mut pb, r);
    pb.claims.extend(pd);
    let skew = skew_symmetry(&mut pb, r);
    pb.claims.extend(skew);
    pb
}

/// For a chain derived from a URDF: each body's spatial inertia positive definite at the true
/// parameters — m > 0 and the rotational inertia about the centre of mass I_C ≻ 0, by
/// Sylvester's criterion on m·I_C = m·Ī − (|h|²·1 − h hᵀ) (three strict claims on constants).
///
/// This replaces the symbolic claims of Properties 2.1–2.2, which for 6–7 joints are
/// determinants and derivatives far too large to prove: the recursion gives H = Σ_i J_iᵀ I_i J_i
/// (symmetric by construction) and the C with Ḣ − 2C skew (docs/urdf.md §3, checked against
/// Pinocchio and at 1000 random states in the generator's tests), and H ≻ 0 follows from every
/// I_i ≻ 0: q̇ᵀHq̇ = Σ_i v_iᵀ I_i v_i, and v_1 = … = v_n = 0 forces q̇ = 0 joint by joint
/// (v_i = X_i v_p + S_i q̇_i with S_i ≠ 0). A refuted claim means that sufficient condition
/// fails for that body (a massless or flat link), not that H is singular.
fn body_inertias(pb: &mut Problem, r: &Robot) -> Vec<Claim> {
    let g = &mut pb.graph;
    let zero = g.constant(0.0);
    let mut out = Vec::new();
    // With base parameters a = β, the bodies' own π are the URDF's.
    let (standard, of): (Vec<f64>, _) = match (&r.base, &r.chain) {
        (Some(_), Some(chain)) => (
            chain.joints.iter().flat_map(|j| j.parameters).collect(),
            "the URDF's parameters",
        ),
        _ => (r.truth[..r.n_a].to_vec(), "true a"),
    };
    for (k, pi) in standard.chunks(10).enumerate() {
        let c: Vec<Id> = pi.iter().map(|&v| g.constant(v)).collect();
        let (m, h) = (c[0], [c[1], c[2], c[3]]);
        // Ī in [m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz] order.
        let bar = [[c[4], c[5], c[7]], [c[5], c[6], c[8]], [c[7], c[8], c[9]]];
        let hh: Vec<Id> = h.iter().map(|&x| g.powi(x, 2)).collect();
        let h2 = g.sum(hh);
        let mic: Vec<Vec<Id>> = (0..3)
            .map(|a| {
                (0..3)
                    .map(|b| {
                        let mi = g.mul(m, bar[a][b]);
                        let hab = g.mul(h[a], h[b]);
                        let cross = if a == b { g.sub(h2, hab) } else { g.neg(hab) };
                        g.sub(mi, cross)
                    })
                    .collect()
            })
            .collect();
        let mut memo = HashMap::new();
        let body = k + 1;
        out.push(plain_strict(
            format!("body {body}: m > 0"),
            format!(
                "0 < m_{body} (its spatial inertia ≻ 0, sufficient with every body's for H ≻ 0)"
            ),
            Location::default(),
            zero,
            m,
        ));
        for d in 1..=3 {
            let delta = minor(g, &mic, (1u32 << d) - 1, &mut memo);
            out.push(plain_strict(
                format!("body {body}: I_C ≻ 0: Δ{d}"),
                format!("0 < Δ{d} of m·I_C, the rotational inertia of body {body} about its centre of mass ({of})"),
                Location::default(),
                zero,
                delta,
            ));
        }
    }
    out
}

/// The 10 standard parameters of each body at which the body claims are made: the truth for
/// `params standard`, the URDF's for `params base` (whose a are the base parameters β).
fn body_parameters(r: &Robot, chain: &Chain) -> Vec<[f64; 10]> {
    match r.base {
        Some(_) => chain.joints.iter().map(|j| j.parameters).collect(),
        None => r.truth[..r.n_a]
            .chunks(10)
            .map(|c| std::array::from_fn(|i| c[i]))
            .collect(),
    }
}

/// The URDF file's name as the spec writes it, for the messages.
fn urdf_name(r: &Robot) -> String {
    let path = r.urdf.as_deref().unwrap_or("the URDF");
    path.rsplit('/').next().unwrap_or(path).to_string()
}

/// The principal minors of the symmetric matrix `m`, one per non-empty subset of its rows.
fn principal_minors(g: &mut Graph, m: &[Vec<Id>]) -> Vec<Id> {
    let n = m.len();
    (1u32..1 << n)
        .map(|set| {
            let rows: Vec<usize> = (0..n).filter(|&i| set & (1 << i) != 0).collect();
            let sub: Vec<Vec<Id>> = rows
                .iter()
                .map(|&i| rows.iter().map(|&j| m[i][j]).collect())
                .collect();
            let all = (1u32 << sub.len()) - 1;
            minor(g, &sub, all, &mut HashMap::new())
        })
        .collect()
}

/// The smallest of `ids` (a node of the graph).
fn smallest(g: &mut Graph, ids: Vec<Id>) -> Id {
    let mut it = ids.into_iter();
    let first = it.next().expect("at least one");
    it.fold(first, |acc, x| g.min(acc, x))
}

/// The smallest principal minor of the 4×4 pseudo-inertia J = [[Σ, h], [hᵀ, m]], Σ =
/// ½tr(Ī)·1 − Ī, of a body's standard parameters [m, h, Ī] about its frame's origin
/// (Wensing, Kim and Slotine 2017): J ⪰ 0 exactly when some mass distribution has these
/// parameters — m ≥ 0 and the principal moments about the centre of mass satisfy the triangle
/// inequalities.
fn pseudo_inertia_minor(g: &mut Graph, pi: &[f64; 10]) -> Id {
    let c: Vec<Id> = pi.iter().map(|&v| g.constant(v)).collect();
    let bar = [[c[4], c[5], c[7]], [c[5], c[6], c[8]], [c[7], c[8], c[9]]];
    let half_trace = {
        let t = g.sum(vec![c[4], c[6], c[9]]);
        let half = g.constant(0.5);
        g.mul(half, t)
    };
    let mut j = vec![vec![c[0]; 4]; 4];
    for a in 0..3 {
        for b in 0..3 {
            j[a][b] = if a == b {
                g.sub(half_trace, bar[a][b])
            } else {
                g.neg(bar[a][b])
            };
        }
        j[a][3] = c[1 + a];
        j[3][a] = c[1 + a];
    }
    let minors = principal_minors(g, &j);
    smallest(g, minors)
}

/// Physical consistency of the URDF's inertias (Wensing, Kim and Slotine 2017), which neither
/// the recursion nor H ≻ 0 checks: a link with izz > ixx + iyy is no rigid body, though its
/// spatial inertia can be positive definite.
///
/// - Per link with an `<inertial>`, at the URDF's values: m ≥ 0 and ½tr(I_C)·1 − I_C ⪰ 0 for
///   its inertia I_C about the centre of mass — the triangle inequalities I₁ ≤ I₂ + I₃ … of its
///   principal moments — as 0 ≤ the smallest principal minor of that matrix and m, named by
///   the link and its line in the URDF.
/// - Per body, the pseudo-inertia J ⪰ 0 of its standard parameters ([`pseudo_inertia_minor`])
///   at the truth (the URDF's values with `params base`), which also covers a spec's `truth`
///   that differs from the URDF.
///
/// Not claimed: J ⪰ 0 at the ends of the `within` ranges. Those ranges bound the estimates
/// (the projection), which the Lyapunov argument does not need physically consistent, and a
/// real body's J is nearly singular (its smallest principal minor at the truth is 10⁻¹¹ to
/// 10⁻⁵ for the Panda's and the UR5's links), so moving any one parameter by 50% breaks it:
/// such a claim would be refuted for every arm of this repository while saying nothing about
/// the controller.
fn physical_consistency(pb: &mut Problem, r: &Robot, chain: &Chain) -> Vec<Claim> {
    let file = urdf_name(r);
    let mut out = Vec::new();
    let g = &mut pb.graph;
    let zero = g.constant(0.0);
    for joint in &chain.joints {
        for (name, at, inertial) in &joint.inertials {
            let [ixx, ixy, ixz, iyy, iyz, izz] = inertial.inertia;
            let ic = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]];
            let c: Vec<Vec<Id>> = ic
                .iter()
                .map(|row| row.iter().map(|&v| g.constant(v)).collect())
                .collect();
            let half_trace = g.constant(0.5 * (ixx + iyy + izz));
            let sigma: Vec<Vec<Id>> = (0..3)
                .map(|a| {
                    (0..3)
                        .map(|b| {
                            if a == b {
                                g.sub(half_trace, c[a][b])
                            } else {
                                g.neg(c[a][b])
                            }
                        })
                        .collect()
                })
                .collect();
            let mut minors = principal_minors(g, &sigma);
            minors.push(g.constant(inertial.mass));
            let rhs = smallest(g, minors);
            out.push(plain(
                format!("link {name}: physical"),
                format!(
                    "0 ≤ m and ½tr(I_C)·1 − I_C ⪰ 0 (the triangle inequalities of the principal \
                     moments), link `{name}` at {file}:{}",
                    at.line
                ),
                Location::default(),
                zero,
                rhs,
            ));
        }
    }
    let params = body_parameters(r, chain);
    for (k, (joint, pi)) in chain.joints.iter().zip(&params).enumerate() {
        let body = k + 1;
        let link = joint.inertials.first().map_or_else(
            || joint.links[0].0.clone(),
            |(name, at, _)| format!("{name}` at {file}:{}", at.line),
        );
        let link = if link.contains('`') {
            format!("`{link}")
        } else {
            format!("`{link}`")
        };
        let rhs = pseudo_inertia_minor(&mut pb.graph, pi);
        out.push(plain(
            format!("body {body}: J ⪰ 0"),
            format!(
                "0 ≤ the principal minors of the pseudo-inertia of body {body} ({link}), at the \
                 truth"
            ),
            Location::default(),
            zero,
            rhs,
        ));
    }
    out
}

/// The 6×6 spatial inertia [[Ī, S(h)], [S(h)ᵀ, m·1]] of standard parameters [m, h, Ī] about a
/// body frame's origin, as numbers (the sign convention of S(h) does not change its
/// eigenvalues).
fn spatial_inertia(pi: &[f64; 10]) -> [[f64; 6]; 6] {
    let [m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz] = *pi;
    let s = [[0.0, -hz, hy], [hz, 0.0, -hx], [-hy, hx, 0.0]];
    let bar = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]];
    let mut out = [[0.0; 6]; 6];
    for a in 0..3 {
        for b in 0..3 {
            out[a][b] = bar[a][b];
            out[a][3 + b] = s[a][b];
            out[3 + b][a] = s[a][b];
        }
        out[3 + a][3 + a] = m;
    }
    out
}

/// Property 2.1 uniformly for a chain from a URDF: m·I ⪯ H(q) ⪯ M·I for every q at the
/// bodies' parameters ([`body_parameters`]), with explicit m > 0 and M derived from the
/// recursion v_k = X_k(q_k)·v_p(k) + S_k·q̇_k and q̇ᵀHq̇ = Σ_k v_kᵀ I_k v_k (docs/urdf.md §3):
///
/// - per body, μ_k·1 ≺ I_k ≺ λ̄_k·1 for numbers μ_k > 0 and λ̄_k (the strict Sylvester claims
///   on I_k − μ_k·1 and λ̄_k·1 − I_k, one claim each, on constants);
/// - ‖X_k(q)‖ ≤ c_k for every q: X_k is the joint's motion (a rotation, norm 1, for a revolute
///   joint; a translation by q_k along the axis for a prismatic one, bounded at the largest
///   |q_k| within the URDF's limits) after the fixed placement [[E, 0], [−E·S(r), E]], whose
///   norm (|r| + √(|r|² + 4))/2 is at most 1 + |r|₁/2 + |r|²/8 (rational); |S_k| = 1;
/// - below: |q̇_k| ≤ |v_k| + c_k|v_p| gives q̇_k² ≤ (1 + c_k²)(|v_k|² + |v_p|²) (only |v_k|²
///   at the base), so |q̇|² ≤ Σ_k W_k|v_k|² with W_k the sum of (1 + c²) over k (when it has a
///   parent) and its children, and q̇ᵀHq̇ ≥ Σ_k μ_k|v_k|² ≥ min_k(μ_k/W_k)·|q̇|²;
/// - above: |v_k| ≤ Σ_{j ≤ k on its path} P_kj|q̇_j| with P_kk = 1 and P_kj the product of
///   c between, so q̇ᵀHq̇ ≤ Σ_k λ̄_k Σ_j P_kj²·|q̇|².
///
/// The claims m ≤ min_k μ_k/W_k and Σ_k λ̄_k Σ_j P_kj² ≤ M are then the arithmetic on
/// constants; both bounds are far from tight (m is small, M large) but hold for every q.
fn chain_uniform_bounds(pb: &mut Problem, r: &Robot, chain: &Chain) -> Vec<Claim> {
    let params = body_parameters(r, chain);
    let (mu, top, mut out) = body_inertia_claims(pb, &params);
    let g = &mut pb.graph;
    let c = joint_norm_bounds(g, chain);
    let m_expr = lower_bound(g, chain, &c, &mu);
    let big_m_expr = upper_bound(g, chain, &c, &top);
    let env = Env::default();
    let v = eval_many(g, &[m_expr, big_m_expr], &env);
    // Evaluations that only choose the stated numbers; the claims decide them exactly.
    let m = if v[0] > 0.0 {
        two_digits(v[0] * 0.99, false)
    } else {
        1e-9
    };
    let big_m = if v[1].is_finite() {
        two_digits(v[1] / 0.99, true)
    } else {
        f64::MAX
    };
    let (mc, bc) = (g.constant(m), g.constant(big_m));
    let of = if r.base.is_some() {
        "the URDF's parameters"
    } else {
        "true a"
    };
    let within = if chain.joints.iter().any(|j| j.kind == JointKind::Prismatic) {
        ", prismatic joints within their URDF limits"
    } else {
        ""
    };
    out.push(plain(
        "H ⪰ m·I".to_string(),
        format!(
            "m ≤ min_k μ_k/W_k, m = {} ({of}, every q{within}: q̇ᵀHq̇ ≥ Σ μ_k|v_k|² ≥ m|q̇|²)",
            real(m)
        ),
        Location::default(),
        mc,
        m_expr,
    ));
    out.push(plain(
        "H ⪯ M·I".to_string(),
        format!(
            "Σ_k λ̄_k Σ_j P_kj² ≤ M, M = {} ({of}, every q{within}: q̇ᵀHq̇ ≤ Σ λ̄_k|v_k|² ≤ M|q̇|²)",
            real(big_m)
        ),
        Location::default(),
        big_m_expr,
        bc,
    ));
    out
}

/// Per body k, numbers μ_k > 0 and λ̄_k with μ_k·1 ≺ I_k ≺ λ̄_k·1, and the strict Sylvester
/// claims that say so ([`chain_uniform_bounds`]).
fn body_inertia_claims(pb: &mut Problem, params: &[[f64; 10]]) -> (Vec<f64>, Vec<f64>, Vec<Claim>) {
    let mut out = Vec::new();
    let mut mu = Vec::new();
    let mut top = Vec::new();
    for (k, pi) in params.iter().enumerate() {
        let body = k + 1;
        let ik = spatial_inertia(pi);
        let (lo, hi) = symmetric_eigen_extremes(ik.iter().map(|r| r.to_vec()).collect());
        let m_k = if lo > 0.0 {
            two_digits(lo * 0.9, false)
        } else {
            1e-9
        };
        let l_k = if hi > 0.0 {
            two_digits(hi / 0.9, true)
        } else {
            1.0
        };
        mu.push(m_k);
        top.push(l_k);
        let g = &mut pb.graph;
        let zero = g.constant(0.0);
        for (bound, name, what) in [
            (
                m_k,
                format!("body {body}: μ·1 ≺ I"),
                format!("I_{body} − μ·1 ≻ 0, μ = {}", real(m_k)),
            ),
            (
                l_k,
                format!("body {body}: I ≺ λ̄·1"),
                format!("λ̄·1 − I_{body} ≻ 0, λ̄ = {}", real(l_k)),
            ),
        ] {
            let b = g.constant(bound);
            let below = name.contains('μ');
            let mat: Vec<Vec<Id>> = (0..6)
                .map(|a| {
                    (0..6)
                        .map(|c| {
                            let v = g.constant(ik[a][c]);
                            match (a == c, below) {
                                (true, true) => g.sub(v, b),
                                (true, false) => g.sub(b, v),
                                (false, true) => v,
                                (false, false) => g.neg(v),
                            }
                        })
                        .collect()
                })
                .collect();
            let mut memo = HashMap::new();
            let minors: Vec<Id> = (1..=6)
                .map(|d| minor(g, &mat, (1u32 << d) - 1, &mut memo))
                .collect();
            let rhs = smallest(g, minors);
            let what = format!("0 < Δ1…Δ6: {what} (the spatial inertia of body {body})");
            out.push(plain_strict(name, what, Location::default(), zero, rhs));
        }
    }
    (mu, top, out)
}

/// c_k ≥ ‖X_k(q)‖ for every q, per joint ([`chain_uniform_bounds`]).
fn joint_norm_bounds(g: &mut Graph, chain: &Chain) -> Vec<Id> {
    // c_k ≥ ‖xlt(r_k)‖ = (|r| + √(|r|² + 4))/2, the norm of [[1, 0], [−S(r), 1]] (S(r) has
    // singular values |r|, |r|, 0): by √(1 + x) ≤ 1 + x/2 and |r| ≤ |r|₁, ‖xlt(r)‖ ≤ 1 +
    // |r|₁/2 + |r|²/8, rational in the f64 values (z3 decides it at once, where square roots
    // known by enclosures took it seconds). For a prismatic joint, times the same bound of
    // ‖xlt(q_k·axis)‖ at the largest |q_k| within its limits.
    let one = g.constant(1.0);
    let (half, eighth) = (g.constant(0.5), g.constant(0.125));
    let xlt_norm = |g: &mut Graph, r: &[f64]| {
        let abs: Vec<Id> = r.iter().map(|&t| g.constant(t.abs())).collect();
        let l1 = g.sum(abs);
        let squares: Vec<Id> = r
            .iter()
            .map(|&t| {
                let t = g.constant(t);
                g.powi(t, 2)
            })
            .collect();
        let r2 = g.sum(squares);
        let lin = g.mul(half, l1);
        let quad = g.mul(eighth, r2);
        g.sum(vec![one, lin, quad])
    };
    chain
        .joints
        .iter()
        .map(|j| {
            let mut ck = xlt_norm(g, &j.translation);
            if j.kind == JointKind::Prismatic {
                let reach = j
                    .limits
                    .map_or(f64::INFINITY, |l| l.lower.abs().max(l.upper.abs()));
                let travel = xlt_norm(g, &[reach]);
                ck = g.mul(ck, travel);
            }
            ck
        })
        .collect()
}

/// min_k μ_k/W_k: the m of q̇ᵀHq̇ ≥ m|q̇|² ([`chain_uniform_bounds`]).
fn lower_bound(g: &mut Graph, chain: &Chain, c: &[Id], mu: &[f64]) -> Id {
    let n = chain.joints.len();
    let one = g.constant(1.0);
    let sq: Vec<Id> = c
        .iter()
        .map(|&ck| {
            let c2 = g.powi(ck, 2);
            g.add(one, c2)
        })
        .collect();
    let ratios: Vec<Id> = (0..n)
        .map(|k| {
            let mut w = vec![if chain.joints[k].parent.is_some() {
                sq[k]
            } else {
                one
            }];
            w.extend(
                (0..n)
                    .filter(|&i| chain.joints[i].parent == Some(k))
                    .map(|i| sq[i]),
            );
            let wk = g.sum(w);
            let mk = g.constant(mu[k]);
            g.div(mk, wk)
        })
        .collect();
    smallest(g, ratios)
}

/// Σ_k λ̄_k Σ_j P_kj²: the M of q̇ᵀHq̇ ≤ M|q̇|² ([`chain_uniform_bounds`]).
fn upper_bound(g: &mut Graph, chain: &Chain, c: &[Id], top: &[f64]) -> Id {
    let one = g.constant(1.0);
    let mut terms = Vec::new();
    for k in 0..chain.joints.len() {
        let mut p = one;
        let mut path = vec![one];
        let mut j = k;
        while let Some(parent) = chain.joints[j].parent {
            p = g.mul(p, c[j]);
            path.push(g.powi(p, 2));
            j = parent;
        }
        let lk = g.constant(top[k]);
        let s = g.sum(path);
        terms.push(g.mul(lk, s));
    }
    g.sum(terms)
}

/// Per joint with nonlinear friction: Assumption 3 per component and parameter, Remark 2's
/// h̄/ḡ, and (62) with the law's weights when the law compensates f_N (not (97)).
fn friction_claims(pb: &mut Problem, c: &CompiledRobot) {
    let r = &c.robot;
    for (i, nl) in r.nonlinear.iter().enumerate() {
        let Some(nl) = nl else { continue };
        let label = format!("joint{}", i + 1);
        for (which, comps, maps) in [("g", &nl.g, &nl.g_bounds), ("h", &nl.h, &nl.h_bounds)] {
            for (k, (comp, m)) in comps.iter().zip(maps).enumerate() {
                for b in m {
                    let name = format!("{label}.{which}[{k}].{}", pb.params[b.param as usize].name);
                    let claim = coordinate(pb, *comp, b, name, &format!("{which}[{k}]"));
                    pb.claims.push(claim);
                }
            }
        }
        let at = Location::default();
        let bars = remark2(pb, &nl.g, &nl.h, nl.gbar, nl.hbar, &label, at);
        pb.claims.extend(bars);
        if r.law != RobotLawKind::Lp
            && let Some((w1, w2)) = c.law.weights[i]
        {
            let claim = lemma5(pb, c.law.f_n[i], w1, w2, &label, at);
            pb.claims.push(claim);
        }
    }
}

/// Remark 2: a declared h̄(x) must bound ‖h(x, 0)‖∞ and a declared ḡ(x) must bound
/// ‖g(x, 0)‖₁ (the norms [`lac_generator::law::product_weights`] puts in w₂ when none is
/// declared), since (62) and Theorem 5 use h̄ and ḡ in their place. For controllers' `product`
/// terms and robots' `nonlinear` terms alike.
pub fn remark2(
    pb: &mut Problem,
    gs: &[Id],
    hs: &[Id],
    gbar: Option<Id>,
    hbar: Option<Id>,
    label: &str,
    at: Location,
) -> Vec<Claim> {
    let mut out = Vec::new();
    let g = &mut pb.graph;
    if let Some(hb) = hbar {
        let abs: Vec<Id> = hs
            .iter()
            .map(|&h| {
                let h0 = g.at_theta_zero(h);
                g.call(Fun::Abs, h0)
            })
            .collect();
        let lhs = g.max_of(abs);
        let what = "‖h(x, 0)‖∞ ≤ h̄(x)".to_string();
        out.push(plain(format!("{label}: h̄"), what, at, lhs, hb));
    }
    if let Some(gb) = gbar {
        let abs: Vec<Id> = gs
            .iter()
            .map(|&c| {
                let c0 = g.at_theta_zero(c);
                g.call(Fun::Abs, c0)
            })
            .collect();
        let lhs = g.sum(abs);
        let what = "‖g(x, 0)‖₁ ≤ ḡ(x)".to_string();
        out.push(plain(format!("{label}: ḡ"), what, at, lhs, gb));
    }
    out
}

/// |e| ≤ 0, i.e. e = 0 for every point: an identity, proved symbolically by z3 or refuted at a
/// state where it fails.
fn identity(pb: &mut Problem, name: String, what: String, e: Id) -> Claim {
    let lhs = pb.graph.call(Fun::Abs, e);
    let zero = pb.graph.constant(0.0);
    plain(name, what, Location::default(), lhs, zero)
}

/// Property 2.1, symmetry: H_ij(q, a) − H_ji(q, a) = 0 for every i < j, q and a.
fn symmetry(pb: &mut Problem, r: &Robot) -> Vec<Claim> {
    let mut out = Vec::new();
    for i in 0..r.n {
        for j in i + 1..r.n {
            let e = pb.graph.sub(r.inertia[i][j], r.inertia[j][i]);
            let name = format!("H: H{}{} = H{}{}", i + 1, j + 1, j + 1, i + 1);
            let what = format!("|H{}{} − H{}{}| ≤ 0", i + 1, j + 1, j + 1, i + 1);
            out.push(identity(pb, name, what, e));
        }
    }
    out
}

/// Ḣ_ij = Σ_k ∂H_ij/∂q_k·q̇_k, or the first k in which H_ij is not differentiable.
fn h_dot(g: &mut Graph, r: &Robot, h: Id) -> Result<Id, usize> {
    let mut parts = Vec::new();
    for k in 0..r.n {
        let d = derivative(g, h, r.q(k)).map_err(|_| k)?;
        let dq = g.var(r.dq(k));
        parts.push(g.mul(d, dq));
    }
    Ok(g.sum(parts))
}

/// Property 2.2: (N + Nᵀ)_ij = 0 for i ≤ j with N = Ḣ − 2C, for every q, q̇ and a. Where H is
/// not differentiable in q (lowering rejects `abs`, `sgn`, `min` and `max` of q in H, so only
/// an H built otherwise), the one claim `Ḣ − 2C: not differentiable`, the refusal 1 ≤ 0 —
/// refuted at every point, so that verification fails — and never an empty list.
fn skew_symmetry(pb: &mut Problem, r: &Robot) -> Vec<Claim> {
    let g = &mut pb.graph;
    let mut n_mat = vec![vec![None; r.n]; r.n];
    for i in 0..r.n {
        for j in 0..r.n {
            let hd = match h_dot(g, r, r.inertia[i][j]) {
                Ok(hd) => hd,
                Err(k) => {
                    let (one, zero) = (g.constant(1.0), g.constant(0.0));
                    let what = format!(
                        "refused, 1 ≤ 0: H{}{} is not differentiable in q{}, so Ḣ − 2C \
                         cannot be formed and its skew-symmetry cannot be claimed",
                        i + 1,
                        j + 1,
                        k + 1
                    );
                    let name = "Ḣ − 2C: not differentiable".to_string();
                    return vec![plain(name, what, Location::default(), one, zero)];
                }
            };
            let two = g.constant(2.0);
            let c2 = g.mul(two, r.coriolis[i][j]);
            n_mat[i][j] = Some(g.sub(hd, c2));
        }
    }
    let mut out = Vec::new();
    for i in 0..r.n {
        for j in i..r.n {
            let (Some(a), Some(b)) = (n_mat[i][j], n_mat[j][i]) else {
                continue;
            };
            let e = pb.graph.add(a, b);
            let (i1, j1) = (i + 1, j + 1);
            let name = format!("Ḣ − 2C: skew {i1}{j1}");
            let what = format!("|(N + Nᵀ){i1}{j1}| ≤ 0, N = Ḣ − 2C");
            out.push(identity(pb, name, what, e));
        }
    }
    out
}

/// Whether `id` is 2π-periodic in q_i: it depends on q_i only through sin(u) and cos(u) with
/// ∂u/∂q_i an exact integer (decided on the exact rational, never on its nearest f64: the
/// coefficient 1 + 10⁻¹⁷ rounds to 1.0 but is not an integer). `Err` says why not — the first
/// place q_i enters otherwise, or a coefficient that is not an integer or is known only by an
/// enclosure (π, and folds involving it), where no reduction is made.
fn periodic(
    g: &mut Graph,
    id: Id,
    q: Var,
    name: &str,
    memo: &mut HashMap<Id, Result<(), String>>,
) -> Result<(), String> {
    if let Some(p) = memo.get(&id) {
        return p.clone();
    }
    let p = if !g.depends_on(id, |v| v == q) {
        Ok(())
    } else {
        match g.node(id) {
            Node::Call(f @ (Fun::Sin | Fun::Cos), u) => match derivative(g, u, q) {
                Err(_) => Err(format!("{name} enters {} non-smoothly", f.name())),
                Ok(d) => match (g.exact(d), g.as_const(d)) {
                    (Some(k), _) if k.is_integer() => Ok(()),
                    (Some(k), _) => Err(format!(
                        "the coefficient of {name} in {} is {k}, not an integer",
                        f.name()
                    )),
                    // An evaluation, for the message only: the decision is that it is not exact.
                    (None, Some(v)) => Err(format!(
                        "the coefficient of {name} in {} (≈ {v}) is not known exactly",
                        f.name()
                    )),
                    (None, None) => Err(format!(
                        "the coefficient of {name} in {} is not a constant",
                        f.name()
                    )),
                },
            },
            Node::Var(_) => Err(format!("{name} enters other than through sin and cos")),
            node => {
                let children: Vec<Id> = node.children().collect();
                children
                    .into_iter()
                    .try_for_each(|c| periodic(g, c, q, name, memo))
            }
        }
    };
    memo.insert(id, p.clone());
    p
}

/// H at the spec's true a (a parameter without a true value stays free), with each joint in
/// which the whole of H is 2π-periodic replaced by its reduced copy `q_i mod 2π`; with, per
/// joint, why it is not reduced (`None` where it is).
fn true_inertia(pb: &mut Problem, r: &Robot) -> (Vec<Vec<Id>>, Vec<Option<String>>) {
    let g = &mut pb.graph;
    let entries: Vec<Id> = r.inertia.iter().flatten().copied().collect();
    let why_not: Vec<Option<String>> = (0..r.n)
        .map(|i| {
            let mut memo = HashMap::new();
            let name = format!("q{}", i + 1);
            entries
                .iter()
                .try_for_each(|&h| periodic(g, h, r.q(i), &name, &mut memo))
                .err()
        })
        .collect();
    let n = r.n;
    let truth = &r.truth;
    let n_a = r.n_a;
    let mut subst = |g: &mut Graph, v: Var| match v {
        Var::Param(j) if usize::from(j) < n_a && truth[usize::from(j)].is_finite() => {
            Some(g.constant(truth[usize::from(j)]))
        }
        Var::Signal(i) if usize::from(i) < n && why_not[usize::from(i)].is_none() => {
            Some(g.var(Var::Signal((5 * n) as u16 + i)))
        }
        _ => None,
    };
    let h = r
        .inertia
        .iter()
        .map(|row| row.iter().map(|&h| g.substitute(h, &mut subst)).collect())
        .collect();
    (h, why_not)
}

/// The determinant of the rows 0…|cols|−1 and the columns in the bit set `cols` of `m`, by
/// expansion along its last row, memoised by column set (O(k·2^k) nodes for Δ_1…Δ_k).
fn minor(g: &mut Graph, m: &[Vec<Id>], cols: u32, memo: &mut HashMap<u32, Id>) -> Id {
    if cols == 0 {
        return g.constant(1.0);
    }
    if let Some(&d) = memo.get(&cols) {
        return d;
    }
    let row = cols.count_ones() as usize - 1;
    let mut terms = Vec::new();
    let mut pos = 0;
    for c in 0..m.len() {
        if cols & (1 << c) == 0 {
            continue;
        }
        let rest = minor(g, m, cols & !(1 << c), memo);
        let t = g.mul(m[row][c], rest);
        terms.push(if (row + pos).is_multiple_of(2) {
            t
        } else {
            g.neg(t)
        });
        pos += 1;
    }
    let d = g.sum(terms);
    memo.insert(cols, d);
    d
}

/// Whether every variable `id` depends on ranges over a bounded set: signals with a declared
/// domain (the reduced joints' period box) and no parameter (one without a true value ranges
/// over [0, ∞) or ℝ).
fn on_compact(pb: &Problem, id: Id) -> bool {
    !pb.graph.depends_on(id, |v| match v {
        Var::Signal(i) => pb.domains.get(usize::from(i)).copied().flatten().is_none(),
        _ => true,
    })
}

/// Property 2.1, H(q) ≻ 0 at the true a, by Sylvester's criterion on the symmetric H (its
/// symmetry is claimed separately): the strict claims 0 < Δ_k(q) for k = 1…n, with no margin
/// (a refutation is a q where H is not positive definite); then the uniform bounds
/// ([`uniform_bounds`]).
fn positive_definite(pb: &mut Problem, r: &Robot) -> Vec<Claim> {
    let (h, why_not) = true_inertia(pb, r);
    let mut memo = HashMap::new();
    let zero = pb.graph.constant(0.0);
    let mut out = Vec::new();
    let unreduced: Vec<String> = why_not.iter().flatten().cloned().collect();
    for k in 1..=r.n {
        let delta = minor(&mut pb.graph, &h, (1u32 << k) - 1, &mut memo);
        let scope = if on_compact(pb, delta) {
            "true a, one period".to_string()
        } else if unreduced.is_empty() {
            "true a; pointwise".to_string()
        } else {
            format!("true a; pointwise, not reduced: {}", unreduced.join("; "))
        };
        let name = format!("H ≻ 0: Δ{k}");
        let what = format!("0 < Δ{k}(q) ({scope})");
        out.push(plain_strict(name, what, Location::default(), zero, delta));
    }
    out.extend(uniform_bounds(pb, r, &h, &why_not));
    out
}

/// How many points of the q domain [`uniform_bounds`] samples for its m and M.
const UNIFORM_SAMPLES: usize = 4096;

/// m is this fraction of the smallest sampled λ_min(H) (rounded down), M the largest sampled
/// λ_max(H) divided by it (rounded up), so that the claims hold with room between the samples
/// and the leading minors of H − m·I stay far enough from 0 for intervals to show it.
const UNIFORM_MARGIN: f64 = 0.5;

/// Property 2.1 as the Lyapunov argument of §4 uses it, uniformly in q: m·I ≺ H(q) ≺ M·I for
/// every q at the true a, with explicit numbers 0 < m and M — the strict claims 0 < Δ_k(H − m·I)
/// and 0 < Δ_k(M·I − H) for k = 1…n (Sylvester), over one period of each joint H is
/// 2π-periodic in (decided exactly, [`periodic`]) and over the whole real line for the others.
///
/// m and M are derived: the extremes of the eigenvalues of H at [`UNIFORM_SAMPLES`] points
/// (seeded random points of the period box, and out to |q| = 10⁶ for the joints not reduced),
/// rounded outwards to two digits past [`UNIFORM_MARGIN`]: evaluations that only choose the
/// numbers. The claims are then proved, or refuted at a q where the stated bound fails:
/// `a1 / (1 + q1²)` has infimum 0 and no m > 0 holds. Where a sample shows H not positive
/// definite, m is 10⁻⁹, refuted where the Δ_k claims are; where H is not finite at a sample,
/// m is 10⁻⁹ and M is 1, for the prover to decide.
fn uniform_bounds(
    pb: &mut Problem,
    r: &Robot,
    h: &[Vec<Id>],
    why_not: &[Option<String>],
) -> Vec<Claim> {
    let (lo, hi) = eigen_extremes(pb, r, h, why_not);
    let m = if lo > 0.0 && lo.is_finite() {
        two_digits(lo * UNIFORM_MARGIN, false)
    } else {
        1e-9
    };
    let big_m = if hi.is_finite() && hi > 0.0 {
        two_digits(hi / UNIFORM_MARGIN, true)
    } else {
        1.0
    };
    let scope = if why_not.iter().all(Option::is_none) {
        "over one period of every joint".to_string()
    } else {
        let free: Vec<String> = (0..r.n)
            .filter(|&i| why_not[i].is_some())
            .map(|i| format!("q{}", i + 1))
            .collect();
        format!("over q ∈ ℝ for {}", free.join(", "))
    };
    let g = &mut pb.graph;
    let (mc, bc) = (g.constant(m), g.constant(big_m));
    let shifted: Vec<Vec<Id>> = (0..r.n)
        .map(|i| {
            (0..r.n)
                .map(|j| if i == j { g.sub(h[i][j], mc) } else { h[i][j] })
                .collect()
        })
        .collect();
    let below: Vec<Vec<Id>> = (0..r.n)
        .map(|i| {
            (0..r.n)
                .map(|j| {
                    if i == j {
                        g.sub(bc, h[i][j])
                    } else {
                        g.neg(h[i][j])
                    }
                })
                .collect()
        })
        .collect();
    let zero = g.constant(0.0);
    let mut out = Vec::new();
    for (mat, name, what) in [
        (
            &shifted,
            "H ⪰ m·I",
            format!("H − m·I ≻ 0, m = {} (true a, {scope})", real(m)),
        ),
        (
            &below,
            "H ⪯ M·I",
            format!("M·I − H ≻ 0, M = {} (true a, {scope})", real(big_m)),
        ),
    ] {
        let mut memo = HashMap::new();
        for k in 1..=r.n {
            let delta = minor(&mut pb.graph, mat, (1u32 << k) - 1, &mut memo);
            out.push(plain_strict(
                format!("{name}: Δ{k}"),
                format!("0 < Δ{k}: {what}"),
                Location::default(),
                zero,
                delta,
            ));
        }
    }
    out
}

/// The smallest λ_min and the largest λ_max of H over the sample of [`uniform_bounds`] (an
/// evaluation in f64: the numbers only choose m and M, which the claims then decide). A
/// parameter without a true value is sampled in [0, 1] of its range.
fn eigen_extremes(
    pb: &Problem,
    r: &Robot,
    h: &[Vec<Id>],
    why_not: &[Option<String>],
) -> (f64, f64) {
    let n = r.n;
    let roots: Vec<Id> = h.iter().flatten().copied().collect();
    let mut rng = crate::rng::Rng::new(0x4832_5f75_6e69);
    let mut signals = vec![0.0; pb.signals.len()];
    let mut params = vec![0.0; 2 * pb.params.len()];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in 0..UNIFORM_SAMPLES {
        for i in 0..n {
            signals[5 * n + i] = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
            signals[i] = if why_not[i].is_none() {
                signals[5 * n + i]
            } else if s % 4 == 0 {
                rng.sign() * rng.decades(-3.0, 6.0)
            } else {
                rng.uniform(-10.0, 10.0)
            };
        }
        for (j, d) in pb.params.iter().enumerate() {
            let a = d.declared.lo.map_or(0.0, |e| e.above);
            let b = d.declared.hi.map_or(a + 1.0, |e| e.below);
            params[j] = rng.uniform(a, b);
        }
        let env = Env {
            signals: &signals,
            params: &params,
            ..Env::default()
        };
        let v = eval_many(&pb.graph, &roots, &env);
        let mat: Vec<Vec<f64>> = v.chunks(n).map(<[f64]>::to_vec).collect();
        let (a, b) = symmetric_eigen_extremes(mat);
        if !(a.is_finite() && b.is_finite()) {
            return (f64::NAN, f64::NAN);
        }
        lo = lo.min(a);
        hi = hi.max(b);
    }
    (lo, hi)
}

/// λ_min and λ_max of a symmetric matrix, by cyclic Jacobi rotations (an evaluation).
pub fn symmetric_eigen_extremes(mut a: Vec<Vec<f64>>) -> (f64, f64) {
    let n = a.len();
    for _sweep in 0..50 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        if off <= 1e-300 || off.is_nan() {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    let d = (0..n).map(|i| a[i][i]);
    d.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
        (l.min(x), h.max(x))
    })
}

/// `x` rounded to two significant digits, up or down.
fn two_digits(x: f64, up: bool) -> f64 {
    let e = 10f64.powi(x.abs().log10().floor() as i32 - 1);
    let k = if up { (x / e).ceil() } else { (x / e).floor() };
    // Two digits in decimal, so that the claim prints `0.0021`, not a binary neighbour's digits.
    format!("{:.1e}", k * e).parse().unwrap_or(x)
}
