#!/usr/bin/env python3
"""Pinocchio reference fixtures for the vendored robot arms (issue 13).

What it writes
--------------
For each vendored URDF (``panda/panda.urdf`` with its two finger joints locked at 0, so the
chain is the 7 revolute arm joints; ``ur5/ur5_robot.urdf``, 6 revolute joints) one JSON file
next to the URDF, ``<robot>/pinocchio_fixtures.json``; and for the synthetic
revolute–prismatic–revolute–prismatic chain ``synthetic/chain_rp.urdf`` (written by
``synthetic/make_chains.py``) ``synthetic/chain_rp.pinocchio_fixtures.json``, the only
fixture with prismatic joints (their q is in metres, dq in m/s, their τ a force in N and
``joint_placements[].kind`` is ``JointModelPX`` … or ``JointModelPrismaticUnaligned``):

``meta``
    versions (pinocchio, numpy, python), the seed, the number of states, the URDF file and its
    SHA-256, the locked joints, the joint names in the order of q, the joint limits used for
    sampling, the gravity vector, the standard-parameter ordering, Pinocchio's per-joint
    (fixed links folded) inertias and their 10 parameters ``a`` (the vector with Y·a = τ), the
    URDF's own per-link ``<inertial>`` values, each joint's placement in its parent's frame,
    and the numerical rank of the stacked regressor (the number of base parameters).
``states``
    a list; each state holds q, dq, ddq (lists of n floats) and
    ``H``     = crba(q), symmetrised (n×n, row-major list of rows),
    ``nle``   = rnea(q, dq, 0) = C(q, dq)·dq + g(q),
    ``g``     = computeGeneralizedGravity(q),
    ``tau``   = rnea(q, dq, ddq) = H·ddq + C·dq + g,
    ``C``     = computeCoriolisMatrix(q, dq) (Pinocchio's C, for which dH/dt − 2C is skew and
                C·dq = nle − g),
    ``Y``     = computeJointTorqueRegressor(q, dq, ddq) (n × 10n, Y·a = tau),
    ``dqr``, ``ddqr``, ``slotine_li`` = H·ddqr + C·dqr + g with Pinocchio's C at random
                reference rates (the value a Slotine–Li regressor built for that same C gives).

All floats are written with Python's ``repr`` (shortest string that reads back to the same
double), so the fixtures carry full precision.

States: q uniform within the joint limits of the URDF (the UR5's ±2π, its elbow ±π), dq, ddq,
dqr, ddqr uniform in ±2 rad/s (rad/s²; m/s and m/s² for a prismatic joint). numpy's ``default_rng(SEED)`` (PCG64), one generator
per robot, drawn in the order q, dq, ddq, dqr, ddqr per state.

How to run (not needed for ``cargo test``; the outputs are committed)
-------------------------------------------------------------------
    python3 -m venv venv && venv/bin/pip install pin==4.1.0 numpy==2.4.6
    venv/bin/python generated/robots/fixtures.py            # all three
    venv/bin/python generated/robots/fixtures.py chain_rp   # or only the named ones

from the repository root (or any directory: paths are relative to this file). The committed
fixtures were written with pin 4.1.0 (Pinocchio 4.1.0, from PyPI, with eigenpy 3.13.0 and
coal 3.0.3), numpy 2.4.6 and CPython 3.11.7 on x86_64 Linux. Other versions should agree to
rounding (~1e-15 relative), not bit for bit.

Parameter ordering (Pinocchio's ``Inertia.toDynamicParameters``), per joint i in q's order:
    [m, m·c_x, m·c_y, m·c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]
in joint i's frame, where c is the centre of mass and I = I_C + m·S(c)ᵀS(c) the inertia about
the frame's origin (not about the centre of mass). Note the order I_xy before I_yy.
"""

import hashlib
import json
import os
import platform
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

SEED = 20261213
STATES = 200
RATE = 2.0  # bound on |dq|, |ddq|, |dqr|, |ddqr|

HERE = os.path.dirname(os.path.abspath(__file__))

ROBOTS = [
    # (name, directory, URDF file, joints to lock at 0, output file in the directory)
    ("panda", "panda", "panda.urdf", ["panda_finger_joint1", "panda_finger_joint2"],
     "pinocchio_fixtures.json"),
    ("ur5", "ur5", "ur5_robot.urdf", [], "pinocchio_fixtures.json"),
    # revolute–prismatic–revolute–prismatic, from synthetic/make_chains.py
    ("chain_rp", "synthetic", "chain_rp.urdf", [], "chain_rp.pinocchio_fixtures.json"),
]

PARAMETER_ORDER = ["m", "mc_x", "mc_y", "mc_z", "I_xx", "I_xy", "I_yy", "I_xz", "I_yz", "I_zz"]


