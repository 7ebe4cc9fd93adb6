"""The visuals of a biped's URDF, read once per file: what :mod:`screwzmp.scenes.biped` draws.

:func:`urdf_visuals` returns, for every ``<visual>`` of every link, a tuple
``(link, index, kind, params, origin (4, 4), color 0xRRGGBB, alpha)`` with ``kind`` one of
``"box"`` (params: size x, y, z in m), ``"cylinder"`` (radius, length in m, along the link's z as
in URDF), ``"sphere"`` (radius) and ``"mesh"`` (params: ``(vertices (m, 3) in m, scaled;
faces (k, 3))``, the mesh file already read with trimesh). The file reading lives here so that
the scene functions stay pure.
"""

from __future__ import annotations

import os
from functools import lru_cache

import numpy as np

from screwzmp.errors import InvalidInputError, ModelError

__all__ = ["urdf_visuals"]

_LINK_COLOR = 0xB0B7C3  # screwzmp.scenes.style COLORS["link"]


def _link_color() -> int:
    try:
        from screwzmp.scenes.style import COLORS
    except ImportError:  # pragma: no cover
        return _LINK_COLOR
    return COLORS["link"]


def _read_mesh(fn: str, scale) -> tuple:
    import trimesh

    try:
        m = trimesh.load(fn, force="mesh")
    except Exception as exc:
        raise ModelError(f"the URDF mesh {fn} cannot be read", file=fn) from exc
    v = np.asarray(m.vertices, float) * np.asarray(scale, float)
    v.setflags(write=False)
    f = np.asarray(m.faces)
    f.setflags(write=False)
    return (v, f)


def _rgb(rgba) -> tuple[int, float]:
    c = np.clip(np.asarray(rgba, float), 0.0, 1.0)
    r, gr, b = (int(round(255 * x)) for x in c[:3])
    return (r << 16) | (gr << 8) | b, float(c[3]) if len(c) > 3 else 1.0


@lru_cache(maxsize=16)
def _visuals_of_file(urdf_path: str) -> tuple:
    import yourdfpy

    return _visuals_of_urdf(yourdfpy.URDF.load(urdf_path), os.path.dirname(urdf_path))


def _visuals_of_urdf(u, base_dir: str) -> tuple:
    """``((link, i, kind, params, origin 4x4, color, alpha), ...)`` for every visual."""
    mats = {m.name: m.color.rgba for m in (u.robot.materials or []) if m.color is not None}
    out = []
    for link in u.robot.links:
        for i, v in enumerate(link.visuals or []):
            geo = v.geometry
            origin = np.eye(4) if v.origin is None else np.asarray(v.origin, float)
            rgba = None
            if v.material is not None:
                rgba = v.material.color.rgba if v.material.color is not None else mats.get(v.material.name)
            color, alpha = _rgb(rgba) if rgba is not None else (_link_color(), 1.0)
            if geo.box is not None:
                item = ("box", tuple(float(x) for x in geo.box.size))
            elif geo.cylinder is not None:
                item = ("cylinder", (float(geo.cylinder.radius), float(geo.cylinder.length)))
            elif geo.sphere is not None:
                item = ("sphere", (float(geo.sphere.radius),))
            elif geo.mesh is not None:
                fn = geo.mesh.filename
                if fn.startswith("file://"):
                    fn = fn[7:]
                if not os.path.isabs(fn):
                    fn = os.path.join(base_dir, fn)
                scale = tuple(geo.mesh.scale) if geo.mesh.scale is not None else (1.0, 1.0, 1.0)
                item = ("mesh", _read_mesh(fn, scale))
            else:  # pragma: no cover - URDF allows nothing else
                continue
            out.append((link.name, i, item[0], item[1], origin, color, alpha))
    return tuple(out)


def urdf_visuals(model) -> tuple:
    """The visuals of ``model``'s URDF (cached per URDF file): tuples
    ``(link, index, kind, params, origin (4, 4), color 0xRRGGBB, alpha)``."""
    path = getattr(model, "urdf_path", None)
    if path is not None and os.path.isfile(str(path)):
        return _visuals_of_file(os.path.abspath(str(path)))
    if not hasattr(model, "urdf"):
        raise InvalidInputError("a biped model needs urdf() or urdf_path", model=repr(model))
    return _visuals_of_urdf(model.urdf(), os.getcwd())
