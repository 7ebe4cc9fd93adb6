"""Reading meshcat command lists back in the scene tests."""

from __future__ import annotations

import numpy as np


def transforms(cmds) -> dict[str, np.ndarray]:
    """Path → its 4×4 transform, from the ``set_transform`` commands of ``cmds``."""
    out = {}
    for c in cmds:
        d = c.lower()
        if d["type"] == "set_transform":
            out[d["path"]] = np.asarray(d["matrix"], float).reshape(4, 4).T
    return out


def visibility(cmds) -> dict[str, bool]:
    """Path → visible, from the ``set_property visible`` commands of ``cmds``."""
    return {c.lower()["path"]: c.lower()["value"] for c in cmds
            if c.lower()["type"] == "set_property" and c.lower()["property"] == "visible"}
