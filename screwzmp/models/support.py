"""Support polygons, the balance margin, the CoP and the imaginary ZMP (seed 000, 27.1.2-27.1.3).

* Single support: the polygon is the stance sole ("in the single-support phase, the support
  polygon is identical to the foot surface"). Its footprint is fixed on the ground: the sole of
  ``data/models/sole.toml`` placed under O with the foot flat (the unpowered foot-edge angles q1,
  q2 tip the mechanism *about* this footprint; they do not move it).
* Double support: the convex hull of both soles ("the convex hulls of the two supporting feet").
  The swing sole is placed by the configuration (forward kinematics of the ``swing_sole`` frame;
  it must then lie on the ground within ``tol``) or given explicitly as ``(x, y, yaw)``: the point
  on the ground under the swing ankle and the heading of the foot.

Against a polygon a ZMP is judged by :func:`assess`:

* ``margin`` — signed distance from the ZMP to the polygon's boundary [m]: positive inside (the
  balance margin: distance to the nearest edge), negative outside (minus the distance to the
  polygon).
* Inside: the gait is balanced and the CoP coincides with the ZMP (eqs. 27.8-27.10).
* Outside: the ZMP is an *imaginary* ZMP (IZMP, Fig. 27.2-27.3b). The CoP cannot leave the
  polygon; it sits on the edge, at the boundary point nearest to the IZMP, about which the
  mechanism starts to rotate. The sole cannot produce the moment ``R_n · d`` (``d`` = distance of
  the IZMP outside the polygon, ``R_n`` the normal ground force): the *unbalanced moment*, whose
  vector is ``((ZMP − CoP) × R)_h``, the horizontal moment of the ground force about the CoP.

Static equilibrium (end of 27.1.2): the vertical projection of the centre of mass lies in the
polygon — :func:`static_equilibrium`. All functions take (N, 3)/(N, 2) batches, vectorised.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull

from screwzmp.checks import as_array
from screwzmp.errors import DegenerateGeometryError, InvalidInputError

__all__ = [
    "Assessment",
    "StaticBalance",
    "SupportPolygon",
    "assess",
    "convex_polygon",
    "static_equilibrium",
    "support_polygon",
    "swing_sole_corners",
]


def convex_polygon(points: Any) -> np.ndarray:
    """Convex hull of ground points ((k, 2) or (k, 3), z ignored) as (m, 2) vertices,
    counter-clockwise seen from above (+z), starting anywhere."""
    p = as_array(points, "support points")
    if p.ndim != 2 or p.shape[1] not in (2, 3) or p.shape[0] < 3 or not np.all(np.isfinite(p)):
        raise InvalidInputError("a support polygon needs at least 3 finite ground points (x, y)",
                                shape=list(p.shape))
    xy = p[:, :2]
    try:
        hull = ConvexHull(xy)
    except Exception as exc:  # scipy's QhullError: all points on a line
        raise DegenerateGeometryError("the support points are collinear: they span no polygon",
                                      points=xy.tolist()) from exc
    return xy[hull.vertices]  # 2-D hulls come counter-clockwise


@dataclass(frozen=True)
class SupportPolygon:
    """A convex support polygon on the ground z = 0.

    ``vertices`` (m, 2) counter-clockwise [m]; ``mode`` ``"single"`` or ``"double"`` (or
    ``"given"``); ``soles`` name → (4, 3) world corners of the soles it was built from.
    """

    vertices: np.ndarray
    mode: str = "given"
    soles: dict = field(default_factory=dict)

    @classmethod
    def from_points(cls, points: Any, mode: str = "given", soles: dict | None = None) -> "SupportPolygon":
        """The convex hull of ``points`` (k, 2 or 3; z ignored) as a support polygon."""
        return cls(convex_polygon(points), mode, dict(soles or {}))

    @classmethod
    def of_sole(cls, sole: dict) -> "SupportPolygon":
        """One sole's rectangle about the point under its ankle: x from −heel to toe, |y| ≤ width/2
        [m] (``sole`` as ``Biped.sole``: a dict with ``heel``, ``toe``, ``width``)."""
        x0, x1, y = -sole["heel"], sole["toe"], 0.5 * sole["width"]
        return cls.from_points([[x0, -y], [x1, -y], [x1, y], [x0, y]], "single")

    @property
    def edges(self) -> tuple[np.ndarray, np.ndarray]:
        """Edge start points and edge vectors, both (m, 2)."""
        v = self.vertices
        return v, np.roll(v, -1, axis=0) - v

    @property
    def area(self) -> float:
        """Area of the polygon (m²), from the shoelace formula on the counter-clockwise vertices."""
        x, y = self.vertices[:, 0], self.vertices[:, 1]
        return float(0.5 * (x @ np.roll(y, -1) - y @ np.roll(x, -1)))

    def half_planes(self) -> tuple[np.ndarray, np.ndarray]:
        """The polygon as the intersection of half-planes ``n_k · p ≤ c_k``: outward unit edge
        normals ``n`` (m, 2) and offsets ``c`` (m,) [m], edge k from ``vertices[k]``. Inside the
        polygon ``min_k (c_k - n_k · p)`` is the distance to the nearest edge (= the margin of
        :meth:`signed_distance`); it turns negative as the point crosses an edge: the cheap
        test of an inner loop (the control simulation watches the ZMP with it)."""
        V, E = self.edges
        n = np.column_stack([E[:, 1], -E[:, 0]]) / np.linalg.norm(E, axis=1)[:, None]
        return n, np.einsum("kj,kj->k", n, V)

    def _closest(self, points: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """For (N, 2|3) points: (inside (N,), distance to boundary (N,), nearest boundary point
        (N, 2), index of the nearest edge (N,))."""
        p = as_array(points, "points")
        p = p[None, :] if p.ndim == 1 else p
        if p.ndim != 2 or p.shape[1] not in (2, 3):
            raise InvalidInputError("points must have shape (N, 2) or (N, 3)", shape=list(p.shape))
        xy = p[:, :2]
        V, E = self.edges
        L2 = np.einsum("kj,kj->k", E, E)
        D = xy[:, None, :] - V[None, :, :]  # (N, m, 2)
        # outward normal of a counter-clockwise edge e = (ex, ey): (ey, −ex)
        s = (D[..., 0] * E[None, :, 1] - D[..., 1] * E[None, :, 0]) / np.sqrt(L2)[None, :]
        inside = np.all(s <= 0.0, axis=1)
        t = np.clip(np.einsum("nkj,kj->nk", D, E) / L2[None, :], 0.0, 1.0)
        C = V[None, :, :] + t[..., None] * E[None, :, :]
        dist = np.linalg.norm(xy[:, None, :] - C, axis=2)
        k = np.argmin(dist, axis=1)
        rows = np.arange(xy.shape[0])
        return inside, dist[rows, k], C[rows, k], k

    def signed_distance(self, points: Any) -> np.ndarray:
        """Balance margin of (N, 2|3) points [m]: + inside (distance to the nearest edge),
        − outside (minus the distance to the polygon). (N,)"""
        inside, d, _, _ = self._closest(points)
        return np.where(inside, d, -d)

    def contains(self, points: Any) -> np.ndarray:
        """Whether (N, 2|3) points lie in the closed polygon, (N,) bool."""
        return self._closest(points)[0]

    def nearest_boundary_point(self, points: Any) -> np.ndarray:
        """The boundary point nearest to each of (N, 2|3) points, (N, 3) on z = 0."""
        _, _, c, _ = self._closest(points)
        return np.column_stack([c, np.zeros(len(c))])

    def as_dict(self) -> dict:
        """The polygon as JSON: mode, vertices (k, 2) m, area (m²), the soles' corners."""
        return {
            "mode": self.mode,
            "vertices": self.vertices.tolist(),
            "area": self.area,
            "soles": {k: np.asarray(v).tolist() for k, v in self.soles.items()},
        }

    to_dict = as_dict  # the earlier name


