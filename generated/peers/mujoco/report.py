"""results.json (every figure, full precision) and results.md (the tables a person reads)."""

import json
import os


def _joints(values, scale, digits):
    return " ".join(f"{v * scale:.{digits}f}" for v in values)


def _check_table(checks):
    lines = ["| spec | payload | M (`mj_fullM`) | bias (`qfrc_bias`) | inverse dynamics "
             "(`mj_inverse`) | friction |", "|---|---|---|---|---|---|"]
    for c in checks:
        lines.append(f"| {c['spec']} | {c['payload_kg']:g} kg | {c['inertia']:.1e} | "
                     f"{c['bias']:.1e} | {c['inverse_dynamics']:.1e} | {c['friction']:.1e} |")
    return lines


def _run_table(runs, time):
    lines = [f"| spec | payload | simulator "
             f"| max \\|q̃\\| per joint, t ≥ {0.75 * time:g} s (mrad) | "
             f"max \\|q̃\\| per joint, t ≥ {0.5 * time:g} s (mrad) | peak \\|τ\\| per joint (N·m) "
             "| samples with a τ at its limit |",
             "|---|---|---|---|---|---|---|"]
    for r in runs:
        head = f"| {r['spec']} | {r['payload_kg']:g} kg | {r['simulator']} |"
        if r.get("max_abs_error_last_quarter") is None:
            lines.append(f"{head} {r['note']} | | | |")
            continue
        lines.append(f"{head} {_joints(r['max_abs_error_last_quarter'], 1e3, 2)} | "
                     f"{_joints(r['max_abs_error_second_half'], 1e3, 2)} | "
                     f"{_joints(r['peak_abs_torque'], 1.0, 1)} | "
                     f"{sum(r['samples_at_torque_limit'])} |")
    return lines


def _worst(values, scale, digits):
    """The largest of the per-joint `values` and its joint (1-based)."""
    joint = max(range(len(values)), key=lambda i: values[i])
    return f"{values[joint] * scale:.{digits}f} (joint {joint + 1})"


def _summary_table(runs, time):
    lines = [f"| spec | payload | simulator | max \\|q̃\\|, t ≥ {0.75 * time:g} s (mrad) "
             f"| max \\|q̃\\|, t ≥ {0.5 * time:g} s (mrad) | peak \\|τ\\| (N·m) |",
             "|---|---|---|---|---|---|"]
    for r in runs:
        head = f"| {r['spec']} | {r['payload_kg']:g} kg | {r['simulator']} |"
        if r.get("max_abs_error_last_quarter") is None:
            lines.append(f"{head} not run | | |")
            continue
        lines.append(f"{head} {_worst(r['max_abs_error_last_quarter'], 1e3, 2)} | "
                     f"{_worst(r['max_abs_error_second_half'], 1e3, 2)} | "
                     f"{_worst(r['peak_abs_torque'], 1.0, 1)} |")
    return lines


def _distance_table(runs):
    lines = ["| spec | max \\|q̃_MuJoCo − q̃_lipgen\\| per joint (mrad) | "
             "max \\|τ_MuJoCo − τ_lipgen\\| per joint (N·m) |", "|---|---|---|"]
    for r in runs:
        if "max_abs_error_difference_to_mujoco" in r:
            q = _joints(r["max_abs_error_difference_to_mujoco"], 1e3, 3)
            tau = _joints(r["max_abs_torque_difference_to_mujoco"], 1.0, 3)
            lines.append(f"| {r['spec']} | {q} | {tau} |")
    return lines


def markdown(results):
    """The two tables with a line on how they were made."""
    meta = results["meta"]
    v = meta["versions"]
    return "\n".join([
        "# The emitted C on MuJoCo",
        "",
        f"Written by `run.py` (MuJoCo {v['mujoco']}, numpy {v['numpy']}, Python {v['python']}, "
        f"{v['cc']}, {v['lipgen']}).",
        "",
        f"## Model check ({meta['states']} random states, seed {meta['seed']})",
        "",
        "Largest relative difference, max|MuJoCo − emitted| / max|emitted| per state, at the "
        "spec's truth (with the payload: m_n + 3 kg in the emitted model).",
        "",
        *_check_table(results["model_check"]),
        "",
        f"## Closed loop ({meta['time']:g} s at {1 / meta['dt']:g} Hz, from rest at q_d(0))",
        "",
        f"MuJoCo: the emitted `P_step` every {meta['dt'] * 1e3:g} ms, τ held over "
        f"{meta['substeps']} {meta['integrator']} steps of "
        f"{meta['dt'] / meta['substeps'] * 1e3:g} ms, the spec's "
        "friction at its truth as `qfrc_applied`. lipgen: `lipgen simulate SPEC --dt "
        f"{meta['dt']:g} --time {meta['time']:g}` (the spec's own model at its truth, RK4, 4 "
        "steps per sample). The payload is a "
        f"{meta['payload_kg']:g} kg point mass at the origin of the last joint's link. "
        "τ is clipped to the URDF's efforts by the controller.",
        "",
        *_run_table(results["runs"], meta["time"]),
        "",
        "The same runs, the worst joint of each:",
        "",
        *_summary_table(results["runs"], meta["time"]),
        "",
        "## The two plants, sample by sample (no payload)",
        "",
        "The largest distance between the two runs at the same sample, over the whole run.",
        "",
        *_distance_table(results["runs"]),
        "",
    ])


def write(results, directory):
    """results.json and results.md into `directory`."""
    with open(os.path.join(directory, "results.json"), "w") as f:
        json.dump(results, f, indent=1, sort_keys=True)
        f.write("\n")
    with open(os.path.join(directory, "results.md"), "w") as f:
        f.write(markdown(results))
