//! The Slotine–Li regressor of a URDF chain, built into the IR by a modified recursive
//! Newton–Euler algorithm (docs/urdf.md §2–§4).
//!
//! One recursion, [`regressor`], gives Y(q, q̇, q̇_r, q̈_r) with
//! Y·π = H(q) q̈_r + C(q, q̇) q̇_r + g(q) for the C with Ḣ − 2C skew-symmetric (docs/urdf.md §3),
//! π the 10 standard parameters per body (`Param(10 i + k)`, Pinocchio's order
//! [m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz], docs/urdf.md notation). The same
//! recursion with other rates gives H (columns: q̈_r = e_k, no velocity, no gravity), C (q̇_r = e_k,
//! no gravity) and g (nothing moving) — [`dynamics`].
//!
//! The forward pass carries the kinematics (ω, ω_r, α_r, ρ per body, shared by every column);
//! the backward pass carries forces as *linear forms in π*: each body's force is a map from the
//! parameters of its subtree to coefficient expressions, so Y's entries come out directly, with
//! no symbolic differentiation, in O(10 n²) nodes (Y has that many entries); Y·π and the like are
//! then sums over them. Hash-consing shares the kinematics between the rows.

// Vectors and matrices are indexed as the formulas write them.
#![allow(clippy::needless_range_loop)]

use std::collections::BTreeMap;

use super::urdf::{Chain, JointKind, Mat3, Vec3};
use crate::ir::{Fun, Graph, Id, Var};

/// Standard gravity along −z of the root link's frame (Pinocchio's default), m/s².
pub const GRAVITY: Vec3 = [0.0, 0.0, -9.81];

/// The number of standard inertial parameters per body.
pub const PER_BODY: usize = 10;

/// The names of a body's parameters, in [`PER_BODY`] order, before the body's number.
pub const PARAMETER_NAMES: [&str; PER_BODY] = [
    "m", "hx", "hy", "hz", "ixx", "ixy", "iyy", "ixz", "iyz", "izz",
];

/// The name of standard parameter `p` (= 10 i + k): `m_1`, `hx_1`, …, `izz_n`, joint i + 1's.
pub fn standard_name(p: usize) -> String {
    format!("{}_{}", PARAMETER_NAMES[p % PER_BODY], p / PER_BODY + 1)
}

/// A scalar linear in π: parameter index → coefficient.
type Lin = BTreeMap<u16, Id>;

/// A 3-vector of expressions.
type V3 = [Id; 3];

/// A 3-vector of linear forms.
type L3 = [Lin; 3];

/// A URDF constant as the IR takes it: entries within 1e-12 of 0 or ±1 are taken as exactly
/// that (a rotation by `rpy="-1.5707963267948966 0 0"` has cos = 6.1e-17 in f64; the true
/// matrix has 0 there), so structural zeros are never multiplied.
fn clean(x: f64) -> f64 {
    for k in [0.0, 1.0, -1.0] {
        if (x - k).abs() < 1e-12 {
            return k;
        }
    }
    x
}

/// One body's joint in the IR: the rotation E(q) about the axis (revolute) as expressions, the
/// constant placement at q = 0, the axis.
struct Joint {
    kind: JointKind,
    parent: Option<usize>,
    /// R0: the joint frame's rotation at q = 0 in the parent's frame.
    r0: Mat3,
    /// z: the axis in the joint's frame (unit).
    z: Vec3,
    /// E(q) = cos q·(1 − z zᵀ) + sin q·S(z) + z zᵀ (revolute; the identity for prismatic).
    e: [[Id; 3]; 3],
    /// The joint frame's origin in the parent's frame: t0 (revolute), t0 + R0 z q (prismatic).
    r: V3,
}

/// The chain's kinematics in the IR, for q_i given as expressions.
pub struct Kinematics {
    joints: Vec<Joint>,
}

