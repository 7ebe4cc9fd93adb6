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

This module computes it from the link kinematics only (pinocchio's forward kinematics for
``R_i, p_i, ω_i, ε_i`` and the link-frame accelerations; masses, mass centres and moments of
inertia straight from the seed table, not from the pinocchio model), so that it is an
independent check of :meth:`Biped.ground_wrench` (pinocchio's RNEA through joint q1). The two
agree to ~1e-12 relative (``tests/test_models_link_sum.py``, hypothesis on random states).
It is a reference implementation (a Python loop over the links), not the fast path.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
import pinocchio as pin

from screwzmp.errors import GroundPullsError, ZmpUndefinedError
from screwzmp.models.external import ExternalWrench, total_external

__all__ = ["link_terms", "gravito_inertial_wrench", "zmp_by_link_sum"]


def link_terms(biped, q: Any, v: Any = None, a: Any = None) -> dict[str, np.ndarray]:
    """Per-link D'Alembert terms of seed eq. 27.2 at one state (seed link order, world frame).

    Returns ``{"OC": (n, 3) mass centres [m], "F": (n, 3) inertial forces [N], "G": (n, 3)
    gravity forces [N], "M": (n, 3) inertial moments about C_i [N m], "omega", "epsilon": (n, 3)
    angular velocity/acceleration [rad/s, rad/s²], "a_C": (n, 3) mass-centre accelerations}``.
    """
    q, v, a = biped._state(q, v, a)
    m, d = biped.model, biped.data
    pin.forwardKinematics(m, d, biped.to_pin(q), biped.to_pin(v), biped.to_pin(a))
    g = biped.gravity
    n = biped.n
    OC, F, G, M = (np.zeros((n, 3)) for _ in range(4))
    om, eps, aC = (np.zeros((n, 3)) for _ in range(3))
    for k, lk in enumerate(biped.table.links):
        jid = int(biped._jid[k])
        X = d.oMi[jid]
        R, p = X.rotation, X.translation
        c = -lk.r_own  # mass centre in the link frame (origin at the own joint)
        vl, al = d.v[jid], d.a[jid]  # spatial velocity/acceleration, link frame, at its origin
        w = vl.angular
        # classical acceleration of the point c: a_lin + α × c + ω × (v_lin + ω × c)
        ac_local = al.linear + np.cross(al.angular, c) + np.cross(w, vl.linear + np.cross(w, c))
        OC[k] = p + R @ c
        om[k] = R @ w
        eps[k] = R @ al.angular
        aC[k] = R @ ac_local
        I = R @ np.diag(lk.J) @ R.T
        F[k] = -lk.mass * aC[k]
        G[k] = lk.mass * g
        M[k] = -(I @ eps[k] + np.cross(om[k], I @ om[k]))
    return {"OC": OC, "F": F, "G": G, "M": M, "omega": om, "epsilon": eps, "a_C": aC}


def gravito_inertial_wrench(biped, q: Any, v: Any = None, a: Any = None,
                            external: Sequence[ExternalWrench] | None = None
                            ) -> tuple[np.ndarray, np.ndarray]:
    """The seed's sums ``(Σ (F_i + G_i) + f_ext, Σ OC_i × (F_i + G_i) + M_i + m_ext,O)``.

    World frame, moment about O. The ground wrench is minus this (eq. 27.2).
    """
    t = link_terms(biped, q, v, a)
    FG = t["F"] + t["G"]
    ef, em = total_external(external)
    force = FG.sum(axis=0) + ef
    moment = (np.cross(t["OC"], FG) + t["M"]).sum(axis=0) + em
    return force, moment


def zmp_by_link_sum(biped, q: Any, v: Any = None, a: Any = None,
                    external: Sequence[ExternalWrench] | None = None) -> np.ndarray:
    """The ZMP on the ground z = 0 by seed eq. 27.7 from the sum over links, (3,) world [m]."""
    force, S = gravito_inertial_wrench(biped, q, v, a, external)
    Rz = -force[2]
    if abs(Rz) <= 1e-12 * max(1.0, np.linalg.norm(force)):
        raise ZmpUndefinedError("the vertical ground reaction is zero: the ZMP does not exist",
                                normal_force=float(Rz))
    if Rz < 0:
        raise GroundPullsError("the ground would have to pull the mechanism down (R_z < 0)",
                               normal_force=float(Rz))
    return np.array([S[1] / Rz, -S[0] / Rz, 0.0])
