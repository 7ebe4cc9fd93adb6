"""The ground and what lies on it: the ground plane (any orientation), support polygons, the ZMP,
the CoP and the imaginary ZMP markers, trajectories on the ground.

The ground plane is a :class:`~screwzmp.geometry.Plane` (a point and a unit normal pointing out of
the ground, any orientation; seed 001 Remark 4: the construction works for any ground). It is
drawn as a thin translucent slab whose *top face is the plane*, with a grid of lines on it and,
optionally, an arrow for its normal. Its local axes are the plane's ``ground_frame()``
(x, y tangent, z = normal): so the glyph's normal is exactly the plane's normal.

A support polygon lies on the ground (seed 000, 27.1.2): given as a
:class:`screwzmp.models.support.SupportPolygon` (vertices (m, 2) on ``z = 0``), as (m, 2) points on
``z = 0`` or as (m, 3) world points on ``plane``. It is drawn filled (translucent) with its edges,
lifted by a hair along the normal so that it never flickers against the ground.
"""

from __future__ import annotations

from functools import lru_cache

import meshcat.geometry as g
import numpy as np

from screwzmp.errors import InvalidInputError
from screwzmp.geometry.plane import Plane
from screwzmp.scenes.primitives import (
    arrow_parts,
    child,
    cylinder,
    frame_matrix,
    material,
    mesh,
    node,
    place,
    rotation_y_to,
    segment_matrix,
    show,
    vec3,
)
from screwzmp.scenes.style import COLORS

__all__ = [
    "cop_marker",
    "friction_cone",
    "ground_plane",
    "izmp_marker",
    "plane_rotation",
    "point_marker",
    "polyline",
    "ring_marker",
    "support_polygon",
    "zmp_marker",
]

_LIFT = 1e-3  # metres: polygons and markers sit this far above the ground plane


def _plane(plane) -> Plane:
    if isinstance(plane, Plane):
        return plane.in_world()
    if plane is None:
        return Plane.horizontal()
    raise InvalidInputError("the ground must be a screwzmp Plane", plane=repr(plane))


def plane_rotation(plane) -> np.ndarray:
    """3x3 rotation ``[e1 e2 n]`` of the ground glyph: tangent axes and the unit normal of
    ``plane`` (its ``ground_frame``, seed 001 section VI-A's frame Ψ0)."""
    return np.asarray(_plane(plane).ground_frame().rotation, dtype=float)


def ground_plane(path: str, plane=None, size: float = 1.0, center=None, grid: float | None = 0.1,
                 color: int = COLORS["ground"], opacity: float = 0.55, thickness: float = 0.004,
                 normal_arrow: float = 0.0) -> list:
    """A square piece of ``plane`` (default: the horizontal ``z = 0``), ``size`` metres wide,
    centred on the projection of ``center`` (default: the plane's point), with grid lines every
    ``grid`` metres (None: no grid) and, if ``normal_arrow > 0``, an arrow of that length along the
    normal."""
    pl = _plane(plane)
    if not (np.isfinite(size) and size > 0):
        raise InvalidInputError("the ground glyph's size must be a positive number of metres", size=size)
    c = pl.point if center is None else pl.project(vec3(center, "center"))
    rot = plane_rotation(pl)
    n = rot[:, 2]
    slab = child(path, "slab")
    cmds = [
        # front faces only: a translucent slab would otherwise be two layers deep
        mesh(slab, g.Box([size, size, thickness]), material(color, opacity, side=0)),
        place(slab, frame_matrix(c - 0.5 * thickness * n, rot)),
    ]
    lines = child(path, "grid")
    if grid:
        k = int(np.floor(size / 2 / grid))
        ts = np.arange(-k, k + 1) * grid
        h = size / 2
        seg = []
        for t in ts:
            seg += [[t, -h, 0], [t, h, 0], [-h, t, 0], [h, t, 0]]
        pos = np.asarray(seg, dtype=np.float32).T
        cmds += [
            mesh(lines, g.PointsGeometry(pos), material(COLORS["ground_grid"], 0.6, kind="line"),
                 object_type=g.LineSegments),
            place(lines, frame_matrix(c + 0.5 * _LIFT * n, rot)),
            show(lines, True),
        ]
    else:
        cmds.append(show(lines, False))
    cmds += arrow_parts(child(path, "normal"), c, c + normal_arrow * n, 0.06 * max(normal_arrow, 1e-9),
                         COLORS["ground_grid"], normal_arrow > 0)
    return cmds


