"""The one exception family of screwzmp.

Every error the library raises on purpose is a :class:`ScrewZmpError`. Each subclass names a
kind of trouble, and every instance carries

* ``message`` — a sentence a student understands ("the ground reaction force is parallel to the
  ground, so the ZMP does not exist (seed 001, Remark 1)"), and
* ``values`` — the offending values (a dict of plain Python/numpy objects), for programs.

The app (``app``) answers any of these with HTTP 422 and ``{"detail": message, "error": kind,
"values": ...}``; a 500 is always a bug.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "Cancelled",
    "DecompositionError",
    "DegenerateGeometryError",
    "FrameMismatchError",
    "GroundPullsError",
    "InfeasibleError",
    "InvalidInputError",
    "ModelError",
    "RecordingFormatError",
    "ScrewZmpError",
    "SolverError",
    "ZmpUndefinedError",
]


class ScrewZmpError(ValueError):
    """Base of every deliberate screwzmp error.

    Subclasses ``ValueError`` so that code written against plain numpy conventions still
    catches it.
    """

    kind = "screwzmp_error"

    def __init__(self, message: str, **values: Any) -> None:
        super().__init__(message)
        self.message = message
        self.values = values

    def __str__(self) -> str:  # pragma: no cover - trivial
        return self.message


class InvalidInputError(ScrewZmpError):
    """A number is not finite, an array has the wrong shape, a parameter is out of range."""

    kind = "invalid_input"


class DegenerateGeometryError(ScrewZmpError):
    """The geometry asked for does not exist: a zero direction, parallel lines that were meant
    to meet, a line parallel to a plane it should cross."""

    kind = "degenerate_geometry"


class FrameMismatchError(ScrewZmpError):
    """Two frame-tagged quantities expressed in different frames were combined without a
    conversion."""

    kind = "frame_mismatch"


class DecompositionError(ScrewZmpError):
    """A wrench cannot be decomposed on the screws given; ``condition`` names the failed
    condition of the seed's rule (DEC1-3, Theorems 1-3 of seed 001)."""

    kind = "decomposition_impossible"

    def __init__(self, message: str, condition: str = "", **values: Any) -> None:
        super().__init__(message, **values)
        self.condition = condition


class ZmpUndefinedError(ScrewZmpError):
    """The ZMP does not exist, e.g. the wrench axis is parallel to the ground (seed 001,
    Remark 1) or there is no normal force at all."""

    kind = "zmp_undefined"


class GroundPullsError(ZmpUndefinedError):
    """The normal component of the ground force points into the ground: the ground would have
    to pull the foot (f·n < 0), which a unilateral contact cannot do."""

    kind = "ground_pulls"


class ModelError(ScrewZmpError):
    """An unknown model name, joint name, or a state that does not fit the model."""

    kind = "model_error"


class SolverError(ScrewZmpError):
    """A numerical solver (BVP, ODE, Riccati, Lyapunov) did not reach a valid answer; the
    message says why instead of returning a wrong one."""

    kind = "solver_failed"


class InfeasibleError(ScrewZmpError):
    """A physically infeasible request: a ZMP outside the support polygon where one inside is
    required, a friction demand outside the friction cone, ..."""

    kind = "infeasible"


class RecordingFormatError(ScrewZmpError):
    """A force-plate or sensor recording that cannot be read (missing columns, bad numbers)."""

    kind = "recording_format"


class Cancelled(ScrewZmpError):
    """A long computation was cancelled through its progress callback."""

    kind = "cancelled"
