"""Frame-tagged points: coordinates that know the frame they are expressed in.

``Point(coords, frame=F)``: the point whose coordinates in F are ``coords`` (world: ``R p + t``).
Subtracting two points gives a free vector only when both are in the same frame (otherwise
:class:`~screwzmp.errors.FrameMismatchError`); :meth:`Wrench.moment_about` accepts a Point in
any frame and converts it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from screwzmp.checks import as_vec3
from screwzmp.geometry.frames import Frame, as_frame, frame_name, point_from_world, point_to_world, require_same_frame

__all__ = ["Point"]


class Point:
    """A point with coordinates ``coords`` (m) in ``frame`` (None = world)."""

    __slots__ = ("coords", "frame")

    def __init__(self, coords: Any, frame: Frame = None) -> None:
        self.coords = as_vec3(coords, "point")
        self.coords.setflags(write=False)
        self.frame = as_frame(frame)

    def in_world(self) -> "Point":
        """The same point with world coordinates."""
        return self if self.frame is None else Point(point_to_world(self.frame, self.coords))

    def expressed_in(self, frame: Frame) -> "Point":
        """The same point with coordinates in ``frame`` (None: the world)."""
        frame = as_frame(frame)
        return Point(point_from_world(frame, self.in_world().coords), frame)

    def __sub__(self, other: "Point") -> np.ndarray:
        """The free vector ``self − other`` (same frame required)."""
        if not isinstance(other, Point):
            return NotImplemented
        require_same_frame(self.frame, other.frame, "two points")
        return self.coords - other.coords

    def isclose(self, other: "Point", atol: float = 1e-9) -> bool:
        """Whether the two points are within ``atol`` (m, per coordinate) of each other in the world."""
        return bool(np.allclose(self.in_world().coords, other.in_world().coords, rtol=0, atol=atol))

    def __repr__(self) -> str:
        where = "" if self.frame is None else f", frame={frame_name(self.frame)}"
        return f"Point({self.coords.tolist()}{where})"
