"""Twists: 6D velocities, the dual of wrenches (seed 001, section III).

``Twist(angular, linear, frame=F)``: the angular velocity ω (rad/s) and the linear velocity
``v`` (m/s) of the body point that coincides with F's origin, both along F's axes. Plücker
order, dual to the wrench's ``(m; f)``: ``T = (ω; v)``, so that the power is ``Wᵀ T = m·ω +
f·v`` in any frame. Pinocchio's ``pin.Motion`` is ``[v; ω]`` (linear first).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from screwzmp.checks import as_array, as_vec3, cross3, finite_scalar
from screwzmp.errors import InvalidInputError
from screwzmp.geometry.frames import Frame, as_frame, frame_name, require_same_frame

__all__ = ["Twist"]


class Twist:
    """Angular velocity ω and linear velocity v at the origin of ``frame`` (None = world)."""

    __slots__ = ("angular", "linear", "frame")

    def __init__(self, angular: Any, linear: Any = (0.0, 0.0, 0.0), frame: Frame = None) -> None:
        self.angular = as_vec3(angular, "angular velocity")
        self.linear = as_vec3(linear, "linear velocity")
        self.frame = as_frame(frame)
        self.angular.setflags(write=False)
        self.linear.setflags(write=False)

    def plucker(self) -> np.ndarray:
        """``(ω; v)`` (6,), angular first (dual of the wrench's ``(m; f)``)."""
        return np.concatenate([self.angular, self.linear])

    @classmethod
    def from_plucker(cls, x6: Any, frame: Frame = None) -> "Twist":
        """From Plücker coordinates ``(ω; v)`` (6,), angular first."""
        x = as_array(x6, "Plücker coordinates")
        if x.shape != (6,):
            raise InvalidInputError("Plücker coordinates of a twist are 6 numbers (ω; v)")
        return cls(x[:3], x[3:], frame)

    def to_pin(self) -> pin.Motion:
        """Pinocchio ``pin.Motion``; its ``.vector`` is ``[v; ω]`` (**linear first**)."""
        return pin.Motion(self.linear.copy(), self.angular.copy())

    @classmethod
    def from_pin(cls, motion: pin.Motion, frame: Frame = None) -> "Twist":
        """From a pinocchio ``pin.Motion`` (``[v; ω]``, linear first) in ``frame``."""
        if not isinstance(motion, pin.Motion):
            raise InvalidInputError("from_pin expects a pinocchio pin.Motion")
        return cls(motion.angular, motion.linear, frame)

    def velocity_at(self, point: Any) -> np.ndarray:
        """Velocity of the body point at ``point`` (this frame's coordinates): v + ω × p."""
        return self.linear + cross3(self.angular, as_vec3(point, "point"))

    def in_world(self) -> "Twist":
        """The same twist with world coordinates (the adjoint of the frame's pose)."""
        if self.frame is None:
            return self
        m = self.frame.act(self.to_pin())
        return Twist(m.angular, m.linear, None)

    def expressed_in(self, frame: Frame) -> "Twist":
        """The same twist with coordinates in ``frame`` (None: the world)."""
        frame = as_frame(frame)
        w = self.in_world()
        if frame is None:
            return w
        m = frame.actInv(w.to_pin())
        return Twist(m.angular, m.linear, frame)

    def __add__(self, other: "Twist") -> "Twist":
        if not isinstance(other, Twist):
            return NotImplemented
        require_same_frame(self.frame, other.frame, "two twists")
        return Twist(self.angular + other.angular, self.linear + other.linear, self.frame)

    def __neg__(self) -> "Twist":
        return Twist(-self.angular, -self.linear, self.frame)

    def __mul__(self, s: float) -> "Twist":
        s = finite_scalar(s, "scale factor")
        return Twist(s * self.angular, s * self.linear, self.frame)

    __rmul__ = __mul__

    def power(self, wrench) -> float:
        """Power of ``wrench`` on this twist (see :meth:`Wrench.power`)."""
        return wrench.power(self)

    def __repr__(self) -> str:
        where = "" if self.frame is None else f", frame={frame_name(self.frame)}"
        return f"Twist(angular={self.angular.tolist()}, linear={self.linear.tolist()}{where})"
