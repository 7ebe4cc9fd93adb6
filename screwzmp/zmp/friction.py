"""What friction under a flat sole can supply: the force cone and the moment about the normal
(the torsional friction, seed 000's M_V, eqs. 27.13, 27.15; seed 001's m̄_n, eq. 10).

About the ZMP ``z`` the ground wrench is a force ``f`` plus a moment ``m̄_n`` along the normal
(seed 001, section V). The sole supplies it as a field of elementary contact forces: at a point
``r`` of the sole a normal pressure ``p(r) ≥ 0`` and a friction force ``t(r)`` with
``|t(r)| ≤ μ p(r)`` (Coulomb, the friction cone of seed 000, Fig. 27.7 / eq. 27.21, point by
point). The wrench is feasible when some such field gives

    ∫ p = f_n,    ∫ t = f_t,    ∫ (r − z) p = 0  (z is the CoP),    ∫ (r − z) ∧ t · n = m̄_n .

This is a convex problem. We discretise the sole into a grid of points (its corners included:
the extreme moments use them) and each cone into a polygon of ``facets`` sides inscribed in the
circle (``|t| ≤ μ p`` replaced by ``d_j · t ≤ μ cos(π/J) p``), which makes every answer
*conservative*: what the linear programme (scipy ``linprog``, HiGHS) finds feasible is feasible
for the true cones; a limit it reports is at most a factor ``1/cos(π/J)`` (0.8 % for J = 24)
below the true one.

* :func:`torsion_limits` — the range ``[M_min, M_max]`` of ``m̄_n`` the sole can give with the
  force ``f`` at the ZMP ``z`` and friction ``μ``. With no tangential force and the CoP at the
  centre of a rectangle, the optimum puts the pressure on the four corners and
  ``M_max = μ f_n · √(a² + b²)`` (half-length ``a``, half-width ``b``): the farther the pressure
  from the CoP, the larger the lever of the friction.
* :func:`least_friction` — the smallest μ that supplies ``(f, m̄_n)`` at ``z`` (at least the
  force cone's ``|f_t| / f_n``, more when there is a moment about the normal), by bisection on
  the feasibility of the linear programme.

Frame: the sole's own ground frame — x, y on the ground (world x, y for the models' horizontal
floor), n = +z. Units: N, N·m, m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog

from screwzmp.errors import InfeasibleError, InvalidInputError, SolverError

__all__ = [
    "ContactField",
    "TorsionLimits",
    "contact_field",
    "least_friction",
    "normal_moment_about",
    "sole_grid",
    "torsion_limits",
]


def _corners(sole) -> np.ndarray:
    c = sole.corners() if hasattr(sole, "corners") else sole
    c = np.asarray(c, dtype=float)
    if c.shape != (4, 2) or not np.all(np.isfinite(c)):
        raise InvalidInputError("a sole is a rectangle: four corners (x, y) in order", shape=list(c.shape))
    return c


def sole_grid(sole, n: tuple[int, int] = (9, 5)) -> np.ndarray:
    """(N, 2) points covering the rectangular ``sole`` (a :class:`~screwzmp.synthesis.double_support.Foot`
    or its (4, 2) corners in order): ``n[0]`` along the first edge, ``n[1]`` along the second,
    corners and edges included."""
    c = _corners(sole)
    u = np.linspace(0.0, 1.0, max(int(n[0]), 2))
    v = np.linspace(0.0, 1.0, max(int(n[1]), 2))
    U, V = np.meshgrid(u, v, indexing="ij")
    e1, e2 = c[1] - c[0], c[3] - c[0]
    return c[0] + U.reshape(-1, 1) * e1 + V.reshape(-1, 1) * e2


def normal_moment_about(zmp, force, moment_o) -> float | np.ndarray:
    """m̄_n = n · (m_O − z ∧ f) [N·m] with n = +z: the moment about the vertical through the ZMP
    of a ground wrench given by its force and its moment about the origin (arrays (…, 3))."""
    z = np.asarray(zmp, float)
    f = np.asarray(force, float)
    m = np.asarray(moment_o, float)
    return m[..., 2] - (z[..., 0] * f[..., 1] - z[..., 1] * f[..., 0])


@dataclass(frozen=True)
class TorsionLimits:
    """``low``, ``high`` [N·m]: the moments about the normal through the ZMP the sole can supply
    (``low ≤ 0 ≤ high`` whenever the force alone is feasible); ``mu``; ``force`` (3,);
    ``zmp`` (2,); ``pressure_high`` (N,) the normal forces of the field that reaches ``high``
    and ``points`` (N, 2) where they act (for drawing); ``facets``."""

    low: float
    high: float
    mu: float
    force: np.ndarray
    zmp: np.ndarray
    pressure_high: np.ndarray
    points: np.ndarray
    facets: int


def _check(zmp, force, mu):
    z = np.asarray(zmp, dtype=float)[:2]
    f = np.asarray(force, dtype=float)
    if z.shape != (2,) or not np.all(np.isfinite(z)):
        raise InvalidInputError("the ZMP is two finite numbers (x, y) on the ground", zmp=np.asarray(zmp).tolist())
    if f.shape != (3,) or not np.all(np.isfinite(f)):
        raise InvalidInputError("the ground force is three finite numbers", force=np.asarray(force).tolist())
    if f[2] <= 0:
        raise InfeasibleError("the ground must push (f_n > 0) for the sole to give any friction", f_n=float(f[2]))
    if not np.isfinite(mu) or mu < 0:
        raise InvalidInputError("the friction coefficient μ must be a non-negative number", mu=mu)
    return z, f


def _lp(pts, z, f, mu, facets, objective=None, moment=None):
    """Variables x = [p (N), tx (N), ty (N)]; returns linprog's result (objective on M_n: +1 max,
    −1 min; or feasibility of M_n = moment)."""
    N = len(pts)
    d = pts - z
    th = 2 * np.pi * np.arange(facets) / facets
    cj = np.cos(np.pi / facets)
    # equalities: Σp = f_n, Σt = f_t, Σ d p = 0 (CoP at z) [, Σ (dx ty − dy tx) = M]
    rows = [np.r_[np.ones(N), np.zeros(2 * N)],
            np.r_[np.zeros(N), np.ones(N), np.zeros(N)],
            np.r_[np.zeros(2 * N), np.ones(N)],
            np.r_[d[:, 0], np.zeros(2 * N)],
            np.r_[d[:, 1], np.zeros(2 * N)]]
    b = [f[2], f[0], f[1], 0.0, 0.0]
    mrow = np.r_[np.zeros(N), -d[:, 1], d[:, 0]]
    if moment is not None:
        rows.append(mrow)
        b.append(float(moment))
    # friction polygons: cos θ_j tx_k + sin θ_j ty_k − μ cos(π/J) p_k ≤ 0
    J = len(th)
    A_ub = np.zeros((J * N, 3 * N))
    for j, t in enumerate(th):
        idx = np.arange(N) + j * N
        A_ub[idx, np.arange(N)] = -mu * cj
        A_ub[idx, N + np.arange(N)] = np.cos(t)
        A_ub[idx, 2 * N + np.arange(N)] = np.sin(t)
    c = np.zeros(3 * N) if objective is None else -objective * mrow
    bounds = [(0, None)] * N + [(None, None)] * (2 * N)
    return linprog(c, A_ub=A_ub, b_ub=np.zeros(J * N), A_eq=np.array(rows), b_eq=np.array(b),
                   bounds=bounds, method="highs"), mrow


def torsion_limits(sole, zmp, force, mu: float, facets: int = 24, grid: tuple[int, int] = (9, 5)) -> TorsionLimits:
    """The moments about the normal through ``zmp`` ((2,), the CoP, on the sole) that the sole can
    supply together with the ground force ``force`` (3,) [N] (tangential f_x, f_y; normal f_z),
    with Coulomb friction ``mu`` at every point. Raises InfeasibleError when the ZMP is off the
    sole or the force alone already leaves the cone (then no moment at all is possible)."""
    z, f = _check(zmp, force, mu)
    pts = sole_grid(sole, grid)
    out = {}
    for sign in (+1, -1):
        res, mrow = _lp(pts, z, f, mu, facets, objective=sign)
        if res.status == 2:
            corners = _corners(sole)
            where = "off the sole" if not _in_rect(corners, z) else "fine, but the force leaves the friction cone"
            raise InfeasibleError(f"no pressure under the sole gives this force at this ZMP (the ZMP is {where})",
                                  zmp=z.tolist(), force=f.tolist(), mu=float(mu))
        if not res.success:
            raise SolverError(f"the linear programme for the torsion limit failed: {res.message}")
        out[sign] = (float(mrow @ res.x), res.x[: len(pts)])
    return TorsionLimits(low=out[-1][0], high=out[1][0], mu=float(mu), force=f, zmp=z,
                         pressure_high=out[1][1], points=pts, facets=int(facets))


def _in_rect(c, z, tol=1e-12):
    e1, e2 = c[1] - c[0], c[3] - c[0]
    u = (z - c[0]) @ e1 / (e1 @ e1)
    v = (z - c[0]) @ e2 / (e2 @ e2)
    return -tol <= u <= 1 + tol and -tol <= v <= 1 + tol


def least_friction(sole, zmp, force, moment_n: float, facets: int = 24, grid: tuple[int, int] = (9, 5),
                   mu_max: float = 1e6) -> float:
    """The smallest friction coefficient μ for which the sole supplies the force ``force`` (3,)
    at ``zmp`` together with the moment ``moment_n`` [N·m] about the normal.

    One linear programme: with ``t_k = μ τ_k`` and ``σ = 1/μ`` the conditions become linear,
    ``Σ τ_k = σ f_t``, ``Σ (r_k − z) ∧ τ_k · n = σ m̄_n``, ``d_j · τ_k ≤ cos(π/J) p_k``, and the
    least μ is ``1 / max σ``. It is at least the force cone's ``|f_t| / f_n``, more when there is a
    moment about the normal. Raises InfeasibleError when the ZMP is off the sole."""
    z, f = _check(zmp, force, 1.0)
    if not np.isfinite(moment_n):
        raise InvalidInputError("the moment about the normal must be a finite number", moment_n=moment_n)
    pts = sole_grid(sole, grid)
    if not _in_rect(_corners(sole), z):
        raise InfeasibleError("the ZMP lies off the sole: no pressure under it can put the CoP there", zmp=z.tolist())
    N = len(pts)
    d = pts - z
    th = 2 * np.pi * np.arange(facets) / facets
    cj = np.cos(np.pi / facets)
    Z = np.zeros(N)
    # variables [p (N), τx (N), τy (N), σ]
    A_eq = np.array([np.r_[np.ones(N), Z, Z, 0.0],
                     np.r_[d[:, 0], Z, Z, 0.0],
                     np.r_[d[:, 1], Z, Z, 0.0],
                     np.r_[Z, np.ones(N), Z, -f[0]],
                     np.r_[Z, Z, np.ones(N), -f[1]],
                     np.r_[Z, -d[:, 1], d[:, 0], -float(moment_n)]])
    b_eq = np.array([f[2], 0.0, 0.0, 0.0, 0.0, 0.0])
    J = len(th)
    A_ub = np.zeros((J * N, 3 * N + 1))
    for j, t in enumerate(th):
        idx = np.arange(N) + j * N
        A_ub[idx, np.arange(N)] = -cj
        A_ub[idx, N + np.arange(N)] = np.cos(t)
        A_ub[idx, 2 * N + np.arange(N)] = np.sin(t)
    c = np.zeros(3 * N + 1)
    c[-1] = -1.0
    bounds = [(0, None)] * N + [(None, None)] * (2 * N) + [(0.0, mu_max)]
    res = linprog(c, A_ub=A_ub, b_ub=np.zeros(J * N), A_eq=A_eq, b_eq=b_eq, bounds=bounds, method="highs")
    if not res.success:
        raise SolverError(f"the linear programme for the least friction failed: {res.message}")
    sigma = float(res.x[-1])
    return 0.0 if sigma >= mu_max * (1 - 1e-9) else 1.0 / sigma


@dataclass(frozen=True)
class ContactField:
    """One field of elementary contact forces that supplies a ground wrench: at ``points`` (N, 2)
    the normal forces ``pressure`` (N,) ≥ 0 and the friction forces ``friction`` (N, 2), each
    inside its (inscribed) cone of coefficient ``mu``. Their sum is the ground force, their CoP
    the ZMP, their moment about the normal through the ZMP ``moment_n``."""

    points: np.ndarray
    pressure: np.ndarray
    friction: np.ndarray
    mu: float
    moment_n: float


def contact_field(sole, zmp, force, moment_n: float, mu: float, facets: int = 24,
                  grid: tuple[int, int] = (9, 5)) -> ContactField:
    """A field of contact forces on ``sole`` that gives the force ``force`` (3,) at ``zmp`` with
    the moment ``moment_n`` about the normal, every elementary force inside its friction cone
    ``mu`` (a vertex of the linear programme: the load sits on few points). Raises
    InfeasibleError, with the torsion range this μ allows, when there is none."""
    z, f = _check(zmp, force, mu)
    if not np.isfinite(moment_n):
        raise InvalidInputError("the moment about the normal must be a finite number", moment_n=moment_n)
    pts = sole_grid(sole, grid)
    res, mrow = _lp(pts, z, f, mu, facets, moment=moment_n)
    if res.status == 2:
        lim = torsion_limits(sole, z, f, mu, facets, grid)
        raise InfeasibleError(
            f"the sole cannot twist the body with {moment_n:.1f} N·m about the normal: with μ = {mu:.2f} "
            f"and this force at this ZMP the friction gives between {lim.low:.1f} and {lim.high:.1f} N·m "
            "— the foot would spin on the ground", moment_n=float(moment_n), low=lim.low, high=lim.high)
    if not res.success:
        raise SolverError(f"the linear programme for the contact field failed: {res.message}")
    N = len(pts)
    return ContactField(points=pts, pressure=res.x[:N], friction=np.column_stack([res.x[N:2 * N], res.x[2 * N:]]),
                        mu=float(mu), moment_n=float(moment_n))
