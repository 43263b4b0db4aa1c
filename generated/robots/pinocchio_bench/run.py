#!/usr/bin/env python3
"""Time Pinocchio's rnea and computeJointTorqueRegressor per call, from C++ (issue 13).

What it does (README.md beside this file has the commands and the results):

1. builds the models with Pinocchio's Python bindings from the URDFs — the Panda with its two
   finger joints locked at 0 (``buildReducedModel``, as ``../fixtures.py`` does), the UR5 and
   the synthetic chains ``../synthetic/chain_N.urdf`` (N = 2, 3, 4, 6, 7; written by
   ``../synthetic/make_chains.py``) — and saves each with ``Model.saveToText`` into the build
   directory;
2. compiles ``bench.cpp`` against the headers of the installed ``pin`` wheel (its cmeel
   prefix, found from the ``pinocchio`` module) in three variants, with g++:
   ``native``  header-only, ``-O3 -DNDEBUG -march=native`` (every algorithm compiled here,
               for this CPU: the fastest Pinocchio can be on this machine);
   ``O3``      header-only, ``-O3 -DNDEBUG`` (CMake's Release flags, portable x86-64);
   ``wheel``   ``-O3 -DNDEBUG`` with ``PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION`` (what CMake's
               ``pinocchio::pinocchio`` target defines): rnea and the regressor are the
               wheel's precompiled instantiations in ``libpinocchio_default.so``;
3. runs every variant on every model ``--repeats`` times, interleaved (variant × robot in
   order, then again), each run timing ``--rounds`` rounds of ``--states`` calls on states
   drawn in memory beforehand; a robot's number is the fastest round over all its runs
   (``fastest``) and the median over its runs of each run's median round (``median``);
4. fits time ∝ n^k on the synthetic chains (least squares in log-log, fastest and median);
5. checks each binary's τ and Y at its state 0 against the Python bindings (≤ 1e-12
   relative), so what is timed computes what the fixtures hold;
6. writes ``timings.json`` beside this file: one entry per (variant, robot) with n,
   rnea_ns and regressor_ns (fastest, median, and the spread of the runs' medians), plus
   machine notes (CPU, cores, load averages, compiler, flags, versions).

Run from the repository root (or anywhere), with the wheel and its Eigen headers installed:
    pip install pin==4.1.0 numpy cmeel-eigen
    python3 generated/robots/pinocchio_bench/run.py [--repeats 3] [--rounds 200]
        [--states 1000] [--variants native,O3,wheel] [--build DIR] [--compile-only]
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
ROBOTS_DIR = os.path.dirname(HERE)

ROBOTS = [
    # (label, URDF relative to generated/robots, joints to lock at 0)
    ("chain_2", "synthetic/chain_2.urdf", []),
    ("chain_3", "synthetic/chain_3.urdf", []),
    ("chain_4", "synthetic/chain_4.urdf", []),
    ("chain_6", "synthetic/chain_6.urdf", []),
    ("chain_7", "synthetic/chain_7.urdf", []),
    ("ur5", "ur5/ur5_robot.urdf", []),
    ("panda", "panda/panda.urdf", ["panda_finger_joint1", "panda_finger_joint2"]),
]

COMMON = ["-std=c++17", "-O3", "-DNDEBUG"]
VARIANTS = {
    "native": dict(flags=COMMON + ["-march=native"], instantiation=False,
                   note="header-only: rnea and the regressor compiled here, for this CPU"),
    "O3": dict(flags=COMMON, instantiation=False,
               note="header-only: rnea and the regressor compiled here, portable x86-64"),
    "wheel": dict(flags=COMMON, instantiation=True,
                  note="PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: rnea and the regressor are "
                       "the wheel's precompiled code in libpinocchio_default.so"),
}
# What pinocchio's CMake targets define (lib/cmake/pinocchio/pinocchioTargets.cmake).
DEFINES = ["-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
           "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12"]


def cmeel_prefix():
    """The wheel's install prefix: .../cmeel.prefix, above .../lib/pythonX.Y/site-packages."""
    path = os.path.dirname(os.path.abspath(pin.__file__))
    while os.path.basename(path) != "cmeel.prefix":
        parent = os.path.dirname(path)
        if parent == path:
            sys.exit("cannot find the cmeel prefix of the pin wheel (pip install pin)")
        path = parent
    return path


