#!/usr/bin/env python3
"""A reference implementation of the recursion of docs/urdf.md, checked against the fixtures.

numpy only (no Pinocchio): it reads ``panda/pinocchio_fixtures.json``,
``ur5/pinocchio_fixtures.json`` and ``synthetic/chain_rp.pinocchio_fixtures.json`` (joint
placements, axes, kinds — revolute or prismatic — and the 10 standard parameters per joint
from their ``meta``) and computes, by the modified
recursive Newton–Euler algorithm of docs/urdf.md (one forward and one backward pass, O(n)):

* ``sl(q, dq, dqr, ddqr)`` = H(q)·ddqr + C(q, dq)·dqr + g(q) for the C with dH/dt − 2C skew,
* the regressor Y_SL(q, dq, dqr, ddqr) (n × 10n) with Y_SL·a = sl(...), and
* Yᵀs and Y·â without forming Y (O(n) each),
* H, C·dq + g, g and the matrix C from the same recursion (and checks that C is the
  Christoffel-symbol C and that dH/dt = C + Cᵀ, by finite differences),

then compares with what Pinocchio wrote: ``slotine_li`` (Pinocchio's own C), ``tau``, ``nle``,
``g``, ``H``, ``C`` and the joint torque regressor ``Y``. It is the executable form of the
design note, the model the Rust generator's emitted code is to agree with.

Run: ``python3 generated/robots/slotine_li_reference.py`` (numpy ≥ 1.20).
"""

import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURES = ["panda/pinocchio_fixtures.json", "ur5/pinocchio_fixtures.json",
            "synthetic/chain_rp.pinocchio_fixtures.json"]


def skew(x):
    return np.array([[0.0, -x[2], x[1]], [x[2], 0.0, -x[0]], [-x[1], x[0], 0.0]])


def rot(axis, angle):
    """Rotation by `angle` about the unit `axis` (Rodrigues)."""
    k = skew(axis)
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


# Spatial vectors as pairs of 3-vectors: motion (v, w) = (linear, angular), force (f, n),
# both at the origin of the body's frame, in its coordinates (Pinocchio's order).

def cross_motion(m1, m2):
    """m1 × m2 (motion on motion)."""
    (v1, w1), (v2, w2) = m1, m2
    return (np.cross(w1, v2) + np.cross(v1, w2), np.cross(w1, w2))


def cross_force(m, f):
    """m ×* f (motion on force)."""
    (v, w), (fl, fn) = m, f
    return (np.cross(w, fl), np.cross(w, fn) + np.cross(v, fl))


def inertia_apply(p, m):
    """I(π)·m for the 10 parameters π = [m, h, Ixx, Ixy, Iyy, Ixz, Iyz, Izz], h = m·c."""
    mass, h = p[0], p[1:4]
    Ixx, Ixy, Iyy, Ixz, Iyz, Izz = p[4:10]
    Ibar = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
    v, w = m
    return (mass * v - np.cross(h, w), Ibar @ w + np.cross(h, v))


def phi(m):
    """The 6×10 matrix Φ(m) with I(π)·m = Φ(m)·π (rows: force linear 0..2, angular 3..5)."""
    v, w = m
    out = np.zeros((6, 10))
    out[0:3, 0] = v
    out[0:3, 1:4] = skew(w)      # −h × w = w × h
    out[3:6, 1:4] = -skew(v)     # h × v = −v × h
    wx, wy, wz = w
    out[3:6, 4:10] = [[wx, wy, 0, wz, 0, 0], [0, wx, wy, 0, wz, 0], [0, 0, 0, wx, wy, wz]]
    return out


def cross_force_matrix(m):
    """The 6×6 matrix of f ↦ m ×* f."""
    v, w = m
    out = np.zeros((6, 6))
    out[0:3, 0:3] = skew(w)
    out[3:6, 3:6] = skew(w)
    out[3:6, 0:3] = skew(v)
    return out