impl Kinematics {
    /// The joints of `chain` with q_i = `q[i]`.
    pub fn new(g: &mut Graph, chain: &Chain, q: &[Id]) -> Kinematics {
        let joints = chain
            .joints
            .iter()
            .zip(q)
            .map(|(j, &qi)| {
                let z = j.axis.map(clean);
                let r0 = j.rotation.map(|row| row.map(clean));
                let t0 = j.translation.map(clean);
                let revolute = j.kind != JointKind::Prismatic;
                let e = if revolute {
                    let (c, s) = (g.call(Fun::Cos, qi), g.call(Fun::Sin, qi));
                    let skew = skew(z);
                    std::array::from_fn(|a| {
                        std::array::from_fn(|b| {
                            let delta = if a == b { 1.0 } else { 0.0 };
                            let zz = clean(z[a] * z[b]);
                            let kc = g.constant(clean(delta - zz));
                            let ks = g.constant(skew[a][b]);
                            let parts = [g.mul(kc, c), g.mul(ks, s), g.constant(zz)];
                            g.sum(parts)
                        })
                    })
                } else {
                    std::array::from_fn(|a| std::array::from_fn(|b| g.constant(f64::from(a == b))))
                };
                let t = constant3(g, t0);
                let r = if revolute {
                    t
                } else {
                    let dir = r0_times(&r0, z).map(clean);
                    std::array::from_fn(|a| {
                        let k = g.constant(dir[a]);
                        let m = g.mul(k, qi);
                        g.add(t[a], m)
                    })
                };
                Joint {
                    kind: j.kind,
                    parent: j.parent,
                    r0,
                    z,
                    e,
                    r,
                }
            })
            .collect();
        Kinematics { joints }
    }

    /// The number of joints n.
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// Rᵢᵀ v = E(q)ᵀ (R0ᵀ v): a parent-frame vector in joint i's frame.
    fn to_child(&self, g: &mut Graph, i: usize, v: &V3) -> V3 {
        let j = &self.joints[i];
        let w: V3 = std::array::from_fn(|a| {
            let col: Vec3 = std::array::from_fn(|b| j.r0[b][a]);
            dot_const(g, col, v)
        });
        std::array::from_fn(|a| {
            let parts: Vec<Id> = (0..3).map(|b| g.mul(j.e[b][a], w[b])).collect();
            g.sum(parts)
        })
    }

    /// Rᵢ L = R0 (E(q) L): a joint-i-frame force in the parent's frame.
    fn to_parent(&self, g: &mut Graph, i: usize, l: &L3) -> L3 {
        let j = &self.joints[i];
        let el: L3 = std::array::from_fn(|a| {
            let mut out = Lin::new();
            for b in 0..3 {
                axpy(g, &mut out, j.e[a][b], &l[b]);
            }
            out
        });
        std::array::from_fn(|a| {
            let mut out = Lin::new();
            for b in 0..3 {
                let k = g.constant(j.r0[a][b]);
                axpy(g, &mut out, k, &el[b]);
            }
            out
        })
    }
}

/// The robot's variables of block `k`, Signal(k n + i) for joints i = 0 … n − 1: q (k = 0), q̇
/// (1), the placeholders q̇_r (5) and q̈_r (6) (`lower::Robot`'s layout).
pub fn signals(g: &mut Graph, n: usize, k: usize) -> Vec<Id> {
    (0..n)
        .map(|i| g.var(Var::Signal((k * n + i) as u16)))
        .collect()
}

/// The rates one recursion runs with.
pub struct Rates<'a> {
    /// q̇ (the velocities that multiply from the left).
    pub dq: &'a [Id],
    /// q̇_r.
    pub dqr: &'a [Id],
    /// q̈_r.
    pub ddqr: &'a [Id],
    /// The gravity vector in the root's frame (zero: none).
    pub gravity: Vec3,
}

/// The forward pass's kinematics of every body, in its own frame (docs/urdf.md §2): ω, the
/// reference ω_r, the reference angular acceleration α_r and ρ (the reference linear
/// acceleration with gravity's −g folded in at the root).
struct Motion {
    w: Vec<V3>,
    wr: Vec<V3>,
    al: Vec<V3>,
    rho: Vec<V3>,
}