def compile_variant(name, prefix, build, cxx):
    spec = VARIANTS[name]
    out = os.path.join(build, f"bench_{name}")
    src = os.path.join(HERE, "bench.cpp")
    cmd = ([cxx] + spec["flags"] + DEFINES
           + (["-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION"] if spec["instantiation"] else [])
           + ["-Wno-deprecated-declarations"]  # the serialization headers' own warnings
           + [f"-I{prefix}/include", f"-I{prefix}/include/eigen3", src, "-o", out,
              f"-L{prefix}/lib", f"-Wl,-rpath,{prefix}/lib", "-lpinocchio_default",
              "-lboost_serialization"])
    if not (os.path.exists(out) and os.path.getmtime(out) > os.path.getmtime(src)):
        print(f"compiling {name}: {' '.join(spec['flags'])}"
              f"{' -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION' if spec['instantiation'] else ''}",
              flush=True)
        t0 = time.time()
        subprocess.run(cmd, check=True)
        print(f"  {time.time() - t0:.0f} s", flush=True)
    # Which algorithms does the binary take from the library? (the `wheel` variant: both)
    undefined = subprocess.run(["nm", "-C", "--undefined-only", out], check=True,
                               capture_output=True, text=True).stdout
    from_library = [alg for alg, symbol in (("rnea", "pinocchio::impl::rnea<"),
                                            ("regressor", "computeJointTorqueRegressor<"))
                    if symbol in undefined]
    assert bool(from_library) == spec["instantiation"], (name, from_library)
    return out, from_library


def write_models(build):
    models = {}
    for label, urdf, locked in ROBOTS:
        full = pin.buildModelFromUrdf(os.path.join(ROBOTS_DIR, urdf))
        if locked:
            model = pin.buildReducedModel(full, [full.getJointId(j) for j in locked],
                                          pin.neutral(full))
        else:
            model = full
        path = os.path.join(build, f"{label}.txt")
        model.saveToText(path)
        models[label] = (model, path)
    return models


