"""The closed loop on MuJoCo: the emitted `P_step` sampled every DT with τ held between samples.

From rest at q_d(0) (`P_desired(0)`), every DT = 1 ms the controller reads the plant's q, q̇ and
the spec's q_d, q̇_d, q̈_d at that sample's time and returns τ (`P_step`, which clips τ to the
URDF's efforts and integrates its estimates over DT). The plant then takes SUBSTEPS MuJoCo steps
of DT/SUBSTEPS with τ held (zero-order hold) and the spec's friction, at each substep's q̇, as an
opposing `qfrc_applied`: qfrc_applied = τ − τ_f(q̇). MuJoCo's RK4 integrator unless told
otherwise (`INTEGRATORS`).
"""

import mujoco
import numpy as np

DT = 0.001
SUBSTEPS = 4
TIME = 20.0
INTEGRATORS = {"RK4": mujoco.mjtIntegrator.mjINT_RK4, "Euler": mujoco.mjtIntegrator.mjINT_EULER,
               "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST}


def closed_loop(model, emitted, friction, time=TIME, integrator="RK4"):
    """q̃ = q − q_d and τ at each sample: (t, errors, torques), arrays of samples × joints."""
    model.opt.timestep = DT / SUBSTEPS
    model.opt.integrator = INTEGRATORS[integrator]
    data = mujoco.MjData(model)
    data.qpos[:] = emitted.desired(0.0)[0]
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    controller = emitted.controller()
    samples = int(round(time / DT))
    t = np.arange(samples) * DT
    errors, torques = np.zeros((samples, emitted.n)), np.zeros((samples, emitted.n))
    for k in range(samples):
        desired = emitted.desired(t[k])
        q, dq = data.qpos.copy(), data.qvel.copy()
        tau = emitted.step(controller, q, dq, desired, DT)
        errors[k], torques[k] = q - desired[0], tau
        for _ in range(SUBSTEPS):
            data.qfrc_applied[:] = tau - friction(data.qvel)
            mujoco.mj_step(model, data)
        if not np.all(np.isfinite(data.qpos)):
            raise RuntimeError(f"the plant diverged at t = {t[k]:.3f} s")
    return t, errors, torques


def summary(t, errors, torques, limits):
    """Per joint: max |q̃| over t ≥ T/2 and over the last quarter, peak |τ|, samples at a limit."""
    end = t[-1] + (t[1] - t[0])
    half, quarter = t >= end / 2, t >= 0.75 * end
    at_limit = np.isclose(np.abs(torques), limits, rtol=0.0, atol=1e-9)
    return {
        "max_abs_error_second_half": np.abs(errors[half]).max(axis=0).tolist(),
        "max_abs_error_last_quarter": np.abs(errors[quarter]).max(axis=0).tolist(),
        "peak_abs_torque": np.abs(torques).max(axis=0).tolist(),
        "samples_at_torque_limit": at_limit.sum(axis=0).astype(int).tolist(),
    }