def floats(x):
    """A numpy array (any shape) as nested lists of Python floats (repr'd by json)."""
    return np.asarray(x, dtype=float).tolist()


def urdf_inertials(path):
    """Each link's <inertial> as written in the URDF (no folding), in document order."""
    links = []
    for link in ET.parse(path).getroot().findall("link"):
        inertial = link.find("inertial")
        entry = {"link": link.get("name")}
        if inertial is None:
            entry["inertial"] = None
        else:
            origin = inertial.find("origin")
            xyz = origin.get("xyz", "0 0 0") if origin is not None else "0 0 0"
            rpy = origin.get("rpy", "0 0 0") if origin is not None else "0 0 0"
            inertia = inertial.find("inertia")
            entry["inertial"] = {
                "mass": float(inertial.find("mass").get("value")),
                "origin_xyz": [float(v) for v in xyz.split()],
                "origin_rpy": [float(v) for v in rpy.split()],
                "inertia": {k: float(inertia.get(k, "0")) for k in
                            ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]},
            }
        links.append(entry)
    return links


def load(directory, urdf, locked):
    path = os.path.join(HERE, directory, urdf)
    full = pin.buildModelFromUrdf(path)
    if locked:
        ids = [full.getJointId(name) for name in locked]
        assert all(i < full.njoints for i in ids), "a joint to lock is missing"
        model = pin.buildReducedModel(full, ids, pin.neutral(full))
    else:
        model = full
    return path, full, model


def check_reduction(full, model, locked, rng):
    """The reduced model's dynamics equal the full model's with the locked joints at rest at 0."""
    keep = [full.joints[full.getJointId(model.names[j])].idx_q for j in range(1, model.njoints)]
    dfull, dred = full.createData(), model.createData()
    for _ in range(20):
        q = rng.uniform(model.lowerPositionLimit, model.upperPositionLimit)
        v = rng.uniform(-RATE, RATE, model.nv)
        a = rng.uniform(-RATE, RATE, model.nv)
        qf, vf, af = pin.neutral(full), np.zeros(full.nv), np.zeros(full.nv)
        qf[keep], vf[keep], af[keep] = q, v, a
        tf = pin.rnea(full, dfull, qf, vf, af)[keep]
        tr = pin.rnea(model, dred, q, v, a)
        assert np.allclose(tf, tr, rtol=1e-12, atol=1e-12), (tf, tr)


def joint_inertias(model):
    out = []
    for j in range(1, model.njoints):
        inertia = model.inertias[j]
        out.append({
            "joint": model.names[j],
            "mass": float(inertia.mass),
            "com": floats(inertia.lever),
            "inertia_about_com": floats(inertia.inertia),
            "parameters": floats(inertia.toDynamicParameters()),
        })
    return out


def placements(model):
    out = []
    for j in range(1, model.njoints):
        m = model.jointPlacements[j]
        kind = model.joints[j].shortname()
        axes = {"X": [1.0, 0.0, 0.0], "Y": [0.0, 1.0, 0.0], "Z": [0.0, 0.0, 1.0]}
        if kind in ("JointModelRX", "JointModelRY", "JointModelRZ",
                    "JointModelPX", "JointModelPY", "JointModelPZ"):
            axis = axes[kind[-1]]
        else:
            axis = floats(model.joints[j].extract().axis)
        out.append({
            "joint": model.names[j],
            "parent": model.names[model.parents[j]],
            "kind": kind,
            "axis": axis,
            "rotation": floats(m.rotation),
            "translation": floats(m.translation),
        })
    return out