/// The forward pass: [`Motion`] of each body for `rates`.
fn motion(g: &mut Graph, k: &Kinematics, rates: &Rates) -> Motion {
    let n = k.n();
    let zero = g.constant(0.0);
    let z3 = [zero; 3];
    let rho0 = constant3(g, rates.gravity.map(|x| -x));
    let (mut w, mut wr, mut al, mut rho) = (vec![z3; n], vec![z3; n], vec![z3; n], vec![z3; n]);
    for i in 0..n {
        let j = &k.joints[i];
        let (wp, wrp, alp, rhop) = match j.parent {
            Some(p) => (w[p], wr[p], al[p], rho[p]),
            None => (z3, z3, z3, rho0),
        };
        let z = constant3(g, j.z);
        let (dq, dqr, ddqr) = (rates.dq[i], rates.dqr[i], rates.ddqr[i]);
        // ρ_p + α_r,p × r + ω_r,p × (ω_p × r), in the parent's frame.
        let r = j.r;
        let a1 = cross(g, &alp, &r);
        let wxr = cross(g, &wp, &r);
        let a2 = cross(g, &wrp, &wxr);
        let s1 = add3(g, &rhop, &a1);
        let sum = add3(g, &s1, &a2);
        let rho_i = k.to_child(g, i, &sum);
        let (wpi, wrpi, alpi) = (
            k.to_child(g, i, &wp),
            k.to_child(g, i, &wrp),
            k.to_child(g, i, &alp),
        );
        let zdq = scale3(g, dq, &z);
        let zdqr = scale3(g, dqr, &z);
        let zddqr = scale3(g, ddqr, &z);
        if j.kind == JointKind::Prismatic {
            // docs/urdf.md §5: the rotation is constant; the slide adds to ρ.
            w[i] = wpi;
            wr[i] = wrpi;
            al[i] = alpi;
            let t1 = cross(g, &w[i], &zdqr);
            let t2 = cross(g, &wr[i], &zdq);
            let e1 = add3(g, &zddqr, &t1);
            let extra = add3(g, &e1, &t2);
            rho[i] = add3(g, &rho_i, &extra);
        } else {
            w[i] = add3(g, &wpi, &zdq);
            wr[i] = add3(g, &wrpi, &zdqr);
            let coriolis = cross(g, &wpi, &zdqr);
            let a1 = add3(g, &alpi, &zddqr);
            al[i] = add3(g, &a1, &coriolis);
            rho[i] = rho_i;
        }
    }
    Motion { w, wr, al, rho }
}

/// Body i's own force F_i and moment N_i about its frame's origin, as linear forms in its
/// parameters π_i (docs/urdf.md §2):
/// F = m ρ + α_r × h + ω_r × (ω × h),
/// N = Ī α_r + ½[ω × (Ī ω_r) + ω_r × (Ī ω) − Ī (ω × ω_r)] + h × ρ.
fn body_wrench(g: &mut Graph, m: &Motion, i: usize) -> (L3, L3) {
    let half = g.constant(0.5);
    let base = (PER_BODY * i) as u16;
    let one = g.constant(1.0);
    let unit = |k: u16| Lin::from([(base + k, one)]);
    let h: L3 = [unit(1), unit(2), unit(3)];
    let (w, wr, al, rho) = (&m.w[i], &m.wr[i], &m.al[i], &m.rho[i]);
    let mut f: L3 = std::array::from_fn(|a| Lin::from([(base, rho[a])]));
    let axh = cross_l(g, al, &h);
    let wxh = cross_l(g, w, &h);
    let wr_wxh = cross_l(g, wr, &wxh);
    add_l(g, &mut f, &axh);
    add_l(g, &mut f, &wr_wxh);
    let mut nm = inertia_times(g, base, al);
    let iwr = inertia_times(g, base, wr);
    let iw = inertia_times(g, base, w);
    let wxwr = cross(g, w, wr);
    let mut bracket = cross_l(g, w, &iwr);
    let b2 = cross_l(g, wr, &iw);
    add_l(g, &mut bracket, &b2);
    let b3 = inertia_times(g, base, &wxwr);
    let minus = g.constant(-1.0);
    for a in 0..3 {
        axpy(g, &mut bracket[a], minus, &b3[a]);
        axpy(g, &mut nm[a], half, &bracket[a]);
    }
    // h × ρ = −(ρ × h)
    let rxh = cross_l(g, rho, &h);
    for a in 0..3 {
        axpy(g, &mut nm[a], minus, &rxh[a]);
    }
    (f, nm)
}

