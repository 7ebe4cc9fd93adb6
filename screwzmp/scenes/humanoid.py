"""A real humanoid (:class:`screwzmp.humanoids.Humanoid`) posed in 3D, with its ZMP analysis.

The robot is drawn from its URDF visuals like the seed's bipeds (:mod:`screwzmp.scenes.biped`:
one node per link, ``path/<link>/v<i>``, placed by forward kinematics), except that the visual
meshes of example-robot-data are large (Talos: 159 000 triangles, G1: 290 000), too much for a
browser scene. They are decimated with trimesh's quadric decimation (``fast-simplification``)
to a total budget of triangles shared in proportion to each mesh's size (default 40 000), once
per robot and cached on disk beside the resolved URDF (the reading and the cache live in
:mod:`screwzmp.models.visuals`: this module stays pure). The shapes stay recognisable; the
dynamics never use them.

:func:`humanoid_zmp_scene` adds the analysis of a :class:`~screwzmp.models.ZmpResult`: the
support polygon (green), the soles' contact patches, the ZMP (blue) or imaginary ZMP (pink),
the CoP (orange), the CoM and its plumb line, and the ground reaction wrench as a screw.
"""

from __future__ import annotations

import meshcat.geometry as g
import numpy as np

from screwzmp.constants import G
from screwzmp.models.visuals import decimated_meshes
from screwzmp.scenes.biped import biped_posture, com_marker, urdf_visuals
from screwzmp.scenes.ground import cop_marker, izmp_marker, polyline, support_polygon, zmp_marker
from screwzmp.scenes.primitives import child, material, mesh, place
from screwzmp.scenes.style import COLORS, Scale
from screwzmp.scenes.wrench import wrench_glyph

__all__ = ["FACE_BUDGET", "humanoid", "humanoid_posture", "humanoid_zmp_scene", "view_meshes"]

FACE_BUDGET = 40_000


def view_meshes(h, budget: int = FACE_BUDGET) -> dict:
    """The decimated visual meshes of humanoid ``h``:
    :func:`screwzmp.models.visuals.decimated_meshes` (which reads and caches them)."""
    return decimated_meshes(str(h.urdf_path), int(budget))


def humanoid(path: str, h, q=None, opacity: float = 1.0, budget: int = FACE_BUDGET) -> list:
    """Commands drawing humanoid ``h`` under ``path`` in configuration ``q`` (pinocchio's
    ``q``, nq; default its reference posture)."""
    from screwzmp.scenes.biped import _geometry

    dec = view_meshes(h, budget)
    cmds = []
    for link, i, kind, params, origin, c, alpha in urdf_visuals(h):
        p = child(path, f"{link}/v{i}")
        if kind == "mesh":
            V, F = dec[(link, i)]
            geom, intrinsic = g.TriangularMeshGeometry(V, F), np.eye(4)
        else:
            geom, intrinsic = _geometry(kind, params)
        cmds.append(mesh(p, geom, material(c, alpha * opacity, kind="phong")))
        cmds.append(place(p, origin @ intrinsic))
    return cmds + humanoid_posture(path, h, h.reference if q is None else q)


def humanoid_posture(path: str, h, q) -> list:
    """Only the link placements at ``q`` (one ``set_transform`` per link)."""
    return biped_posture(path, h, q)


def humanoid_zmp_scene(path: str, h, q, result, scale: Scale | None = None) -> list:
    """The analysis of ``result`` (``h.zmp(q, ...)``) around the posed robot (module doc)."""
    W = result.ground_wrench
    s = scale or Scale(newton=0.5 / max(h.total_mass * G, 1.0), newton_metre=0.02, width=0.012)
    cmds = support_polygon(child(path, "support"), result.support)
    for side, pts in h.sole_points(q).items():
        tp = child(path, f"patch/{side}")
        cmds += polyline(tp, np.vstack([pts, pts[:1]]) + [0, 0, 0.003],
                         COLORS["left"] if side == "left" else COLORS["right"])
    a = result.assessment
    inside = bool(a.inside)
    # sized for a 1-2 m robot seen whole (the seed bipeds' defaults vanish under its feet)
    cmds += zmp_marker(child(path, "zmp"), result.zmp if inside else np.zeros(3), radius=0.02,
                       visible=inside)
    cmds += izmp_marker(child(path, "izmp"), result.zmp if not inside else np.zeros(3), radius=0.02,
                        visible=not inside)
    cmds += cop_marker(child(path, "cop"), a.cop, radius=0.035)
    cmds += com_marker(child(path, "com"), result.com)
    wp = child(path, "ground_wrench")
    cmds += wrench_glyph(wp, W, s, near=a.cop if not inside else result.zmp)
    return cmds
