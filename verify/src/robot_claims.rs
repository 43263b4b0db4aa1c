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
//! - Property 2.2: Ḣ − 2C skew-symmetric, (N + Nᵀ)_ij = 0 for N = Ḣ − 2C with
//!   Ḣ = Σ_k ∂H/∂q_k·q̇_k built symbolically.
//!
//! Signals are the controller's inputs q, q̇, q_d, q̇_d, q̈_d (5n, see [`Robot::input_names`])
//! followed by n copies of q reduced modulo 2π (`q1 mod 2π`, …, on [−3.2, 3.2], a whole
//! period): the positive-definiteness claims use the reduced copy of each joint in which H is
//! 2π-periodic (q_i only inside sin and cos of arguments with an integer coefficient of q_i),
//! so that intervals and z3 work on a bounded box. (The graph's q̇_r placeholders of the
//! regressor share those indices; no claim mentions the regressor.)
//!
//! **Why 0 < Δ_k(q), and why it is enough.** A refutation must be as true as a proof: it
//! must show a state where H is not positive definite, some Δ_k(q) ≤ 0. A margin claim
//! δ_k ≤ Δ_k(q) with δ_k taken from samples (half the sampled minimum, as once here) is
//! refuted wherever the true minimum dips below δ_k, with H positive definite all the same;
//! the strict claim is refuted only at a real failure. The Lyapunov argument needs more than
//! pointwise positivity, λ_min(H(q)) ≥ m > 0 for every q; the strict claim gives it where the
//! claim's domain is compact — every joint H depends on reduced to its period box, every
//! parameter at its true value (the claim text then reads "one period"): Δ_k is continuous
//! there, so 0 < Δ_k everywhere means min Δ_k = m_k > 0, and with ‖H‖ ≤ M on the box
//! λ_min ≥ Δ_n / M^(n−1) > 0. A claim Δ_k ≥ m for an m found by bisection with the prover
//! would only add a number whose failure refutes nothing. Where the domain is unbounded (a
//! joint H is not periodic in, or a parameter without a true value; the text reads
//! "pointwise") a proved 0 < Δ_k is pointwise only — 1/(1 + q²) > 0 has infimum 0 — unless
//! intervals proved it (finitely many boxes, each with Δ_k.lo > 0, bound Δ_k below
//! uniformly, see [`crate::branch`]); such an H would need a uniform claim Δ_k ≥ m with a
//! proved m > 0. No manipulator spec of this repository has one.

// Matrices are indexed by joint, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use std::collections::HashMap;

use lac_generator::ir::diff::derivative;
use lac_generator::ir::{Fun, Graph, Id, Node, Var};
use lac_generator::robot::CompiledRobot;
use lac_generator::robot::lower::{Robot, RobotLawKind};

use crate::claim::{
    Claim, Location, ParamDomain, Problem, coordinate, lemma5, plain, plain_strict,
};

/// Half-width of the box on which a joint angle reduced modulo 2π is claimed: more than π, so
/// the box holds a whole period whatever the rounding of π.
pub const PERIOD_BOX: f64 = 3.2;

