"""A walk of several mirrored half-steps (:class:`screwzmp.synthesis.walk.Walk`) as a scene.

Half-step k of a walk is the model's half-step, placed on its stance foot and, for odd k (the
left foot in support), mirrored y → −y. A mirror is not a rigid motion, but the models' links
are symmetric about their own x-z plane, so the mirror image of a link is the link placed by
the *conjugated* placement ``Mir · M · Mir`` (Mir = diag(1, −1, 1)), a proper rotation and a
mirrored position: every visual then appears exactly where and how the mirror image would be.
"""

from __future__ import annotations

import numpy as np

from screwzmp.scenes.biped import _geometry, _visual_links, urdf_visuals
from screwzmp.scenes.primitives import child, material, mesh, place

__all__ = ["walk_figure", "walk_placements"]

_MIR = np.diag([1.0, -1.0, 1.0, 1.0])


def walk_placements(model, q, foot, mirror: float) -> dict:
    """World 4×4 placements of the model's links at joint angles ``q`` (model numbering) on the
    stance foot at ``foot`` (x, y) [m], mirrored when ``mirror`` < 0."""
    T = np.eye(4)
    T[:2, 3] = np.asarray(foot, dtype=float)
    out = {}
    for name, M in model.link_placements(q).items():
        H = np.asarray(M.homogeneous, dtype=float)
        out[name] = T @ (_MIR @ H @ _MIR if mirror < 0 else H)
    return out


def walk_figure(path: str, model, q, foot, mirror: float, opacity: float = 1.0,
                color: int | None = None) -> list:
    """Commands drawing the figure of a walk sample under ``path`` (as
    :func:`screwzmp.scenes.biped`, placed by :func:`walk_placements`)."""
    cmds = []
    for link, i, kind, params, origin, c, alpha in urdf_visuals(model):
        geom, intrinsic = _geometry(kind, params)
        p = child(path, f"{link}/v{i}")
        cmds.append(mesh(p, geom, material(c if color is None else color, alpha * opacity, kind="phong")))
        cmds.append(place(p, origin @ intrinsic))
    pl = walk_placements(model, q, foot, mirror)
    for link in _visual_links(model):
        cmds.append(place(child(path, link), pl[link]))
    return cmds