def fixtures(name, directory, urdf, locked, output):
    path, full, model = load(directory, urdf, locked)
    data = model.createData()
    n = model.nv
    assert model.nq == n and model.njoints == n + 1, "only 1-dof joints expected"
    rng = np.random.default_rng(SEED)
    lo, hi = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    params = np.concatenate([model.inertias[j].toDynamicParameters()
                             for j in range(1, model.njoints)])

    states = []
    stacked = []
    for _ in range(STATES):
        q = rng.uniform(lo, hi)
        dq = rng.uniform(-RATE, RATE, n)
        ddq = rng.uniform(-RATE, RATE, n)
        dqr = rng.uniform(-RATE, RATE, n)
        ddqr = rng.uniform(-RATE, RATE, n)

        H = pin.crba(model, data, q).copy()
        H = np.triu(H) + np.triu(H, 1).T
        nle = pin.rnea(model, data, q, dq, np.zeros(n)).copy()
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        tau = pin.rnea(model, data, q, dq, ddq).copy()
        C = pin.computeCoriolisMatrix(model, data, q, dq).copy()
        Y = pin.computeJointTorqueRegressor(model, data, q, dq, ddq).copy()

        # Self-consistency of what is written, at Pinocchio's own precision.
        scale = 1.0 + np.abs(tau).max()
        assert np.allclose(H @ ddq + nle, tau, rtol=0, atol=1e-11 * scale)
        assert np.allclose(C @ dq + g, nle, rtol=0, atol=1e-11 * scale)
        assert np.allclose(Y @ params, tau, rtol=0, atol=1e-11 * scale)
        # dH/dt − 2C skew, dH/dt by central differences along dq.
        h = 1e-6
        Hp = pin.crba(model, data, pin.integrate(model, q, dq * h)).copy()
        Hm = pin.crba(model, data, pin.integrate(model, q, -dq * h)).copy()
        dH = (np.triu(Hp) + np.triu(Hp, 1).T - np.triu(Hm) - np.triu(Hm, 1).T) / (2 * h)
        N = dH - 2 * C
        assert np.abs(N + N.T).max() < 1e-6 * (1 + np.abs(dH).max()), np.abs(N + N.T).max()

        states.append({
            "q": floats(q), "dq": floats(dq), "ddq": floats(ddq),
            "H": floats(H), "nle": floats(nle), "g": floats(g), "tau": floats(tau),
            "C": floats(C), "Y": floats(Y),
            "dqr": floats(dqr), "ddqr": floats(ddqr),
            "slotine_li": floats(H @ ddqr + C @ dqr + g),
        })
        stacked.append(Y)

    if locked:
        check_reduction(full, model, locked, np.random.default_rng(SEED + 1))

    W = np.vstack(stacked)
    sv = np.linalg.svd(W, compute_uv=False)
    rank = int((sv > sv[0] * max(W.shape) * np.finfo(float).eps * 1e3).sum())

    with open(path, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()

    meta = {
        "robot": name,
        "urdf": urdf,
        "urdf_sha256": sha,
        "generator": "fixtures.py",
        "versions": {
            "pinocchio": pin.__version__,
            "numpy": np.__version__,
            "python": platform.python_version(),
        },
        "seed": SEED,
        "rng": "numpy.random.default_rng(seed), PCG64; per state in order q, dq, ddq, dqr, ddqr",
        "states": STATES,
        "rate_bound": RATE,
        "n": n,
        "locked_joints_at_zero": locked,
        "joint_names": [model.names[j] for j in range(1, model.njoints)],
        "lower_limits": floats(lo),
        "upper_limits": floats(hi),
        "gravity": floats(model.gravity.linear),
        "parameter_ordering": PARAMETER_ORDER,
        "parameter_note": (
            "Per joint i (q's order), 10 parameters in joint i's frame: mass, first moment m*c, "
            "inertia about the joint frame's origin I = I_C + m*S(c)^T*S(c), ordered as in "
            "Pinocchio's Inertia.toDynamicParameters (I_xy before I_yy). 'parameters' is the "
            "concatenation a with Y*a = tau. Fixed links (and, for the Panda, the locked "
            "fingers) are folded into the joint whose body they are rigidly attached to."
        ),
        "parameters": floats(params),
        "joint_inertias": joint_inertias(model),
        "joint_placements": placements(model),
        "urdf_link_inertials": urdf_inertials(path),
        "regressor_rank": rank,
        "regressor_rank_note": (
            "numerical rank of the 200 stacked n x 10n regressors (SVD, tolerance "
            "1e3*eps*max(shape)*sigma_max): the number of base parameters"
        ),
        "state_members": {
            "H": "crba(q), symmetrised, rows",
            "nle": "rnea(q, dq, 0) = C(q,dq) dq + g(q)",
            "g": "computeGeneralizedGravity(q)",
            "tau": "rnea(q, dq, ddq)",
            "C": "computeCoriolisMatrix(q, dq), rows; dH/dt - 2C skew-symmetric",
            "Y": "computeJointTorqueRegressor(q, dq, ddq), n rows of 10n; Y a = tau",
            "slotine_li": "H(q) ddqr + C(q,dq) dqr + g(q) with Pinocchio's C",
        },
    }
    out = os.path.join(HERE, directory, output)
    with open(out, "w") as f:
        json.dump({"meta": meta, "states": states}, f, separators=(",", ":"))
        f.write("\n")
    print(f"{os.path.relpath(out)}: {n} joints, {STATES} states, rank {rank} of {10 * n}, "
          f"{os.path.getsize(out)} bytes")


def main():
    print(f"pinocchio {pin.__version__}, numpy {np.__version__}, python {sys.version.split()[0]}")
    wanted = sys.argv[1:] or [robot[0] for robot in ROBOTS]
    unknown = set(wanted) - {robot[0] for robot in ROBOTS}
    if unknown:
        sys.exit(f"unknown robot(s) {sorted(unknown)}; known: {[r[0] for r in ROBOTS]}")
    for robot in ROBOTS:
        if robot[0] in wanted:
            fixtures(*robot)


if __name__ == "__main__":
    main()
