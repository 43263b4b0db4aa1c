#!/usr/bin/env python3
"""An independent plant: the emitted C of the Panda and UR5 specs run on MuJoCo.

For each spec in SPECS (`generated/specs/NAME.lac`, its C in `generated/c/NAME.{h,c}`):
1. the model check (`check.py`): MuJoCo's mass matrix, bias and inverse dynamics of the robot
   built from the spec's URDF (`plant.py`) against the emitted `P_inertia` and `P_bias` at the
   spec's truth, without and with a PAYLOAD_KG point mass at the last link's origin;
2. the closed loop (`loop.py`): the emitted `P_step` at 1 kHz on MuJoCo for 20 s, without and
   with the payload;
3. the project's own simulation of the run without payload (`lipgen.py`).
It writes `results.json` and `results.md` next to itself (`report.py`). Not part of
`cargo test`; see README.md in this folder for the commands and the versions.
"""

import argparse
import os
import platform
import subprocess
import tempfile

import mujoco
import numpy as np

import check
import emitted as emitted_c
import lipgen
import loop
import plant
import report
import spec as specs

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
SPECS = ["panda_95", "panda_97", "ur5_95"]
PAYLOAD_KG = 3.0
SEED = 20261222
STATES = 100


def _relative(path):
    return os.path.relpath(path, REPO)


def _with_payload(emitted, theta, mass):
    """θ with the payload: the last joint's mass m_n + mass (its m·c and inertia unchanged)."""
    theta = theta.copy()
    theta[emitted.params.index(f"m_{emitted.n}")] += mass
    return theta


def _mujoco_rows(name, spec, emitted, friction, limits, args):
    """MuJoCo's rows of one spec, without and with payload, and the unloaded trajectory."""
    rows, unloaded = [], None
    for mass in (0.0, PAYLOAD_KG):
        model = plant.rigid_body_model(spec)
        if mass:
            plant.add_point_mass(model, mass)
        t, errors, torques = loop.closed_loop(model, emitted, friction, args.time,
                                              args.integrator)
        if not mass:
            unloaded = (t, errors, torques)
        rows.append({"spec": name, "payload_kg": mass, "simulator": "MuJoCo",
                     "torque_limits": limits, **loop.summary(t, errors, torques, limits)})
        print(f"  MuJoCo, payload {mass:g} kg: peak |q̃| last quarter "
              f"{max(rows[-1]['max_abs_error_last_quarter']) * 1e3:.2f} mrad")
    return rows, unloaded


def _lipgen_rows(name, spec, limits, mujoco_run, args):
    """lipgen's rows of one spec: the run without payload (with its sample-by-sample distance
    to MuJoCo's run) and the payload row it cannot run."""
    document, t, errors, torques = lipgen.simulate(args.lipgen, REPO, _relative(spec.path),
                                                   loop.DT, args.time)
    row = {"spec": name, "payload_kg": 0.0, "simulator": "lipgen", "torque_limits": limits,
           **loop.summary(t, errors, torques, limits)}
    _agree(document, row)
    mt, merrors, mtorques = mujoco_run
    if mt.shape != t.shape or np.abs(mt - t).max() > 1e-9:
        raise RuntimeError("lipgen's samples are not at MuJoCo's times")
    row["max_abs_error_difference_to_mujoco"] = np.abs(errors - merrors).max(axis=0).tolist()
    row["max_abs_torque_difference_to_mujoco"] = np.abs(torques - mtorques).max(axis=0).tolist()
    print(f"  lipgen: peak |q̃| last quarter {max(row['max_abs_error_last_quarter']) * 1e3:.2f} "
          f"mrad; farthest from MuJoCo's q̃ "
          f"{max(row['max_abs_error_difference_to_mujoco']) * 1e3:.3f} mrad")
    return [row, {"spec": name, "payload_kg": PAYLOAD_KG, "simulator": "lipgen",
                  "note": "not run: `lipgen simulate --theta` keeps m_n inside the spec's box "
                          "(within 50% of the URDF's), and m_n + 3 kg is outside it"}]


