"""The seed's own route to the ground wrench and the ZMP: D'Alembert's sum over the links.

Seed 000, eqs. 27.2-27.7. Every link ``i`` carries, at its mass centre ``C_i``,

* the gravity force ``G_i = m_i g``,
* the inertial force ``F_i = −m_i a_{C_i}``,
* the moment of the inertial forces about ``C_i``: ``M_i = −(I_i ε_i + ω_i × I_i ω_i)``,

with ``I_i = R_i diag(J_x, J_y, J_z) R_iᵀ`` (the table's principal moments, world axes). The
dynamic equilibrium with the ground reaction ``R`` and its moment ``M_O`` about O (eq. 27.2):

    R + Σ (F_i + G_i) + f_ext = 0,
    M_O + Σ (OC_i × (F_i + G_i) + M_i) + m_ext,O = 0.

On a horizontal ground through O the ZMP follows from eq. 27.7,
``(R × OZMP)_h = (Σ OC_i × (F_i + G_i) + Σ M_i)_h`` with ``OZMP_z = 0``:

    x_ZMP = S_y / R_z,   y_ZMP = −S_x / R_z,   S = Σ OC_i × (F_i + G_i) + Σ M_i + m_ext,O.

Independence: this module uses **nothing of pinocchio**. The link kinematics come from the seed
table alone (:func:`link_kinematics`, a numpy recursion from the support outwards, the
"series of + joints" of MS), the masses and moments from the table too. So it is an independent
check of :meth:`Biped.ground_wrench` (pinocchio's RNEA through joint q1, on the model read from
the generated URDF): the two agree to ~1e-15 relative (``tests/test_models_link_sum.py``,
hypothesis on random states of both models). Every function has a batch form: ``q, v, a`` of
shape (N, n) give (N, …) arrays, vectorised over the samples (a loop over the n links only).
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from screwzmp.errors import GroundPullsError, ZmpUndefinedError
from screwzmp.geometry.frames import axis_rotation
from screwzmp.models.external import ExternalWrench, total_external
from screwzmp.models.tables import R0

__all__ = ["gravito_inertial_wrench", "link_kinematics", "link_terms", "zmp_by_link_sum"]


def link_kinematics(biped, q: Any, v: Any = None, a: Any = None) -> dict[str, np.ndarray]:
    """World kinematics of every link from the seed table alone (no pinocchio), batch.

    ``q, v, a``: (n,) or (N, n), seed order. Recursion from the support (joint 1 at O; link frames
    = ``R0`` at q = 0; joint ``j`` turns link ``j`` about its table axis ``e~_j``):

        R_j = R_p exp(q_j [e~_j]×),           p_j = p_p + R_p (r~_{p,j} − r~_{p,p}),
        ω_j = ω_p + u_j q̇_j,                  ε_j = ε_p + u_j q̈_j + ω_p × u_j q̇_j,   u_j = R_j e~_j,
        a_j = a_p + ε_p × d + ω_p × (ω_p × d),  d = p_j − p_p,
        C_j = p_j − R_j r~_{j,j},  a_C = a_j + ε_j × (C_j − p_j) + ω_j × (ω_j × (C_j − p_j)).

    Returns arrays (N, n, ...) (or without the N axis for a single state): ``R`` (3, 3) link
    rotations, ``p`` joint positions, ``C`` mass centres, ``omega``, ``epsilon``, ``a_C``.
    """
    q, v, a = biped._state(q, v, a, batch=True)
    single = q.ndim == 1
    q, v, a = np.atleast_2d(q), np.atleast_2d(v), np.atleast_2d(a)
    N, n = q.shape
    t = biped.table
    R = np.empty((N, n, 3, 3))
    p = np.empty((N, n, 3))
    w = np.empty((N, n, 3))
    e = np.empty((N, n, 3))
    aj = np.empty((N, n, 3))  # acceleration of the joint point (origin of the link frame)
    C = np.empty((N, n, 3))
    aC = np.empty((N, n, 3))
    zero = np.zeros((N, 3))
    for lk in t.links:  # parents are numbered before their children
        j = lk.id - 1
        par = int(t.parent[j]) - 1
        if par < 0:
            Rp, pp, wp, ep, ap = np.broadcast_to(R0, (N, 3, 3)), zero, zero, zero, zero
            d = np.zeros((N, 3))
        else:
            pl = t.link(par + 1)
            Rp, pp, wp, ep, ap = R[:, par], p[:, par], w[:, par], e[:, par], aj[:, par]
            d = Rp @ (pl.r[lk.id] - pl.r_own)
        R[:, j] = Rp @ axis_rotation(lk.axis, q[:, j])
        p[:, j] = pp + d
        u = R[:, j] @ lk.axis
        w[:, j] = wp + u * v[:, j, None]
        e[:, j] = ep + u * a[:, j, None] + np.cross(wp, u * v[:, j, None])
        aj[:, j] = ap + np.cross(ep, d) + np.cross(wp, np.cross(wp, d))
        c = -(R[:, j] @ lk.r_own)  # from the joint to the mass centre, world
        C[:, j] = p[:, j] + c
        aC[:, j] = aj[:, j] + np.cross(e[:, j], c) + np.cross(w[:, j], np.cross(w[:, j], c))
    out = {"R": R, "p": p, "C": C, "omega": w, "epsilon": e, "a_C": aC}
    return {k: x[0] for k, x in out.items()} if single else out


def link_terms(biped, q: Any, v: Any = None, a: Any = None) -> dict[str, np.ndarray]:
    """Per-link D'Alembert terms of seed eq. 27.2 (seed link order, world frame), batch.

    Returns ``{"OC": mass centres [m], "F": inertial forces [N], "G": gravity forces [N],
    "M": inertial moments about C_i [N m], "omega", "epsilon", "a_C"}``, each (n, 3) for one
    state or (N, n, 3) for a batch.
    """
    k = link_kinematics(biped, q, v, a)
    t = biped.table
    m = np.array([lk.mass for lk in t.links])
    J = np.array([lk.J for lk in t.links])  # (n, 3) principal moments, link frames
    R, om, eps = k["R"], k["omega"], k["epsilon"]
    # I ω in the world = R diag(J) Rᵀ ω, without forming I
    Iom = np.einsum("...ij,...j->...i", R, J * np.einsum("...ji,...j->...i", R, om))
    Ieps = np.einsum("...ij,...j->...i", R, J * np.einsum("...ji,...j->...i", R, eps))
    F = -m[:, None] * k["a_C"]
    G = np.broadcast_to(m[:, None] * biped.gravity, F.shape).copy()
    M = -(Ieps + np.cross(om, Iom))
    return {"OC": k["C"], "F": F, "G": G, "M": M, "omega": om, "epsilon": eps, "a_C": k["a_C"]}


def gravito_inertial_wrench(biped, q: Any, v: Any = None, a: Any = None,
                            external: Sequence[ExternalWrench] | None = None
                            ) -> tuple[np.ndarray, np.ndarray]:
    """The seed's sums ``(Σ (F_i + G_i) + f_ext, Σ OC_i × (F_i + G_i) + M_i + m_ext,O)``.

    World frame, moment about O; (3,), (3,) for one state, (N, 3), (N, 3) for a batch (the
    external wrenches constant). The ground wrench is minus this (eq. 27.2).
    """
    t = link_terms(biped, q, v, a)
    FG = t["F"] + t["G"]
    ef, em = total_external(external)
    force = FG.sum(axis=-2) + ef
    moment = (np.cross(t["OC"], FG) + t["M"]).sum(axis=-2) + em
    return force, moment


def zmp_by_link_sum(biped, q: Any, v: Any = None, a: Any = None,
                    external: Sequence[ExternalWrench] | None = None) -> np.ndarray:
    """The ZMP on the ground z = 0 by seed eq. 27.7 from the sum over links: (3,) or (N, 3).

    Raises :class:`ZmpUndefinedError` if ``R_z = 0`` and :class:`GroundPullsError` if ``R_z < 0``
    (for a batch: if any sample does)."""
    force, S = gravito_inertial_wrench(biped, q, v, a, external)
    f2, S2 = np.atleast_2d(force), np.atleast_2d(S)
    Rz = -f2[:, 2]
    tiny = np.abs(Rz) <= 1e-12 * np.maximum(1.0, np.linalg.norm(f2, axis=1))
    if np.any(tiny):
        raise ZmpUndefinedError("the vertical ground reaction is zero: the ZMP does not exist",
                                sample=int(np.argmax(tiny)))
    if np.any(Rz < 0):
        raise GroundPullsError("the ground would have to pull the mechanism down (R_z < 0)",
                               sample=int(np.argmax(Rz < 0)))
    z = np.column_stack([S2[:, 1] / Rz, -S2[:, 0] / Rz, np.zeros(len(Rz))])
    return z[0] if np.ndim(force) == 1 else z
