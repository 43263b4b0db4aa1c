"""The project's own simulation of the same run: `lipgen simulate SPEC --dt DT --time T`.

lipgen's plant is the spec's own model (its RK4, 4 steps per sample) at the spec's truth. Its
JSON gives per joint max |q̃| over t ≥ T/2 and peak |τ|; its `--csv` trajectory gives q̃ and τ at
every sample, from which the same summary as the MuJoCo runs' is computed (and the JSON's
figures are checked against it). lipgen takes no payload: `--theta m_n=…` must stay inside the
spec's parameter box, and a 3 kg payload is far outside it.
"""

import csv
import json
import os
import subprocess
import tempfile

import numpy as np


def simulate(lipgen, repo, spec_path, dt, time):
    """(JSON document, t, errors, torques) of `lipgen simulate` of the spec (relative to `repo`)."""
    with tempfile.TemporaryDirectory() as scratch:
        trajectory = os.path.join(scratch, "run.csv")
        done = subprocess.run(
            [lipgen, "simulate", spec_path, "--dt", repr(dt), "--time", repr(time),
             "--format", "json", "--progress", "never", "--csv", trajectory],
            check=True, capture_output=True, text=True, cwd=repo)
        document = json.loads(done.stdout)
        with open(trajectory) as f:
            rows = list(csv.reader(f))
    header, values = rows[0], np.array(rows[1:], dtype=float)
    column = {name: i for i, name in enumerate(header)}
    n = len(document["joints"])
    errors = values[:, [column[f"q_err{i + 1}"] for i in range(n)]]
    torques = values[:, [column[f"tau{i + 1}"] for i in range(n)]]
    return document, values[:, column["t"]], errors, torques


def version(lipgen):
    """`lipgen --version`'s line."""
    return subprocess.run([lipgen, "--version"], check=True, capture_output=True,
                          text=True).stdout.strip()
