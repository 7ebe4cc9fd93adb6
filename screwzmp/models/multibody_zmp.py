"""The ZMP of a mechanism in motion (seed 000, eqs. 27.2-27.7), judged against its support.

The ground wrench ``W = (f; m_O)`` on the mechanism is what the ground must supply so that the
motion ``(q, q̇, q̈)`` happens: minus the gravito-inertial wrench of eq. 27.2, minus external
wrenches. It comes from pinocchio's RNEA (:meth:`Biped.ground_wrench`); the seed's sum over links
(:mod:`screwzmp.models.link_sum`) is the independent check. The ZMP is then found by the
geometric core (seed 001): :func:`screwzmp.zmp.construct_zmp` (the four steps, kept in
``ZmpResult.construction``) and :func:`screwzmp.zmp.explicit_zmp` (eq. 15) — on a horizontal
ground through O both reduce to eq. 27.7, ``x = −m_Oy / f_z``, ``y = m_Ox / f_z``.

In double support the total ground wrench is the same (it does not depend on how it is shared
between the feet), so this is the global ZMP the seed requires inside the convex hull of both
soles. The support analysis (margin, CoP, IZMP, unbalanced moment) is
:func:`screwzmp.models.support.assess`; it needs the ground z = 0 where the soles lie.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from screwzmp.geometry import Plane, Wrench
from screwzmp.models.external import ExternalWrench
from screwzmp.models.support import Assessment, SupportPolygon, assess, support_polygon
from screwzmp.zmp import ZmpConstruction, construct_zmp, explicit_zmp, explicit_zmp_many

__all__ = ["ZmpBatch", "ZmpResult", "multibody_zmp", "multibody_zmp_many"]


def _is_floor(ground: Plane) -> bool:
    g = ground.in_world()
    return bool(np.allclose(g.normal, [0.0, 0.0, 1.0], atol=1e-12) and abs(g.point[2]) <= 1e-12)


def _polygon(biped, q, support, swing_sole) -> SupportPolygon:
    if isinstance(support, SupportPolygon):
        return support
    return support_polygon(biped, q, mode=support, swing_sole=swing_sole)


@dataclass(frozen=True)
class ZmpResult:
    """The ZMP of one state and its support analysis.

    ``zmp`` (3,) world [m]; ``ground_wrench`` (:class:`Wrench`, world, about O); ``normal_force``
    ``R_n`` [N]; ``torques`` ``P`` (n,) of eq. 27.27 [N m] (``torques[0:2]`` the unpowered
    foot-edge moments); ``com`` (3,); ``construction`` (seed 001's steps); ``support``
    (:class:`SupportPolygon` or None on a ground other than z = 0) and, with it, ``inside``,
    ``margin`` [m], ``cop`` (3,), ``izmp``, ``unbalanced_moment`` ``R_n·d`` [N m],
    ``unbalanced_moment_vector`` (3,), ``edge``.
    """

    zmp: np.ndarray
    ground_wrench: Wrench
    normal_force: float
    torques: np.ndarray
    com: np.ndarray
    construction: ZmpConstruction
    support: SupportPolygon | None
    assessment: Assessment | None

    def __getattr__(self, name: str):  # inside, margin, cop, ... from the assessment
        if name in Assessment.__dataclass_fields__:
            a = object.__getattribute__(self, "assessment")
            return None if a is None else getattr(a, name)
        raise AttributeError(name)

    def as_dict(self) -> dict:
        """The result as JSON: the ZMP (3,), the ground wrench, the support polygon and the
        assessment (inside, margin, unbalanced moment, nearest edge), the joint torques."""
        a = self.assessment
        return {
            "zmp": self.zmp.tolist(),
            "ground_wrench": {"force": self.ground_wrench.force.tolist(),
                              "moment": self.ground_wrench.moment.tolist(),
                              "about": [0.0, 0.0, 0.0]},
            "normal_force": self.normal_force,
            "cop": None if a is None else np.asarray(a.cop).tolist(),
            "support": None if self.support is None else self.support.as_dict(),
            "inside": None if a is None else a.inside,
            "izmp": None if a is None else a.izmp,
            "margin": None if a is None else a.margin,
            "distance_outside": None if a is None else a.distance_outside,
            "unbalanced_moment": None if a is None else a.unbalanced_moment,
            "unbalanced_moment_vector": None if a is None else np.asarray(a.unbalanced_moment_vector).tolist(),
            "nearest_edge": None if a is None else [
                self.support.vertices[a.edge].tolist(),
                self.support.vertices[(a.edge + 1) % len(self.support.vertices)].tolist()],
            "torques": self.torques.tolist(),
            "unpowered_torques": self.torques[:2].tolist(),
            "com": self.com.tolist(),
            "construction": {k: (np.asarray(v).tolist() if isinstance(v, np.ndarray) else v)
                             for k, v in self.construction.as_dict().items()
                             if k in ("P", "l", "l_norm", "pitch", "theta", "m_bar_n",
                                      "axis_point", "axis_direction")},
        }

    to_dict = as_dict  # the earlier name


def multibody_zmp(biped, q: Any, v: Any = None, a: Any = None, ground: Plane | None = None,
                  external: Sequence[ExternalWrench] | None = None,
                  support: str | SupportPolygon = "single", swing_sole: Any = None) -> ZmpResult:
    """The ZMP of ``biped`` in the state ``(q, v, a)`` (seed order, (n,) each) on ``ground``
    (default the floor z = 0), with optional external wrenches, judged against ``support``.

    Raises :class:`~screwzmp.errors.GroundPullsError` when the motion needs the ground to pull
    (f·n < 0) and :class:`~screwzmp.errors.ZmpUndefinedError` when f·n = 0 (seed 001, Remark 1).
    """
    g = Plane.horizontal() if ground is None else ground
    w = biped.ground_wrench(q, v, a, external=external)
    con = construct_zmp(w, g)
    z = explicit_zmp(w, g)
    P = biped.inverse_dynamics(q, v, a, external=external)
    com = biped.com(q)
    poly = asmt = None
    if _is_floor(g):
        poly = _polygon(biped, q, support, swing_sole)
        asmt = assess(poly, z, w.force)
    fn = float(w.force @ g.in_world().normal)
    return ZmpResult(z, w, fn, P, com, con, poly, asmt)


@dataclass(frozen=True)
class ZmpBatch:
    """ZMPs along a trajectory: ``zmp`` (N, 3) (NaN where it does not exist), ``forces``,
    ``moments`` (N, 3) ground wrench about O, ``normal_force`` (N,), ``valid`` (N,) bool, and
    against ``support``: ``inside``, ``margin``, ``cop``, ``unbalanced_moment`` (N,)/(N, 3)."""

    zmp: np.ndarray
    forces: np.ndarray
    moments: np.ndarray
    normal_force: np.ndarray
    valid: np.ndarray
    support: SupportPolygon | None
    assessment: Assessment | None

    def __getattr__(self, name: str):
        if name in Assessment.__dataclass_fields__:
            a = object.__getattribute__(self, "assessment")
            return None if a is None else getattr(a, name)
        raise AttributeError(name)


def multibody_zmp_many(biped, q: Any, v: Any = None, a: Any = None, ground: Plane | None = None,
                       external: Any = None, support: str | SupportPolygon = "single",
                       invalid: str = "nan", swing_sole: Any = None) -> ZmpBatch:
    """Batch ZMP along a trajectory: ``q, v, a`` (N, n) → :class:`ZmpBatch`.

    One ``pin.rnea`` per sample, the rest vectorised (:meth:`Biped.ground_wrench_many`,
    :func:`screwzmp.zmp.zmp_many`, :func:`assess`). Samples without a ZMP (the ground would pull,
    or f·n = 0) are NaN with ``valid = False`` (``invalid="raise"`` raises instead). ``support``:
    ``"single"``, ``"double"`` with the swing sole placed explicitly (``swing_sole = (x, y,
    yaw)``, the same for every sample), or a :class:`SupportPolygon` fixed over the batch.
    """
    if isinstance(support, str) and support == "double":
        if swing_sole is None:
            from screwzmp.errors import InvalidInputError

            raise InvalidInputError("along a trajectory, double support needs the swing sole's place: "
                                    "support.swing_sole = (x, y, yaw)")
        support = support_polygon(biped, None, "double", swing_sole=swing_sole)
    g = Plane.horizontal() if ground is None else ground
    F, M = biped.ground_wrench_many(q, v, a, external=external)
    Z = explicit_zmp_many(F, M, ground=g, invalid=invalid)
    fn = F @ g.in_world().normal
    valid = np.all(np.isfinite(Z), axis=1)
    poly = asmt = None
    if _is_floor(g):
        if isinstance(support, SupportPolygon):
            poly = support
        elif support == "single":
            poly = support_polygon(biped, None, "single")
        else:
            from screwzmp.errors import InvalidInputError

            raise InvalidInputError('along a trajectory, support must be "single" or a '
                                    "SupportPolygon built once", support=str(support))
        Zs = np.where(valid[:, None], Z, 0.0)
        asmt = assess(poly, Zs, F)
        if not valid.all():
            nan = np.nan
            asmt = Assessment(
                np.where(valid, asmt.inside, False), np.where(valid, asmt.margin, nan),
                np.where(valid[:, None], asmt.cop, nan), np.where(valid, asmt.izmp, False),
                np.where(valid, asmt.distance_outside, nan), np.where(valid, asmt.unbalanced_moment, nan),
                np.where(valid[:, None], asmt.unbalanced_moment_vector, nan), asmt.edge)
    return ZmpBatch(Z, F, M, fn, valid, poly, asmt)
