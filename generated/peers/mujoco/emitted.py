"""The emitted C of a robot spec, compiled into a shared library and called through ctypes.

`generated/c/NAME.{h,c}` is compiled with `cc -O2 -shared -fPIC` together with a two-line shim
that reports `sizeof` the controller's struct (so Python allocates exactly one). The prefix, the
struct's name, the joint and parameter counts, the parameter names and the truth array are read
from the header; nothing about a particular robot is written here.
"""

import ctypes
import os
import re
import subprocess

import numpy as np

DOUBLES = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")


def _header_facts(header):
    """(prefix, struct name, joints, parameter names) as the header declares them."""
    init = re.search(r"void (\w+)_init\((\w+) \*self\);", header)
    joints = re.search(r"#define \w+_JOINTS (\d+)", header)
    params = re.search(r"/\* Parameters \(a, alpha, theta\), in the order of `theta` arguments: "
                       r"([^*]+)\. \*/", header)
    model_api = init and all(f"{init.group(1)}_{f}(" in header
                             for f in ("inertia", "bias", "friction", "desired", "step"))
    if not (model_api and joints and params and "_TRUTH[" in header):
        raise ValueError("the header lacks the model API (P_init, P_step, P_inertia, P_bias, "
                         "P_friction, P_desired, P_TRUTH, P_JOINTS, the parameter list): "
                         "regenerate generated/c with a lipgen that emits it")
    names = [name.strip() for name in params.group(1).split(",")]
    return init.group(1), init.group(2), int(joints.group(1)), names


def compile_library(c_dir, stem, build_dir):
    """`c_dir/stem.c` and a sizeof shim as `build_dir/stem.so`; returns (path, header text)."""
    with open(os.path.join(c_dir, f"{stem}.h")) as f:
        header = f.read()
    _, struct, _, _ = _header_facts(header)
    shim = os.path.join(build_dir, f"{stem}_size.c")
    with open(shim, "w") as f:
        f.write(f'#include <stddef.h>\n#include "{stem}.h"\n'
                f"size_t lac_state_size(void) {{ return sizeof({struct}); }}\n")
    library = os.path.join(build_dir, f"{stem}.so")
    subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-I", c_dir, os.path.join(c_dir, f"{stem}.c"),
                    shim, "-o", library, "-lm"], check=True)
    return library, header


class Emitted:
    """One robot's emitted controller and model functions (`P_step`, `P_inertia`, `P_bias`, …)."""

    def __init__(self, c_dir, stem, build_dir):
        library, header = compile_library(c_dir, stem, build_dir)
        self.prefix, self.struct, self.n, self.params = _header_facts(header)
        self.lib = ctypes.CDLL(library)
        self.lib.lac_state_size.restype = ctypes.c_size_t
        array = ctypes.c_double * len(self.params)
        truth = array.in_dll(self.lib, f"{self.prefix.upper()}_TRUTH")
        self.truth = np.array(truth[:], dtype=float)
        self._declare()

    def _function(self, name, *args):
        f = getattr(self.lib, f"{self.prefix}_{name}")
        f.argtypes, f.restype = list(args), None
        return f

    def _declare(self):
        state, d = ctypes.c_void_p, ctypes.c_double
        self._init = self._function("init", state)
        self._step = self._function("step", state, DOUBLES, DOUBLES, DOUBLES, DOUBLES, DOUBLES,
                                    d, DOUBLES)
        self._inertia = self._function("inertia", DOUBLES, DOUBLES, DOUBLES)
        self._bias = self._function("bias", DOUBLES, DOUBLES, DOUBLES, DOUBLES)
        self._friction = self._function("friction", DOUBLES, DOUBLES, DOUBLES, DOUBLES)
        self._desired = self._function("desired", d, DOUBLES, DOUBLES, DOUBLES)

    def parameter(self, theta, name):
        """The value of the parameter `name` in `theta` (the header's order)."""
        return theta[self.params.index(name)]

    def inertia(self, q, theta):
        """H(q, a) at `theta`, an n×n array."""
        out = np.zeros(self.n * self.n)
        self._inertia(np.ascontiguousarray(q), theta, out)
        return out.reshape(self.n, self.n)

    def bias(self, q, dq, theta):
        """C(q, q̇)·q̇ + g(q) at `theta`."""
        out = np.zeros(self.n)
        self._bias(np.ascontiguousarray(q), np.ascontiguousarray(dq), theta, out)
        return out

    def friction(self, q, dq, theta):
        """The model's joint friction Z(q̇)·α + f_N(x, θ) at `theta`."""
        out = np.zeros(self.n)
        self._friction(np.ascontiguousarray(q), np.ascontiguousarray(dq), theta, out)
        return out

    def desired(self, t):
        """(q_d, q̇_d, q̈_d) of the spec's trajectory at time t."""
        q, dq, ddq = np.zeros(self.n), np.zeros(self.n), np.zeros(self.n)
        self._desired(t, q, dq, ddq)
        return q, dq, ddq

    def controller(self):
        """A fresh controller state set by `P_init`: a buffer of exactly sizeof(T) bytes."""
        state = ctypes.create_string_buffer(self.lib.lac_state_size())
        self._init(state)
        return state

    def step(self, state, q, dq, desired, dt):
        """One sample of `P_step`: the torque it returns (estimates updated inside `state`)."""
        tau = np.zeros(self.n)
        qd, dqd, ddqd = desired
        self._step(state, np.ascontiguousarray(q), np.ascontiguousarray(dq), qd, dqd, ddqd, dt, tau)
        return tau