def stance_sole_corners(biped) -> np.ndarray:
    """World corners (4, 3) of the stance sole's footprint (foot flat under O)."""
    return biped.table.sole.corners()


def swing_sole_corners(biped, q: Any = None, swing_sole: Any = None, tol: float = 0.01) -> np.ndarray:
    """World corners (4, 3) of the swing sole: from ``swing_sole = (x, y, yaw)`` (the ground
    point under the swing ankle [m] and the foot's heading [rad]) if given, else from the
    configuration ``q`` (then every corner must be within ``tol`` [m] of the ground)."""
    sole = biped.table.sole
    if swing_sole is not None:
        s = as_array(swing_sole, "swing_sole")
        if s.shape != (3,) or not np.all(np.isfinite(s)):
            raise InvalidInputError("swing_sole must be (x, y, yaw): 3 finite numbers [m, m, rad]",
                                    swing_sole=np.asarray(swing_sole).tolist())
        c, sn = np.cos(s[2]), np.sin(s[2])
        Rz = np.array([[c, -sn, 0.0], [sn, c, 0.0], [0.0, 0.0, 1.0]])
        return sole.corners() @ Rz.T + np.array([s[0], s[1], 0.0])
    if q is None:
        raise InvalidInputError("double support needs the configuration q or the swing sole "
                                "placement swing_sole = (x, y, yaw)")
    X = biped.link_placements(q)["swing_sole"]
    corners = (sole.corners() - sole.center) @ X.rotation.T + X.translation
    h = float(np.max(np.abs(corners[:, 2])))
    if h > tol:
        raise InvalidInputError(
            f"the swing sole is {h:.3f} m off the ground in this configuration; double support "
            "needs both soles on the ground (or give the swing sole's place explicitly)",
            height=h, tolerance=tol)
    return corners


