//! The claims of a manipulator spec (paper §4): everything the Lyapunov argument of the robot
//! laws (72)/(76), (85)/(86), (87)/(89) and (95) rests on, each a [`Claim`] of one [`Problem`].
//!
//! - Assumption 3 per joint, component and parameter of the nonlinear friction f_N,i = g_i·h_i
//!   (as in controllers' products, [`coordinate`]);
//! - Remark 2's ‖h_i(x, 0)‖∞ ≤ h̄_i(x) and ‖g_i(x, 0)‖₁ ≤ ḡ_i(x) where declared ([`remark2`]);
//! - Lemma 5's (62) per joint with the law's own weights w_i = [L_iℓ_i, ‖h_i(0)‖L_i +
//!   ‖g_i(0)‖ℓ_i] ([`lemma5`]), for the laws that compensate f_N;
//! - Property 2.1: H(q) symmetric, H_ij − H_ji = 0, and positive definite at the true a, by
//!   Sylvester's criterion: every leading principal minor Δ_k(q) ≥ δ_k > 0;
//! - Property 2.2: Ḣ − 2C skew-symmetric, (N + Nᵀ)_ij = 0 for N = Ḣ − 2C with
//!   Ḣ = Σ_k ∂H/∂q_k·q̇_k built symbolically.
//!
//! Signals are the controller's inputs q, q̇, q_d, q̇_d, q̈_d (5n, see [`Robot::input_names`])
//! followed by n copies of q reduced modulo 2π (`q1 mod 2π`, …, on [−3.2, 3.2], a whole
//! period): the positive-definiteness claims use the reduced copy of each joint in which H is
//! 2π-periodic (q_i only inside sin and cos of arguments with an integer coefficient of q_i),
//! so that intervals and z3 work on a bounded box. (The graph's q̇_r placeholders of the
//! regressor share those indices; no claim mentions the regressor.)

// Matrices are indexed by joint, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use std::collections::HashMap;

use lac_generator::diff::derivative;
use lac_generator::eval::{Env, eval};
use lac_generator::ir::{Fun, Graph, Id, Node, Var};
use lac_generator::robot::CompiledRobot;
use lac_generator::robot::lower::{Robot, RobotLawKind};

use crate::claim::{Claim, Location, Problem, coordinate, lemma5, plain};
use crate::rng::Rng;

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
    let mut pb = Problem {
        graph: r.graph.clone(),
        signals,
        domains_outer: domains.clone(),
        domain_ends: Vec::new(),
        domains,
        error: "s".into(),
        params: r
            .params
            .iter()
            .map(|p| (p.name.to_string(), p.nonneg))
            .collect(),
        claims: Vec::new(),
    };
    friction_claims(&mut pb, c);
    let sym = symmetry(&mut pb, r);
    pb.claims.extend(sym);
    let pd = positive_definite(&mut pb, r);
    pb.claims.extend(pd);
    let skew = skew_symmetry(&mut pb, r);
    pb.claims.extend(skew);
    pb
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
                    let name = format!("{label}.{which}[{k}].{}", pb.params[b.param as usize].0);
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

/// A sampled lower bound of sign·f over the problem's signals (their domains where declared,
/// else magnitudes 10⁻³…10² of both signs and 0) and parameters (10⁻⁴…10⁴, both signs where
/// free): the least of 4096 random points, then refined locally around it.
fn sampled_min(pb: &Problem, f: Id, sign: f64, seed: u64) -> f64 {
    let mut rng = Rng::new(seed);
    let p = pb.params.len();
    let draw = |rng: &mut Rng| {
        let x: Vec<f64> = (0..pb.signals.len())
            .map(|i| match pb.domains.get(i).copied().flatten() {
                Some((lo, hi)) => rng.uniform(lo, hi),
                None if rng.chance(0.05) => 0.0,
                None => rng.sign() * rng.decades(-3.0, 2.0),
            })
            .collect();
        let th: Vec<f64> = (0..2 * p)
            .map(|j| {
                let m = rng.decades(-4.0, 4.0);
                if pb.params[j % p].1 {
                    m
                } else {
                    rng.sign() * m
                }
            })
            .collect();
        (x, th)
    };
    let at = |(x, th): &(Vec<f64>, Vec<f64>)| {
        let env = Env {
            signals: x,
            params: th,
            ..Env::default()
        };
        let v = sign * eval(&pb.graph, f, &env);
        if v.is_nan() { f64::INFINITY } else { v }
    };
    let mut best = draw(&mut rng);
    let mut low = at(&best);
    for _ in 0..4096 {
        let pt = draw(&mut rng);
        let v = at(&pt);
        if v < low {
            (low, best) = (v, pt);
        }
    }
    for k in 0..1024 {
        let scale = 0.1 * 0.5f64.powi(k / 128);
        let x: Vec<f64> = best
            .0
            .iter()
            .enumerate()
            .map(|(i, &xi)| {
                let y = xi + scale * rng.uniform(-1.0, 1.0) * xi.abs().max(1.0);
                match pb.domains.get(i).copied().flatten() {
                    Some((lo, hi)) => y.clamp(lo, hi),
                    None => y,
                }
            })
            .collect();
        let pt = (x, best.1.clone());
        let v = at(&pt);
        if v < low {
            (low, best) = (v, pt);
        }
    }
    low
}

/// The margin δ_k claimed for Δ_k: half its sampled minimum m when m > 0 (so Δ_k ≥ δ_k > 0
/// proves Δ_k > 0); when m ≤ 0 the claim is already false at a sampled state, and δ_k is 10⁻⁶
/// of the largest |Δ_k| seen (at least 10⁻⁹), clear of the falsifier's rounding tolerance.
fn margin(pb: &Problem, delta: Id, seed: u64) -> f64 {
    let m = sampled_min(pb, delta, 1.0, seed);
    if m > 0.0 && m.is_finite() {
        return m / 2.0;
    }
    let big = -sampled_min(pb, delta, -1.0, seed);
    let scale = [big.abs(), m.abs()]
        .into_iter()
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max);
    (1e-6 * scale).max(1e-9)
}

/// Property 2.1, H(q) ≻ 0 at the true a, by Sylvester's criterion on the symmetric H (its
/// symmetry is claimed separately): δ_k ≤ Δ_k(q) for k = 1…n, δ_k > 0 from [`margin`].
/// (A strict Δ_k > 0 needs a strict claim the provers honour; δ_k > 0 is sufficient.)
fn positive_definite(pb: &mut Problem, r: &Robot) -> Vec<Claim> {
    let h = true_inertia(pb, r);
    let mut memo = HashMap::new();
    let mut out = Vec::new();
    for k in 1..=r.n {
        let delta = minor(&mut pb.graph, &h, (1u32 << k) - 1, &mut memo);
        let d = margin(pb, delta, 0x5D_0000 + k as u64);
        let lhs = pb.graph.constant(d);
        let name = format!("H ≻ 0: Δ{k}");
        let what = format!("Δ{k}(q) ≥ {d:.3e} (true a)");
        out.push(plain(name, what, Location::default(), lhs, delta));
    }
    out
}
