"""The graphical construction of the ZMP (seed 001, section V, steps 1-4), every step kept.

Given the ground reaction wrench W on the screw S = (ω, r, λ) and a ground plane (point o,
unit normal n pointing out of the ground, any orientation):

1. ``P`` = the intersection of the axis (Δ) with the ground.
2. Theorem 2 at P with the common pitch λ: ``W = W'_n + W'_⊥`` where W'_n is normal to the
   ground and W'_⊥ is perpendicular to W, both through P:
   ``f'_n = (|f|² / (f·n)) n``, ``f'_⊥ = f − f'_n`` (⊥ f, in the plane of f and n),
   ``m'_n = λ f'_n``, ``m'_⊥ = λ f'_⊥``.
3. ``l`` from P, perpendicular to the plane of W and W'_n, ``|l| = |λ| |f'_⊥| / |f|``; in
   closed form ``l = f × m'_⊥ / |f|²`` (so ``l × f = m'_⊥`` and ``l ⊥ n``).
4. ``ZMP = P + l``. The wrench about the ZMP is the pure force f plus the residual moment
   ``m̄_n = m'_n``, normal to the ground (seed 001 eq. 10-12).

Remark 1: the axis parallel to the ground (f·n = 0) or a pure moment (f = 0) → the ZMP does
not exist (:class:`~screwzmp.errors.ZmpUndefinedError`); f·n < 0 →
:class:`~screwzmp.errors.GroundPullsError`. Remark 2: with θ the angle between f'_n and f,
``|f'_⊥|/|f| = tan θ`` and ``|l| ≈ |λ| θ`` for small θ (``l_small_angle``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from screwzmp.checks import TOL, as_batch3, cross3
from screwzmp.errors import InvalidInputError
from screwzmp.geometry.plane import Plane
from screwzmp.geometry.screw import Screw
from screwzmp.geometry.wrench import Wrench
from screwzmp.zmp.explicit import check_normal_force

__all__ = ["ZmpConstruction", "ZmpConstructionBatch", "construct_zmp", "construct_zmp_many"]


@dataclass(frozen=True)
class ZmpConstruction:
    """Every intermediate of seed 001's construction, in world coordinates (SI units).

    Attributes: ``wrench`` (the input, world frame, moment about the world origin),
    ``ground``, ``screw`` (axis and pitch λ), ``P`` (step 1), ``W_n``, ``W_perp`` (step 2, as
    wrenches about the world origin) with ``f_n``, ``f_perp``, ``m_n``, ``m_perp``; ``l``
    (step 3); ``zmp`` (step 4); ``m_bar_n`` (residual normal moment at the ZMP, = m'_n);
    ``moment_at_zmp`` (the wrench's moment about the ZMP, computed directly: equals m̄_n);
    ``theta`` (angle between f'_n and f, rad) and ``l_small_angle`` (|λ| θ, Remark 2).
    """

    wrench: Wrench
    ground: Plane
    screw: Screw
    pitch: float
    P: np.ndarray
    f_n: np.ndarray
    f_perp: np.ndarray
    m_n: np.ndarray
    m_perp: np.ndarray
    W_n: Wrench
    W_perp: Wrench
    l: np.ndarray
    zmp: np.ndarray
    m_bar_n: np.ndarray
    moment_at_zmp: np.ndarray
    theta: float
    l_small_angle: float

    def as_dict(self) -> dict:
        """Plain numbers for JSON (vectors as lists), one key per step."""
        return {
            "axis_point": self.screw.r,
            "axis_direction": self.screw.omega,
            "pitch": self.pitch,
            "P": self.P,
            "W_n": {"force": self.f_n, "moment": self.W_n.moment, "moment_along_axis": self.m_n},
            "W_perp": {
                "force": self.f_perp,
                "moment": self.W_perp.moment,
                "moment_along_axis": self.m_perp,
            },
            "f_n": self.f_n,
            "f_perp": self.f_perp,
            "m_n": self.m_n,
            "m_perp": self.m_perp,
            "l": self.l,
            "l_norm": float(np.linalg.norm(self.l)),
            "zmp": self.zmp,
            "m_bar_n": self.m_bar_n,
            "theta": self.theta,
            "l_small_angle": self.l_small_angle,
            "ground": {"point": self.ground.point, "normal": self.ground.normal},
        }

    to_dict = as_dict  # the earlier name


def construct_zmp(wrench: Wrench, ground: Plane | None = None, tol: float = TOL) -> ZmpConstruction:
    """Seed 001 section V, steps 1-4, for one wrench (any frame) on ``ground`` (any plane)."""
    if not isinstance(wrench, Wrench):
        raise InvalidInputError("construct_zmp expects a Wrench")
    if ground is not None and not isinstance(ground, Plane):
        raise InvalidInputError("the ground must be a Plane(point, normal)", ground=repr(ground)[:200])
    w = wrench.in_world()
    g = (Plane.horizontal() if ground is None else ground).in_world()
    f = w.force
    nf = w.intensity  # |f| without overflow; 0 for a pure moment or the zero wrench
    fn = float(f @ g.normal) if nf > 0 else 0.0
    check_normal_force(fn, nf, tol)

    s = w.screw()  # (ω = f/|f|, r, λ)
    lam = s.pitch
    P = s.axis.intersect_plane(g, tol=tol)  # step 1

    n = g.normal  # step 2 (Theorem 2 at P, pitch λ)
    with np.errstate(over="ignore", invalid="ignore"):  # overflow is refused just below
        f_n = (nf * (nf / fn)) * n  # |f|²/(f·n), ordered so that |f|² cannot overflow
        f_perp = f - f_n
        m_n = lam * f_n
        m_perp = lam * f_perp
        l = cross3(f / nf, m_perp / nf)  # step 3: f × m'_⊥ / |f|²
        z = P + l  # step 4
        parts = (z, f_n, m_n, m_perp, cross3(P, f_n), cross3(P, f_perp))
    if not all(np.isfinite(x).all() for x in parts):
        raise InvalidInputError(
            "the construction overflows: the input values are too large for floating-point "
            "numbers; use SI values of a realistic size", zmp=z.tolist())
    W_n = Wrench(f_n, cross3(P, f_n) + m_n)
    W_perp = Wrench(f_perp, cross3(P, f_perp) + m_perp)
    theta = float(np.arctan2(np.linalg.norm(cross3(f / nf, n)), fn / nf))
    return ZmpConstruction(
        wrench=w,
        ground=g,
        screw=s,
        pitch=lam,
        P=P,
        f_n=f_n,
        f_perp=f_perp,
        m_n=m_n,
        m_perp=m_perp,
        W_n=W_n,
        W_perp=W_perp,
        l=l,
        zmp=z,
        m_bar_n=m_n.copy(),
        moment_at_zmp=w.moment_about(z),
        theta=theta,
        l_small_angle=abs(lam) * theta,
    )


@dataclass(frozen=True)
class ZmpConstructionBatch:
    """:func:`construct_zmp_many`'s result: arrays (N, 3) or (N,), world coordinates.

    Fields as in :class:`ZmpConstruction`: ``pitch`` (N,), ``axis_point`` (N, 3) (the axis
    point closest to the ground point ``o``), ``P``, ``f_n``, ``f_perp``, ``m_n``, ``m_perp``,
    ``l``, ``zmp``, ``m_bar_n`` (N, 3), ``theta`` (N,). Rows whose ZMP does not exist are NaN
    when ``invalid="nan"``.
    """

    pitch: np.ndarray
    axis_point: np.ndarray
    P: np.ndarray
    f_n: np.ndarray
    f_perp: np.ndarray
    m_n: np.ndarray
    m_perp: np.ndarray
    l: np.ndarray
    zmp: np.ndarray
    m_bar_n: np.ndarray
    theta: np.ndarray


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Column-wise dot product of (3, N) arrays."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Column-wise a × b of (3, N) arrays (or (3, 1) against (3, N))."""
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def construct_zmp_many(
    forces: Any,
    moments: Any,
    ground: Plane | None = None,
    about: Any = (0.0, 0.0, 0.0),
    invalid: str = "raise",
    tol: float = TOL,
) -> ZmpConstructionBatch:
    """Vectorised :func:`construct_zmp` for (N, 3) forces and moments (about ``about``).

    Computed relative to the ground point ``o`` (better conditioned far from the origin), with
    the closed forms of the module docstring and ``l = −(λ / f·n) f × n`` (= f × m'_⊥ / |f|²).
    Internally works on contiguous (3, N) arrays; the results are (N, 3) views of them.
    """
    if not (isinstance(invalid, str) and invalid in ("raise", "nan")):
        raise InvalidInputError('invalid must be "raise" or "nan"', invalid=invalid)
    f = as_batch3(forces, "forces", allow_single=False)
    N = f.shape[0]
    m = as_batch3(moments, "moments", n=N, allow_single=False)
    a = as_batch3(about, "about", n=N)
    g = (Plane.horizontal() if ground is None else ground).in_world()
    o, n = g.point, g.normal
    nc, oc = n[:, None], o[:, None]

    F = np.ascontiguousarray(f.T)
    Mo = np.ascontiguousarray(m.T)
    d = (a - o).T
    if np.any(d):
        Mo = Mo + _cross(np.broadcast_to(d, F.shape), F)
    nf2 = _dot(F, F)
    fn = n[0] * F[0] + n[1] * F[1] + n[2] * F[2]
    ok = fn > tol * np.sqrt(nf2)
    if not ok.all():
        i = int(np.flatnonzero(~ok)[0])
        if invalid == "raise":
            check_normal_force(float(fn[i]), float(np.sqrt(nf2[i])), tol)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv2 = 1.0 / nf2
        lam = _dot(F, Mo) * inv2
        r = _cross(F, Mo)
        r *= inv2  # axis point relative to o
        P = r - (_dot(r, np.broadcast_to(nc, r.shape)) / fn) * F  # step 1 (relative to o)
        f_n = (nf2 / fn) * nc  # step 2
        f_perp = F - f_n
        m_n = lam * f_n
        m_perp = lam * f_perp
        l = _cross(F, np.broadcast_to(nc, F.shape))  # step 3
        l *= -lam / fn
        P += oc
        z = P + l  # step 4
        theta = np.arctan2(np.sqrt(np.maximum(nf2 - fn * fn, 0.0)), fn)
        r += oc
    r, P, f_n, f_perp, m_n, m_perp, l, z = (x.T for x in (r, P, f_n, f_perp, m_n, m_perp, l, z))
    arrays = dict(
        pitch=lam, axis_point=r, P=P, f_n=f_n, f_perp=f_perp, m_n=m_n, m_perp=m_perp,
        l=l, zmp=z, m_bar_n=m_n, theta=theta,
    )
    if not ok.all():
        bad = ~ok
        for k, v in arrays.items():
            v[bad] = np.nan
    return ZmpConstructionBatch(**arrays)