/// The backward pass: τ_i = z_iᵀ N_i (revolute) or z_iᵀ F_i (prismatic) of the subtree's
/// totals, the parent collecting R F and R N + r × (R F); each τ_i a linear form.
fn backward(g: &mut Graph, k: &Kinematics, wrenches: Vec<(L3, L3)>) -> Vec<Lin> {
    let n = k.n();
    let (mut force, mut moment): (Vec<L3>, Vec<L3>) = wrenches.into_iter().unzip();
    let mut rows: Vec<Lin> = vec![Lin::new(); n];
    for i in (0..n).rev() {
        let j = &k.joints[i];
        let carried = if j.kind == JointKind::Prismatic {
            &force[i]
        } else {
            &moment[i]
        };
        let mut tau = Lin::new();
        for a in 0..3 {
            let za = g.constant(j.z[a]);
            axpy(g, &mut tau, za, &carried[a]);
        }
        rows[i] = tau;
        if let Some(p) = j.parent {
            let rf = k.to_parent(g, i, &force[i]);
            let rn = k.to_parent(g, i, &moment[i]);
            let r = j.r;
            let rxrf = cross_l(g, &r, &rf);
            add_l(g, &mut force[p], &rf);
            add_l(g, &mut moment[p], &rn);
            add_l(g, &mut moment[p], &rxrf);
        }
    }
    rows
}

/// Y(q, q̇, q̇_r, q̈_r): n rows of 10 n entries, with H q̈_r + C q̇_r + g = Y·π (docs/urdf.md §2:
/// the symmetrised forward and backward passes, the forces kept linear in π). O(n²) entries.
pub fn regressor(g: &mut Graph, k: &Kinematics, rates: &Rates) -> Vec<Vec<Id>> {
    let n = k.n();
    let zero = g.constant(0.0);
    let m = motion(g, k, rates);
    let wrenches = (0..n).map(|i| body_wrench(g, &m, i)).collect();
    let rows = backward(g, k, wrenches);
    rows.into_iter()
        .map(|row| {
            (0..PER_BODY * n)
                .map(|c| row.get(&(c as u16)).copied().unwrap_or(zero))
                .collect()
        })
        .collect()
}

/// Y·π for π given as expressions (`pi[10 i + k]`), in O(n) (docs/urdf.md §4): each body's own
/// wrench is evaluated at its π_i first, so the backward pass carries plain vectors (a linear
/// form with one key) instead of forms over the whole subtree. The same numbers as
/// [`regressor`]'s rows times π, up to rounding.
pub fn times(g: &mut Graph, k: &Kinematics, rates: &Rates, pi: &[Id]) -> Vec<Id> {
    let n = k.n();
    assert_eq!(pi.len(), PER_BODY * n, "π has 10 entries per body");
    let zero = g.constant(0.0);
    let m = motion(g, k, rates);
    let wrenches = (0..n)
        .map(|i| {
            let (f, nm) = body_wrench(g, &m, i);
            (at(g, &f, pi), at(g, &nm, pi))
        })
        .collect();
    backward(g, k, wrenches)
        .into_iter()
        .map(|row| row.get(&0).copied().unwrap_or(zero))
        .collect()
}

