"""Wrenches: 6D forces (seed 001, sections III-IV).

A ``Wrench(force, moment, frame=F)`` stores the force ``f`` and the moment ``m`` **about the
origin of its frame F**, both with coordinates along F's axes (``frame=None``: the world).
Seed 001 eq. 2 writes it in Plücker coordinates, moment first:

    ᴿW = (m; f) = v ((r ∧ ω; ω) + λ (ω; 0)).

Pinocchio's ``pin.Force`` has the opposite order ``[f; τ]`` (linear first). Both conversions
are here and named by their order: :meth:`Wrench.plucker` / :meth:`Wrench.from_plucker` for
``(m; f)`` and :meth:`Wrench.to_pin` / :meth:`Wrench.from_pin` for ``[f; τ]``.

Changing the frame uses the dual adjoint (pinocchio's ``SE3.act`` on a ``Force``):
``f_w = R f_F``, ``m_w = R m_F + t × R f_F`` for the pose ``(R, t)`` of F in the world.
"""

from __future__ import annotations

import math
from typing import Any, Iterable

import numpy as np
import pinocchio as pin

from screwzmp.checks import TOL, as_array, as_vec3, cross3, finite_scalar, norm3
from screwzmp.errors import DecompositionError, DegenerateGeometryError, InvalidInputError
from screwzmp.geometry.frames import Frame, as_frame, frame_name, require_same_frame, same_frame
from screwzmp.geometry.screw import Screw

__all__ = ["FORCE_ATOL", "Wrench"]

#: A force smaller than this (in newtons) counts as zero: the wrench is a pure moment.
FORCE_ATOL = 1e-12


