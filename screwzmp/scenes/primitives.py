"""Low-level meshcat building blocks shared by the glyphs: paths, placed meshes, segments.

Everything here returns meshcat command objects (:mod:`meshcat.commands`) built with meshcat's own
geometry classes; nothing is sent anywhere.

Paths
    A glyph lives under a *stable* path so that drawing it again replaces it. A path given
    without a leading ``/`` is put under ``/meshcat`` (meshcat's own root, and the subtree that
    :meth:`app.scene_hub.SceneHub.reset` clears): ``"wrench/grf"`` is ``/meshcat/wrench/grf``. A
    path with a leading ``/`` is used as it is (e.g. ``/Grid``, ``/Cameras/default``).

Deterministic identifiers
    meshcat objects carry UUIDs. Here they are derived from the path (uuid5), so drawing the same
    glyph twice yields byte-identical ``set_object`` commands; the scene hub then forwards only
    what changed (usually a few ``set_transform``), which keeps a slider-driven scene fast.

Geometry conventions
    meshcat's (three.js's) cylinder has its axis along its local ``y`` and its centre at the
    origin. :func:`segment_matrix` places a unit-height cylinder on a segment ``a -> b``
    (scaled along ``y`` by ``|b - a|``).
"""

from __future__ import annotations

import math
import uuid
from functools import lru_cache

import meshcat.geometry as g
import numpy as np
from meshcat.commands import Delete, SetObject, SetProperty, SetTransform
from meshcat.path import Path

from screwzmp.errors import InvalidInputError

__all__ = [
    "Frozen",
    "arrow_parts",
    "child",
    "cylinder",
    "delete",
    "disc_parts",
    "frame_matrix",
    "material",
    "mesh",
    "node",
    "place",
    "rotation_y_to",
    "segment_matrix",
    "show",
    "vec3",
]

_RADIAL = 32  # radial segments of cylinders and discs

_NAMESPACE = uuid.UUID("6f1f7e5e-6c3a-4f43-9c1a-2b7d3c5e9a10")


class Frozen:
    """A meshcat command lowered once, for commands repeated identically on every redraw (a
    biped's meshes): ``lower()`` returns the same dict every time, which the scene hub
    recognises as unchanged without comparing it. Treat the dict as read-only."""

    __slots__ = ("data",)

    def __init__(self, cmd) -> None:
        self.data = cmd.lower()

    def lower(self) -> dict:
        """The frozen command dict (the same object on every call)."""
        return self.data

    @property
    def path(self) -> str:
        """The scene path the command acts on (as the lowered command's ``"path"``)."""
        return self.data.get("path", "")


def node(path: str | Path) -> Path:
    """The meshcat :class:`~meshcat.path.Path` of ``path`` (relative paths go under
    ``/meshcat``)."""
    if isinstance(path, Path):
        return path
    if not isinstance(path, str) or not path.strip("/"):
        raise InvalidInputError("a scene path must be a non-empty string such as 'wrench/grf'",
                                path=path)
    if path.startswith("/"):
        return Path().append(path)
    return Path(("meshcat",)).append(path)


def child(path: str | Path, name: str) -> Path:
    """``path/name`` as a meshcat Path."""
    return node(path).append(name)


def vec3(x, name: str = "vector") -> np.ndarray:
    """``x`` as a finite float array of shape (3,), or :class:`InvalidInputError`."""
    a = np.asarray(x, dtype=float)
    if a.shape != (3,):
        raise InvalidInputError(f"the {name} must have 3 components", **{name: np.asarray(x).tolist()})
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"the {name} must be finite (no NaN or infinity)", **{name: a})
    return a


@lru_cache(maxsize=8192)
def _uuids_of(key: str) -> tuple[str, str, str]:
    """The object, geometry and material UUIDs of the node ``key`` (name-based, so the same path
    always gets the same UUIDs; cached: a slider move redraws the same paths)."""
    return tuple(str(uuid.uuid5(_NAMESPACE, key + part)) for part in ("#object", "#geometry", "#material"))


def _stable_uuids(obj: g.Object, path: Path) -> None:
    obj.uuid, obj.geometry.uuid, obj.material.uuid = _uuids_of(path.lower())


def material(color: int, opacity: float = 1.0, kind: str = "lambert", **extra) -> g.Material:
    """A meshcat material of colour ``0xRRGGBB`` (``kind``: lambert, phong, basic, line)."""
    cls = {
        "lambert": g.MeshLambertMaterial,
        "phong": g.MeshPhongMaterial,
        "basic": g.MeshBasicMaterial,
        "line": g.LineBasicMaterial,
    }[kind]
    m = cls(color=int(color), opacity=float(opacity), **extra)
    if opacity < 1.0:
        m.properties.setdefault("depthWrite", False)
    return m


def mesh(path: str | Path, geometry: g.Geometry, mat: g.Material, object_type=g.Mesh) -> SetObject:
    """``set_object`` of ``geometry`` with ``mat`` at ``path`` (deterministic UUIDs)."""
    p = node(path)
    obj = object_type(geometry, mat)
    _stable_uuids(obj, p)
    return SetObject(obj, path=p)


