"""Input checks shared by the library's packages (geometry, zmp, models, control, stability).

Every public function validates its numbers here, so that a NaN, an infinity or a wrong shape
becomes an :class:`~screwzmp.errors.InvalidInputError` with a sentence a student understands,
instead of a silent NaN three functions later.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from screwzmp.errors import DegenerateGeometryError, InvalidInputError

__all__ = [
    "TOL",
    "as_array",
    "as_batch3",
    "as_vec3",
    "check_deviations",
    "cross3",
    "finite_array",
    "finite_scalar",
    "norm3",
    "positive_scalar",
    "renamed",
    "unit",
]

#: Default relative tolerance of the geometric predicates (parallel, meets, lies on, ...).
TOL = 1e-9


def as_array(x: Any, name: str) -> np.ndarray:
    """``np.asarray(x, float)``; text, dicts, ragged lists → InvalidInputError naming ``name``.

    Finiteness and shape are the caller's to check."""
    try:
        return np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be numbers (an array of floats)", **{name: repr(x)[:200]}) from None


def as_vec3(x: Any, name: str) -> np.ndarray:
    """Return ``x`` as a finite float array of shape (3,), or raise InvalidInputError."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a vector of 3 numbers", **{name: repr(x)}) from None
    if a.shape != (3,):
        raise InvalidInputError(
            f"{name} must be a vector of 3 numbers, got shape {a.shape}", **{name: a.tolist()}
        )
    if not np.isfinite(a).all():
        raise InvalidInputError(
            f"{name} must contain finite numbers only (no NaN or infinity)", **{name: a.tolist()}
        )
    return a.copy()


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a × b`` for two 3-vectors (several times faster than ``np.cross`` at this size);
    other shapes go to ``np.cross``."""
    if np.ndim(a) != 1 or np.ndim(b) != 1:
        return np.cross(a, b)
    a0, a1, a2 = a[0], a[1], a[2]
    b0, b1, b2 = b[0], b[1], b[2]
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], dtype=float)


def norm3(v: np.ndarray) -> float:
    """Euclidean norm of a vector that does not overflow for huge finite components.

    ``np.linalg.norm`` squares the components, so ``|(1e200, 0, 0)|`` comes out as ``inf``;
    here the vector is first divided by its largest component (the norm is exact up to
    rounding for every finite vector whose norm is itself below 1.8e308).
    """
    v = np.asarray(v, dtype=float)
    if v.shape == (3,):
        a, b, c = v.tolist()
        q = a * a + b * b + c * c  # Python floats: an overflow is inf, silently
    else:
        with np.errstate(over="ignore", under="ignore"):
            q = float(np.sum(v * v))
    if 1e-280 < q < 1e300:  # the plain formula is exact here (the usual case, fast)
        return math.sqrt(q)
    s = float(np.max(np.abs(v)))
    if s == 0.0 or not math.isfinite(s):
        return s
    return s * math.sqrt(float(np.sum((v / s) ** 2)))


def as_batch3(x: Any, name: str, n: int | None = None, allow_single: bool = True) -> np.ndarray:
    """Return ``x`` as a finite float array of shape (N, 3).

    A single (3,) vector is accepted when ``allow_single`` and is returned as (1, 3) (numpy
    broadcasting then applies it to every sample). ``n`` fixes N when given.
    """
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be an array of 3-vectors", **{name: repr(x)}) from None
    if a.ndim == 1 and allow_single and a.shape == (3,):
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] != 3:
        raise InvalidInputError(
            f"{name} must have shape (N, 3), got {a.shape}", **{name: f"shape {a.shape}"}
        )
    if n is not None and a.shape[0] not in (1, n):
        raise InvalidInputError(
            f"{name} has {a.shape[0]} rows but {n} were expected", **{name: f"shape {a.shape}"}
        )
    if not np.all(np.isfinite(a)):
        bad = int(np.argmax(~np.all(np.isfinite(a), axis=1)))
        raise InvalidInputError(
            f"{name} must contain finite numbers only; row {bad} does not",
            row=bad,
            **{name: a[bad].tolist()},
        )
    return a


