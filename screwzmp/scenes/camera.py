"""The camera and the viewer's own furniture (grid, axes, background).

meshcat 0.3.2's viewer draws the scene (z up) under a root rotated by -90° about x (three.js is
y up) and keeps its camera at ``/Cameras/default/rotated/<object>``, under a group rotated by
+90° about x that cancels it: the camera lives in three.js's own y-up coordinates,
``(x, y, z)_scene -> (x, z, -y)``. It is orbited by three.js OrbitControls. meshcat 0.3.2 has no
``set_cam_pos``/``set_cam_target`` command; instead:

* ``set_property "position"`` on ``/Cameras/default/rotated/<object>`` places the camera, and
* ``set_property "target"`` on the same path sets the point it looks at and orbits about;
  meshcat stores it on the camera and ``/static/js/scene.js`` hands it to the OrbitControls,

both in those y-up coordinates. :func:`camera_look_at` takes world (scene) points and converts.
"""

from __future__ import annotations

import math

import numpy as np
from meshcat.commands import SetProperty
from meshcat.path import Path

from screwzmp.errors import InvalidInputError
from screwzmp.scenes.primitives import vec3

__all__ = ["CAMERA_PATH", "camera_eye_from_commands", "camera_frame", "camera_look_at", "viewer_style"]

CAMERA_PATH = "/Cameras/default/rotated/<object>"
_CAM = Path(("Cameras", "default", "rotated", "<object>"))
_Y_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # scene -> camera coords
DEFAULT_FOV = 75.0  # degrees, vertical: meshcat's default PerspectiveCamera


def camera_look_at(eye, target=(0.0, 0.0, 0.0)) -> list:
    """Commands putting the camera at world point ``eye`` looking at (and orbiting about) world
    point ``target`` (metres)."""
    e = vec3(eye, "camera eye")
    w = vec3(target, "camera target")
    if np.linalg.norm(e - w) < 1e-9:
        raise InvalidInputError("the camera eye must differ from its target", eye=e, target=w)
    return [
        SetProperty("position", [float(x) for x in _Y_UP @ e], _CAM),
        SetProperty("target", [float(x) for x in _Y_UP @ w], _CAM),
    ]


def camera_frame(points, direction=(1.0, -0.8, 0.55), margin: float = 1.15,
                 fov_deg: float = DEFAULT_FOV, min_radius: float = 0.05) -> list:
    """Commands framing ``points`` ((N, 3) or (3,), metres): the camera looks at the centre of
    their bounding box from ``direction`` (world, need not be unit), far enough for the bounding
    sphere (times ``margin``) to fit the vertical field of view ``fov_deg``."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    if p.size == 0 or not np.all(np.isfinite(p)):
        raise InvalidInputError("camera_frame needs finite points", points=p)
    d = vec3(direction, "view direction")
    nd = np.linalg.norm(d)
    if nd == 0:
        raise InvalidInputError("the view direction must not be zero", direction=d)
    lo, hi = p.min(axis=0), p.max(axis=0)
    center = (lo + hi) / 2
    radius = max(float(np.linalg.norm(hi - lo)) / 2, min_radius)
    dist = margin * radius / math.sin(math.radians(fov_deg) / 2)
    return camera_look_at(center + dist * d / nd, center)


def camera_eye_from_commands(commands) -> tuple[np.ndarray, np.ndarray]:
    """The world (eye, target) that a list from :func:`camera_look_at` sets (its inverse)."""
    eye = target = None
    for cmd in commands:
        d = cmd.lower()
        if d["type"] == "set_property" and d["path"] == CAMERA_PATH:
            if d["property"] == "position":
                eye = _Y_UP.T @ np.asarray(d["value"], float)
            elif d["property"] == "target":
                target = _Y_UP.T @ np.asarray(d["value"], float)
    if eye is None or target is None:
        raise InvalidInputError("these commands do not place the camera")
    return eye, target


def viewer_style(grid: bool = True, axes: bool = False, background: str = "light") -> list:
    """Commands for meshcat's own scene furniture: its 20 m grid in the world ``z = 0`` plane,
    its axes triad at the origin, and the background (``"light"``: white to light grey, like a
    printed figure; ``"meshcat"``: meshcat's sky gradient; ``"none"``: transparent)."""
    cmds = [
        SetProperty("visible", bool(grid), Path(("Grid",))),
        SetProperty("visible", bool(axes), Path(("Axes",))),
    ]
    bg = Path(("Background",))
    if background == "light":
        cmds += [SetProperty("top_color", [1.0, 1.0, 1.0], bg),
                 SetProperty("bottom_color", [0.86, 0.88, 0.91], bg),
                 SetProperty("visible", True, bg)]
    elif background == "meshcat":
        cmds += [SetProperty("top_color", [135 / 255, 206 / 255, 250 / 255], bg),
                 SetProperty("bottom_color", [25 / 255, 25 / 255, 112 / 255], bg),
                 SetProperty("visible", True, bg)]
    elif background == "none":
        cmds += [SetProperty("visible", False, bg)]
    else:
        raise InvalidInputError("background is 'light', 'meshcat' or 'none'", background=background)
    return cmds