/// Builds every claim of a manipulator spec: Assumption 3 per bound, Remark 2's h̄ and ḡ, (62)
/// per joint, then H = Hᵀ, H ≻ 0 and the skew-symmetry of Ḣ − 2C (Properties 2.1–2.2).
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
        let bodies = body_inertias(&mut pb, r);
        pb.claims.extend(bodies);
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
        if r.law != RobotLawKind::Lp {
            if let Some((w1, w2)) = c.law.weights[i] {
                let claim = lemma5(pb, c.law.f_n[i], w1, w2, &label, at);
                pb.claims.push(claim);
            }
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

/// Ḣ_ij = Σ_k ∂H_ij/∂q_k·q̇_k, or `None` where H is not differentiable in q.
fn h_dot(g: &mut Graph, r: &Robot, h: Id) -> Option<Id> {
    let mut parts = Vec::new();
    for k in 0..r.n {
        let d = derivative(g, h, r.q(k)).ok()?;
        let dq = g.var(r.dq(k));
        parts.push(g.mul(d, dq));
    }
    Some(g.sum(parts))
}

/// Property 2.2: (N + Nᵀ)_ij = 0 for i ≤ j with N = Ḣ − 2C, for every q, q̇ and a. Empty when H
/// is not differentiable in q (lowering should reject such an H).
fn skew_symmetry(pb: &mut Problem, r: &Robot) -> Vec<Claim> {
    let g = &mut pb.graph;
    let mut n_mat = vec![vec![None; r.n]; r.n];
    for i in 0..r.n {
        for j in 0..r.n {
            let Some(hd) = h_dot(g, r, r.inertia[i][j]) else {
                return Vec::new();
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

/// Whether `id` depends on q_i only through sin(u) and cos(u) with ∂u/∂q_i an integer
/// constant, so that it is 2π-periodic in q_i.
fn periodic(g: &mut Graph, id: Id, q: Var, memo: &mut HashMap<Id, bool>) -> bool {
    if let Some(&p) = memo.get(&id) {
        return p;
    }
    let p = if !g.depends_on(id, |v| v == q) {
        true
    } else {
        match g.node(id) {
            Node::Call(Fun::Sin | Fun::Cos, u) => derivative(g, u, q)
                .ok()
                .and_then(|d| g.as_const(d))
                .is_some_and(|k| k.fract() == 0.0),
            Node::Var(_) => false,
            node => {
                let children: Vec<Id> = node.children().collect();
                children.into_iter().all(|c| periodic(g, c, q, memo))
            }
        }
    };
    memo.insert(id, p);
    p
}

/// H at the spec's true a (a parameter without a true value stays free), with each joint in
/// which the whole of H is 2π-periodic replaced by its reduced copy `q_i mod 2π`.
fn true_inertia(pb: &mut Problem, r: &Robot) -> Vec<Vec<Id>> {
    let g = &mut pb.graph;
    let entries: Vec<Id> = r.inertia.iter().flatten().copied().collect();
    let reduced: Vec<bool> = (0..r.n)
        .map(|i| {
            let mut memo = HashMap::new();
            entries.iter().all(|&h| periodic(g, h, r.q(i), &mut memo))
        })
        .collect();
    let n = r.n;
    let truth = &r.truth;
    let n_a = r.n_a;
    let mut subst = |g: &mut Graph, v: Var| match v {
        Var::Param(j) if usize::from(j) < n_a && truth[usize::from(j)].is_finite() => {
            Some(g.constant(truth[usize::from(j)]))
        }
        Var::Signal(i) if usize::from(i) < n && reduced[usize::from(i)] => {
            Some(g.var(Var::Signal((5 * n) as u16 + i)))
        }
        _ => None,
    };
    r.inertia
        .iter()
        .map(|row| row.iter().map(|&h| g.substitute(h, &mut subst)).collect())
        .collect()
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
        terms.push(if (row + pos) % 2 == 0 { t } else { g.neg(t) });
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
/// (see the module doc for why this is also the uniform bound the proof needs).
fn positive_definite(pb: &mut Problem, r: &Robot) -> Vec<Claim> {
    let h = true_inertia(pb, r);
    let mut memo = HashMap::new();
    let zero = pb.graph.constant(0.0);
    let mut out = Vec::new();
    for k in 1..=r.n {
        let delta = minor(&mut pb.graph, &h, (1u32 << k) - 1, &mut memo);
        let scope = if on_compact(pb, delta) {
            "true a, one period"
        } else {
            "true a; pointwise"
        };
        let name = format!("H ≻ 0: Δ{k}");
        let what = format!("0 < Δ{k}(q) ({scope})");
        out.push(plain_strict(name, what, Location::default(), zero, delta));
    }
    out
}