def _polygon_points(polygon, plane) -> tuple[np.ndarray, np.ndarray]:
    verts = getattr(polygon, "vertices", polygon)
    v = np.asarray(verts, dtype=float)
    if v.ndim != 2 or v.shape[1] not in (2, 3) or v.shape[0] < 3 or not np.all(np.isfinite(v)):
        raise InvalidInputError("a support polygon needs at least 3 finite vertices (m, 2) or (m, 3)",
                                shape=list(v.shape))
    if v.shape[1] == 2:
        pl = Plane.horizontal() if plane is None else _plane(plane)
        if plane is not None and not np.allclose(pl.normal, [0, 0, 1]):
            raise InvalidInputError("(m, 2) polygon vertices lie on z = 0; give (m, 3) points for "
                                    "another ground")
        v = np.column_stack([v, np.zeros(len(v))])
    pl = _plane(plane) if plane is not None else None
    if pl is None:  # Newell's normal of the polygon, oriented towards +z when possible
        nrm = np.sum(np.cross(v, np.roll(v, -1, axis=0)), axis=0)
        if np.linalg.norm(nrm) == 0:
            raise InvalidInputError("the polygon's vertices are collinear")
        nrm = nrm / np.linalg.norm(nrm)
        if nrm[2] < 0:
            nrm = -nrm
    else:
        nrm = pl.normal
    return v, np.asarray(nrm, dtype=float)


def support_polygon(path: str, polygon, plane=None, color: int = COLORS["support"],
                    opacity: float = 0.35, width: float = 0.006) -> list:
    """The support polygon, filled and outlined (vertices in order around it; a
    ``SupportPolygon`` is already convex and counter-clockwise)."""
    v, n = _polygon_points(polygon, plane)
    lifted = v + 2 * _LIFT * n
    # the same polygon is drawn again at every move of a slider that does not touch it (the
    # soles of a walk under its time slider): its two meshes are built once
    return list(_support_polygon_cmds(node(path).lower(), lifted.shape[0], lifted.tobytes(), int(color),
                                      float(opacity), float(width)))


@lru_cache(maxsize=512)
def _support_polygon_cmds(path: str, m: int, lifted_bytes: bytes, color: int, opacity: float,
                          width: float) -> tuple:
    lifted = np.frombuffer(lifted_bytes, dtype=float).reshape(m, 3)
    faces = np.array([[0, i, i + 1] for i in range(1, m - 1)], dtype=np.uint32)
    fill = child(path, "fill")
    cmds = [
        mesh(fill, g.TriangularMeshGeometry(lifted, faces), material(color, opacity)),
        place(fill, np.eye(4)),
    ]
    edges = child(path, "edges")
    # one thin cylinder per edge (WebGL lines are 1 px wide): a merged triangle mesh
    verts, tris = [], []
    for i in range(m):
        a, b = lifted[i], lifted[(i + 1) % m]
        M = segment_matrix(a, b)
        ring = _tube(0.5 * width)
        k = sum(len(x) for x in verts)
        pts = (M[:3, :3] @ ring[0].T).T + M[:3, 3]
        verts.append(pts)
        tris.append(ring[1] + k)
    cmds += [
        mesh(edges, g.TriangularMeshGeometry(np.vstack(verts), np.vstack(tris)), material(color)),
        place(edges, np.eye(4)),
    ]
    return tuple(cmds)