def _runs(name, spec, emitted, friction, limits, args):
    """The closed-loop rows of one spec: MuJoCo without and with payload, lipgen without."""
    rows, unloaded = _mujoco_rows(name, spec, emitted, friction, limits, args)
    if args.lipgen is not None:
        rows += _lipgen_rows(name, spec, limits, unloaded, args)
    return rows


def _agree(document, row):
    """lipgen's own JSON figures equal those computed from its CSV trajectory."""
    for i, joint in enumerate(document["joints"]):
        for mine, theirs in ((row["max_abs_error_second_half"][i], joint["max_abs_error"]),
                             (row["peak_abs_torque"][i], joint["max_abs_torque"])):
            if abs(mine - theirs) > 1e-12 * max(1.0, abs(theirs)):
                raise RuntimeError(f"lipgen's CSV gives {mine}, its JSON {theirs}")


def _robot(name, args, build):
    spec = specs.read(os.path.join(REPO, "generated", "specs", f"{name}.lac"))
    emitted = emitted_c.Emitted(args.c_dir, name, build)
    friction = plant.Friction(emitted)
    checks = []
    for mass in (0.0, PAYLOAD_KG):
        model = plant.rigid_body_model(spec)
        if mass:
            plant.add_point_mass(model, mass)
        theta = _with_payload(emitted, emitted.truth, mass)
        rng = np.random.default_rng(SEED)  # the same states for each spec and payload
        worst = check.model_check(model, emitted, friction, theta, args.states, rng)
        checks.append({"spec": name, "payload_kg": mass, "states": args.states, **worst})
        print(f"{name}, payload {mass:g} kg: model check {worst}")
    return checks, _runs(name, spec, emitted, friction, specs.efforts(spec), args)


def _cc_version():
    return subprocess.run(["cc", "--version"], check=True, capture_output=True,
                          text=True).stdout.splitlines()[0]


def _meta(args):
    return {
        "versions": {"mujoco": mujoco.__version__, "numpy": np.__version__,
                     "python": platform.python_version(), "cc": _cc_version(),
                     "lipgen": lipgen.version(args.lipgen) if args.lipgen else None},
        "seed": SEED, "states": args.states, "rate_bound": check.RATE,
        "dt": loop.DT, "substeps": loop.SUBSTEPS, "time": args.time,
        "integrator": args.integrator,
        "payload_kg": PAYLOAD_KG,
        "payload": "a point mass at the origin of the last joint's body: MuJoCo's body_mass, "
                   "body_ipos, body_inertia and body_iquat recomposed, then mj_setConst",
        "windows": {"second_half": "t >= time/2 (lipgen's window)",
                    "last_quarter": "t >= 3*time/4"},
        "c_compile": "cc -O2 -shared -fPIC NAME.c -lm",
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", default=SPECS, help="specs to run (default: all)")
    parser.add_argument("--lipgen", type=os.path.abspath,
                        default=os.path.join(REPO, "target", "release", "lipgen"),
                        help="the lipgen binary (default: target/release/lipgen)")
    parser.add_argument("--no-lipgen", dest="lipgen", action="store_const", const=None,
                        help="skip the project's own simulation")
    parser.add_argument("--c-dir", default=os.path.join(REPO, "generated", "c"))
    parser.add_argument("--time", type=float, default=loop.TIME)
    parser.add_argument("--integrator", choices=sorted(loop.INTEGRATORS), default="RK4",
                        help="MuJoCo's integrator in the closed loop (default: RK4)")
    parser.add_argument("--states", type=int, default=STATES)
    parser.add_argument("--out", default=HERE, help="where results.json and .md go")
    args = parser.parse_args()
    if args.lipgen is not None and not os.path.isfile(args.lipgen):
        parser.error(f"no lipgen at {args.lipgen}: build it (`cargo build --release --features "
                     "cli --bin lipgen`), name one with --lipgen, or pass --no-lipgen")
    results = {"meta": _meta(args), "model_check": [], "runs": []}
    with tempfile.TemporaryDirectory() as build:
        for name in args.names:
            checks, runs = _robot(name, args, build)
            results["model_check"] += checks
            results["runs"] += runs
    report.write(results, args.out)
    print(f"wrote results.json and results.md in {args.out}")


if __name__ == "__main__":
    main()
