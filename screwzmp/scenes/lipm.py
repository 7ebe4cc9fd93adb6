"""The linear inverted pendulum of a push-recovery trial (:func:`screwzmp.models.lipm.recover`)
as a 3D scene: the ground, the soles that stand, the leg from the CoP to the centre of mass at
one instant, the CoM's path, the CoP and the capture point ξ = c + ċ/ω.

Pure function, no I/O; the whole scene for one instant (declarative: the same arguments give
the same commands). The motion is along world x in the plane y = 0; the soles are drawn
``width`` wide.
"""

from __future__ import annotations

import meshcat.geometry as g
import numpy as np

from screwzmp.scenes.biped import com_marker
from screwzmp.scenes.ground import cop_marker, ground_plane, point_marker, polyline, support_polygon
from screwzmp.scenes.primitives import material, mesh, place, segment_matrix
from screwzmp.scenes.style import COLORS

__all__ = ["CAPTURE_COLOR", "lipm_scene"]

#: colour of the capture point (brown: neither a ZMP nor a CoP)
CAPTURE_COLOR = 0x8C564B


def _sole(heel: float, toe: float, width: float) -> np.ndarray:
    L = max(toe - heel, 0.01)           # a point foot is drawn as a 1 cm stud
    x0 = heel if toe > heel else heel - 0.005
    return np.array([[x0, -width / 2], [x0 + L, -width / 2], [x0 + L, width / 2], [x0, width / 2]])


def lipm_scene(path: str, recovery, k: int, width: float = 0.10) -> list:
    """Commands for the instant ``recovery.t[k]``: every sole that has stood so far (green), the
    leg (grey) from the CoP to the CoM (black ball with its plumb line), the CoM's whole path
    (black line), the CoP (orange disc) and the capture point (brown ball on the ground)."""
    r = recovery
    k = int(np.clip(k, 0, len(r.t) - 1))
    t = r.t[k]
    cmds = ground_plane(f"{path}/ground", None, size=3.0, center=(0.6, 0.0, 0.0), grid=0.1, opacity=0.25)
    for i, ph in enumerate(r.phases):
        if ph.t0 <= t + 1e-12:
            cmds += support_polygon(f"{path}/sole{i}", _sole(ph.heel, ph.toe, width))
    c = np.array([r.c[k], 0.0, r.z_c])
    p = np.array([r.p[k], 0.0, 0.0])
    leg = f"{path}/leg"
    cmds += [mesh(leg, g.Cylinder(1.0, 0.008), material(0x7F7F7F)), place(leg, segment_matrix(p, c))]
    cmds += com_marker(f"{path}/com", c, radius=0.035)
    path_pts = np.column_stack([r.c, np.zeros_like(r.c), np.full_like(r.c, r.z_c)])
    keep = np.abs(r.c - r.p) < 1.5 * r.z_c      # stop drawing once the body has fallen far
    if keep.sum() >= 2:
        cmds += polyline(f"{path}/trace", path_pts[keep], color=COLORS["com"], opacity=0.6)
    cmds += cop_marker(f"{path}/cop", p, radius=0.03)
    cmds += point_marker(f"{path}/xi", [r.xi[k], 0.0, 0.02], radius=0.02, color=CAPTURE_COLOR)
    return cmds