def _tube(radius: float, segments: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of an open unit-height tube of ``radius`` along y, centred."""
    a = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    ring = np.column_stack([radius * np.cos(a), np.zeros(segments), radius * np.sin(a)])
    verts = np.vstack([ring + [0, -0.5, 0], ring + [0, 0.5, 0]])
    faces = []
    for i in range(segments):
        j = (i + 1) % segments
        faces += [[i, j, segments + i], [j, segments + j, segments + i]]
    return verts, np.asarray(faces, dtype=np.uint32)


def point_marker(path: str, point, radius: float = 0.015, color: int = COLORS["point"],
                 visible: bool = True) -> list:
    """A small sphere at ``point`` (metres)."""
    p = vec3(point, "point")
    s = child(path, "sphere")
    cmds = [mesh(s, g.Sphere(radius), material(color))]
    if visible:
        cmds += [place(s, frame_matrix(p)), show(s, True)]
    else:
        cmds.append(show(s, False))
    return cmds


def _ground_marker(path, point, normal, radius, color, disc, visible):
    p = vec3(point, "point")
    n = vec3(normal, "normal")
    cmds = point_marker(path, p + (radius + _LIFT) * n / np.linalg.norm(n), radius, color, visible)
    d = child(path, "disc")
    cmds.append(mesh(d, cylinder(0.15 * radius, disc), material(color, 0.9)))
    if visible and disc > 0:
        cmds += [place(d, frame_matrix(p + 3 * _LIFT * n / np.linalg.norm(n), rotation_y_to(n))),
                 show(d, True)]
    else:
        cmds.append(show(d, False))
    return cmds


def zmp_marker(path: str, point, normal=(0.0, 0.0, 1.0), radius: float = 0.012,
               color: int = COLORS["zmp"], visible: bool = True) -> list:
    """The ZMP: a blue sphere resting on the ground at ``point``."""
    return _ground_marker(path, point, normal, radius, color, 0.0, visible)


def cop_marker(path: str, point, normal=(0.0, 0.0, 1.0), radius: float = 0.02,
               color: int = COLORS["cop"], visible: bool = True) -> list:
    """The CoP: an orange disc flat on the ground at ``point`` with a small sphere (when the ZMP
    equals the CoP, the ZMP's sphere sits in the CoP's disc)."""
    return _ground_marker(path, point, normal, 0.4 * radius, color, radius, visible)


def izmp_marker(path: str, point, normal=(0.0, 0.0, 1.0), radius: float = 0.012,
                color: int = COLORS["izmp"], visible: bool = True) -> list:
    """An imaginary ZMP (outside the support polygon, seed 000 Fig. 27.2-27.3b): a pink sphere."""
    return _ground_marker(path, point, normal, radius, color, 0.0, visible)


def polyline(path: str, points, color: int = COLORS["cop"], opacity: float = 1.0) -> list:
    """A polyline through ``points`` (N, 3) (e.g. a CoP trajectory), one pixel wide."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2 or not np.all(np.isfinite(p)):
        raise InvalidInputError("a polyline needs at least 2 finite points (N, 3)", shape=list(p.shape))
    ln = child(path, "line")
    return [
        mesh(ln, g.PointsGeometry(p.astype(np.float32).T), material(color, opacity, kind="line"),
             object_type=g.Line),
        place(ln, np.eye(4)),
    ]


def ring_marker(path: str, point, normal=(0.0, 0.0, 1.0), radius: float = 0.022,
                color: int = 0xFF7F0E, height: float = 0.004, opacity: float = 0.9) -> list:
    """A flat ring lying on the plane of unit ``normal`` around ``point`` (m): a second answer
    drawn around a first one (lesson 3: the ZMP of eq. 15 around the constructed ZMP). meshcat
    has no torus: a short open tube wall (``path/ring``) of ``radius``, ``height`` tall."""
    p = vec3(point, "point")
    n = vec3(normal, "normal")
    n = n / np.linalg.norm(n)
    ring = child(path, "ring")
    return [mesh(ring, g.Cylinder(height, radius, radius, radius), material(color, opacity)),
            place(ring, frame_matrix(p + 0.5 * height * n, rotation_y_to(n)))]


def friction_cone(path: str, apex, mu: float, height: float = 0.25, color: int = 0x2CA02C,
                  opacity: float = 0.22) -> list:
    """The Coulomb friction cone at a contact point ``apex`` (m) on horizontal ground:
    half-angle ``atan(mu)``, opening upwards, ``height`` tall (its top radius is ``mu * height``).
    The force on the foot must lie inside it (seed 000, 27.3)."""
    a = vec3(apex, "apex")
    if not (mu >= 0.0 and np.isfinite(mu)):
        raise InvalidInputError("the friction coefficient mu must be a finite number >= 0", mu=mu)
    r = float(mu) * float(height)
    # meshcat's cylinder axis is its local y: radiusBottom 0 at -h/2 (the apex), r at +h/2
    rot = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])  # local y -> world z
    return [mesh(path, cylinder(height, r, top=r, bottom=0.0), material(color, opacity)),
            place(path, frame_matrix(a + [0.0, 0.0, 0.5 * height], rot))]