/// Yᵀy for y given per joint, in O(n) (docs/urdf.md §4): Σ_i y_i τ_i = Σ_j φ_jᵀ F_j + ψ_jᵀ N_j
/// over the bodies' own wrenches, with the duals of the backward pass's totals carried forward,
/// ψ_j = R_jᵀ ψ_p + y_j z_j (revolute), φ_j = R_jᵀ (φ_p + ψ_p × r_j) (+ y_j z_j, prismatic);
/// then (Yᵀy)_{10 j + k} = φ_jᵀ ∂F_j/∂π_jk + ψ_jᵀ ∂N_j/∂π_jk.
pub fn transpose_times(g: &mut Graph, k: &Kinematics, rates: &Rates, y: &[Id]) -> Vec<Id> {
    let n = k.n();
    assert_eq!(y.len(), n, "y has one entry per joint");
    let zero = g.constant(0.0);
    let z3 = [zero; 3];
    let m = motion(g, k, rates);
    let (mut phi, mut psi) = (vec![z3; n], vec![z3; n]);
    let mut out = vec![zero; PER_BODY * n];
    for j in 0..n {
        let joint = &k.joints[j];
        let (mut f, mut t) = match joint.parent {
            Some(p) => {
                let pxr = cross(g, &psi[p], &joint.r);
                let sum = add3(g, &phi[p], &pxr);
                (k.to_child(g, j, &sum), k.to_child(g, j, &psi[p]))
            }
            None => (z3, z3),
        };
        let z = constant3(g, joint.z);
        let yz = scale3(g, y[j], &z);
        if joint.kind == JointKind::Prismatic {
            f = add3(g, &f, &yz);
        } else {
            t = add3(g, &t, &yz);
        }
        (phi[j], psi[j]) = (f, t);
        let (force, moment) = body_wrench(g, &m, j);
        let mut parts: BTreeMap<u16, Vec<Id>> = BTreeMap::new();
        for (dual, form) in [(&phi[j], &force), (&psi[j], &moment)] {
            for a in 0..3 {
                for (&p, &c) in &form[a] {
                    let term = g.mul(dual[a], c);
                    parts.entry(p).or_default().push(term);
                }
            }
        }
        for (p, terms) in parts {
            out[usize::from(p)] = g.sum(terms);
        }
    }
    out
}

/// A vector of linear forms at π: one key (0) holding Σ_p c_p π_p per component.
fn at(g: &mut Graph, l: &L3, pi: &[Id]) -> L3 {
    std::array::from_fn(|a| {
        let terms: Vec<Id> = l[a]
            .iter()
            .map(|(&p, &c)| g.mul(c, pi[usize::from(p)]))
            .collect();
        let v = g.sum(terms);
        if g.is_zero(v) {
            Lin::new()
        } else {
            Lin::from([(0, v)])
        }
    })
}

/// H(q, π), C(q, q̇, π) and g(q, π) of a chain, π given as expressions, by the O(n) recursion
/// of [`times`]: H e_k with q̈_r = e_k (nothing moving, no gravity), C e_k with q̇_r = e_k (no
/// gravity), g with nothing moving — one pass per column, O(n²) for H and C.
pub struct Dynamics {
    /// H(q, π), row-major.
    pub inertia: Vec<Vec<Id>>,
    /// C(q, q̇, π).
    pub coriolis: Vec<Vec<Id>>,
    /// g(q, π).
    pub gravity: Vec<Id>,
}

