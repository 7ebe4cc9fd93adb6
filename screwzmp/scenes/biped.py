"""The biped from its URDF, in any posture, and animated along a trajectory.

The model is a :class:`screwzmp.models.Biped` (``load_biped("vukobratovic14")``; anything with
``urdf()`` returning a ``yourdfpy.URDF`` and ``link_placements(q)`` returning world
``pin.SE3`` placements of the URDF links works). Joint angles ``q`` are in *seed numbering*
(``q1 .. qn``, radians), as everywhere in ``screwzmp.models``.

No file is read here: the URDF's visuals (and any mesh files) come from
:func:`screwzmp.models.visuals.urdf_visuals` (cached per URDF file).

Scene layout under ``path``: one node per URDF link that has visuals, ``path/<link>``, placed by
:func:`biped_posture` (a ``set_transform`` per link: the link frame in the world), and under it
``path/<link>/v<i>``, the link's i-th visual (box, cylinder, sphere from meshcat's own
primitives; a mesh file through trimesh) with its URDF ``<origin>`` and material colour. So a new
posture costs one small ``set_transform`` per link, and :func:`biped_animation` animates the same
nodes with a meshcat animation (``set_animation``: keyframes of position and quaternion per link,
played by the viewer).
"""

from __future__ import annotations

import os

import meshcat.geometry as g
import meshcat.transformations as tf
import numpy as np
from meshcat.animation import Animation, AnimationClip, js_position, js_quaternion
from meshcat.commands import SetAnimation

from screwzmp.errors import InvalidInputError, ModelError
from screwzmp.models.visuals import urdf_visuals
from screwzmp.scenes.ground import point_marker
from screwzmp.scenes.primitives import Frozen, child, cylinder, material, mesh, node, place, segment_matrix, vec3
from screwzmp.scenes.style import COLORS

__all__ = [
    "biped",
    "biped_animation",
    "biped_points",
    "biped_posture",
    "com_marker",
    "stop_animation",
    "urdf_visuals",
]


def _geometry(kind: str, params) -> tuple[g.Geometry, np.ndarray]:
    """meshcat geometry + its intrinsic placement (URDF cylinders are along z, meshcat's along y)."""
    if kind == "box":
        return g.Box(list(params)), np.eye(4)
    if kind == "cylinder":
        radius, length = params
        c = g.Cylinder(length, radius)
        c.radialSegments = 24
        return c, tf.rotation_matrix(np.pi / 2, [1.0, 0.0, 0.0])
    if kind == "sphere":
        return g.Sphere(params[0]), np.eye(4)
    if kind == "mesh":  # vertices (m, 3) and faces (k, 3), read by screwzmp.models.visuals
        vertices, faces = params
        return g.TriangularMeshGeometry(np.asarray(vertices, float), np.asarray(faces)), np.eye(4)
    raise ModelError(f"unknown URDF geometry {kind}")  # pragma: no cover


def biped(path: str, model, q=None, opacity: float = 1.0, color: int | None = None) -> list:
    """Commands drawing ``model`` from its URDF under ``path``, in posture ``q`` (seed
    numbering, radians; default the upright ``q = 0``). ``color`` overrides the URDF colours;
    ``opacity`` < 1 makes the figure translucent (to see a ZMP construction through it).

    The figure's objects do not depend on ``q``: for a model with a URDF file they are built and
    lowered once per (file, path, opacity, colour) and the same :class:`~screwzmp.scenes.
    primitives.Frozen` commands are returned on every call, so a redraw costs the posture only
    (the scene hub recognises them at once)."""
    urdf = getattr(model, "urdf_path", None)
    if urdf is not None and os.path.isfile(str(urdf)):
        cmds = list(_figure_cached(os.path.abspath(str(urdf)), str(path), float(opacity), color, model))
    else:
        cmds = _figure(path, model, opacity, color)
    q = np.zeros(model.n) if q is None else q
    return cmds + biped_posture(path, model, q)


def _figure(path, model, opacity, color) -> list:
    cmds = []
    for link, i, kind, params, origin, c, alpha in urdf_visuals(model):
        geom, intrinsic = _geometry(kind, params)
        p = child(path, f"{link}/v{i}")
        cmds.append(mesh(p, geom, material(c if color is None else color, alpha * opacity, kind="phong")))
        cmds.append(place(p, origin @ intrinsic))
    return cmds


_FIGURES: dict = {}


def _figure_cached(urdf: str, path: str, opacity: float, color, model) -> tuple:
    key = (urdf, path, opacity, color)
    hit = _FIGURES.get(key)
    if hit is None:
        if len(_FIGURES) >= 32:
            _FIGURES.pop(next(iter(_FIGURES)))
        hit = _FIGURES[key] = tuple(Frozen(c) for c in _figure(path, model, opacity, color))
    return hit


