#!/usr/bin/env python3
"""Synthetic serial chains for issue 13's scaling benchmark, and a chain with prismatic joints.

Writes, next to this file (standard library only, deterministic: no random numbers, the same
bytes on every run):

``chain_N.urdf`` for N = 2, 3, 4, 6, 7
    the first N revolute joints of one 7-joint arm (``MASTER`` below) and the links they move,
    plus a fixed ``tool`` link on link N (so every chain also exercises the folding of a fixed
    joint). chain_N is therefore a prefix of chain_7, except that the tool's 0.2 kg is folded
    into link N instead of link 7: the scaling in N compares like with like.
``chain_N.urdf`` for N = 10, 13, 16, 24, 32
    the first N revolute joints of ``LONG``: the master arm followed by its joints 2–7 again,
    each repeat smaller and lighter, for the step's growth past n = 7 (no Pinocchio timings).
``chain_rp.urdf``
    a 4-joint revolute–prismatic–revolute–prismatic chain (``RP`` below) with a fixed tool.
    The first prismatic joint (joint_2) slides along its frame's x axis (Pinocchio builds a
    ``JointModelPX``), the second (joint_4) along the unaligned unit axis (0, 0.6, 0.8)
    (``JointModelPrismaticUnaligned``), so both of Pinocchio's prismatic kinds are covered;
    each joint kind sits on a body moved by the other kind. Its Pinocchio fixtures are
    ``chain_rp.pinocchio_fixtures.json`` (written by ``../fixtures.py chain_rp``).
``chain_N_95.lac`` for N = 2, 3, 4, 6, 7, 10, 13, 16, 24, 32
    the robot spec of controller (95) on ``chain_N.urdf``, written as ``../../specs/panda_95.lac``
    is (``params standard within 50%``, per joint Coulomb and viscous friction in Zα and a
    Stribeck part as a ``nonlinear`` term, the Panda's gains and ε, the first N of its per-joint
    tuning and friction), so that the scaling benchmark (``../../scaling/``) compares like with
    like across N and with the Panda.

Construction (what makes the chains "realistic" and "varied"):

* **Joint axes** cycle through the kinds arms have and the URDF reader must handle: +z, +y,
  +z, −y (a negative axis), +z, the unaligned unit axis (0, 0.6, 0.8), +x.
* **Joint origins** are offsets of 0.05–0.33 m (link lengths of a mid-size arm, cf. the
  Panda's 0.316 m and 0.384 m) with roll/pitch/yaw angles of 0, ±π/2 (the usual twists between
  consecutive axes) and small odd angles (0.1–0.4 rad) so no placement is special.
* **Links** are solid boxes, the long side ``length`` along a link axis, the cross-section
  ``width`` × 0.8·``width``; masses decrease from 3.5 kg at the shoulder to 0.8 kg at the
  wrist (the Panda's links are 0.6–4.0 kg). Each link's inertia about its centre of mass is
  the box's, m/12·(b² + c²) etc., hence physically consistent (positive, triangle
  inequalities hold), with three distinct principal moments, so every inertial rotation
  changes the tensor. The centre of mass sits at mid-length with a small lateral offset.
  Odd-numbered links state their inertia in principal axes turned by an ``<inertial>``
  ``rpy`` (the parser must rotate it); even-numbered links state the already-rotated full
  tensor (off-diagonal terms) with ``rpy`` 0. Both are how real URDFs are written.
  The tool is a 0.2 kg, 5 cm cube 2 cm above the tip.
* **Limits**: revolute ±(2.4–3.0) rad, prismatic −0.2…0.4 m and −0.1…0.25 m; the fixtures
  sample q uniformly within them.
* Numbers are written with 6 significant digits (π/2 in full); the URDF text is the truth
  (Pinocchio and the Rust reader both read it, nothing uses the unrounded values).

Run (from anywhere; the outputs are committed):
    python3 generated/robots/synthetic/make_chains.py
"""

import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
HALF_PI = math.pi / 2

