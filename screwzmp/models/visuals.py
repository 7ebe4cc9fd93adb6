"""The visuals of a biped's URDF, read once per file: what :mod:`screwzmp.scenes.biped` draws.

:func:`urdf_visuals` returns, for every ``<visual>`` of every link, a tuple
``(link, index, kind, params, origin (4, 4), color 0xRRGGBB, alpha)`` with ``kind`` one of
``"box"`` (params: size x, y, z in m), ``"cylinder"`` (radius, length in m, along the link's z as
in URDF), ``"sphere"`` (radius) and ``"mesh"`` (params: ``(vertices (m, 3) in m, scaled;
faces (k, 3))``, the mesh file already read with trimesh). The file reading lives here so that
the scene functions stay pure.
"""

from __future__ import annotations

import hashlib
import os
import pathlib
from functools import lru_cache

import numpy as np

from screwzmp.errors import InvalidInputError, ModelError

__all__ = ["decimated_meshes", "urdf_visuals"]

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


@lru_cache(maxsize=8)
def decimated_meshes(urdf_path: str, budget: int) -> dict:
    """``{(link, i): (vertices (V, 3) float32 in m, faces (F, 3) uint32)}`` for every mesh visual
    of the URDF file ``urdf_path``, decimated (trimesh's quadric decimation) to ``budget``
    triangles in all, shared in proportion to each mesh's size (at least 60 each). Cached in an
    ``.npz`` beside the URDF (a damaged cache is rebuilt); for the large meshes of
    example-robot-data's humanoids (Talos: 159 000 triangles) in a browser scene."""
    import trimesh

    meshes = [(link, i, params[0], params[1])
              for link, i, kind, params, *_ in _visuals_of_file(os.path.abspath(urdf_path)) if kind == "mesh"]
    key = hashlib.sha1(f"{urdf_path}:{budget}:1".encode()).hexdigest()[:12]
    cache = pathlib.Path(urdf_path).with_suffix(f".view-{key}.npz")
    if cache.exists():
        try:
            z = np.load(cache)
            return {(str(z[f"l{k}"]), int(z[f"i{k}"])): (z[f"v{k}"], z[f"f{k}"])
                    for k in range(int(z["n"]))}
        except Exception:  # a damaged cache is rebuilt
            pass
    total = sum(len(F) for *_, F in meshes) or 1
    out, arrays = {}, {"n": np.array(len(meshes))}
    for k, (link, i, V, F) in enumerate(meshes):
        target = max(60, int(budget * len(F) / total))
        if len(F) > target:
            m = trimesh.Trimesh(np.array(V, float), np.array(F, np.int64), process=False)  # writable copies
            m = m.simplify_quadric_decimation(face_count=target)
            V, F = np.asarray(m.vertices), np.asarray(m.faces)
        V, F = np.asarray(V, np.float32), np.asarray(F, np.uint32)
        out[(link, i)] = (V, F)
        arrays.update({f"l{k}": np.array(link), f"i{k}": np.array(i), f"v{k}": V, f"f{k}": F})
    tmp = cache.with_suffix(".tmp.npz")
    try:
        np.savez(tmp, **arrays)
        tmp.replace(cache)
    except OSError:  # a read-only folder: no cache, the next process decimates again
        pass
    return out
