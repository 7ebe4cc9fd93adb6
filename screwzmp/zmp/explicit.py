"""The explicit ZMP of a ground reaction wrench (seed 001, section VI-A, eq. 15).

In a ground frame Ψ0 whose xy-plane is the ground and whose z axis points out of it (any
orientation of the ground, seed 001 Remark 4), the ZMP of the wrench ⁰W = (⁰m; ⁰f) is

    ⁰z = (−⁰m_y / ⁰f_z,  ⁰m_x / ⁰f_z,  0)                                  (seed 001, eq. 15)

:func:`explicit_zmp` does exactly that (express the wrench in Ψ0 with the dual adjoint, apply
eq. 15, map the point back to the world). :func:`explicit_zmp_many` is the vectorised batch form for
(N, 3) arrays, written coordinate-free: with ``o`` the ground point, ``n`` its unit normal and
``m_o`` the moment about ``o``,

    z = o + (n × m_o) / (f·n),

which is eq. 15 with ``e3 = n`` (``n × m_o`` = (−m_y, m_x, 0) in Ψ0).

Existence: the ZMP is undefined when ``f·n = 0`` — the wrench axis is parallel to the ground,
or the wrench is a pure moment (seed 001, Remark 1) — and physically meaningless when
``f·n < 0`` (the ground would have to pull the foot). Both raise, see the errors below.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from screwzmp.checks import TOL, as_batch3, norm3
from screwzmp.errors import GroundPullsError, InvalidInputError, ZmpUndefinedError
from screwzmp.geometry.plane import Plane
from screwzmp.geometry.wrench import Wrench

__all__ = ["check_normal_force", "explicit_zmp", "explicit_zmp_many", "zmp_many"]

_Z = np.array([0.0, 0.0, 1.0])


def check_normal_force(fn: float, f_norm: float, tol: float = TOL) -> None:
    """Raise unless the normal force ``fn = f·n`` supports the foot (relative tolerance).

    A non-finite ``fn`` or ``f_norm`` means the inputs overflowed: InvalidInputError.
    """
    if not (np.isfinite(fn) and np.isfinite(f_norm)):
        raise InvalidInputError(
            "the force is too large: its size overflows the range of floating-point numbers; "
            "use SI values of a realistic size",
            normal_force=float(fn), force_norm=float(f_norm),
        )
    if f_norm == 0.0:
        raise ZmpUndefinedError(
            "the ground wrench has no force (it is a pure moment or zero), so there is no "
            "normal force and the ZMP does not exist (seed 001, Remark 1)",
            normal_force=0.0,
        )
    if abs(fn) <= tol * f_norm:
        raise ZmpUndefinedError(
            "the ground reaction force is parallel to the ground (f·n = 0): the wrench axis "
            "never crosses the ground and the ZMP does not exist (seed 001, Remark 1)",
            normal_force=float(fn),
        )
    if fn < 0:
        raise GroundPullsError(
            "the normal component of the ground force points into the ground (f·n < 0): the "
            "ground would have to pull the foot, which a contact cannot do",
            normal_force=float(fn),
        )


def explicit_zmp(wrench: Wrench, ground: Plane | None = None, tol: float = TOL) -> np.ndarray:
    """The ZMP (world point, (3,)) of the ground reaction ``wrench`` on ``ground``.

    Seed 001 eq. 15 evaluated in the ground frame Ψ0 = ``ground.ground_frame()`` (origin on the
    plane, z = normal), then mapped back to world coordinates. ``wrench`` may be expressed in
    any frame; ``ground`` defaults to the plane z = 0 with normal +z.
    """
    if not isinstance(wrench, Wrench):
        raise InvalidInputError("explicit_zmp expects a Wrench")
    if ground is not None and not isinstance(ground, Plane):
        raise InvalidInputError("the ground must be a Plane(point, normal)", ground=repr(ground)[:200])
    g = (Plane.horizontal() if ground is None else ground).in_world()
    psi0 = g.ground_frame()
    w0 = wrench.expressed_in(psi0)
    f, m = w0.force, w0.moment
    check_normal_force(float(f[2]), norm3(f), tol)
    z0 = np.array([-m[1] / f[2], m[0] / f[2], 0.0])  # eq. 15
    z = np.asarray(psi0.act(z0), dtype=float)
    if not np.isfinite(z).all():
        raise InvalidInputError("the ZMP is not a finite point: the input values overflow", zmp=z.tolist())
    return z


def explicit_zmp_many(
    forces: Any,
    moments: Any,
    ground: Plane | None = None,
    about: Any = (0.0, 0.0, 0.0),
    invalid: str = "raise",
    tol: float = TOL,
) -> np.ndarray:
    """Batch ZMP of N ground wrenches, world coordinates: (N, 3) → (N, 3).

    ``forces`` (N, 3) and ``moments`` (N, 3) in world axes, the moments about ``about`` ((3,)
    or (N, 3), default the world origin). ``invalid`` says what to do with samples whose ZMP
    does not exist (``f·n ≤ tol·|f|``, Remark 1) or whose ground would pull (``f·n < 0``):
    ``"raise"`` (default; the error names the first such sample) or ``"nan"`` (those rows are
    NaN). Vectorised numpy, no Python loop per sample.
    """
    if not (isinstance(invalid, str) and invalid in ("raise", "nan")):
        raise InvalidInputError('invalid must be "raise" or "nan"', invalid=invalid)
    f = as_batch3(forces, "forces", allow_single=False)
    n_samples = f.shape[0]
    m = as_batch3(moments, "moments", n=n_samples, allow_single=False)
    if m.shape[0] != n_samples:
        raise InvalidInputError("forces and moments must have the same number of rows")
    a = as_batch3(about, "about", n=n_samples)
    g = (Plane.horizontal() if ground is None else ground).in_world()
    o, nrm = g.point, g.normal

    fx, fy, fz = f[:, 0], f[:, 1], f[:, 2]
    d = a - o  # moment about o: m_o = m + (a − o) × f
    if np.any(d):
        m = m + np.cross(np.broadcast_to(d, f.shape), f)
    with np.errstate(divide="ignore", invalid="ignore"):
        if np.array_equal(nrm, _Z):  # eq. 15 directly (the ground frame is the world's)
            fn = fz
            out = np.empty_like(f)
            np.divide(m[:, 1], fn, out=out[:, 0])
            np.negative(out[:, 0], out=out[:, 0])
            np.divide(m[:, 0], fn, out=out[:, 1])
            out[:, 2] = 0.0
            if np.any(o):
                out += o
        else:
            fn = f @ nrm
            out = np.cross(nrm, m) / fn[:, None] + o

    with np.errstate(over="ignore", invalid="ignore"):
        nf2 = fx * fx + fy * fy + fz * fz
        ok = fn > tol * np.sqrt(nf2)
    if not ok.all():
        # |f|² overflows for huge finite forces: redo the test for those rows with a scaled norm
        for i in np.flatnonzero(~ok & np.isfinite(fn) & (fn > 0) & ~np.isfinite(nf2)):
            ok[i] = fn[i] > tol * norm3(f[i]) and np.isfinite(out[i]).all()
    if not ok.all():
        bad = np.flatnonzero(~ok)
        if invalid == "nan":
            out[bad] = np.nan
        else:
            i = int(bad[0])
            try:
                check_normal_force(float(fn[i]), norm3(f[i]), tol)
            except ZmpUndefinedError as e:
                e.values.update(sample=i, count=int(bad.size))
                e.message = f"sample {i} (and {bad.size - 1} more): " + e.message
                e.args = (e.message,)
                raise
    return out


#: The earlier name of :func:`explicit_zmp_many` (eq. 15 in batch, beside ``construct_zmp_many``).
zmp_many = explicit_zmp_many
