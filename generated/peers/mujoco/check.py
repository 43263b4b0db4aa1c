"""The model check: MuJoCo's M, bias and inverse dynamics against the emitted model's.

At random states (q uniform within the URDF's joint ranges, q̇ and q̈ uniform in ±RATE) the
peer compares
- `mj_fullM` with `P_inertia(q, θ)`,
- `qfrc_bias` with `P_bias(q, q̇, θ)` = C(q, q̇)·q̇ + g(q),
- `mj_inverse`'s `qfrc_inverse` with `P_inertia·q̈ + P_bias` (no friction on either side:
  MuJoCo's passive forces are 0, the spec's friction is left out),
- the plant's friction (`plant.Friction`, written from the spec's formula) with `P_friction`,
at θ = the spec's truth (with a payload: m_n + its mass). Each figure is the largest over the
states of max|difference| / max|emitted value| at that state.
"""

import mujoco
import numpy as np

RATE = 2.0


def _relative(mine, theirs):
    return float(np.abs(mine - theirs).max() / max(np.abs(theirs).max(), 1e-300))


def _state(model, rng):
    low, high = model.jnt_range[:, 0], model.jnt_range[:, 1]
    q = rng.uniform(low, high)
    return q, rng.uniform(-RATE, RATE, model.nv), rng.uniform(-RATE, RATE, model.nv)


def _one(model, data, emitted, friction, theta, q, dq, ddq):
    """The four relative errors at one state."""
    data.qpos[:], data.qvel[:], data.qacc[:] = q, dq, ddq
    mujoco.mj_forward(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    bias = data.qfrc_bias.copy()
    data.qacc[:] = ddq
    mujoco.mj_inverse(model, data)
    inertia, emitted_bias = emitted.inertia(q, theta), emitted.bias(q, dq, theta)
    return {
        "inertia": _relative(full, inertia),
        "bias": _relative(bias, emitted_bias),
        "inverse_dynamics": _relative(data.qfrc_inverse, inertia @ ddq + emitted_bias),
        "friction": _relative(friction(dq), emitted.friction(q, dq, theta)),
    }


def model_check(model, emitted, friction, theta, states, rng):
    """The largest relative error of each quantity over `states` random states."""
    data = mujoco.MjData(model)
    worst = {}
    for _ in range(states):
        for name, value in _one(model, data, emitted, friction, theta, *_state(model, rng)).items():
            worst[name] = max(worst.get(name, 0.0), value)
    return worst