class Wrench:
    """Force ``f`` (N) and moment ``m`` (N·m) about the origin of ``frame`` (None = world)."""

    __slots__ = ("force", "moment", "frame")

    def __init__(self, force: Any, moment: Any = (0.0, 0.0, 0.0), frame: Frame = None) -> None:
        self.force = as_vec3(force, "force")
        self.moment = as_vec3(moment, "moment")
        self.frame = as_frame(frame)
        self.force.setflags(write=False)
        self.moment.setflags(write=False)

    # -- 6-vectors ----------------------------------------------------------------------
    def plucker(self) -> np.ndarray:
        """Seed 001 Plücker coordinates ``(m; f)`` (6,), **moment first** (eq. 2)."""
        return np.concatenate([self.moment, self.force])

    @classmethod
    def from_plucker(cls, x6: Any, frame: Frame = None) -> "Wrench":
        """From seed 001 Plücker coordinates ``(m; f)`` (6,), moment first."""
        x = as_array(x6, "Plücker coordinates")
        if x.shape != (6,):
            raise InvalidInputError(
                "Plücker coordinates of a wrench are 6 numbers (m; f)", shape=list(x.shape)
            )
        return cls(x[3:], x[:3], frame)

    def to_pin(self) -> pin.Force:
        """Pinocchio ``pin.Force``; its ``.vector`` is ``[f; τ]`` (**force first**)."""
        return pin.Force(self.force.copy(), self.moment.copy())

    @classmethod
    def from_pin(cls, force: pin.Force, frame: Frame = None) -> "Wrench":
        """From a pinocchio ``pin.Force`` (``[f; τ]``, force first)."""
        if not isinstance(force, pin.Force):
            raise InvalidInputError("from_pin expects a pinocchio pin.Force")
        return cls(force.linear, force.angular, frame)

    @classmethod
    def from_moment_about(cls, force: Any, moment: Any, point: Any, frame: Frame = None) -> "Wrench":
        """The wrench of ``force`` f (3,) N with ``moment`` m_P (3,) N·m about ``point`` P (3,) m.

        Stored about the frame's origin O: m_O = m_P + P × f (seed 001 eq. 2's moment transport;
        all three in ``frame``'s coordinates, None = the world).
        """
        f = as_vec3(force, "force")
        return cls(f, as_vec3(moment, "moment") + cross3(as_vec3(point, "point"), f), frame)

    # -- moments and frames -------------------------------------------------------------
    def moment_about(self, point: Any) -> np.ndarray:
        """The moment about ``point``: ``m + (o − p) × f`` (o = this frame's origin).

        ``point``: coordinates in this wrench's frame, or a :class:`~screwzmp.geometry.point.Point`
        in any frame (converted). The result is along this wrench's frame axes.
        """
        from screwzmp.geometry.point import Point

        if isinstance(point, Point):
            point = point.expressed_in(self.frame).coords
        p = as_vec3(point, "point")
        return self.moment - cross3(p, self.force)

    def in_world(self) -> "Wrench":
        """The same wrench with world coordinates (moment about the world origin)."""
        if self.frame is None:
            return self
        f = self.frame.act(self.to_pin())
        return Wrench(f.linear, f.angular, None)

    def expressed_in(self, frame: Frame) -> "Wrench":
        """The same wrench with coordinates in ``frame`` (moment about its origin)."""
        frame = as_frame(frame)
        w = self.in_world()
        if frame is None:
            return w
        f = frame.actInv(w.to_pin())
        return Wrench(f.linear, f.angular, frame)

    def about(self, point: Any) -> "Wrench":
        """The same wrench expressed in a frame parallel to this one with origin ``point``."""
        p = as_vec3(point, "point")
        base = self.frame if self.frame is not None else pin.SE3.Identity()
        shifted = base * pin.SE3(np.eye(3), p)
        return self.expressed_in(shifted)

    # -- arithmetic (same frame only) ---------------------------------------------------
    def __add__(self, other: "Wrench") -> "Wrench":
        if not isinstance(other, Wrench):
            return NotImplemented
        require_same_frame(self.frame, other.frame, "two wrenches")
        return Wrench(self.force + other.force, self.moment + other.moment, self.frame)

    def __sub__(self, other: "Wrench") -> "Wrench":
        if not isinstance(other, Wrench):
            return NotImplemented
        return self + (-other)

    def __neg__(self) -> "Wrench":
        return Wrench(-self.force, -self.moment, self.frame)

    def __mul__(self, s: float) -> "Wrench":
        s = finite_scalar(s, "scale factor")
        return Wrench(s * self.force, s * self.moment, self.frame)

    __rmul__ = __mul__

    @staticmethod
    def total(wrenches: Iterable["Wrench"], frame: Frame = None) -> "Wrench":
        """Sum of wrenches given in any frames, converted to ``frame`` first (seed 001 eq. 5)."""
        frame = as_frame(frame)
        f = np.zeros(3)
        m = np.zeros(3)
        for w in wrenches:
            x = w.expressed_in(frame) if not same_frame(w.frame, frame) else w
            f = f + x.force
            m = m + x.moment
        return Wrench(f, m, frame)

    def isclose(self, other: "Wrench", rtol: float = 1e-9, atol: float = 1e-9) -> bool:
        """Equal as wrenches (compared in world coordinates)."""
        a, b = self.in_world().plucker(), other.in_world().plucker()
        return bool(np.allclose(a, b, rtol=rtol, atol=atol * max(1.0, float(np.abs(b).max()))))

    # -- screw view (seed 001 eq. 2-4) --------------------------------------------------
    def _scaled(self) -> tuple[np.ndarray, np.ndarray, float]:
        """``(f/s_f, m/s_m, s_m/s_f)`` with ``s_f``, ``s_m`` the largest |component| of f and m.

        The axis point and the pitch are ``(f × m)/|f|²`` and ``f·m/|f|²``: computed from the
        scaled parts times ``s_m/s_f``, neither |f|² nor f × m can overflow or underflow for
        huge or tiny finite inputs. Needs f ≠ 0.
        """
        sf = float(np.max(np.abs(self.force)))
        sm = float(np.max(np.abs(self.moment))) or 1.0
        with np.errstate(over="ignore"):
            ratio = sm / sf
        return self.force / sf, self.moment / sm, ratio

    def _pitch_and_point(self) -> tuple[float, np.ndarray]:
        """``(λ, r)`` of a wrench with a force (r = the axis point closest to the origin)."""
        f, m, k = self._scaled()
        nf2 = float(f @ f)
        with np.errstate(over="ignore", invalid="ignore"):
            return float(f @ m) / nf2 * k, cross3(f, m) * (k / nf2)

    @property
    def is_zero(self) -> bool:
        """No moment and no force above ``FORCE_ATOL`` (the wrench has no screw)."""
        return norm3(self.force) <= FORCE_ATOL and not np.any(self.moment)

    @property
    def is_pure_moment(self) -> bool:
        """No force (|f| ≤ FORCE_ATOL) and a non-zero moment: λ = ∞ (seed 001 eq. 4)."""
        return norm3(self.force) <= FORCE_ATOL and bool(np.any(self.moment))

    @property
    def is_pure_force(self) -> bool:
        """Non-zero force with zero pitch, f·m = 0 (to ``TOL``), seed 001 eq. 3."""
        if norm3(self.force) <= FORCE_ATOL:
            return False
        lam, _ = self._pitch_and_point()
        # |λ| ≤ TOL·max(1 m, |m|/|f|), i.e. |f·m| ≤ TOL |f| max(|f|, |m|): relative to the
        # wrench's own lever, at least 1 m
        return abs(lam) <= TOL * max(1.0, norm3(self.moment) / norm3(self.force))

    @property
    def kind(self) -> str:
        """``"zero"``, ``"pure force"`` (λ = 0), ``"pure moment"`` (λ = ∞) or ``"general"``."""
        if self.is_zero:
            return "zero"
        if self.is_pure_moment:
            return "pure moment"
        if self.is_pure_force:
            return "pure force"
        return "general"

    @property
    def pitch(self) -> float:
        """λ = f·m / |f|² (metres); ``math.inf`` for a pure moment. Frame-invariant."""
        if norm3(self.force) <= FORCE_ATOL:
            if not np.any(self.moment):
                raise DegenerateGeometryError(
                    "the zero wrench (no force, no moment) has no pitch", force=self.force.tolist()
                )
            return math.inf
        return self._pitch_and_point()[0]

    @property
    def intensity(self) -> float:
        """v = |f| (N), the intensity on :meth:`screw` (whose ω is f/|f|); 0 for a pure moment."""
        nf = norm3(self.force)
        return 0.0 if nf <= FORCE_ATOL else nf

    @property
    def pseudo_intensity(self) -> float | None:
        """v* = |m| (N·m) for a pure moment (seed 001 eq. 4); None for any other wrench."""
        return norm3(self.moment) if self.is_pure_moment else None

    def screw(self) -> Screw:
        """The screw ``S = (ω, r, λ)`` of this wrench, in the wrench's frame.

        ``f ≠ 0``: ``ω = f/|f|``, ``r = f × m / |f|²`` (the axis point closest to the frame
        origin), ``λ = f·m/|f|²``. Pure moment: ``ω = m/|m|``, λ = ∞, ``r`` = the frame origin.
        A force of at most ``FORCE_ATOL`` counts as none. The zero wrench has no screw
        (DegenerateGeometryError). Computed from the wrench divided by its largest component,
        so huge finite inputs give the right axis; an axis point beyond the float range raises
        InvalidInputError.
        """
        if norm3(self.force) <= FORCE_ATOL:
            nm = norm3(self.moment)
            if nm == 0.0:
                raise DegenerateGeometryError(
                    "the zero wrench (no force, no moment) has no screw axis",
                    force=self.force.tolist(),
                )
            return Screw(self.moment / nm, np.zeros(3), math.inf, self.frame)
        lam, r = self._pitch_and_point()
        f = self.force
        if not (np.isfinite(r).all() and math.isfinite(lam)):
            raise InvalidInputError(
                "the wrench's axis lies beyond the range of floating-point numbers: the moment "
                "is too large for the force; use SI values of a realistic size",
                force=self.force.tolist(), moment=self.moment.tolist(),
            )
        return Screw(f / norm3(f), r, lam, self.frame)

    def axis(self):
        """The screw axis (Δ) as a :class:`~screwzmp.geometry.line.Line`, directed along f."""
        return self.screw().axis

    @classmethod
    def on_screw(cls, screw: Screw, intensity: float) -> "Wrench":
        """The wrench of intensity ``v`` on ``screw`` (seed 001 eq. 2), in the screw's frame.

        For a pure-moment screw (λ = ∞) ``intensity`` is the pseudo-intensity v* (eq. 4).
        """
        v = finite_scalar(intensity, "intensity")
        return cls.from_plucker(v * screw.unit_plucker(), screw.frame)

    def intensity_on(self, screw: Screw, tol: float = TOL) -> float:
        """The (pseudo-)intensity ``v`` with ``self == Wrench.on_screw(screw, v)``.

        Raises DecompositionError (condition ``"on_screw"``) if the wrench is not on that screw.
        """
        s = screw.expressed_in(self.frame) if not same_frame(screw.frame, self.frame) else screw
        u = s.unit_plucker()
        x = self.plucker()
        v = float(x @ u) / float(u @ u)
        resid = np.linalg.norm(x - v * u)
        if resid > tol * max(1.0, float(np.linalg.norm(x))) * max(1.0, float(np.linalg.norm(s.r))):
            raise DecompositionError(
                "the wrench does not lie on this screw (its axis or pitch differ)",
                condition="on_screw",
                residual=float(resid),
            )
        return v

    # -- power ---------------------------------------------------------------------------
    def power(self, twist) -> float:
        """Power ``Wᵀ T = m·ω + f·v`` (W) supplied on a twist; frames are reconciled first.

        The twist is converted to this wrench's frame when they differ; the number does not
        depend on the frame (the wrench is the dual of the twist, seed 001 section III).
        """
        t = twist if same_frame(twist.frame, self.frame) else twist.expressed_in(self.frame)
        return float(self.plucker() @ t.plucker())

    def __repr__(self) -> str:
        where = "" if self.frame is None else f", frame={frame_name(self.frame)}"
        return f"Wrench(force={self.force.tolist()}, moment={self.moment.tolist()}{where})"
