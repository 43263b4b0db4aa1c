"""The plant: MuJoCo's rigid-body model of a robot, built from the same URDF as the spec.

What is changed on the way in, so that the plant is the rigid-body model the spec describes:
- every `<visual>` and `<collision>` is dropped (no meshes to find, no contacts);
- each joint the spec locks becomes `type="fixed"` (the Panda's fingers, at q = 0, the
  configuration the spec folds them in at), and MuJoCo fuses the fixed links into their
  parents (its URDF default `fusestatic`), as the spec folds them into the joint's body;
- MuJoCo's own joint damping, armature and dry friction (from the URDF's `<dynamics>`) are 0;
- the constraint solver is disabled (no joint-limit or contact forces); gravity −9.81 z.
The plant's joint friction is the spec's, applied by `Plant.friction` from the true values.
"""

import re

import mujoco
import numpy as np


def _plain_urdf(path, locked):
    """The URDF's text without meshes, with the locked joints fixed."""
    with open(path) as f:
        text = f.read()
    text = re.sub(r"<visual\b.*?</visual>", "", text, flags=re.S)
    text = re.sub(r"<collision\b.*?</collision>", "", text, flags=re.S)
    for joint in locked:
        text, count = re.subn(rf'(<joint\s+name="{re.escape(joint)}"\s+type=")\w+(")',
                              r"\1fixed\2", text)
        if count != 1:
            raise ValueError(f"{path}: cannot lock joint {joint!r}")
    return text


def rigid_body_model(spec):
    """The MjModel of the spec's robot (see the module doc), its dofs in the spec's joint order."""
    model = mujoco.MjModel.from_xml_string(_plain_urdf(spec.urdf, spec.locked))
    names = [model.joint(i).name for i in range(model.njnt)]
    if names != spec.joints or model.nv != len(spec.joints):
        raise ValueError(f"{spec.urdf}: MuJoCo's joints {names} are not the spec's {spec.joints}")
    model.dof_damping[:] = 0.0
    model.dof_armature[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    model.opt.gravity[:] = [0.0, 0.0, -9.81]
    return model


def add_point_mass(model, mass):
    """A point `mass` at the origin of the last joint's body (its frame), folded into that body.

    The body's mass, centre of mass (`body_ipos`) and principal inertia (`body_inertia`,
    `body_iquat`) are recomposed by the parallel-axis theorem, then `mj_setConst` recomputes
    what MuJoCo derives from them. In the spec's standard parameters of that joint this is
    m_n + mass with m·c and the inertia about the joint's origin unchanged.
    """
    body = model.jnt_bodyid[model.njnt - 1]
    m0, c0 = model.body_mass[body], model.body_ipos[body].copy()
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, model.body_iquat[body])
    rotation = rotation.reshape(3, 3)
    inertia = rotation @ np.diag(model.body_inertia[body]) @ rotation.T
    total = m0 + mass
    com = m0 * c0 / total

    def shift(m, r):
        return m * (r @ r * np.eye(3) - np.outer(r, r))

    inertia = inertia + shift(m0, c0 - com) + shift(mass, -com)
    principal, axes = np.linalg.eigh(inertia)
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, axes.flatten())
    model.body_mass[body] = total
    model.body_ipos[body] = com
    model.body_inertia[body] = principal
    model.body_iquat[body] = quat
    mujoco.mj_setConst(model, mujoco.MjData(model))
    return model


class Friction:
    """The spec's joint friction with its true values: fc·sgn(q̇) + fv·q̇ + d·sgn(q̇)·exp(−w·q̇²).

    Per joint i the parameters `fc{i}`, `fv{i}`, `d{i}`, `w{i}` (1-based), read by name from the
    truth of the emitted C; a torque that opposes q̇ is subtracted from the joint's torque.
    """

    def __init__(self, emitted):
        def values(symbol):
            return np.array([emitted.parameter(emitted.truth, f"{symbol}{i + 1}")
                             for i in range(emitted.n)])

        self.fc, self.fv, self.d, self.w = (values(s) for s in ("fc", "fv", "d", "w"))

    def __call__(self, dq):
        sign = np.sign(dq)
        return self.fc * sign + self.fv * dq + self.d * sign * np.exp(-self.w * dq * dq)