def place(path: str | Path, matrix: np.ndarray) -> SetTransform:
    """``set_transform`` of the node at ``path`` to the 4x4 homogeneous ``matrix`` (world
    coordinates if the parents are not transformed)."""
    m = np.asarray(matrix, dtype=float)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        raise InvalidInputError("a placement must be a finite 4x4 matrix", matrix=m)
    return SetTransform(m, node(path))


def show(path: str | Path, visible: bool = True) -> SetProperty:
    """Show or hide the node at ``path`` (and its children)."""
    return SetProperty("visible", bool(visible), node(path))


def delete(path: str | Path) -> Delete:
    """Remove ``path`` and everything under it."""
    return Delete(node(path))


def rotation_y_to(direction: np.ndarray) -> np.ndarray:
    """A 3x3 rotation taking the unit ``y`` axis to the unit vector along ``direction``."""
    # Rodrigues' formula about k = (y × d)/|y × d| with cos θ = y·d, sin θ = |y × d|, in plain
    # floats (a 3-vector through numpy's cross and norm costs more than the arithmetic)
    d = np.asarray(direction, dtype=float)
    if d.shape != (3,):
        raise InvalidInputError("a direction must have 3 components", direction=d)
    x, y, z = float(d[0]), float(d[1]), float(d[2])
    n = math.sqrt(x * x + y * y + z * z)
    if not math.isfinite(n) or n == 0.0:
        raise InvalidInputError("a direction must be a finite non-zero vector", direction=d)
    x, y, z = x / n, y / n, z / n
    c = min(1.0, max(-1.0, y))
    s = math.hypot(x, z)
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    kx, kz = z / s, -x / s  # the axis (k_y = 0)
    v = 1.0 - c
    return np.array([
        [c + v * kx * kx, -s * kz, v * kx * kz],
        [s * kz, c, -s * kx],
        [v * kx * kz, s * kx, c + v * kz * kz],
    ])


def frame_matrix(origin, rotation=None, scale=None) -> np.ndarray:
    """The 4x4 matrix ``[R diag(scale) | origin]``."""
    m = np.eye(4)
    r = np.eye(3) if rotation is None else np.asarray(rotation, dtype=float)
    if scale is not None:
        r = r * np.asarray(scale, dtype=float)[None, :]
    m[:3, :3] = r
    m[:3, 3] = np.asarray(origin, dtype=float)
    return m


def segment_matrix(a, b, min_length: float = 1e-9) -> np.ndarray:
    """Placement of a unit-height ``y``-axis cylinder (centred at its origin) on the segment
    ``a -> b``: rotation ``y -> (b - a)``, scale ``|b - a|`` along ``y``, centre at the
    midpoint."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    d = b - a
    length = float(np.linalg.norm(d))
    if length < min_length:
        return frame_matrix((a + b) / 2, np.eye(3), (1.0, min_length, 1.0))
    return frame_matrix((a + b) / 2, rotation_y_to(d), (1.0, length, 1.0))


def cylinder(height: float, radius: float, top: float | None = None, bottom: float | None = None) -> g.Cylinder:
    """meshcat's cylinder (axis along local y, centred) of ``height`` and ``radius`` (m), with
    optional different ``top`` / ``bottom`` radii (``top=0``: a cone), 32 radial segments."""
    c = g.Cylinder(height, radius, radiusTop=top, radiusBottom=bottom)
    c.radialSegments = _RADIAL
    return c


def arrow_parts(path, tail, tip, width: float, color: int, visible: bool = True,
                head_ratio=(3.0, 1.2)) -> list:
    """``path/shaft`` and ``path/head`` of an arrow from ``tail`` to ``tip`` (m, world), ``width``
    the shaft's diameter: a shaft (unit cylinder scaled to length) and a cone head; the head shrinks for short
    arrows so that the tip is always at ``tip``."""
    tail, tip = np.asarray(tail, float), np.asarray(tip, float)
    v = tip - tail
    length = float(np.linalg.norm(v))
    shaft, head = child(path, "shaft"), child(path, "head")
    head_len = head_ratio[0] * width
    cmds = [
        mesh(shaft, cylinder(1.0, 0.5 * width), material(color)),
        mesh(head, cylinder(1.0, 1.0, top=0.0, bottom=head_ratio[1] * width), material(color)),
    ]
    if length <= 0.0 or not visible:
        return cmds + [show(shaft, False), show(head, False)]
    u = v / length
    h = min(head_len, 0.5 * length)
    base = tip - h * u
    cmds += [
        place(shaft, segment_matrix(tail, base)),
        place(head, frame_matrix((base + tip) / 2, rotation_y_to(u), (1.0, h, 1.0))),
        show(shaft, True),
        show(head, True),
    ]
    return cmds


def disc_parts(path, names, centers, radii, normal, thickness: float, color: int, visible: bool = True,
               opacity: float = 0.9) -> list:
    """Flat discs ``path/<name>`` centred at ``centers`` (m) with ``radii``, faces normal to
    ``normal``, ``thickness`` thick (the moment discs of seed 001 Fig. 1b)."""
    cmds = []
    rot = rotation_y_to(normal)
    for name, c, rad in zip(names, centers, radii):
        p = child(path, name)
        cmds.append(mesh(p, cylinder(thickness, rad), material(color, opacity)))
        if visible:
            cmds += [place(p, frame_matrix(c, rot)), show(p, True)]
        else:
            cmds.append(show(p, False))
    return cmds
