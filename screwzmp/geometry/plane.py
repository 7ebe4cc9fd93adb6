"""Planes of any orientation (the ground of seed 001, which is never assumed horizontal).

A plane is ``{x : (x − o)·n = 0}`` with a point ``o`` on it and a unit normal ``n``. For the
ground, ``n`` points *out of* the ground (into the half-space where the robot is), so that a
supporting ground force has ``f·n > 0``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from screwzmp.checks import TOL, as_batch3, as_vec3, finite_scalar, unit
from screwzmp.geometry.frames import (
    Frame,
    as_frame,
    frame_from,
    point_from_world,
    point_to_world,
    vector_from_world,
    vector_to_world,
)

__all__ = ["Plane", "tangent_basis"]


def tangent_basis(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors ``(e1, e2)`` with ``(e1, e2, n)`` a right-handed orthonormal basis.

    ``e1`` is the world x axis projected on the plane when that is well defined (|n_x| < 0.9),
    else the projected world y axis; so a horizontal ground gets ``e1 = x``, ``e2 = y``.
    """
    n = unit(as_vec3(normal, "normal"), "normal")
    ref = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = ref - (ref @ n) * n
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    return e1, e2


class Plane:
    """A plane through ``point`` with unit ``normal`` (any orientation), in ``frame``.

    ``Plane(point, normal)``: both (3,), finite, the normal non-zero (it is normalised).
    """

    __slots__ = ("point", "normal", "frame")

    def __init__(self, point: Any, normal: Any, frame: Frame = None) -> None:
        p = as_vec3(point, "plane point")
        n = as_vec3(normal, "ground normal")
        self.normal = unit(n, "ground normal")
        self.point = p
        self.frame = as_frame(frame)
        self.point.setflags(write=False)
        self.normal.setflags(write=False)

    @classmethod
    def horizontal(cls, height: float = 0.0) -> "Plane":
        """The world plane ``z = height`` with normal +z."""
        return cls([0.0, 0.0, finite_scalar(height, "height")], [0.0, 0.0, 1.0])

    @classmethod
    def from_frame(cls, pose: pin.SE3) -> "Plane":
        """The xy-plane of ``pose`` (normal = its z axis), in world coordinates."""
        pose = as_frame(pose)
        return cls(pose.translation, pose.rotation[:, 2])

    # -- frames -------------------------------------------------------------------------
    def in_world(self) -> "Plane":
        """The same plane with world coordinates."""
        if self.frame is None:
            return self
        return Plane(point_to_world(self.frame, self.point), vector_to_world(self.frame, self.normal))

    def expressed_in(self, frame: Frame) -> "Plane":
        """The same plane with coordinates in ``frame``."""
        w = self.in_world()
        frame = as_frame(frame)
        return Plane(point_from_world(frame, w.point), vector_from_world(frame, w.normal), frame)

    def ground_frame(self) -> pin.SE3:
        """The frame Ψ0 of seed 001 section VI-A: origin ``point``, xy-plane = the plane, z = n.

        Returned as the pose in this plane's own coordinates (the world when ``frame`` is None).
        Its x, y axes are :func:`tangent_basis` of the normal.
        """
        e1, e2 = tangent_basis(self.normal)
        return frame_from(np.column_stack([e1, e2, self.normal]), self.point)

    # -- queries ------------------------------------------------------------------------
    def signed_distance(self, p: Any) -> np.ndarray | float:
        """``(p − o)·n`` for a point (3,) → float, or points (N, 3) → (N,)."""
        a = np.asarray(p, dtype=float)
        if a.ndim == 1:
            return float((as_vec3(a, "point") - self.point) @ self.normal)
        return (as_batch3(a, "points") - self.point) @ self.normal

    def project(self, p: Any) -> np.ndarray:
        """Orthogonal projection of point(s) (3,) or (N, 3) on the plane."""
        a = np.asarray(p, dtype=float)
        d = self.signed_distance(a)
        if a.ndim == 1:
            return a - d * self.normal
        return a - np.asarray(d)[:, None] * self.normal

    def contains(self, p: Any, tol: float = TOL) -> bool:
        """True when the point lies on the plane within ``tol·max(1, |p|, |o|)`` metres."""
        a = as_vec3(p, "point")
        scale = max(1.0, float(np.linalg.norm(a)), float(np.linalg.norm(self.point)))
        return abs(self.signed_distance(a)) <= tol * scale

    def __repr__(self) -> str:
        return f"Plane(point={self.point.tolist()}, normal={self.normal.tolist()})"
