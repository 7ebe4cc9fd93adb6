"""Screws: an undirected axis (Δ) plus a pitch λ (seed 001, section III).

``S = (ω, r, λ)``: ``r`` a point on the axis, ``ω`` a unit direction, ``λ`` the pitch in metres.
Because the axis is undirected, ``S(ω, r, λ) == S(−ω, r, λ)`` (seed 001, section III). The
pitch λ = ∞ (``math.inf``) denotes a pure moment (seed 001 eq. 4); such a screw is fixed by its
direction alone (a moment is a free vector), so two infinite-pitch screws with parallel axes are
equal wherever their axes lie; ``r`` is kept only for drawing.

The direction ``ω`` stored in a screw is the reference for the sign of an intensity: a wrench of
intensity ``v`` on ``S`` has force ``v ω`` (seed 001 eq. 2).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from screwzmp.checks import TOL, cross3
from screwzmp.errors import InvalidInputError
from screwzmp.geometry.frames import Frame
from screwzmp.geometry.line import Line

__all__ = ["Screw"]


class Screw:
    """A screw ``(ω, r, λ)`` in ``frame`` (None = world): axis ``Line(r, ω)`` and pitch λ."""

    __slots__ = ("axis", "pitch")

    def __init__(self, omega: Any, r: Any, pitch: float, frame: Frame = None) -> None:
        try:
            lam = float(pitch)
        except (TypeError, ValueError):
            raise InvalidInputError("the pitch must be a number (or math.inf)", pitch=repr(pitch)) from None
        if math.isnan(lam):
            raise InvalidInputError("the pitch must not be NaN", pitch=lam)
        if math.isinf(lam):
            lam = math.inf  # -inf and +inf are the same pure-moment screw
        self.axis = Line(r, omega, frame)
        self.pitch = lam

    @classmethod
    def on_axis(cls, axis: Line, pitch: float) -> "Screw":
        """The screw with the given axis (its direction is the sign reference) and pitch."""
        return cls(axis.direction, axis.point, pitch, axis.frame)

    @classmethod
    def pure_force(cls, axis: Line) -> "Screw":
        """λ = 0 (seed 001 eq. 3)."""
        return cls.on_axis(axis, 0.0)

    @classmethod
    def pure_moment(cls, direction: Any, point: Any = (0.0, 0.0, 0.0), frame: Frame = None) -> "Screw":
        """λ = ∞ (seed 001 eq. 4); ``point`` only places the drawing of the axis."""
        return cls(direction, point, math.inf, frame)

    # -- accessors ----------------------------------------------------------------------
    @property
    def omega(self) -> np.ndarray:
        """ω (3,): the unit direction of the axis (seed 001 eq. 1)."""
        return self.axis.direction

    @property
    def r(self) -> np.ndarray:
        """r (3,): the point of the axis nearest the frame's origin (seed 001 eq. 1)."""
        return self.axis.point

    @property
    def frame(self) -> Frame:
        """The frame of the coordinates (None: the world)."""
        return self.axis.frame

    @property
    def is_pure_moment(self) -> bool:
        """True for the infinite pitch (λ = ∞): a pure moment about ω."""
        return math.isinf(self.pitch)

    @property
    def is_pure_force(self) -> bool:
        """True for the zero pitch (λ = 0): a pure force along the axis."""
        return self.pitch == 0.0

    def unit_plucker(self) -> np.ndarray:
        """Plücker coordinates ``(m; f)`` (6,) of the unit-intensity wrench on this screw.

        ``(r ∧ ω + λ ω; ω)`` for finite λ (seed 001 eq. 2), ``(ω; 0)`` for λ = ∞ (eq. 4, unit
        pseudo-intensity).
        """
        w, r = self.omega, self.r
        if self.is_pure_moment:
            return np.concatenate([w, np.zeros(3)])
        return np.concatenate([cross3(r, w) + self.pitch * w, w])

    # -- frames -------------------------------------------------------------------------
    def in_world(self) -> "Screw":
        """The same screw with world coordinates."""
        return Screw.on_axis(self.axis.in_world(), self.pitch)

    def expressed_in(self, frame: Frame) -> "Screw":
        """The same screw with coordinates in ``frame`` (None: the world)."""
        return Screw.on_axis(self.axis.expressed_in(frame), self.pitch)

    def reversed(self) -> "Screw":
        """The same screw with the opposite reference direction (the same screw, seed §III)."""
        return Screw.on_axis(self.axis.reversed(), self.pitch)

    # -- comparison ---------------------------------------------------------------------
    def isclose(self, other: "Screw", tol: float = TOL, pitch_atol: float = 1e-12) -> bool:
        """Same undirected axis (for λ = ∞: parallel axes) and the same pitch."""
        a, b = self.in_world(), other.in_world()
        if a.is_pure_moment or b.is_pure_moment:
            return a.is_pure_moment and b.is_pure_moment and a.axis.is_parallel(b.axis, tol)
        if abs(a.pitch - b.pitch) > pitch_atol + tol * max(abs(a.pitch), abs(b.pitch)):
            return False
        return a.axis.same_axis(b.axis, tol)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Screw):
            return NotImplemented
        return self.isclose(other)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"Screw(omega={self.omega.tolist()}, r={self.r.tolist()}, pitch={self.pitch})"