# Joint k of the 7-joint master arm: (origin xyz, origin rpy, axis, limit ±) and the link it
# moves: (mass, length, width, main direction of the box in the link frame, lateral com
# offset, inertial rpy for the box's principal axes).
MASTER = [
    dict(xyz=(0.0, 0.0, 0.30), rpy=(0.0, 0.0, 0.0), axis=(0, 0, 1), limit=2.9,
         mass=3.5, length=0.30, width=0.11, along=(0, 0, 1), offset=(0.0, -0.02, 0.0),
         irpy=(0.0, 0.0, 0.3)),
    dict(xyz=(0.0, 0.05, 0.15), rpy=(-HALF_PI, 0.0, 0.0), axis=(0, 1, 0), limit=2.4,
         mass=3.0, length=0.33, width=0.10, along=(1, 0, 0), offset=(0.0, 0.0, 0.015),
         irpy=(0.2, 0.0, 0.0)),
    dict(xyz=(0.33, 0.0, 0.0), rpy=(HALF_PI, 0.0, 0.1), axis=(0, 0, 1), limit=2.9,
         mass=2.6, length=0.28, width=0.09, along=(0, 0, 1), offset=(0.01, 0.0, 0.0),
         irpy=(0.0, 0.25, 0.0)),
    dict(xyz=(0.0, 0.0, 0.28), rpy=(-HALF_PI, 0.0, 0.0), axis=(0, -1, 0), limit=2.6,
         mass=2.2, length=0.25, width=0.08, along=(0, 1, 0), offset=(-0.012, 0.0, 0.0),
         irpy=(0.0, 0.0, -0.35)),
    dict(xyz=(0.0, -0.25, 0.03), rpy=(0.2, -0.1, 0.4), axis=(0, 0, 1), limit=3.0,
         mass=1.6, length=0.20, width=0.07, along=(0, 0, 1), offset=(0.0, 0.01, 0.0),
         irpy=(0.15, -0.1, 0.2)),
    dict(xyz=(0.05, 0.0, 0.20), rpy=(0.0, HALF_PI, 0.0), axis=(0, 0.6, 0.8), limit=2.8,
         mass=1.2, length=0.14, width=0.06, along=(1, 0, 0), offset=(0.0, 0.008, -0.005),
         irpy=(0.0, 0.0, 0.4)),
    dict(xyz=(0.14, 0.0, 0.0), rpy=(0.1, 0.2, -0.3), axis=(1, 0, 0), limit=3.0,
         mass=0.8, length=0.10, width=0.06, along=(1, 0, 0), offset=(0.0, 0.0, 0.006),
         irpy=(0.3, 0.1, 0.0)),
]
SIZES = [2, 3, 4, 6, 7]

# Longer chains, for the step's growth past n = 7 (Pinocchio's timings cover only SIZES):
# prefixes of LONG, which is MASTER followed by its joints 2–7 again and again, each repeat
# at 0.8 of the length and 0.6 of the mass of the one it copies (a snake-like arm whose
# outer links get lighter, as an arm's do).
LONG_SIZES = [10, 13, 16, 24, 32]


