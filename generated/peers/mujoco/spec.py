"""What the peer reads from a robot spec (`.lac`): its URDF, its joints and the joints it locks.

Only these three clauses are read, by pattern; the parameters and their true values come from
the emitted C (`P_TRUTH`, in the order of the header's parameter list), so the spec's grammar
is not re-implemented here.
"""

import os
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass


@dataclass
class Spec:
    """A robot spec's file, its URDF (an absolute path) and the joints of q, in order."""

    path: str
    urdf: str
    joints: list
    locked: list


def _names(clause, text):
    """The bracketed, comma-separated names after `clause` (an empty list when absent)."""
    found = re.search(rf"\b{clause}\s*\[([^\]]*)\]", text)
    return [] if found is None else [name.strip() for name in found.group(1).split(",")]


def read(path):
    """The spec at `path`: its `urdf "..."` (relative to the spec), `joints [...]`, `lock [...]`."""
    with open(path) as f:
        text = f.read()
    urdf = re.search(r'\burdf\s+"([^"]+)"', text)
    if urdf is None:
        raise ValueError(f"{path}: no `urdf \"...\"` clause: this peer runs robot specs only")
    joints = _names("joints", text)
    if not joints:
        raise ValueError(f"{path}: no `joints [...]` list")
    return Spec(
        path=path,
        urdf=os.path.normpath(os.path.join(os.path.dirname(path), urdf.group(1))),
        joints=joints,
        locked=_names("lock", text),
    )


def efforts(spec):
    """Each of the spec's joints' `<limit effort>` in its URDF (the controller's torque limit)."""
    joints = {j.get("name"): j for j in ET.parse(spec.urdf).getroot().findall("joint")}
    return [float(joints[name].find("limit").get("effort")) for name in spec.joints]
