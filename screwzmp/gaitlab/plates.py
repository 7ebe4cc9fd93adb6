"""Force platforms → ground reaction wrenches, centres of pressure, free moments and the ZMP of
the whole body, in the lab frame (seed 001 eq. 15; seed 002 (A), (B) and its double support).

**The plate's wrench at its surface.** A plate measures the force ``F`` and the moment ``M_O``
the subject exerts on it, about its transducer origin ``O`` and in plate axes. With ``origin``
the vector from ``O`` to the surface centre ``S`` (plate axes, see :mod:`screwzmp.gaitlab.c3d`),
the moment about ``S`` is

    M_S = M_O + (O − S) × F = M_O + F × origin.

**Into the lab.** The surface frame Ψ_S has the pose ``(R, s)`` (``R`` = plate axes in the lab,
``s`` = the surface centre). The dual adjoint (seed 001 §III; pinocchio's ``SE3.act`` on a
``Force``) gives the wrench in lab axes about the lab origin: ``f = R F``, ``m = R M_S + s × R F``.
The **ground reaction on the foot** is minus that (Newton's third law):

    W_g = (m_g; f_g) = −(R M_S + s × R F;  R F).

(``(F, M)`` as recorded times the plate's ``reaction_sign``: some labs record the reaction
directly, see :mod:`screwzmp.gaitlab.c3d`.)

**CoP of one plate** = the ZMP of W_g on the plate's surface plane (seed 001 eq. 15 through
:func:`screwzmp.zmp.zmp_many`): ``p = s + (n × m_s)/(f·n)`` with ``n`` the surface normal (up).
Only samples whose normal force ``f·n`` exceeds ``min_fz`` (default 50 N) have a CoP; the
others are NaN — a plate nobody stands on measures noise.

**Free moment** = the moment of W_g about the CoP, along the normal: ``T_n = n · (m_g − p × f_g)``
(N·m, positive counter-clockwise seen from above). Its components in the surface vanish by the
definition of the CoP, so W_g is exactly "a force through p plus a moment T_n about n".

**ZMP of the whole body** (seed 002 (A), (B)): the contacts are the loaded plates, each a force
``f_j`` and a moment ``τ_j`` about its surface centre ``p_j``; the ZMP on the (common) surface
plane at height ``p_z``. In double support both plates count; with one foot loaded it is that
foot's CoP. :func:`whole_body_zmp` also computes it by the second route — summing the wrenches
about the lab origin and applying eq. 15 — and the tests check both agree, and agree with seed
002's double-support formula ``p = (p_R f_Rz + p_L f_Lz)/(f_Rz + f_Lz)`` from the two CoPs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from screwzmp.errors import InvalidInputError
from screwzmp.gaitlab.c3d import C3dTrial, ForcePlatform
from screwzmp.geometry import Plane
from screwzmp.zmp import explicit_zmp_many, zmp_from_contacts_many

__all__ = [
    "DEFAULT_MIN_FZ",
    "PlateReaction",
    "WholeBodyZmp",
    "plate_reaction",
    "plate_surface_wrench",
    "whole_body_zmp",
]

#: Default load threshold (N): below this normal force a plate has no CoP.
DEFAULT_MIN_FZ = 50.0


def plate_surface_wrench(plate: ForcePlatform) -> tuple[np.ndarray, np.ndarray]:
    """The subject's wrench on the plate about the surface centre, plate axes: ``(F, M_S)``,
    each (N, 3), N and N·m. ``M_S = M_O + F × origin`` (module doc)."""
    F = plate.forces
    return F, plate.moments + np.cross(F, plate.origin)


@dataclass(frozen=True)
class PlateReaction:
    """The ground reaction of one plate on the foot, lab frame, per analog sample.

    ``force`` (N, 3) N; ``moment`` (N, 3) N·m about the lab origin; ``moment_centre`` (N, 3)
    N·m about the plate's surface centre; ``normal_force`` (N,) = f·n; ``loaded`` (N,) bool
    (f·n > min_fz); ``cop`` (N, 3) m (NaN where not loaded); ``free_moment`` (N,) N·m (NaN
    where not loaded); ``plane`` the surface plane (normal up).
    """

    plate: ForcePlatform
    force: np.ndarray
    moment: np.ndarray
    moment_centre: np.ndarray
    normal_force: np.ndarray
    loaded: np.ndarray
    cop: np.ndarray
    free_moment: np.ndarray
    plane: Plane


def plate_reaction(plate: ForcePlatform, min_fz: float = DEFAULT_MIN_FZ) -> PlateReaction:
    """Ground reaction wrench, CoP and free moment of one plate (module doc), lab frame."""
    if not (np.isfinite(min_fz) and min_fz >= 0):
        raise InvalidInputError("the load threshold min_fz must be a number ≥ 0 (newtons)",
                                min_fz=min_fz)
    F, MS = plate_surface_wrench(plate)
    R, s = plate.rotation, plate.centre
    sg = plate.reaction_sign
    f = sg * (F @ R.T)               # ground reaction force on the foot, lab axes
    m_s = sg * (MS @ R.T)            # its moment about the surface centre s, lab axes
    m = m_s + np.cross(s, f)         # dual adjoint: moment about the lab origin
    n = plate.normal
    plane = Plane(point=s, normal=n)
    fn = f @ n
    loaded = fn > min_fz
    cop = np.full_like(f, np.nan)
    if loaded.any():
        cop[loaded] = explicit_zmp_many(f[loaded], m[loaded], ground=plane, invalid="nan")  # eq. 15
    m_cop = m - np.cross(cop, f)
    free = np.where(loaded, m_cop @ n, np.nan)
    return PlateReaction(plate, f, m, m_s, fn, loaded, cop, free, plane)


@dataclass(frozen=True)
class WholeBodyZmp:
    """The ZMP of the whole body, lab frame: ``zmp`` (N, 3) m, NaN where no plate is loaded;
    ``zmp_summed`` the same by the second route (sum of wrenches + eq. 15); ``loaded`` (N, P)
    bool; ``double_support`` (N,) bool (two or more plates loaded); ``plane`` the ground."""

    zmp: np.ndarray
    zmp_summed: np.ndarray
    loaded: np.ndarray
    double_support: np.ndarray
    plane: Plane


def _common_plane(reactions: list[PlateReaction], tol: float = 1e-3) -> Plane:
    p0 = reactions[0].plane
    for r in reactions[1:]:
        if (np.linalg.norm(np.cross(r.plane.normal, p0.normal)) > 1e-3
                or abs(float(p0.signed_distance(r.plane.point))) > tol):
            raise InvalidInputError(
                "the force plates' surfaces are not in one plane, so one ground plane for the "
                "whole-body ZMP is not defined; pass ground=Plane(...)",
                plates=[int(x.plate.index) + 1 for x in reactions])
    return p0


def whole_body_zmp(reactions: list[PlateReaction], ground: Plane | None = None) -> WholeBodyZmp:
    """Seed 002 (A), (B) on the loaded plates, per sample; NaN where none is loaded.

    ``ground`` defaults to the plates' common surface plane (they must be coplanar within
    1 mm). Seed 002 works with a horizontal ground; a tilted ``ground`` uses the second route.
    """
    if not reactions:
        raise InvalidInputError("the whole-body ZMP needs at least one force plate")
    plane = _common_plane(reactions) if ground is None else ground.in_world()
    loaded = np.stack([r.loaded for r in reactions], axis=1)  # (N, P)
    any_loaded = loaded.any(axis=1)
    mask = loaded[..., None]
    f = np.where(mask, np.stack([r.force for r in reactions], axis=1), 0.0)          # (N, P, 3)
    tau = np.where(mask, np.stack([r.moment_centre for r in reactions], axis=1), 0.0)
    pts = np.broadcast_to(np.stack([r.plate.centre for r in reactions]), f.shape)
    N = f.shape[0]
    zmp = np.full((N, 3), np.nan)
    summed = np.full((N, 3), np.nan)
    idx = np.flatnonzero(any_loaded)
    if idx.size:
        horizontal = np.allclose(plane.normal, [0.0, 0.0, 1.0], atol=1e-9)
        if horizontal:
            zmp[idx] = zmp_from_contacts_many(pts[idx], f[idx], tau[idx],
                                              height=float(plane.point[2]))
        ftot = f[idx].sum(axis=1)
        mtot = (tau[idx] + np.cross(pts[idx], f[idx])).sum(axis=1)  # about the lab origin
        summed[idx] = explicit_zmp_many(ftot, mtot, ground=plane, invalid="nan")
        if not horizontal:
            zmp[idx] = summed[idx]
    return WholeBodyZmp(zmp, summed, loaded, loaded.sum(axis=1) >= 2, plane)


def trial_reactions(trial: C3dTrial, min_fz: float = DEFAULT_MIN_FZ) -> list[PlateReaction]:
    """:func:`plate_reaction` of every plate of ``trial``."""
    return [plate_reaction(p, min_fz) for p in trial.platforms]


__all__.append("trial_reactions")