def cross_check(model, result):
    c = result["check"]
    q, v, a = (np.array(c[k]) for k in ("q", "v", "a"))
    data = model.createData()
    tau = pin.rnea(model, data, q, v, a)
    Y = pin.computeJointTorqueRegressor(model, data, q, v, a)
    Yc = np.array(c["Y_column_major"]).reshape(Y.shape, order="F")
    for got, want in ((np.array(c["tau"]), tau), (Yc, Y)):
        err = np.abs(got - want).max() / max(1.0, np.abs(want).max())
        assert err <= 1e-12, (result["robot"], err)


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--rounds", type=int, default=200)
    ap.add_argument("--states", type=int, default=1000)
    ap.add_argument("--variants", default="native,O3,wheel")
    ap.add_argument("--build", default=os.path.join(HERE, "build"),
                    help="scratch directory for the binaries and models (default: ./build)")
    ap.add_argument("--cxx", default="g++")
    ap.add_argument("--out", default=os.path.join(HERE, "timings.json"))
    ap.add_argument("--compile-only", action="store_true",
                    help="only build the binaries (e.g. under `nice`, then time without it)")
    args = ap.parse_args()
    variants = args.variants.split(",")
    os.makedirs(args.build, exist_ok=True)

    prefix = cmeel_prefix()
    binaries = {v: compile_variant(v, prefix, args.build, args.cxx) for v in variants}
    if args.compile_only:
        return
    models = write_models(args.build)

    load_before = os.getloadavg()
    started = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    runs = {}
    for rep in range(args.repeats):
        for v in variants:
            for label, _, _ in ROBOTS:
                model, path = models[label]
                cmd = [binaries[v][0], path, label, "--states", str(args.states),
                       "--rounds", str(args.rounds)]
                result = json.loads(subprocess.run(cmd, check=True, capture_output=True,
                                                   text=True).stdout)
                if rep == 0:
                    cross_check(model, result)
                runs.setdefault((v, label), []).append(result)
                print(f"[{rep + 1}/{args.repeats}] {v:6s} {label:8s} n={result['n']} "
                      f"rnea {result['rnea_ns']['fastest']:8.1f} ns "
                      f"regressor {result['regressor_ns']['fastest']:8.1f} ns "
                      f"(fastest round)", flush=True)
    load_after = os.getloadavg()

    entries = []
    for v in variants:
        for label, urdf, locked in ROBOTS:
            rs = runs[(v, label)]
            entry = {"variant": v, "robot": label, "n": rs[0]["n"], "urdf": urdf}
            if locked:
                entry["locked_at_zero"] = locked
            for key in ("rnea_ns", "regressor_ns"):
                medians = [r[key]["median"] for r in rs]
                entry[key] = {
                    "fastest": min(r[key]["fastest"] for r in rs),
                    "median": statistics.median(medians),
                    "run_medians_min_max": [min(medians), max(medians)],
                }
            entries.append(entry)

    # Growth with n on the synthetic chains: least-squares slope of log(time) on log(n).
    slopes = {}
    for v in variants:
        chains = [e for e in entries if e["variant"] == v and e["robot"].startswith("chain_")]
        if len(chains) >= 2:
            x = np.log([e["n"] for e in chains])
            slopes[v] = {f"{key}_{stat}": round(float(np.polyfit(x, np.log(
                [e[key][stat] for e in chains]), 1)[0]), 3)
                for key in ("rnea_ns", "regressor_ns") for stat in ("fastest", "median")}

    compiler = subprocess.run([args.cxx, "--version"], capture_output=True,
                              text=True).stdout.splitlines()[0]
    notes = {
        "what": "ns per call of pinocchio::rnea(model, data, q, v, a) and "
                "pinocchio::computeJointTorqueRegressor(model, data, q, v, a), called from "
                "C++ (bench.cpp), states precomputed in memory, one Data object",
        "method": f"{args.repeats} runs per (variant, robot), interleaved; each run: one "
                  f"warm-up pass, then {args.rounds} rounds of {args.states} calls (states "
                  "cycled), steady_clock per round; 'fastest' = fastest round of all runs / "
                  "calls, 'median' = median over runs of the run's median round",
        "variants": {v: {"flags": " ".join(VARIANTS[v]["flags"] + (
            ["-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION"] if VARIANTS[v]["instantiation"]
            else [])), "note": VARIANTS[v]["note"],
            "algorithms_from_library": binaries[v][1]} for v in variants},
        "compiler": compiler,
        "cpu": cpu_model(),
        "logical_cpus": os.cpu_count(),
        "machine": "a shared 2-core box (other engineers' compiles and tests run at the same "
                   "time): the fastest rounds are the stable number; the medians and their "
                   "spread over runs show the load",
        "also_passed_to_every_compile": DEFINES + ["-Wno-deprecated-declarations"],
        "load_average_1_5_15_before": [round(x, 2) for x in load_before],
        "load_average_1_5_15_after": [round(x, 2) for x in load_after],
        "started_utc": started,
        "versions": {"pinocchio": pin.__version__, "numpy": np.__version__,
                     "python": platform.python_version(), "platform": platform.platform()},
    }
    with open(args.out, "w") as f:
        json.dump({"notes": notes, "loglog_slope_synthetic_chains": slopes,
                   "timings": entries}, f, indent=1)
        f.write("\n")
    print(f"wrote {os.path.relpath(args.out)}")
    print(f"{'variant':7s} {'robot':8s} {'n':>2s} {'rnea fastest/median':>22s} "
          f"{'regressor fastest/median':>26s}")
    for e in entries:
        print(f"{e['variant']:7s} {e['robot']:8s} {e['n']:2d} "
              f"{e['rnea_ns']['fastest']:10.1f} {e['rnea_ns']['median']:10.1f} "
              f"{e['regressor_ns']['fastest']:12.1f} {e['regressor_ns']['median']:12.1f}")
    for v, s in slopes.items():
        print(f"{v}: time ~ n^k on chain_2..chain_7, k = {s}")


if __name__ == "__main__":
    main()
