"""Double support: distributing the ground reaction between the two feet (seed 000, section 27.2.2,
eqs. 27.20-27.26).

Given the ZMP ``p`` and the total ground reaction — its vertical part ``R_z`` and the friction
force ``T`` — the seed distributes them so that

* the total moments of the reaction forces under each foot vanish (27.20): each foot's reaction
  is a pure force through a point of its own sole (its centre of pressure) — the seed takes the
  centres ``A``, ``B`` of the supporting surfaces;
* the vertical components are inversely proportional to the distances from the ZMP (27.22):
  ``R_a / R_b = ℓ_b / ℓ_a``, and so are the friction forces (27.23): ``|T_a| / |T_b| = ℓ_b / ℓ_a``
  — friction shared in proportion to the normal pressure, which by the similar triangles of
  Fig. 27.8 holds whatever the direction of ``T``;
* ``T = T_a + T_b``, ``R = R_a + R_b`` and the moments about the ZMP cancel (27.26):
  ``ℓ_a × T_a + ℓ_b × T_b = 0``, ``ℓ_a × R_a + ℓ_b × R_b = 0``;
* each foot stays inside the friction cone (27.21): ``|T_i| / R_i ≤ μ`` (the same ratio
  ``|T| / R_z`` for both feet, by 27.23).

With pure forces at ``A`` and ``B`` the last condition forces the ZMP onto the segment AB. For a
ZMP elsewhere in the enveloping polygon (the convex hull of both soles) the feet's pressure
centres move off the sole centres: every point of the hull is ``λ p_a + (1 − λ) p_b`` with
``p_a`` on sole a and ``p_b`` on sole b, and we take the pair that moves the pressure centres
least, weighted by the loads (``λ |p_a − A|² + (1 − λ) |p_b − B|²``, see :func:`_points`): the
common shift of A and B across AB, and beyond a centre the nearer foot alone. This choice is
ours (the seed does not say), made so that the distribution is **continuous** in the ZMP: as the
ZMP passes a sole centre the other foot's share goes smoothly to zero instead of jumping. Then
``ℓ_a = p_a − p``, ``ℓ_b = p_b − p`` and all of 27.20-27.26 hold exactly.

Refusals (:class:`~screwzmp.errors.InfeasibleError`, with the reason): a ZMP outside the
enveloping polygon, a ground that would have to pull (``R_z ≤ 0``), a friction demand outside
the cone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog
from scipy.spatial import ConvexHull, QhullError

from screwzmp.errors import DegenerateGeometryError, InfeasibleError, InvalidInputError

__all__ = ["DoubleSupport", "Foot", "distribute", "distribute_many", "enveloping_polygon"]


#: |x|, |y| bound of a foot's centre [m] and bound of a sole's length and width [m]
MAX_REACH = 1000.0
MAX_SOLE = 10.0


@dataclass(frozen=True)
class Foot:
    """A rectangular sole on the ground: ``center`` (2,) world x, y of the centre of the
    supporting surface [m], ``yaw`` [rad] (heading of its long axis), ``length``, ``width`` [m]
    (default 0.24 × 0.10, the models' sole)."""

    center: tuple
    yaw: float = 0.0
    length: float = 0.24
    width: float = 0.10

    def __post_init__(self) -> None:
        c = np.asarray(self.center, dtype=float)
        if c.shape != (2,) or not np.all(np.isfinite(c)):
            raise InvalidInputError("a foot's centre is two finite numbers (x, y) in metres",
                                    center=np.asarray(self.center).tolist())
        for name in ("yaw", "length", "width"):
            v = float(getattr(self, name))
            if not np.isfinite(v) or (name != "yaw" and v <= 0):
                kind = " positive" if name != "yaw" else ""
                raise InvalidInputError(f"a foot's {name} must be a finite{kind} number",
                                        **{name: v})
        # physical bounds (the convex hull and the linear programme need sane magnitudes)
        if np.max(np.abs(c)) > MAX_REACH:
            raise InvalidInputError(f"a foot's centre must lie within {MAX_REACH:.0f} m of the origin",
                                    center=c.tolist())
        if max(float(self.length), float(self.width)) > MAX_SOLE:
            raise InvalidInputError(f"a sole longer or wider than {MAX_SOLE:.0f} m is not a foot",
                                    length=float(self.length), width=float(self.width))
        object.__setattr__(self, "center", c)

    @property
    def axes(self) -> np.ndarray:
        """(2, 2) rows: the sole's long axis and lateral axis in the ground plane (from ``yaw``)."""
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        return np.array([[c, s], [-s, c]])  # rows: long axis, lateral axis

    def corners(self) -> np.ndarray:
        """(4, 2) corners, counter-clockwise."""
        u, w = self.axes
        hl, hw = 0.5 * self.length, 0.5 * self.width
        return self.center + np.array([-hl * u - hw * w, hl * u - hw * w, hl * u + hw * w, -hl * u + hw * w])

    def halfplanes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(N (4, 2), c (4,))`` with the sole = {x : N x ≤ c}."""
        u, w = self.axes
        hl, hw = 0.5 * self.length, 0.5 * self.width
        N = np.array([u, -u, w, -w])
        c = N @ self.center + np.array([hl, hl, hw, hw])
        return N, c

    def contains(self, x, tol: float = 1e-12) -> np.ndarray:
        """Whether the points ``x`` (..., 2) lie on the sole (within ``tol`` m), shape (...,)."""
        N, c = self.halfplanes()
        return np.all(np.asarray(x) @ N.T <= c + tol, axis=-1)


def enveloping_polygon(foot_a: Foot, foot_b: Foot) -> np.ndarray:
    """The convex hull of both soles, (M, 2) vertices counter-clockwise (seed 27.1.3)."""
    pts = np.vstack([foot_a.corners(), foot_b.corners()])
    try:
        hull = ConvexHull(pts)
    except QhullError as exc:  # two soles always span an area; this is a numerical failure
        raise DegenerateGeometryError("the enveloping polygon of the two soles cannot be computed "
                                      "(sizes or positions out of any physical range)",
                                      corners=pts.tolist()) from exc
    return pts[hull.vertices]


def _inside_hull(poly: np.ndarray, x: np.ndarray, tol: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
    """Point(s) (…, 2) inside the convex CCW polygon? and the signed distance outside (≤ 0 in)."""
    e = np.roll(poly, -1, axis=0) - poly
    n = np.stack([e[:, 1], -e[:, 0]], axis=1)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    d = np.einsum("...mk,mk->...m", np.asarray(x)[..., None, :] - poly, n)
    dist = d.max(axis=-1)
    return dist <= tol, dist


@dataclass(frozen=True)
class DoubleSupport:
    """The distributed reaction. Vertical forces ``R_a``, ``R_b`` [N] (upwards), friction forces
    ``T_a``, ``T_b`` (2,) [N], points of application ``p_a``, ``p_b`` (2,) [m] (each foot's
    centre of pressure; the moment of its reaction about it is zero, 27.20), lever vectors
    ``l_a = p_a − p``, ``l_b = p_b − p`` (2,) from the ZMP, ``share_a`` = R_a / R_z,
    ``friction_ratio`` |T| / R_z (the same under both feet, 27.23), ``mu``, ``at_centres``
    (True when the ZMP lies on AB and the seed's ℓ_a, ℓ_b to the sole centres apply as such),
    ``zmp`` (2,), ``polygon`` (M, 2) enveloping polygon. ``forces()`` gives both 3-D forces.
    """

    R_a: float
    R_b: float
    T_a: np.ndarray
    T_b: np.ndarray
    p_a: np.ndarray
    p_b: np.ndarray
    l_a: np.ndarray
    l_b: np.ndarray
    share_a: float
    friction_ratio: float
    mu: float
    at_centres: bool
    zmp: np.ndarray
    polygon: np.ndarray

    def forces(self) -> tuple[np.ndarray, np.ndarray]:
        """The two ground forces on the feet, (3,) each [N] (world)."""
        return (np.array([self.T_a[0], self.T_a[1], self.R_a]), np.array([self.T_b[0], self.T_b[1], self.R_b]))

    def as_dict(self) -> dict:
        """The double-support split as JSON: the reactions R and torsions T of both feet, their
        CoPs, levers, forces, the share of foot a and the friction demand."""
        fa, fb = self.forces()
        return {"R_a": self.R_a, "R_b": self.R_b, "T_a": self.T_a, "T_b": self.T_b,
                "p_a": self.p_a, "p_b": self.p_b, "l_a": self.l_a, "l_b": self.l_b,
                "force_a": fa, "force_b": fb, "share_a": self.share_a,
                "friction_ratio": self.friction_ratio, "mu": self.mu,
                "at_centres": self.at_centres, "zmp": self.zmp, "polygon": self.polygon}

    to_dict = as_dict  # the earlier name


def _vec(x, n: int, what: str) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.shape != (n,) or not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{what} must be {n} finite numbers", value=np.asarray(x).tolist())
    return a


def _points(p: np.ndarray, fa: Foot, fb: Foot) -> tuple[np.ndarray, np.ndarray, float, bool]:
    """Pressure centres p_a, p_b on the soles and the share λ of foot a with
    p = λ p_a + (1 − λ) p_b, the pressure centres moved as little as possible from the sole
    centres: minimise the load-weighted displacement

        λ |p_a − A|² + (1 − λ) |p_b − B|²

    (convex in the perspective variables u = λ p_a, w = (1 − λ) p_b = p − u). Without the soles'
    edges its minimum is the common shift δ = p − λA − (1 − λ)B of both centres with
    λ = 1 − s clipped to [0, 1] (s: the ZMP's position along AB): the seed's lever rule on AB,
    the same shift across it, and beyond a centre (s < 0 or s > 1) the nearer foot carries all,
    its pressure centre on the ZMP — continuous in the ZMP, with no jump at s = 0 or 1. When that
    shift would leave a sole, scipy's SLSQP solves the convex programme with the edges."""
    A, B = fa.center, fb.center
    AB = B - A
    L2 = float(AB @ AB)
    if L2 < 1e-18:
        raise InvalidInputError("the two feet have the same centre", center=A.tolist())
    s = float((p - A) @ AB / L2)
    lam = float(np.clip(1.0 - s, 0.0, 1.0))
    d = p - lam * A - (1.0 - lam) * B
    pa, pb = A + d, B + d
    ok_a = lam <= 0.0 or fa.contains(pa, 1e-12)
    ok_b = lam >= 1.0 or fb.contains(pb, 1e-12)
    if ok_a and ok_b:
        if lam >= 1.0:
            pb = B.copy()     # foot b carries nothing: its (empty) pressure centre stays at B
        if lam <= 0.0:
            pa = A.copy()
        return pa, pb, lam, bool(0.0 < lam < 1.0 and np.linalg.norm(d) < 1e-12)
    return _points_constrained(p, fa, fb)


def _points_constrained(p: np.ndarray, fa: Foot, fb: Foot) -> tuple[np.ndarray, np.ndarray, float, bool]:
    """The convex programme of :func:`_points` with the soles' edges (u = λ p_a, λ).

    Candidates: all on foot a (λ = 1, p_a = p, if p is on sole a), all on foot b, and the
    interior optimum from SLSQP started at the deepest feasible point (a linear programme);
    the cheapest that satisfies the edges wins."""
    A, B = fa.center, fb.center
    Na, ca = fa.halfplanes()
    Nb, cb = fb.halfplanes()
    cands = []
    # (a ZMP within 0.1 µm of a sole — in the hull, a rounding error off that sole — counts as on it:
    # the other foot's share would be below 1e-6 and its pressure centre ill-defined)
    if fa.contains(p, 1e-7):
        cands.append((float((p - A) @ (p - A)), p.copy(), B.copy(), 1.0))
    if fb.contains(p, 1e-7):
        cands.append((float((p - B) @ (p - B)), A.copy(), p.copy(), 0.0))
    # a strictly feasible start: u ∈ λ·sole_a, p − u ∈ (1 − λ)·sole_b, largest common slack t
    A_ub = np.vstack([np.column_stack([Na, -ca, np.ones(4)]), np.column_stack([-Nb, cb, np.ones(4)])])
    b_ub = np.concatenate([np.zeros(4), cb - Nb @ p])
    lp = linprog(c=[0, 0, 0, -1.0], A_ub=A_ub, b_ub=b_ub,
                 bounds=[(None, None), (None, None), (0.0, 1.0), (None, 1.0)], method="highs")
    if lp.success and lp.x[3] >= -1e-9 and 1e-9 < lp.x[2] < 1 - 1e-9:
        from scipy.optimize import minimize

        def cost(x):
            u, lam = x[:2], x[2]
            w = p - u
            ea, eb = u - lam * A, w - (1 - lam) * B
            return float(ea @ ea / lam + eb @ eb / (1 - lam))

        cons = [{"type": "ineq", "fun": lambda x: x[2] * ca - Na @ x[:2]},
                {"type": "ineq", "fun": lambda x: (1 - x[2]) * cb - Nb @ (p - x[:2])}]
        res = minimize(cost, lp.x[:3], method="SLSQP", bounds=[(None, None), (None, None), (1e-9, 1 - 1e-9)],
                       constraints=cons, options={"ftol": 1e-14, "maxiter": 200})
        for x in ([res.x] if res.success else []) + [lp.x[:3]]:
            u, lam = x[:2], float(x[2])
            pa, pb = u / lam, (p - u) / (1 - lam)
            if fa.contains(pa, 1e-9) and fb.contains(pb, 1e-9):
                cands.append((cost(x), pa, pb, lam))
                break
    if not cands:
        raise InfeasibleError("no pressure centres on the two soles reproduce this ZMP", zmp=p.tolist())
    _, pa, pb, lam = min(cands, key=lambda c: c[0])
    return pa, pb, float(lam), False


def distribute(zmp, force, foot_a: Foot, foot_b: Foot, mu: float = 0.6) -> DoubleSupport:
    """Distribute the total ground reaction ``force`` (3,) [N] (world: friction T = force[:2],
    vertical R_z = force[2]) acting at ``zmp`` ((2,) or (3,) on the ground) between two feet
    (eqs. 27.20-27.26); check the friction cone (27.21) with coefficient ``mu``.

    Raises InfeasibleError when the ZMP lies outside the enveloping polygon of the feet, when
    R_z ≤ 0 (the ground would have to pull), or when |T| / R_z > μ (the feet would slide).
    """
    z = np.asarray(zmp, dtype=float)
    if z.shape == (3,):
        if not np.isfinite(z[2]) or abs(z[2]) > 1e-9:
            raise InvalidInputError("the ZMP lies on the ground: its third coordinate must be 0 "
                                    "(or give only x, y)", zmp=z.tolist())
        z = z[:2]
    p = _vec(z, 2, "the ZMP (x, y)")
    f = _vec(force, 3, "the total ground reaction force")
    if not np.isfinite(mu) or mu < 0:
        raise InvalidInputError("the friction coefficient μ must be a non-negative number", mu=mu)
    poly = enveloping_polygon(foot_a, foot_b)
    inside, dist = _inside_hull(poly, p)
    if not inside:
        raise InfeasibleError(
            f"the ZMP ({p[0]:.4g}, {p[1]:.4g}) m lies {dist * 1000:.4g} mm outside the enveloping "
            "polygon of the two feet: no distribution of pressure under them can produce it, "
            "the mechanism would tip over that edge", zmp=p.tolist(), distance=float(dist))
    Rz = float(f[2])
    if Rz <= 0:
        raise InfeasibleError("the vertical reaction must push (R_z > 0); the ground cannot pull the feet",
                              R_z=Rz)
    T = f[:2]
    ratio = float(np.linalg.norm(T) / Rz)
    if ratio > mu * (1 + 1e-12):
        raise InfeasibleError(
            f"the friction demand |T|/R_z = {ratio:.3f} exceeds μ = {mu:.3f}: the reaction leaves "
            "the friction cone (27.21) and the feet would slide", friction_ratio=ratio, mu=float(mu))
    pa, pb, lam, at_c = _points(p, foot_a, foot_b)
    Ra, Rb = lam * Rz, (1.0 - lam) * Rz
    return DoubleSupport(R_a=Ra, R_b=Rb, T_a=lam * T, T_b=(1.0 - lam) * T, p_a=pa, p_b=pb,
                         l_a=pa - p, l_b=pb - p, share_a=lam, friction_ratio=ratio, mu=float(mu),
                         at_centres=at_c, zmp=p, polygon=poly)


def distribute_many(zmp, force, foot_a: Foot, foot_b: Foot, mu: float = 0.6) -> dict:
    """Batch form: ``zmp`` (N, 2|3), ``force`` (N, 3) → dict of arrays ``R_a``, ``R_b`` (N,),
    ``T_a``, ``T_b``, ``p_a``, ``p_b`` (N, 2), ``ok`` (N,) bool and ``reason`` (N,) str ("" when
    ok). The common case (ZMP in the band between the soles) is vectorised; others go through
    :func:`distribute` one by one. Samples that are refused get NaN and their reason."""
    Z = np.asarray(zmp, dtype=float)
    F = np.asarray(force, dtype=float)
    if Z.ndim != 2 or Z.shape[1] not in (2, 3) or F.ndim != 2 or F.shape != (Z.shape[0], 3):
        raise InvalidInputError("zmp must be (N, 2) or (N, 3) and force (N, 3)",
                                zmp=list(Z.shape), force=list(F.shape))
    if not (np.all(np.isfinite(Z)) and np.all(np.isfinite(F))):
        raise InvalidInputError("zmp and force must be finite numbers")
    if Z.shape[1] == 3 and np.any(np.abs(Z[:, 2]) > 1e-9):
        raise InvalidInputError("the ZMP lies on the ground: its third coordinate must be 0 "
                                "(or give only x, y)", rows=np.flatnonzero(np.abs(Z[:, 2]) > 1e-9)[:10].tolist())
    P = Z[:, :2]
    N = P.shape[0]
    A, B = foot_a.center, foot_b.center
    AB = B - A
    s = (P - A) @ AB / (AB @ AB)
    d = P - (A + s[:, None] * AB)
    pa, pb = A + d, B + d
    lam = 1.0 - s
    Rz = F[:, 2]
    ratio = np.linalg.norm(F[:, :2], axis=1) / np.where(Rz > 0, Rz, np.nan)
    fast = ((s >= 0) & (s <= 1) & foot_a.contains(pa) & foot_b.contains(pb)
            & (Rz > 0) & (ratio <= mu * (1 + 1e-12)))
    out = {k: np.full((N, 2), np.nan) for k in ("T_a", "T_b", "p_a", "p_b")}
    out.update({k: np.full(N, np.nan) for k in ("R_a", "R_b")})
    out["ok"] = fast.copy()
    out["reason"] = np.array([""] * N, dtype=object)
    out["R_a"][fast], out["R_b"][fast] = lam[fast] * Rz[fast], (1 - lam[fast]) * Rz[fast]
    out["T_a"][fast] = lam[fast, None] * F[fast, :2]
    out["T_b"][fast] = (1 - lam[fast, None]) * F[fast, :2]
    out["p_a"][fast], out["p_b"][fast] = pa[fast], pb[fast]
    for k in np.flatnonzero(~fast):
        try:
            r = distribute(P[k], F[k], foot_a, foot_b, mu)
        except InfeasibleError as exc:
            out["reason"][k] = exc.message
            continue
        out["ok"][k] = True
        out["R_a"][k], out["R_b"][k] = r.R_a, r.R_b
        out["T_a"][k], out["T_b"][k], out["p_a"][k], out["p_b"][k] = r.T_a, r.T_b, r.p_a, r.p_b
    return out
