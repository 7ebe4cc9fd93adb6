"""The reference scale of a figure (seed 001, Fig. 2): how long one metre, one newton and one
newton-metre are drawn.

"In order to have a meaning, 'reference lengths' must be provided" (seed 001, section III). The
glyph has three rows, starting at ``origin`` and running along ``along``:

1. a bar of ``metres`` m (drawn 1:1) with end ticks, labelled e.g. "0.1 m";
2. a force arrow of ``newtons`` N (``scale.newton * newtons`` long), labelled e.g. "10 N";
3. two discs, large then small, ``scale.newton_metre * newton_metres`` apart on a short axis,
   labelled e.g. "1 Nm".

Unless given, the three values are chosen as round numbers (1, 2 or 5 times a power of ten) whose
drawn length is at most ``length``.
"""

from __future__ import annotations

import numpy as np

from screwzmp.errors import InvalidInputError
from screwzmp.scenes.labels import label
from screwzmp.scenes.primitives import (
    arrow_parts,
    child,
    cylinder,
    disc_parts,
    material,
    mesh,
    place,
    segment_matrix,
    vec3,
)
from screwzmp.scenes.style import COLORS, Scale, nice_number

__all__ = ["reference_scale", "reference_values", "screen_axes"]


def reference_values(scale: Scale, length: float = 0.2) -> tuple[float, float, float]:
    """Round reference values ``(metres, newtons, newton_metres)`` drawn at most ``length`` long."""
    if not (np.isfinite(length) and length > 0):
        raise InvalidInputError("the reference length must be positive", length=length)
    return (nice_number(length), nice_number(length / scale.newton),
            nice_number(length / scale.newton_metre))


def screen_axes(eye, target) -> tuple[np.ndarray, np.ndarray]:
    """``(along, up)`` for a reference scale that faces a camera at ``eye`` looking at
    ``target``: screen-right and world-up (z) made perpendicular to it."""
    d = vec3(target, "target") - vec3(eye, "eye")
    right = np.cross(d, [0.0, 0.0, 1.0])
    if np.linalg.norm(right) < 1e-9:
        right = np.array([1.0, 0.0, 0.0])
    return right / np.linalg.norm(right), np.array([0.0, 0.0, 1.0])


def _fmt(x: float, unit: str) -> str:
    return f"{x:g} {unit}"


def reference_scale(path: str, scale: Scale = Scale(), origin=(0.0, 0.0, 0.0),
                    along=(1.0, 0.0, 0.0), up=(0.0, 0.0, 1.0), length: float = 0.2,
                    metres: float | None = None, newtons: float | None = None,
                    newton_metres: float | None = None, labels: bool = True) -> list:
    """Commands drawing the reference scale (see the module docstring); rows are stacked along
    ``up`` (the metre bar on top)."""
    o = vec3(origin, "origin")
    a = vec3(along, "along")
    u = vec3(up, "up")
    if np.linalg.norm(a) == 0 or np.linalg.norm(np.cross(a, u)) < 1e-9:
        raise InvalidInputError("'along' and 'up' must be non-zero and not parallel", along=a, up=u)
    a = a / np.linalg.norm(a)
    u = u - (u @ a) * a
    u = u / np.linalg.norm(u)
    dm, dn, dnm = reference_values(scale, length)
    metres = dm if metres is None else float(metres)
    newtons = dn if newtons is None else float(newtons)
    newton_metres = dnm if newton_metres is None else float(newton_metres)
    for name, v in (("metres", metres), ("newtons", newtons), ("newton_metres", newton_metres)):
        if not (np.isfinite(v) and v > 0):
            raise InvalidInputError(f"the reference {name} must be positive", **{name: v})
    w = scale.width
    row = max(6.0 * w, 0.05)
    color = COLORS["scale"]
    cmds = []
    # 1. metre bar with end ticks
    p0, p1 = o + 2 * row * u, o + 2 * row * u + metres * a
    bar = child(path, "metre/bar")
    cmds += [mesh(bar, cylinder(1.0, 0.25 * w), material(color)), place(bar, segment_matrix(p0, p1))]
    for name, p in (("tick0", p0), ("tick1", p1)):
        t = child(path, f"metre/{name}")
        cmds += [mesh(t, cylinder(1.0, 0.25 * w), material(color)),
                 place(t, segment_matrix(p - 1.2 * w * u, p + 1.2 * w * u))]
    # 2. force arrow
    q0 = o + row * u
    cmds += arrow_parts(child(path, "newton"), q0, q0 + scale.newton * newtons * a, w, color)
    # 3. moment discs on a short axis
    r0 = o
    r1 = o + scale.newton_metre * newton_metres * a
    ax = child(path, "newton_metre/axis")
    cmds += [mesh(ax, cylinder(1.0, 0.12 * w), material(COLORS["axis"], 0.8)),
             place(ax, segment_matrix(r0 - 2 * w * a, r1 + 2 * w * a))]
    cmds += disc_parts(child(path, "newton_metre"), ("disc_large", "disc_small"), (r0, r1),
                        (3.2 * w, 1.8 * w), a, 0.3 * w, color)
    if labels:
        gap = 4 * w * a
        cmds += label(f"{path}/labels/metre", _fmt(metres, "m"), p1 + gap)
        cmds += label(f"{path}/labels/newton", _fmt(newtons, "N"),
                      q0 + scale.newton * newtons * a + gap)
        cmds += label(f"{path}/labels/newton_metre", _fmt(newton_metres, "Nm"), r1 + gap)
    return cmds