/// [`Dynamics`] of `k` with velocities `dq` and parameters `pi` (`pi[10 i + k]`).
pub fn dynamics(g: &mut Graph, k: &Kinematics, dq: &[Id], gravity: Vec3, pi: &[Id]) -> Dynamics {
    let n = k.n();
    let zero = g.constant(0.0);
    let one = g.constant(1.0);
    let zeros = vec![zero; n];
    let unit = |c: usize| -> Vec<Id> { (0..n).map(|i| if i == c { one } else { zero }).collect() };
    let columns = |g: &mut Graph, moving: bool| -> Vec<Vec<Id>> {
        let cols: Vec<Vec<Id>> = (0..n)
            .map(|c| {
                let e = unit(c);
                let rates = if moving {
                    Rates {
                        dq,
                        dqr: &e,
                        ddqr: &zeros,
                        gravity: [0.0; 3],
                    }
                } else {
                    Rates {
                        dq: &zeros,
                        dqr: &zeros,
                        ddqr: &e,
                        gravity: [0.0; 3],
                    }
                };
                times(g, k, &rates, pi)
            })
            .collect();
        (0..n)
            .map(|i| (0..n).map(|c| cols[c][i]).collect())
            .collect()
    };
    let inertia = columns(g, false);
    let coriolis = columns(g, true);
    let still = Rates {
        dq: &zeros,
        dqr: &zeros,
        ddqr: &zeros,
        gravity,
    };
    let gravity = times(g, k, &still, pi);
    Dynamics {
        inertia,
        coriolis,
        gravity,
    }
}

fn skew(z: Vec3) -> Mat3 {
    [[0.0, -z[2], z[1]], [z[2], 0.0, -z[0]], [-z[1], z[0], 0.0]]
}

fn r0_times(r0: &Mat3, v: Vec3) -> Vec3 {
    std::array::from_fn(|a| (0..3).map(|b| r0[a][b] * v[b]).sum())
}

fn constant3(g: &mut Graph, v: Vec3) -> V3 {
    v.map(|x| g.constant(x))
}

/// Σ_b k_b v_b with constant k (zeros skipped by the IR's simplification).
fn dot_const(g: &mut Graph, k: Vec3, v: &V3) -> Id {
    let parts: Vec<Id> = (0..3)
        .map(|b| {
            let c = g.constant(k[b]);
            g.mul(c, v[b])
        })
        .collect();
    g.sum(parts)
}

fn add3(g: &mut Graph, a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| g.add(a[i], b[i]))
}

fn scale3(g: &mut Graph, k: Id, v: &V3) -> V3 {
    std::array::from_fn(|i| g.mul(k, v[i]))
}

fn cross(g: &mut Graph, a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let p = g.mul(a[j], b[k]);
        let q = g.mul(a[k], b[j]);
        g.sub(p, q)
    })
}

/// acc += k·x, coefficient by coefficient; zero coefficients are dropped.
fn axpy(g: &mut Graph, acc: &mut Lin, k: Id, x: &Lin) {
    for (&p, &c) in x {
        let t = g.mul(k, c);
        let sum = match acc.get(&p) {
            Some(&old) => g.add(old, t),
            None => t,
        };
        if g.is_zero(sum) {
            acc.remove(&p);
        } else {
            acc.insert(p, sum);
        }
    }
}

fn add_l(g: &mut Graph, acc: &mut L3, x: &L3) {
    let one = g.constant(1.0);
    for a in 0..3 {
        axpy(g, &mut acc[a], one, &x[a]);
    }
}

/// a × l for an expression vector a and a vector of linear forms l.
fn cross_l(g: &mut Graph, a: &V3, l: &L3) -> L3 {
    let minus = g.constant(-1.0);
    std::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let mut out = Lin::new();
        axpy(g, &mut out, a[j], &l[k]);
        let neg = g.mul(minus, a[k]);
        axpy(g, &mut out, neg, &l[j]);
        out
    })
}

/// Ī v for body `base`'s inertia parameters (about the frame's origin) and an expression vector.
fn inertia_times(g: &mut Graph, base: u16, v: &V3) -> L3 {
    // Ī = [[I_xx, I_xy, I_xz], [I_xy, I_yy, I_yz], [I_xz, I_yz, I_zz]], offsets in PER_BODY order.
    const INDEX: [[u16; 3]; 3] = [[4, 5, 7], [5, 6, 8], [7, 8, 9]];
    std::array::from_fn(|a| {
        let mut out = Lin::new();
        for b in 0..3 {
            if !g.is_zero(v[b]) {
                out.insert(base + INDEX[a][b], v[b]);
            }
        }
        out
    })
}
