"""Frames: poses relative to the world, as pinocchio ``SE3`` objects, and frame tags.

A frame ``F`` is the pose of a coordinate frame in the world: ``F.rotation`` (3×3) has F's axes
as columns (in world coordinates) and ``F.translation`` is F's origin in the world. A point with
coordinates ``p_F`` in F has world coordinates ``R p_F + t`` (``F.act(p_F)``).

Every frame-tagged quantity of :mod:`screwzmp.geometry` (Wrench, Twist, Line, Screw, Plane)
stores ``frame``: ``None`` for the world frame, or such a pose. Two quantities *combine* only
when they are expressed in the same frame; otherwise :func:`require_same_frame` raises
:class:`~screwzmp.errors.FrameMismatchError` (convert one with ``.in_world()`` or
``.expressed_in(F)`` first). Frames are compared by value (their 4×4 matrices, to 1e-12).
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np
import pinocchio as pin

from screwzmp.errors import FrameMismatchError, InvalidInputError

__all__ = [
    "Frame",
    "as_frame",
    "axis_rotation",
    "frame_from",
    "frame_name",
    "point_from_world",
    "point_to_world",
    "require_same_frame",
    "same_frame",
    "skew",
    "vector_from_world",
    "vector_to_world",
]

Frame = Optional[pin.SE3]
_I3 = np.eye(3)


def skew(k: Any) -> np.ndarray:
    """The cross-product matrix [k]× of ``k``: ``skew(k) @ x == k × x``; (3,) → (3, 3) and,
    batched, (..., 3) → (..., 3, 3) (the inertia tensors' ``p̂``, :mod:`screwzmp.models.inertia`)."""
    if np.ndim(k) == 1:  # the common case, kept cheap (axis_rotation calls it per joint)
        return np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    p = np.asarray(k, dtype=float)
    z = np.zeros(p.shape[:-1])
    x, y, w = p[..., 0], p[..., 1], p[..., 2]
    return np.stack([np.stack([z, -w, y], -1), np.stack([w, z, -x], -1), np.stack([-y, x, z], -1)], -2)


def axis_rotation(axis: Any, angle: Any, K: Any = None, KK: Any = None) -> np.ndarray:
    """Rotation matrices (..., 3, 3) by ``angle`` (..., rad) about a fixed unit ``axis`` (3,).

    Rodrigues' formula R = I + sin θ K + (1 − cos θ) K², K = [axis]× (:func:`skew`); a caller
    that turns many times about the same axis may pass ``K`` and ``KK`` = K² precomputed.
    """
    if K is None:
        K = skew(axis)
        KK = K @ K
    angle = np.asarray(angle)
    s = np.sin(angle)[..., None, None]
    c = np.cos(angle)[..., None, None]
    return _I3 + s * K + (1.0 - c) * KK


def as_frame(frame: Any) -> Frame:
    """Validate a frame tag: ``None`` (world) or a ``pin.SE3`` with a proper rotation.

    A 4×4 homogeneous matrix is accepted and converted. The identity pose is kept as given
    (it compares equal to ``None``).
    """
    if frame is None:
        return None
    if isinstance(frame, pin.SE3):
        m = np.asarray(frame.homogeneous, dtype=float)
    else:
        try:
            m = np.asarray(frame, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInputError("a frame must be a pinocchio SE3 pose or a 4x4 matrix") from None
        if m.shape != (4, 4):
            raise InvalidInputError(
                "a frame must be a pinocchio SE3 pose or a 4x4 matrix", shape=list(m.shape)
            )
    if not np.isfinite(m).all():
        raise InvalidInputError("a frame pose must contain finite numbers only")
    r = m[:3, :3]
    det = float(
        r[0, 0] * (r[1, 1] * r[2, 2] - r[1, 2] * r[2, 1])
        - r[0, 1] * (r[1, 0] * r[2, 2] - r[1, 2] * r[2, 0])
        + r[0, 2] * (r[1, 0] * r[2, 1] - r[1, 1] * r[2, 0])
    )
    if float(np.abs(r.T @ r - _I3).max()) > 1e-9 or det < 0:
        raise InvalidInputError(
            "a frame's rotation must be orthonormal with determinant +1", rotation=r.tolist()
        )
    return pin.SE3(r.copy(), m[:3, 3].copy())


def frame_from(rotation: Any = None, translation: Any = None) -> pin.SE3:
    """Build a frame from a rotation (3×3, default identity) and an origin (default 0)."""
    r = np.eye(3) if rotation is None else np.asarray(rotation, dtype=float)
    t = np.zeros(3) if translation is None else np.asarray(translation, dtype=float)
    h = np.eye(4)
    h[:3, :3] = r
    h[:3, 3] = t
    return as_frame(h)  # type: ignore[return-value]


def _matrix(frame: Frame) -> np.ndarray:
    return np.eye(4) if frame is None else frame.homogeneous


def same_frame(a: Frame, b: Frame, atol: float = 1e-12) -> bool:
    """True when two frame tags denote the same pose (``None`` = world = identity)."""
    if a is None and b is None:
        return True
    return bool(np.allclose(_matrix(a), _matrix(b), rtol=0.0, atol=atol))


def frame_name(frame: Frame) -> str:
    """A short description of a frame tag for error messages."""
    if frame is None or same_frame(frame, None):
        return "the world frame"
    t = np.round(frame.translation, 4).tolist()
    return f"a frame with origin {t}"


def require_same_frame(a: Frame, b: Frame, what: str) -> None:
    """Raise FrameMismatchError unless ``a`` and ``b`` are the same frame."""
    if not same_frame(a, b):
        raise FrameMismatchError(
            f"cannot combine {what}: one is expressed in {frame_name(a)}, the other in "
            f"{frame_name(b)}; convert one first with .in_world() or .expressed_in(frame)",
            frame_a=_matrix(a).tolist(),
            frame_b=_matrix(b).tolist(),
        )


def point_to_world(frame: Frame, p: np.ndarray) -> np.ndarray:
    """World coordinates of point(s) ``p`` ((3,) or (N, 3)) given in ``frame``: R p + t."""
    if frame is None:
        return np.array(p, dtype=float)
    return np.asarray(p) @ frame.rotation.T + frame.translation


def point_from_world(frame: Frame, p: np.ndarray) -> np.ndarray:
    """Coordinates in ``frame`` of world point(s) ``p``: Rᵀ (p − t)."""
    if frame is None:
        return np.array(p, dtype=float)
    return (np.asarray(p) - frame.translation) @ frame.rotation


def vector_to_world(frame: Frame, v: np.ndarray) -> np.ndarray:
    """World coordinates of free vector(s) ``v`` given in ``frame``: R v."""
    if frame is None:
        return np.array(v, dtype=float)
    return np.asarray(v) @ frame.rotation.T


def vector_from_world(frame: Frame, v: np.ndarray) -> np.ndarray:
    """Coordinates in ``frame`` of world free vector(s) ``v``: Rᵀ v."""
    if frame is None:
        return np.array(v, dtype=float)
    return np.asarray(v) @ frame.rotation
