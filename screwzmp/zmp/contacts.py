"""The ZMP from several measured contacts, double support and centres of pressure (seed 002).

Horizontal ground assumed *here* (seed 002 works in world axes with the ZMP at a known height
``p_z``); for a ground of any orientation, sum the contact wrenches and use
:func:`screwzmp.zmp.explicit_zmp` (the tests check that both agree).

Seed 002 (A), (B): N forces ``f_j`` and moments ``τ_j`` measured at points ``p_j``; the ZMP at
height ``p_z`` is

    p_x = Σ_j {−τ_jy − (p_jz − p_z) f_jx + p_jx f_jz} / Σ_j f_jz                     (A)
    p_y = Σ_j { τ_jx − (p_jz − p_z) f_jy + p_jy f_jz} / Σ_j f_jz                     (B)

Double support (seed 002 part 2, with its index typos corrected): with no contact moments and
both feet at the ZMP height, ``p_x = (p_Rx f_Rz + p_Lx f_Lz)/(f_Rz + f_Lz)`` (same for y).
Discrete centre of pressure: ``p = Σ p_i f_iz / Σ f_iz``; continuous: ``p = ∫ ξ ρ dS / ∫ ρ dS``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from screwzmp.checks import as_array, finite_scalar
from screwzmp.errors import GroundPullsError, InvalidInputError, ZmpUndefinedError

__all__ = [
    "PressureCop",
    "center_of_pressure",
    "double_support_zmp",
    "pressure_cop",
    "pressure_cop_grid",
    "zmp_from_contacts",
    "zmp_from_contacts_many",
]


def _arr(x: Any, name: str, shape_tail: tuple[int, ...]) -> np.ndarray:
    a = as_array(x, name)
    if a.shape[a.ndim - len(shape_tail):] != shape_tail or a.ndim < len(shape_tail):
        raise InvalidInputError(
            f"{name} must have shape (..., {', '.join(map(str, shape_tail))}), got {a.shape}",
            shape=list(a.shape),
        )
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{name} must contain finite numbers only (no NaN or infinity)")
    return a


def _check_total(fz: np.ndarray, scale: np.ndarray, what: str) -> None:
    bad = ~(fz > 1e-12 * np.maximum(scale, 1e-300))
    if np.any(bad):
        i = int(np.flatnonzero(bad.ravel())[0])
        v = float(fz.ravel()[i])
        if v < 0 and abs(v) > 1e-12 * float(scale.ravel()[i]):
            raise GroundPullsError(
                f"the total normal force of the {what} is negative: the ground would have to "
                "pull", sample=i, normal_force=v,
            )
        raise ZmpUndefinedError(
            f"the total normal force of the {what} is zero, so the ZMP does not exist "
            "(nothing presses on the ground)", sample=i, normal_force=v,
        )


def zmp_from_contacts_many(points: Any, forces: Any, moments: Any = None, height: Any = 0.0) -> np.ndarray:
    """Seed 002 (A), (B), batch form: points/forces/moments (T, N, 3) → ZMPs (T, 3).

    ``height`` is p_z, a scalar or (T,); the returned z coordinate is p_z. ``moments`` None
    means the contacts transmit no moments.
    """
    p = _arr(points, "points", (3,))
    f = _arr(forces, "forces", (3,))
    for a, what in ((p, "points"), (f, "forces")):
        if a.ndim not in (2, 3):
            raise InvalidInputError(
                f"{what} must have shape (N, 3) for one instant or (T, N, 3) for T instants",
                **{what: list(a.shape)})
    if p.ndim == 2:
        p = p[None]
    if f.ndim == 2:
        f = f[None]
    tau = np.zeros_like(f) if moments is None else _arr(moments, "moments", (3,))
    if tau.ndim not in (2, 3):
        raise InvalidInputError("moments must have the shape of the forces", moments=list(tau.shape))
    if tau.ndim == 2:
        tau = tau[None]
    try:
        p, f, tau = np.broadcast_arrays(p, f, tau)
    except ValueError:
        raise InvalidInputError(
            "points, forces and moments must have matching shapes (one row per contact)",
            points=list(np.shape(points)), forces=list(np.shape(forces)),
        ) from None
    pz = as_array(height, "height")
    if not np.all(np.isfinite(pz)):
        raise InvalidInputError("the ZMP height p_z must be finite")
    if pz.shape not in ((), (p.shape[0],)):
        raise InvalidInputError(
            f"the ZMP height p_z must be one number or one per instant ({p.shape[0]})",
            height=list(pz.shape))
    pz = np.broadcast_to(pz, p.shape[:1])
    fz = f[..., 2].sum(axis=-1)
    _check_total(fz, np.abs(f).sum(axis=(-1, -2)), "contacts")
    dz = p[..., 2] - pz[:, None]
    px = (-tau[..., 1] - dz * f[..., 0] + p[..., 0] * f[..., 2]).sum(axis=-1) / fz  # (A)
    py = (tau[..., 0] - dz * f[..., 1] + p[..., 1] * f[..., 2]).sum(axis=-1) / fz  # (B)
    return np.stack([px, py, np.broadcast_to(pz, px.shape)], axis=-1)


def zmp_from_contacts(points: Any, forces: Any, moments: Any = None, height: float = 0.0) -> np.ndarray:
    """Seed 002 (A), (B) for one instant: points, forces, moments (N, 3) → the ZMP (3,)."""
    p = _arr(points, "points", (3,))
    if p.ndim != 2:
        raise InvalidInputError("points must have shape (N, 3) (one row per contact)")
    f = _arr(forces, "forces", (3,))
    tau = None if moments is None else _arr(moments, "moments", (3,))
    return zmp_from_contacts_many(p[None], f[None], None if tau is None else tau[None],
                                  finite_scalar(height, "height"))[0]


def double_support_zmp(p_right: Any, f_right: Any, p_left: Any, f_left: Any) -> np.ndarray:
    """Double support (seed 002 part 2, typos corrected): (3,) or (T, 3) each → (…, 3).

    ``p_x = (p_Rx f_Rz + p_Lx f_Lz)/(f_Rz + f_Lz)``, likewise y; assumes no contact moments
    τ_x, τ_y and both contact points at the ZMP height p_z (their z must agree).
    """
    pr, fr = _arr(p_right, "p_right", (3,)), _arr(f_right, "f_right", (3,))
    pl, fl = _arr(p_left, "p_left", (3,)), _arr(f_left, "f_left", (3,))
    if not np.allclose(pr[..., 2], pl[..., 2], atol=1e-9):
        raise InvalidInputError(
            "the double-support formula needs both feet at the same height p_z "
            "(use zmp_from_contacts otherwise)",
        )
    fz = fr[..., 2] + fl[..., 2]
    _check_total(np.atleast_1d(fz), np.atleast_1d(np.abs(fr).sum(-1) + np.abs(fl).sum(-1)),
                 "two feet")
    w = (fr[..., 2] / fz)[..., None]
    out = w * pr + (1.0 - w) * pl
    out[..., 2] = pr[..., 2]
    return out


def center_of_pressure(points: Any, normal_forces: Any) -> np.ndarray:
    """Discrete centre of pressure ``Σ p_i f_iz / Σ f_iz`` (seed 002).

    points (N, 3) with normal forces (N,) → (3,); batch: (T, N, 3) and (T, N) → (T, 3).
    """
    p = _arr(points, "points", (3,))
    fz = as_array(normal_forces, "normal_forces")
    if fz.shape != p.shape[:-1]:
        raise InvalidInputError(
            "normal_forces must have one value per point", points=list(p.shape), forces=list(fz.shape)
        )
    if not np.all(np.isfinite(fz)):
        raise InvalidInputError("normal_forces must be finite")
    tot = fz.sum(axis=-1)
    _check_total(np.atleast_1d(tot), np.atleast_1d(np.abs(fz).sum(axis=-1)), "pressure points")
    return np.einsum("...i,...ij->...j", fz, p) / tot[..., None]


@dataclass(frozen=True)
class PressureCop:
    """Centre of pressure of a continuous pressure distribution over a rectangular sole.

    ``cop`` (3,) at z = ``height``; ``force`` = ∫ρ dS (N); ``error`` an upper estimate of the
    absolute error of ``cop`` (m) from the integrator's own error estimates.
    """

    cop: np.ndarray
    force: float
    error: float


def pressure_cop(
    pressure: Callable[[np.ndarray, np.ndarray], np.ndarray],
    sole: tuple[float, float, float, float],
    height: float = 0.0,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> PressureCop:
    """``p = (∫ξρ dS, ∫ηρ dS) / ∫ρ dS`` over the sole rectangle ``(x_min, x_max, y_min, y_max)``.

    ``pressure(xi, eta)`` must accept arrays (vectorised, returns Pa = N/m²) and be ≥ 0: a sole
    can only push, so a negative value at any evaluated point raises GroundPullsError (otherwise
    the "CoP" could leave the sole). Integrated with ``scipy.integrate.cubature`` (adaptive
    Genz-Malik) to relative accuracy ``rtol``: for smooth pressures the CoP is exact to ~1e-10
    of the sole size; the returned ``error`` bounds it.
    """
    from scipy.integrate import cubature

    sb = as_array(sole, "sole")
    if sb.shape != (4,):
        raise InvalidInputError("the sole must be 4 numbers (x_min, x_max, y_min, y_max) in m",
                                sole=repr(sole)[:200])
    x0, x1, y0, y1 = (finite_scalar(v, "sole bound") for v in sb)
    if not (x1 > x0 and y1 > y0):
        raise InvalidInputError("the sole rectangle needs x_min < x_max and y_min < y_max", sole=list(sole))

    def integrand(x: np.ndarray) -> np.ndarray:
        xi, eta = x[:, 0], x[:, 1]
        rho = np.asarray(pressure(xi, eta), dtype=float) * np.ones_like(xi)
        neg = rho < 0
        if np.any(neg):
            i = int(np.argmax(neg))
            raise GroundPullsError(
                f"the pressure is negative ({rho[i]:.3g} Pa) at x = {xi[i]:.4g} m, y = {eta[i]:.4g} m: "
                "a sole can only push on the ground, so a pressure must be >= 0 everywhere",
                x=float(xi[i]), y=float(eta[i]), pressure=float(rho[i]),
            )
        return np.stack([rho, xi * rho, eta * rho], axis=-1)

    res = cubature(integrand, [x0, y0], [x1, y1], rtol=rtol, atol=atol)
    if res.status != "converged":
        raise ZmpUndefinedError("the pressure integral did not converge", status=str(res.status))
    F, Mx, My = (float(v) for v in res.estimate)
    if not np.all(np.isfinite(res.estimate)):
        raise InvalidInputError("the pressure function returned non-finite values")
    _check_total(np.array([F]), np.array([abs(F) + 1e-300]), "pressure distribution")
    cop = np.array([Mx / F, My / F, finite_scalar(height, "height")])
    e = np.asarray(res.error, dtype=float)
    err = float((e[1] + e[2] + (abs(cop[0]) + abs(cop[1])) * e[0]) / abs(F))
    return PressureCop(cop=cop, force=F, error=err)


def pressure_cop_grid(xs: Any, ys: Any, pressure: Any, height: float = 0.0) -> np.ndarray:
    """CoP of pressures sampled on a grid (batch): ``pressure`` (..., len(xs), len(ys)) → (..., 3).

    Composite Simpson rule (``scipy.integrate.simpson``) on each axis: error O(h⁴) for smooth
    pressures (h the grid step); exact for pressures polynomial of degree ≤ 2 in each variable
    (the moment integrands are then cubic). Pressures must be ≥ 0 (GroundPullsError otherwise).
    """
    from scipy.integrate import simpson

    x = as_array(xs, "xs")
    y = as_array(ys, "ys")
    rho = as_array(pressure, "pressure")
    if x.ndim != 1 or y.ndim != 1 or rho.shape[-2:] != (x.size, y.size):
        raise InvalidInputError("pressure must have shape (..., len(xs), len(ys))")
    if not (np.all(np.isfinite(rho)) and np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise InvalidInputError("pressures and grid coordinates must be finite")
    if np.any(rho < 0):
        raise GroundPullsError(
            f"a sampled pressure is negative ({float(rho.min()):.3g} Pa): a sole can only push on "
            "the ground, so every pressure must be >= 0", pressure=float(rho.min()),
        )
    F = simpson(simpson(rho, x=y, axis=-1), x=x, axis=-1)
    Mx = simpson(simpson(rho * x[:, None], x=y, axis=-1), x=x, axis=-1)
    My = simpson(simpson(rho * y[None, :], x=y, axis=-1), x=x, axis=-1)
    _check_total(np.atleast_1d(F), np.atleast_1d(np.abs(F)) + 1e-300, "pressure distribution")
    return np.stack([Mx / F, My / F, np.full_like(np.asarray(F), finite_scalar(height, "height"))], axis=-1)