class Chain:
    def __init__(self, meta):
        self.n = meta["n"]
        self.R0 = [np.array(j["rotation"]) for j in meta["joint_placements"]]
        self.p0 = [np.array(j["translation"]) for j in meta["joint_placements"]]
        self.axis = [np.array(j["axis"]) for j in meta["joint_placements"]]
        self.prismatic = [joint_is_prismatic(j["kind"]) for j in meta["joint_placements"]]
        names = [j["joint"] for j in meta["joint_placements"]]
        self.parent = [names.index(j["parent"]) if j["parent"] in names else -1
                       for j in meta["joint_placements"]]
        self.params = [np.array(j["parameters"]) for j in meta["joint_inertias"]]
        self.gravity = np.array(meta["gravity"])

    def kinematics(self, q):
        """(R_i, p_i): frame i in its parent's frame after the joint's motion: a rotation by q_i
        about the axis (revolute) or a translation by q_i along it (prismatic)."""
        return [(self.R0[i], self.p0[i] + self.R0[i] @ (self.axis[i] * q[i]))
                if self.prismatic[i] else (self.R0[i] @ rot(self.axis[i], q[i]), self.p0[i])
                for i in range(self.n)]

    def motion_subspace(self, i):
        """S_i = (linear, angular): (z_i, 0) for a prismatic joint, (0, z_i) for a revolute one."""
        zero = np.zeros(3)
        return (self.axis[i], zero) if self.prismatic[i] else (zero, self.axis[i])

    def project(self, i, f):
        """S_iᵀ f for a force (or the rows of a 6×k block) f = (linear, angular)."""
        return self.axis[i] @ (f[0] if self.prismatic[i] else f[1])

    def forward(self, q, dq, dqr, ddqr, gravity=True):
        """Forward pass: v_i, v_r,i, a_r,i per body (body coordinates)."""
        X = self.kinematics(q)
        zero = (np.zeros(3), np.zeros(3))
        a0 = (-self.gravity if gravity else np.zeros(3), np.zeros(3))
        v, vr, ar = [], [], []
        for i in range(self.n):
            R, p = X[i]
            P = self.parent[i]
            vp, vrp, arp = (zero, zero, a0) if P < 0 else (v[P], vr[P], ar[P])
            S = self.motion_subspace(i)
            vi = motion_in_child(R, p, vp)
            vi = (vi[0] + S[0] * dq[i], vi[1] + S[1] * dq[i])
            vri = motion_in_child(R, p, vrp)
            vri = (vri[0] + S[0] * dqr[i], vri[1] + S[1] * dqr[i])
            ari = motion_in_child(R, p, arp)
            c = cross_motion(vi, (S[0] * dqr[i], S[1] * dqr[i]))
            ari = (ari[0] + S[0] * ddqr[i] + c[0], ari[1] + S[1] * ddqr[i] + c[1])
            v.append(vi), vr.append(vri), ar.append(ari)
        return X, v, vr, ar

    def body_blocks(self, v, vr, ar):
        """A_i (6×10) with f_i = A_i·π_i = I a_r + ½[v ×* I v_r − I (v × v_r) + v_r ×* I v]."""
        out = []
        for i in range(self.n):
            vxvr = cross_motion(v[i], vr[i])
            a_eff = (ar[i][0] - 0.5 * vxvr[0], ar[i][1] - 0.5 * vxvr[1])
            A = (phi(a_eff) + 0.5 * cross_force_matrix(v[i]) @ phi(vr[i])
                 + 0.5 * cross_force_matrix(vr[i]) @ phi(v[i]))
            out.append(A)
        return out

    def sl(self, q, dq, dqr, ddqr, params=None, gravity=True):
        """H·ddqr + C·dqr + g by one forward and one backward pass (O(n))."""
        params = self.params if params is None else params
        X, v, vr, ar = self.forward(q, dq, dqr, ddqr, gravity)
        f = []
        for i in range(self.n):
            vxvr = cross_motion(v[i], vr[i])
            a_eff = (ar[i][0] - 0.5 * vxvr[0], ar[i][1] - 0.5 * vxvr[1])
            Ia = inertia_apply(params[i], a_eff)
            t1 = cross_force(v[i], inertia_apply(params[i], vr[i]))
            t2 = cross_force(vr[i], inertia_apply(params[i], v[i]))
            f.append([Ia[0] + 0.5 * (t1[0] + t2[0]), Ia[1] + 0.5 * (t1[1] + t2[1])])
        tau = np.zeros(self.n)
        for i in reversed(range(self.n)):
            tau[i] = self.project(i, f[i])
            P = self.parent[i]
            if P >= 0:
                fl, fn = force_in_parent(*X[i], f[i])
                f[P][0] = f[P][0] + fl
                f[P][1] = f[P][1] + fn
        return tau

    def sl3(self, q, dq, dqr, ddqr, careless=False, gravity=True):
        """The same value by the 3-vector recursion written out in docs/urdf.md (§2 for revolute
        joints, §5 for prismatic ones).

        `careless`: the standard RNEA with the reference rates put in the second slot only
        (ω × (ω_r × r), ω × (ω_r × h), ω × (Ī ω_r)); same C·dq, but dH/dt − 2C not skew.
        """
        cr, n = np.cross, self.n
        X = self.kinematics(q)
        w, wr, al, rho = [None] * n, [None] * n, [None] * n, [None] * n
        for i in range(n):
            R, r = X[i]
            z, P = self.axis[i], self.parent[i]
            if P < 0:
                g0 = -self.gravity if gravity else np.zeros(3)
                wp, wrp, alp, rhop = np.zeros(3), np.zeros(3), np.zeros(3), g0
            else:
                wp, wrp, alp, rhop = w[P], wr[P], al[P], rho[P]
            if self.prismatic[i]:
                w[i] = R.T @ wp
                wr[i] = R.T @ wrp
                al[i] = R.T @ alp
            else:
                w[i] = R.T @ wp + z * dq[i]
                wr[i] = R.T @ wrp + z * dqr[i]
                al[i] = R.T @ alp + z * ddqr[i] + cr(R.T @ wp, z * dqr[i])
            if careless:
                rho[i] = R.T @ (rhop + cr(alp, r) + cr(wp, cr(wrp, r)))
            else:
                rho[i] = R.T @ (rhop + cr(alp, r) + cr(wrp, cr(wp, r)))
            if self.prismatic[i]:
                if careless:
                    rho[i] = rho[i] + z * ddqr[i] + 2 * cr(w[i], z * dqr[i])
                else:
                    rho[i] = (rho[i] + z * ddqr[i] + cr(w[i], z * dqr[i])
                              + cr(wr[i], z * dq[i]))
        F, N, tau = [None] * n, [None] * n, np.zeros(n)
        for i in range(n):
            m, h = self.params[i][0], self.params[i][1:4]
            Ixx, Ixy, Iyy, Ixz, Iyz, Izz = self.params[i][4:10]
            I = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
            if careless:
                F[i] = m * rho[i] + cr(al[i], h) + cr(w[i], cr(wr[i], h))
                N[i] = I @ al[i] + cr(w[i], I @ wr[i]) + cr(h, rho[i])
            else:
                F[i] = m * rho[i] + cr(al[i], h) + cr(wr[i], cr(w[i], h))
                N[i] = (I @ al[i] + 0.5 * (cr(w[i], I @ wr[i]) + cr(wr[i], I @ w[i])
                                           - I @ cr(w[i], wr[i])) + cr(h, rho[i]))
        for i in reversed(range(n)):
            tau[i] = self.axis[i] @ (F[i] if self.prismatic[i] else N[i])
            P = self.parent[i]
            if P >= 0:
                R, r = X[i]
                F[P] = F[P] + R @ F[i]
                N[P] = N[P] + R @ N[i] + cr(r, R @ F[i])
        return tau

    def regressor(self, q, dq, dqr, ddqr):
        """Y_SL (n × 10n): column block i = A_i carried to every ancestor j, times S_jᵀ."""
        X, v, vr, ar = self.forward(q, dq, dqr, ddqr)
        A = self.body_blocks(v, vr, ar)
        Y = np.zeros((self.n, 10 * self.n))
        for i in range(self.n):
            block, j = A[i], i
            while j >= 0:
                Y[j, 10 * i:10 * i + 10] = self.project(j, (block[0:3], block[3:6]))
                P = self.parent[j]
                if P >= 0:
                    block = force_matrix_in_parent(*X[j], block)
                j = P
        return Y

    def regressor_transpose_times(self, q, dq, dqr, ddqr, s):
        """Yᵀs in O(n): w_i = X_i w_p + S_i s_i (a velocity driven by s), (Yᵀs)_i = A_iᵀ w_i."""
        X, v, vr, ar = self.forward(q, dq, dqr, ddqr)
        A = self.body_blocks(v, vr, ar)
        out, w = [], []
        for i in range(self.n):
            P = self.parent[i]
            wp = (np.zeros(3), np.zeros(3)) if P < 0 else w[P]
            wi = motion_in_child(*X[i], wp)
            S = self.motion_subspace(i)
            wi = (wi[0] + S[0] * s[i], wi[1] + S[1] * s[i])
            w.append(wi)
            out.append(A[i].T @ np.concatenate(wi))
        return np.concatenate(out)