def support_polygon(biped, q: Any = None, mode: str = "single", swing_sole: Any = None,
                    tol: float = 0.01) -> SupportPolygon:
    """The support polygon of ``biped``: ``mode="single"`` (stance sole) or ``"double"``
    (convex hull of both soles; swing sole from ``swing_sole`` or from ``q``)."""
    stance = stance_sole_corners(biped)
    if mode == "single":
        return SupportPolygon(convex_polygon(stance), "single", {"stance_sole": stance})
    if mode == "double":
        swing = swing_sole_corners(biped, q, swing_sole, tol)
        return SupportPolygon(convex_polygon(np.vstack([stance, swing])), "double",
                              {"stance_sole": stance, "swing_sole": swing})
    raise InvalidInputError('the support mode must be "single" or "double"', mode=str(mode))


@dataclass(frozen=True)
class Assessment:
    """A ZMP (or a batch) judged against a support polygon; see the module docstring.

    Arrays are (N,)/(N, 3) for a batch, scalars/(3,) for one point: ``inside``, ``margin`` [m],
    ``cop`` [m] (= ZMP inside, nearest edge point outside), ``izmp`` (not inside),
    ``distance_outside`` ``d`` [m], ``unbalanced_moment`` ``R_n·d`` [N m],
    ``unbalanced_moment_vector`` ``((ZMP − CoP) × R)_h`` [N m], ``edge`` index of the nearest
    edge (``vertices[edge] → vertices[edge+1]``).
    """

    inside: Any
    margin: Any
    cop: Any
    izmp: Any
    distance_outside: Any
    unbalanced_moment: Any
    unbalanced_moment_vector: Any
    edge: Any


def assess(polygon: SupportPolygon, zmp: Any, force: Any) -> Assessment:
    """Judge ZMP(s) ``zmp`` ((3,) or (N, 3), on z = 0) with ground force(s) ``force`` against
    ``polygon``. Vectorised."""
    z = np.asarray(zmp, dtype=float)
    f = np.asarray(force, dtype=float)
    single = z.ndim == 1
    z2, f2 = np.atleast_2d(z), np.atleast_2d(f)
    inside, d, c, k = polygon._closest(z2)
    cop = np.where(inside[:, None], z2, np.column_stack([c, np.zeros(len(c))]))
    out = np.where(inside, 0.0, d)
    Rn = f2[:, 2]
    um = Rn * out
    umv = np.cross(z2 - cop, f2)
    umv[:, 2] = 0.0
    margin = np.where(inside, d, -d)
    if single:
        return Assessment(bool(inside[0]), float(margin[0]), cop[0], bool(not inside[0]),
                          float(out[0]), float(um[0]), umv[0], int(k[0]))
    return Assessment(inside, margin, cop, ~inside, out, um, umv, k)


@dataclass(frozen=True)
class StaticBalance:
    """Static equilibrium of a frozen posture: ``com`` (3,), its vertical ``projection`` (3,) on
    the ground, ``inside``, ``margin`` [m] (signed distance to the polygon's edge), ``support``."""

    com: np.ndarray
    projection: np.ndarray
    inside: bool
    margin: float
    support: SupportPolygon

    def as_dict(self) -> dict:
        """The static balance as JSON: CoM (3,), its ground projection, inside, margin (m) and the
        support polygon."""
        return {"com": self.com.tolist(), "projection": self.projection.tolist(),
                "inside": self.inside, "margin": self.margin, "support": self.support.as_dict()}

    to_dict = as_dict  # the earlier name


def static_equilibrium(biped, q: Any, mode: str = "single", swing_sole: Any = None) -> StaticBalance:
    """Is the posture ``q`` statically balanced? The CoM's vertical projection must lie in the
    support polygon (seed 000, end of 27.1.2). Equals the ZMP test at zero velocity and
    acceleration."""
    com = biped.com(q)
    poly = support_polygon(biped, q, mode, swing_sole)
    proj = np.array([com[0], com[1], 0.0])
    margin = float(poly.signed_distance(proj)[0])
    return StaticBalance(com, proj, margin >= 0.0, margin, poly)
