"""Plücker lines: undirected-or-directed straight lines in space (axes of screws).

A line through point ``p`` with unit direction ``d`` has Plücker coordinates, in the order
this library uses everywhere for line-like 6-vectors (seed 001 eq. 2's order),

    L = (m; d),   m = p × d   (the moment of the unit direction about the frame origin).

``m`` does not depend on which point ``p`` of the line is used; ``d·m = 0``. The point of the
line closest to the frame origin is ``d × m``. A ``Line`` carries a direction (needed for
intensities' signs), but :meth:`Line.same_axis` and ``==`` compare lines as undirected axes,
as seed 001 section III requires of a screw's axis.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from screwzmp.checks import TOL, as_array, as_vec3, cross3, unit
from screwzmp.errors import DegenerateGeometryError, InvalidInputError
from screwzmp.geometry.frames import (
    Frame,
    as_frame,
    point_from_world,
    point_to_world,
    require_same_frame,
    vector_from_world,
    vector_to_world,
)
from screwzmp.geometry.plane import Plane

__all__ = ["Line"]


def _scale(*pts: np.ndarray) -> float:
    return max([1.0] + [float(np.linalg.norm(p)) for p in pts])


class Line:
    """A straight line ``{point + t·direction}`` in ``frame`` (None = world).

    ``point`` is stored as the point of the line closest to the frame origin and
    ``direction`` as a unit vector; ``moment = point × direction``.
    """

    __slots__ = ("point", "direction", "frame")

    def __init__(self, point: Any, direction: Any, frame: Frame = None) -> None:
        p = as_vec3(point, "line point")
        d = unit(as_vec3(direction, "line direction"), "line direction")
        self.direction = d
        self.point = p - (p @ d) * d  # closest point to the origin
        self.frame = as_frame(frame)
        self.point.setflags(write=False)
        self.direction.setflags(write=False)

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_point_direction(cls, point: Any, direction: Any, frame: Frame = None) -> "Line":
        """The line through ``point`` along ``direction`` (non-zero)."""
        return cls(point, direction, frame)

    @classmethod
    def from_points(cls, a: Any, b: Any, frame: Frame = None) -> "Line":
        """The line through ``a`` and ``b``, directed from a to b; a == b raises."""
        a = as_vec3(a, "first point")
        b = as_vec3(b, "second point")
        if np.linalg.norm(b - a) <= 1e-15 * _scale(a, b):
            raise DegenerateGeometryError(
                "two equal points do not define a line", a=a.tolist(), b=b.tolist()
            )
        return cls(a, b - a, frame)

    @classmethod
    def from_plucker(cls, x6: Any, frame: Frame = None) -> "Line":
        """From Plücker coordinates ``(m; d)`` (6,), ``d ≠ 0``, ``d·m = 0``."""
        x = as_array(x6, "Plücker line coordinates")
        if x.shape != (6,) or not np.all(np.isfinite(x)):
            raise InvalidInputError("Plücker line coordinates must be 6 finite numbers (m; d)")
        m, d = x[:3], x[3:]
        nd = np.linalg.norm(d)
        if nd == 0:
            raise DegenerateGeometryError("the direction part d of a Plücker line must not be zero")
        if abs(d @ m) > TOL * nd * max(np.linalg.norm(m), nd):
            raise DegenerateGeometryError(
                "these are not Plücker coordinates of a line: d·m must be 0", d_dot_m=float(d @ m)
            )
        return cls(cross3(d, m) / nd**2, d, frame)

    # -- coordinates --------------------------------------------------------------------
    @property
    def moment(self) -> np.ndarray:
        """``m = p × d`` (3,)."""
        return cross3(self.point, self.direction)

    def plucker(self) -> np.ndarray:
        """Plücker coordinates ``(m; d)`` (6,), moment first (seed 001 order)."""
        return np.concatenate([self.moment, self.direction])

    def at(self, t: Any) -> np.ndarray:
        """Point(s) ``point + t·direction`` for a scalar (→ (3,)) or an array (N,) (→ (N, 3))."""
        t = np.asarray(t, dtype=float)
        return self.point + t[..., None] * self.direction

    def reversed(self) -> "Line":
        """The same axis with the opposite direction."""
        return Line(self.point, -self.direction, self.frame)

    # -- frames -------------------------------------------------------------------------
    def in_world(self) -> "Line":
        """The same line with world coordinates."""
        if self.frame is None:
            return self
        return Line(point_to_world(self.frame, self.point), vector_to_world(self.frame, self.direction))

    def expressed_in(self, frame: Frame) -> "Line":
        """The same line with coordinates in ``frame`` (None: the world)."""
        w = self.in_world()
        frame = as_frame(frame)
        return Line(point_from_world(frame, w.point), vector_from_world(frame, w.direction), frame)

    # -- predicates ---------------------------------------------------------------------
    def distance_to_point(self, p: Any) -> float:
        """Distance from point ``p`` (same frame) to the line."""
        p = as_vec3(p, "point")
        return float(np.linalg.norm(cross3(p - self.point, self.direction)))

    def contains(self, p: Any, tol: float = TOL) -> bool:
        """Whether ``p`` (3,) lies on the line, within ``tol`` relative to the coordinates' size."""
        p = as_vec3(p, "point")
        return self.distance_to_point(p) <= tol * _scale(p, self.point)

    def is_parallel(self, other: "Line", tol: float = TOL) -> bool:
        """Directions parallel or antiparallel (within ``tol`` radians)."""
        require_same_frame(self.frame, other.frame, "two lines")
        return float(np.linalg.norm(cross3(self.direction, other.direction))) <= tol

    def same_axis(self, other: "Line", tol: float = TOL) -> bool:
        """The two lines are the same undirected axis."""
        return self.is_parallel(other, tol) and self.contains(other.point, tol)

    def __eq__(self, other: object) -> bool:
        """The same undirected axis in space, whatever frames the two are expressed in
        (compared in world coordinates; :meth:`same_axis` itself requires one frame)."""
        if not isinstance(other, Line):
            return NotImplemented
        return self.in_world().same_axis(other.in_world())

    __hash__ = None  # type: ignore[assignment]

    # -- two lines ----------------------------------------------------------------------
    def closest_points(self, other: "Line", tol: float = TOL) -> tuple[np.ndarray, np.ndarray]:
        """The closest points ``(p on self, q on other)`` of two non-parallel lines.

        Parallel lines have infinitely many pairs of closest points: DegenerateGeometryError
        (use :meth:`distance`, which handles them).
        """
        require_same_frame(self.frame, other.frame, "two lines")
        d1, d2 = self.direction, other.direction
        c = cross3(d1, d2)
        s2 = float(c @ c)
        if np.sqrt(s2) <= tol:
            raise DegenerateGeometryError(
                "the lines are parallel, so they have no unique pair of closest points "
                "(their distance is still defined)",
                direction_a=d1.tolist(),
                direction_b=d2.tolist(),
            )
        w = other.point - self.point
        t1 = float(cross3(w, d2) @ c) / s2
        t2 = float(cross3(w, d1) @ c) / s2
        return self.at(t1), other.at(t2)

    def distance(self, other: "Line", tol: float = TOL) -> float:
        """Shortest distance between two lines (parallel lines included)."""
        require_same_frame(self.frame, other.frame, "two lines")
        c = cross3(self.direction, other.direction)
        w = other.point - self.point
        nc = float(np.linalg.norm(c))
        if nc <= tol:
            return float(np.linalg.norm(cross3(w, self.direction)))
        return abs(float(w @ c)) / nc

    def intersection(self, other: "Line", tol: float = TOL) -> np.ndarray:
        """The point where two lines meet; raises if they are parallel or skew."""
        p, q = self.closest_points(other, tol)
        if np.linalg.norm(p - q) > tol * _scale(p, q):
            raise DegenerateGeometryError(
                "the lines do not meet: they are skew (distance "
                f"{np.linalg.norm(p - q):.3g} m)",
                distance=float(np.linalg.norm(p - q)),
            )
        return 0.5 * (p + q)

    # -- line and plane -----------------------------------------------------------------
    def intersect_plane(self, plane: Plane, tol: float = TOL) -> np.ndarray:
        """The point where the line crosses ``plane`` (same frame).

        A line parallel to the plane (|d·n| ≤ tol) raises DegenerateGeometryError.
        """
        require_same_frame(self.frame, plane.frame, "a line and a plane")
        dn = float(self.direction @ plane.normal)
        if abs(dn) <= tol:
            raise DegenerateGeometryError(
                "the line is parallel to the plane, so it does not cross it in one point",
                direction=self.direction.tolist(),
                normal=plane.normal.tolist(),
            )
        t = float((plane.point - self.point) @ plane.normal) / dn
        return self.at(t)

    def __repr__(self) -> str:
        return f"Line(point={self.point.tolist()}, direction={self.direction.tolist()})"