def _visual_links(model) -> list[str]:
    seen = []
    for link, *_ in urdf_visuals(model):
        if link not in seen:
            seen.append(link)
    return seen


def biped_posture(path: str, model, q) -> list:
    """One ``set_transform`` per link with visuals: the link frames in the world at posture ``q``
    ((n,) seed numbering, radians), from ``model.link_placements(q)`` (pinocchio forward
    kinematics)."""
    placements = model.link_placements(q)
    cmds = []
    for link in _visual_links(model):
        if link not in placements:
            raise ModelError(f"the model gives no placement for the URDF link {link}", link=link)
        cmds.append(place(child(path, link), np.asarray(placements[link].homogeneous, float)))
    return cmds


def biped_points(model, q) -> np.ndarray:
    """World origins of the link frames at ``q`` ((k, 3)), e.g. to frame the camera on the
    figure (:func:`screwzmp.scenes.camera_frame`)."""
    pl = model.link_placements(q)
    return np.array([np.asarray(pl[k].translation, float) for k in pl])


def biped_animation(path: str, model, times, qs, play: bool = True, repetitions: int = 1,
                    loop: bool = False, points: dict | None = None) -> list:
    """A meshcat animation of the figure drawn by :func:`biped` along the trajectory ``qs``
    ((N, n) seed numbering, radians) at ``times`` ((N,) seconds, increasing). The viewer plays it
    (``repetitions`` times, or forever if ``loop``); its controls pause and scrub it.

    ``points``: ``{path: (N, 3) world positions}`` of other nodes that move with it (e.g. a ZMP
    marker drawn at the origin under ``"zmp"``, animated along the ZMP trajectory); their node is
    translated to each position at the same times."""
    try:
        t = np.asarray(times, dtype=float)
        Q = np.asarray(qs, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError("the animation needs (N,) times and (N, n) joint angles "
                                "(every row the same length)") from None
    if t.ndim != 1 or len(t) < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InvalidInputError("animation times must be (N,) increasing finite seconds, N >= 2",
                                shape=list(t.shape))
    if Q.ndim != 2 or Q.shape[0] != len(t) or not np.all(np.isfinite(Q)):
        raise InvalidInputError("the trajectory must be (N, n) finite joint angles, one row per time",
                                shape=list(Q.shape), times=len(t))
    links = _visual_links(model)
    clips = {link: AnimationClip(fps=1, name="default") for link in links}  # fps 1: times in s
    t = t - t[0]
    for ti, qi in zip(t, Q):
        pl = model.link_placements(qi)
        for link in links:
            m = np.asarray(pl[link].homogeneous, float)
            clips[link].set_property(float(ti), "position", "vector3", [float(x) for x in js_position(m)])
            clips[link].set_property(float(ti), "quaternion", "quaternion",
                                     [float(x) for x in js_quaternion(m)])
    anim = Animation(default_framerate=1)
    for link in links:
        anim.clips[child(path, link)] = clips[link]
    for other, pos in (points or {}).items():
        P = np.asarray(pos, dtype=float)
        if P.shape != (len(t), 3) or not np.all(np.isfinite(P)):
            raise InvalidInputError(f"the positions of {other!r} must be (N, 3) finite, one per time",
                                    shape=list(P.shape), times=len(t))
        clip = AnimationClip(fps=1, name="default")
        for ti, p in zip(t, P):
            clip.set_property(float(ti), "position", "vector3", [float(x) for x in p])
        anim.clips[node(other)] = clip
    reps = 1_000_000 if loop else int(repetitions)
    return [SetAnimation(anim, play=bool(play), repetitions=reps)]


def stop_animation() -> list:
    """Stop and forget the page's animation (meshcat keeps one at a time): an empty
    ``set_animation``. Send it before going back to static postures."""
    return [SetAnimation(Animation(), play=False)]


def com_marker(path: str, com, ground_height: float = 0.0, radius: float = 0.025) -> list:
    """The centre of mass: a black ball at ``com`` (m) and a thin plumb line down to the ground
    plane ``z = ground_height`` (its vertical projection, for static balance)."""
    c = vec3(com, "centre of mass")
    cmds = point_marker(path, c, radius=radius, color=COLORS["com"])
    line = child(path, "plumb")
    foot = np.array([c[0], c[1], ground_height])
    cmds += [mesh(line, cylinder(1.0, 0.12 * radius), material(COLORS["com"], 0.6)),
             place(line, segment_matrix(foot, c))]
    return cmds