def joint_is_prismatic(kind):
    """Pinocchio's joint model name (meta.joint_placements[].kind) → prismatic or revolute."""
    if kind in ("JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned"):
        return True
    if kind in ("JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"):
        return False
    raise ValueError(f"joint kind {kind} not supported (revolute and prismatic only)")


def motion_in_child(R, p, m):
    """Parent-frame motion m in the child's frame (Pinocchio's M.actInv)."""
    v, w = m
    return (R.T @ (v - np.cross(p, w)), R.T @ w)


def force_in_parent(R, p, f):
    """Child-frame force f in the parent's frame (Pinocchio's M.act)."""
    fl, fn = R @ f[0], R @ f[1]
    return (fl, fn + np.cross(p, fl))


def force_matrix_in_parent(R, p, block):
    out = np.empty_like(block)
    out[0:3] = R @ block[0:3]
    out[3:6] = R @ block[3:6] + skew(p) @ out[0:3]
    return out


def rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return np.abs(a - b).max() / max(1.0, np.abs(b).max())


def check(fixture):
    with open(os.path.join(HERE, fixture)) as f:
        fx = json.load(f)
    chain = Chain(fx["meta"])
    n = chain.n
    a = np.concatenate(chain.params)
    worst = {}
    careless_defect = []
    rng = np.random.default_rng(1)

    def note(key, err):
        worst[key] = max(worst.get(key, 0.0), err)

    for index, st in enumerate(fx["states"]):
        q, dq, ddq = (np.array(st[k]) for k in ("q", "dq", "ddq"))
        dqr, ddqr = np.array(st["dqr"]), np.array(st["ddqr"])
        z = np.zeros(n)
        note("slotine_li (Pinocchio's C)", rel(chain.sl(q, dq, dqr, ddqr), st["slotine_li"]))
        note("3-vector form (docs/urdf.md)", rel(chain.sl3(q, dq, dqr, ddqr), st["slotine_li"]))
        note("tau", rel(chain.sl(q, dq, dq, ddq), st["tau"]))
        note("nle", rel(chain.sl(q, dq, dq, z), st["nle"]))
        note("g", rel(chain.sl(q, z, z, z), st["g"]))
        H = np.column_stack([chain.sl(q, z, z, e, gravity=False) for e in np.eye(n)])
        note("H", rel(H, st["H"]))
        C = np.column_stack([chain.sl(q, dq, e, z, gravity=False) for e in np.eye(n)])
        note("C (= Pinocchio's)", rel(C, st["C"]))
        # Ḣ = C + Cᵀ (⇔ Ḣ − 2C skew for symmetric Ḣ), Ḣ by central differences.
        h = 1e-6
        Hp = np.column_stack([chain.sl(q + h * dq, z, z, e, gravity=False) for e in np.eye(n)])
        Hm = np.column_stack([chain.sl(q - h * dq, z, z, e, gravity=False) for e in np.eye(n)])
        note("dH/dt - (C + C^T) [finite differences]", rel((Hp - Hm) / (2 * h), C + C.T))
        if index < 10:
            # C is the Christoffel-symbol C: C_ij = Σ_k ½(∂_k H_ij + ∂_j H_ik − ∂_i H_jk) dq_k.
            def Hat(x):
                return np.column_stack([chain.sl(x, z, z, e, gravity=False) for e in np.eye(n)])
            dH = [(Hat(q + h * e) - Hat(q - h * e)) / (2 * h) for e in np.eye(n)]
            Cc = np.array([[sum(0.5 * (dH[k][i, j] + dH[j][i, k] - dH[i][j, k]) * dq[k]
                                for k in range(n)) for j in range(n)] for i in range(n)])
            note("C - Christoffel C [finite differences]", rel(C, Cc))
            # The careless substitution: the same C·dq, another C, dH/dt − 2C' not skew.
            Cp = np.column_stack([chain.sl3(q, dq, e, z, careless=True, gravity=False)
                                  for e in np.eye(n)])
            note("careless C' dq = C dq", rel(Cp @ dq, C @ dq))
            Np = C + C.T - 2 * Cp
            careless_defect.append(np.abs(Np + Np.T).max() / np.abs(C + C.T).max())
        Y = chain.regressor(q, dq, dqr, ddqr)
        note("Y_SL a", rel(Y @ a, st["slotine_li"]))
        note("Y_SL(dqr=dq, ddqr=ddq) = Pinocchio's Y", rel(chain.regressor(q, dq, dq, ddq),
                                                              st["Y"]))
        s = rng.uniform(-1, 1, n)
        note("Y^T s in O(n)", rel(chain.regressor_transpose_times(q, dq, dqr, ddqr, s), Y.T @ s))
        ahat = a * rng.uniform(0.5, 1.5, a.size)
        note("Y ahat in O(n)", rel(chain.sl(q, dq, dqr, ddqr, np.split(ahat, n)), Y @ ahat))
    return worst, min(careless_defect)


def main():
    ok = True
    for fixture in FIXTURES:
        worst, careless = check(fixture)
        print(fixture)
        for k, e in worst.items():
            bound = 1e-6 if "finite" in k else 1e-12
            ok &= e <= bound
            print(f"  {k:45s} {e:.2e}  {'ok' if e <= bound else 'FAIL'}")
        ok &= careless > 0.1
        print(f"  {'careless: skew defect of dH/dt - 2C (min)':45s} {careless:.2e}  "
              f"{'ok (not skew, as expected)' if careless > 0.1 else 'FAIL'}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