def _repeat(j, k):
    c = dict(j)
    scale = 0.8 ** (1 + (k - 7) // 6)
    c["xyz"] = tuple(scale * x for x in j["xyz"])
    c["length"] = scale * j["length"]
    c["width"] = scale * j["width"]
    c["offset"] = tuple(scale * x for x in j["offset"])
    c["mass"] = (0.6 ** (1 + (k - 7) // 6)) * j["mass"]
    return c


LONG = MASTER + [_repeat(MASTER[1 + (k - 7) % 6], k) for k in range(7, 32)]

# The revolute–prismatic–revolute–prismatic chain.
RP = [
    dict(kind="revolute", xyz=(0.0, 0.0, 0.25), rpy=(0.0, 0.0, 0.0), axis=(0, 0, 1),
         lower=-2.9, upper=2.9,
         mass=2.8, length=0.25, width=0.10, along=(0, 0, 1), offset=(0.015, 0.0, 0.0),
         irpy=(0.0, 0.0, 0.2)),
    dict(kind="prismatic", xyz=(0.1, 0.0, 0.15), rpy=(0.0, -0.4, 0.2), axis=(1, 0, 0),
         lower=-0.2, upper=0.4,
         mass=1.9, length=0.35, width=0.07, along=(1, 0, 0), offset=(0.0, 0.01, 0.0),
         irpy=(0.1, 0.0, 0.0)),
    dict(kind="revolute", xyz=(0.3, 0.0, 0.02), rpy=(HALF_PI, 0.0, 0.3), axis=(0, 1, 0),
         lower=-2.6, upper=2.6,
         mass=1.3, length=0.22, width=0.06, along=(1, 0, 0), offset=(0.0, 0.0, 0.01),
         irpy=(0.0, 0.3, 0.0)),
    dict(kind="prismatic", xyz=(0.22, 0.0, 0.0), rpy=(0.0, 0.0, -0.25), axis=(0, 0.6, 0.8),
         lower=-0.1, upper=0.25,
         mass=0.7, length=0.15, width=0.05, along=(0, 0, 1), offset=(0.005, 0.01, 0.0),
         irpy=(0.2, 0.0, 0.1)),
]

TOOL = dict(mass=0.2, xyz=(0.0, 0.0, 0.04), width=0.05)

# Per joint k of the master arm, for the specs: K_D, true Coulomb and viscous friction, true
# Stribeck excess d = F_s − F_c, and the desired q_d,k(t) = offset + amplitude·(1 − cos t)
# (within the joint limits). The Panda's values (`panda_95.lac`) joint by joint.
SPEC_JOINTS = [
    dict(kd=20, fc=0.5, fv=0.2, d=0.3, offset=0.0, amplitude=0.4),
    dict(kd=20, fc=0.5, fv=0.2, d=0.3, offset=-0.3, amplitude=0.3),
    dict(kd=20, fc=0.5, fv=0.2, d=0.3, offset=0.0, amplitude=0.3),
    dict(kd=20, fc=0.5, fv=0.2, d=0.3, offset=-1.0, amplitude=0.4),
    dict(kd=10, fc=0.3, fv=0.1, d=0.2, offset=0.0, amplitude=0.3),
    dict(kd=10, fc=0.3, fv=0.1, d=0.2, offset=1.0, amplitude=-0.3),
    dict(kd=5, fc=0.2, fv=0.05, d=0.1, offset=0.5, amplitude=0.4),
]
# Joints 8–32 of LONG: the trajectories of the joints they copy, the wrist's gain and friction.
SPEC_JOINTS_LONG = SPEC_JOINTS + [
    dict(SPEC_JOINTS[1 + (k - 7) % 6], kd=5, fc=0.2, fv=0.05, d=0.1) for k in range(7, 32)
]


def num(x):
    """6 significant digits, π/2 in full; no "-0"."""
    if abs(abs(x) - HALF_PI) < 1e-15:
        return repr(math.copysign(HALF_PI, x))
    if abs(x) < 1e-12:
        return "0"
    s = f"{x:.6g}"
    return "0" if s in ("0", "-0") else s


def vec(v):
    return " ".join(num(x) for x in v)


def rpy_matrix(r, p, y):
    """URDF: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def box_inertia(mass, length, width, along):
    """The inertia about its centre of a box, long side `length` along the link axis `along`
    (x, y or z), the other two sides `width` and 0.8·`width` (in axis order): three distinct
    principal moments."""
    k = along.index(1)
    sides = [0.0, 0.0, 0.0]
    sides[k] = length
    others = [i for i in range(3) if i != k]
    sides[others[0]], sides[others[1]] = width, 0.8 * width
    return [[mass / 12.0 * sum(sides[m] ** 2 for m in range(3) if m != i) if i == j else 0.0
             for j in range(3)] for i in range(3)]


def rotate(R, I):
    RI = [[sum(R[i][k] * I[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return [[sum(RI[i][k] * R[j][k] for k in range(3)) for j in range(3)] for i in range(3)]


def inertial(index, spec):
    """The <inertial> element of link `index` (1-based) for `spec`."""
    n = math.sqrt(sum(c * c for c in spec["along"]))
    u = [c / n for c in spec["along"]]
    com = [0.5 * spec["length"] * u[i] + spec["offset"][i] for i in range(3)]
    I = box_inertia(spec["mass"], spec["length"], spec["width"], spec["along"])
    if index % 2 == 1:
        rpy = spec["irpy"]   # the tensor as stated, turned about the centre by the rpy
    else:
        I = rotate(rpy_matrix(*spec["irpy"]), I)   # the rotated tensor written out
        rpy = (0.0, 0.0, 0.0)
    return (f'    <inertial>\n'
            f'      <origin xyz="{vec(com)}" rpy="{vec(rpy)}"/>\n'
            f'      <mass value="{num(spec["mass"])}"/>\n'
            f'      <inertia ixx="{num(I[0][0])}" ixy="{num(I[0][1])}" ixz="{num(I[0][2])}" '
            f'iyy="{num(I[1][1])}" iyz="{num(I[1][2])}" izz="{num(I[2][2])}"/>\n'
            f'    </inertial>\n')


def tool_inertial():
    m, w = TOOL["mass"], TOOL["width"]
    i = m / 12.0 * 2 * w * w
    return (f'    <inertial>\n'
            f'      <origin xyz="0 0 0.02" rpy="0 0 0"/>\n'
            f'      <mass value="{num(m)}"/>\n'
            f'      <inertia ixx="{num(i)}" ixy="0" ixz="0" iyy="{num(i)}" iyz="0" '
            f'izz="{num(i)}"/>\n'
            f'    </inertial>\n')


def urdf(name, joints, comment):
    out = ['<?xml version="1.0"?>\n',
           f'<!-- {comment} Written by make_chains.py (deterministic); do not edit. -->\n',
           f'<robot name="{name}">\n',
           '  <link name="base_link"/>\n']
    parent = "base_link"
    for k, spec in enumerate(joints, start=1):
        kind = spec.get("kind", "revolute")
        lower = spec.get("lower", -spec.get("limit", 0.0))
        upper = spec.get("upper", spec.get("limit", 0.0))
        effort, velocity = (100.0, 2.0) if kind == "revolute" else (500.0, 0.5)
        out.append(f'  <joint name="joint_{k}" type="{kind}">\n'
                   f'    <parent link="{parent}"/>\n'
                   f'    <child link="link_{k}"/>\n'
                   f'    <origin xyz="{vec(spec["xyz"])}" rpy="{vec(spec["rpy"])}"/>\n'
                   f'    <axis xyz="{vec(spec["axis"])}"/>\n'
                   f'    <limit lower="{num(lower)}" upper="{num(upper)}" '
                   f'effort="{num(effort)}" velocity="{num(velocity)}"/>\n'
                   f'  </joint>\n')
        out.append(f'  <link name="link_{k}">\n{inertial(k, spec)}  </link>\n')
        parent = f"link_{k}"
    last = joints[-1]
    n = math.sqrt(sum(c * c for c in last["along"]))
    tip = [last["length"] * c / n for c in last["along"]]
    out.append(f'  <joint name="tool_joint" type="fixed">\n'
               f'    <parent link="{parent}"/>\n'
               f'    <child link="tool"/>\n'
               f'    <origin xyz="{vec(tip)}" rpy="0 0 0"/>\n'
               f'  </joint>\n')
    out.append(f'  <link name="tool">\n{tool_inertial()}  </link>\n')
    out.append('</robot>\n')
    return "".join(out)


def wrap(head, items, indent, width=100):
    """`head` then the comma-separated `items`, lines broken before `width`, continuation lines
    indented by `indent` spaces; ends with ";"."""
    lines, line = [], head
    for k, item in enumerate(items):
        piece = item + ("," if k + 1 < len(items) else ";")
        if len(line) + 1 + len(piece) > width and line.strip():
            lines.append(line.rstrip())
            line = " " * indent
        line += (" " if line.strip() and not line.endswith((" ", "[")) else "") + piece
    lines.append(line)
    return "\n".join(lines) + "\n"


def spec(n):
    """The robot spec of controller (95) on chain_n.urdf."""
    joints = SPEC_JOINTS_LONG[:n]
    ks = range(1, n + 1)
    name = f"Chain{n}Smooth"
    out = [f"/// Synthetic {n}-joint chain (`chain_{n}.urdf`, written by make_chains.py) with controller\n",
           "/// (95), as `generated/specs/panda_95.lac` is: the scaling benchmark's spec for n = "
           f"{n}.\n",
           "/// Written by make_chains.py (deterministic); do not edit.\n",
           f"pub robot {name} {{\n",
           f'    urdf "chain_{n}.urdf"\n',
           wrap("        joints [", [f"joint_{k}" for k in ks], 16)[:-2] + "];\n",
           "    params standard within 50%;\n"]
    out.append(wrap("    alpha", [f"fc{k}, fv{k}" for k in ks], 10))
    out.append(wrap("    friction [", [f"fc{k} * sgn(dq{k}) + fv{k} * dq{k}" for k in ks], 14)[:-2]
               + "];\n")
    out.append(wrap("    theta", [f"d{k} >= 0, w{k} >= 0" for k in ks], 10))
    for k in ks:
        out.append(f"    nonlinear {k}: [d{k}] * [sgn(dq{k}) * exp(-dq{k}^2 * w{k})] "
                   f"bounds g: [{{d{k}: 1}}], h: [{{w{k}: dq{k}^2}}], hbar: 1;\n")
    out.append(f"    lambda [{', '.join('5' for _ in ks)}];\n")
    out.append(f"    kd [{', '.join(str(j['kd']) for j in joints)}];\n")
    out.append("    gains a [1], alpha [1], beta [1];\n")
    out.append(f"    law smooth(eps = [{', '.join('0.05' for _ in ks)}]);\n")
    truth = [f"fc{k} = {num(j['fc'])}, fv{k} = {num(j['fv'])}" for k, j in zip(ks, joints)]
    truth += [f"d{k} = {num(j['d'])}, w{k} = 100" for k, j in zip(ks, joints)]
    out.append(wrap("    truth", truth, 8))

    def desired(k, j):
        a = j["amplitude"]
        wave = f"{num(abs(a))} * (1 - cos(t))"
        if j["offset"] == 0:
            return f"q{k} = {wave}" if a > 0 else f"q{k} = -{wave}"
        return f"q{k} = {num(j['offset'])} {'+' if a > 0 else '-'} {wave}"

    out.append(wrap("    desired", [desired(k, j) for k, j in zip(ks, joints)], 8))
    out.append("}\n")
    return "".join(out)


def main():
    for n in SIZES + LONG_SIZES:
        path = os.path.join(HERE, f"chain_{n}.urdf")
        if n <= len(MASTER):
            what = (f"Synthetic {n}-joint revolute chain: the first {n} joints of the "
                    f"7-joint master arm, with a fixed tool.")
        else:
            what = (f"Synthetic {n}-joint revolute chain: the 7-joint master arm and its joints "
                    f"2-7 repeated, smaller and lighter, with a fixed tool.")
        text = urdf(f"chain_{n}", LONG[:n], what)
        with open(path, "w") as f:
            f.write(text)
        print(f"{os.path.relpath(path)}: {n} revolute joints, {len(text)} bytes")
        path = os.path.join(HERE, f"chain_{n}_95.lac")
        text = spec(n)
        with open(path, "w") as f:
            f.write(text)
        print(f"{os.path.relpath(path)}: controller (95), {len(text)} bytes")
    path = os.path.join(HERE, "chain_rp.urdf")
    text = urdf("chain_rp", RP, "Synthetic revolute-prismatic-revolute-prismatic chain, "
                "with a fixed tool.")
    with open(path, "w") as f:
        f.write(text)
    print(f"{os.path.relpath(path)}: R-P-R-P, {len(text)} bytes")


if __name__ == "__main__":
    main()