def finite_scalar(x: Any, name: str) -> float:
    """Return ``x`` as a finite float or raise InvalidInputError."""
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number", **{name: repr(x)}) from None
    if not np.isfinite(v):
        raise InvalidInputError(f"{name} must be a finite number", **{name: v})
    return v


def unit(v: np.ndarray, name: str) -> np.ndarray:
    """Return ``v / |v|``; a zero vector raises DegenerateGeometryError naming ``name``."""
    nrm = norm3(v)
    if nrm == 0.0 or not np.isfinite(nrm):
        raise DegenerateGeometryError(f"the {name} must not be the zero vector", **{name: v.tolist()})
    return v / nrm


def renamed(new_value: Any, old_value: Any, new: str, old: str, default: Any = None) -> Any:
    """The value of a keyword renamed from ``old`` to ``new``: ``old_value`` (with a
    DeprecationWarning) when the caller still passes the old name, else ``new_value``; both at
    once (``new_value`` not ``default``) is an InvalidInputError."""
    if old_value is None:
        return new_value
    if new_value is not default and new_value != default:
        raise InvalidInputError(f"give {new} only ({old} is its old name)", **{new: new_value, old: old_value})
    warnings.warn(f"{old}= is deprecated: use {new}=", DeprecationWarning, stacklevel=3)
    return old_value


def positive_scalar(x: Any, name: str) -> float:
    """Return ``x`` as a finite float > 0, or raise InvalidInputError naming ``name``."""
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number", **{name: str(x)}) from None
    if not np.isfinite(v) or v <= 0:
        raise InvalidInputError(f"{name} must be a positive number", **{name: v})
    return v


def finite_array(x: Any, name: str, n: int | None = None, message: str | None = None) -> np.ndarray:
    """Return ``x`` as a float array of finite numbers (any shape), or raise InvalidInputError.

    ``n`` fixes the size of the last axis (a (n,) vector, or (N, n) rows): then the sentence is
    "``name`` must be ``n`` finite numbers" and the error carries the shape it got; without it,
    "``name`` must be finite". ``message`` replaces either sentence.
    """
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be numbers (an array of floats)", **{name: repr(x)[:200]}) from None
    if n is not None:
        if a.shape[-1:] != (n,) or not np.all(np.isfinite(a)):
            raise InvalidInputError(message or f"{name} must be {n} finite numbers", got=list(a.shape))
    elif not np.all(np.isfinite(a)):
        raise InvalidInputError(message or f"{name} must be finite", **{name: x})
    return a


def check_deviations(deviations: Any, default: Any, min_deviation: float) -> list:
    """The eight allowed deviations of the stability analysis (seed 000, 27.4), checked.

    Seven angles (rad) for the subsystems S1..S7 and a pair (unpowered q2, ankle q4) for the
    composite S8*, each positive and between ``min_deviation`` and π; ``deviations`` None gives
    ``default``. Returns ``[d1, ..., d7, (d2, d4)]`` as floats, or raises InvalidInputError.
    """
    devs = list(default if deviations is None else deviations)
    if len(devs) != 8:
        raise InvalidInputError(
            "give eight allowed deviations: seven angles for S1..S7 and a pair (q2, q4) for S8*",
            got=len(devs),
        )
    try:
        out = [float(d) for d in devs[:7]]
    except (TypeError, ValueError):
        raise InvalidInputError(
            "the first seven allowed deviations (S1..S7) are single angles in radians"
        ) from None
    try:
        out.append(tuple(float(x) for x in devs[7]))
    except (TypeError, ValueError):
        raise InvalidInputError(
            "the eighth allowed deviation is a pair (unpowered q2, ankle q4) in radians"
        ) from None
    flat = out[:7] + list(out[7])
    if len(out[7]) != 2 or any(not np.isfinite(d) or d <= 0 for d in flat):
        raise InvalidInputError("every allowed deviation must be a positive angle (rad)", deviations=flat)
    if any(not min_deviation <= d <= np.pi for d in flat):
        raise InvalidInputError(f"every allowed deviation must lie between {min_deviation:g} rad and π",
                                deviations=flat)
    return out
