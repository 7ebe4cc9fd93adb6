"""Postures of the seed bipeds: a sagittal step with both soles flat (closed-form leg IK).

Seed 000's mechanisms are rooted at the stance foot; a double-support posture must close the
chain: the swing sole flat on the ground where the step puts it. :func:`step_posture` solves the
two legs as planar two-link chains in the sagittal plane (shank and thigh lengths from the
table), keeping the pelvis upright and both feet flat:

* stance leg (q3, q4, q5 in the 14-link model; q4, q5, q6 in the 20-link): ankle at
  ``(0, 0.1002)`` (x, z), hip at ``(p, H − drop)`` with ``p = shift · step``;
* swing leg (q6, q7, q8; q11, q12, q13): from the swing hip down to its ankle at
  ``(step, 0.1002 + clearance)``;
* knees in front of the hip–ankle lines (knee flexion ``≥ 0`` with the sign conventions of
  :mod:`screwzmp.models.biped`), pelvis upright (``q_ankle + q_knee + q_hip = 0`` on the stance
  side), swing foot flat (``q_hip + q_knee + q_ankle = 0`` on the swing side).

Other joints keep the values of ``base`` (e.g. the trunk angles). The pelvis is lowered when a
leg would have to stretch beyond ``reach`` of its length.

:func:`planted_accelerations` then makes joint accelerations consistent with double support
(the swing sole does not accelerate: ``J q̈ + J̇ q̇ = 0``), by adjusting the free leg joints.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from screwzmp.errors import InfeasibleError, InvalidInputError

__all__ = ["LEG_ROLES", "PLANTED_FREE", "leg_lengths", "planted_accelerations", "step_posture"]

#: roles of the sagittal leg joints (ankle, knee, hip) of each model
LEG_ROLES = {
    "vukobratovic14": (("stance_ankle", "stance_knee", "stance_hip"),
                       ("swing_hip", "swing_knee", "swing_ankle")),
    "vukobratovic20": (("stance_ankle_sagittal", "stance_knee", "stance_hip_sagittal"),
                       ("swing_hip_sagittal", "swing_knee", "swing_ankle_sagittal")),
}


#: joints whose accelerations :func:`planted_accelerations` adjusts by default: every leg joint
#: but the stance ankle (the 14-link legs are sagittal only, so out-of-plane motions of the
#: swing foot cannot be cancelled there)
PLANTED_FREE = {
    "vukobratovic14": ("stance_knee", "stance_hip", "swing_hip", "swing_knee", "swing_ankle"),
    "vukobratovic20": ("stance_knee", "stance_hip_sagittal", "stance_hip_transverse", "stance_hip_frontal",
                       "swing_hip_frontal", "swing_hip_transverse", "swing_hip_sagittal", "swing_knee",
                       "swing_ankle_sagittal", "swing_ankle_frontal"),
}


def leg_lengths(biped) -> tuple[float, float, float]:
    """``(shank, thigh, ankle height)`` [m] from the table's reference geometry."""
    joints, _ = biped.table.reference_geometry()
    (a, k, h), _ = LEG_ROLES[biped.name]
    pa, pk, ph = (joints[biped.index(r)] for r in (a, k, h))
    return float(np.linalg.norm(pk - pa)), float(np.linalg.norm(ph - pk)), float(pa[2])


def _two_link(base: np.ndarray, end: np.ndarray, l1: float, l2: float, knee_side: float) -> np.ndarray:
    """Knee position of a planar 2-link chain (x, z) from ``base`` to ``end``; the knee lies on
    the side ``knee_side`` (+1: +x side of the base→end line when it points up)."""
    d = end - base
    L = float(np.hypot(*d))
    cos_a = (l1 * l1 + L * L - l2 * l2) / (2 * l1 * L)
    a = np.arccos(np.clip(cos_a, -1.0, 1.0))
    u = d / L
    # rotate u by ±a in the x-z plane; the normal (u_z, −u_x) points to +x for an upward u
    nrm = np.array([u[1], -u[0]])
    return base + l1 * (np.cos(a) * u + knee_side * np.sin(a) * nrm)


def step_posture(biped, step: float = 0.0, shift: float = 0.5, drop: float = 0.0,
                 clearance: float = 0.0, base: Any = None, reach: float = 0.98) -> np.ndarray:
    """Joint angles (n,) of a sagittal step: swing foot ``step`` [m] ahead of the stance foot
    (negative: behind) and ``clearance`` [m] above the ground, pelvis at ``shift · step`` [m]
    ahead of the stance ankle and ``drop`` [m] below its upright height (more if a leg would be
    stretched beyond ``reach`` of its length), both feet flat, pelvis upright."""
    for name, val in (("step", step), ("shift", shift), ("drop", drop), ("clearance", clearance)):
        if not np.isfinite(val):
            raise InvalidInputError(f"{name} must be a finite number", **{name: val})
    if biped.name not in LEG_ROLES:
        raise InvalidInputError(f"no leg roles are known for {biped.name}")
    q = biped.neutral() if base is None else np.array(biped._vec(base, "base posture", batch=False))
    ls, lt, h_ankle = leg_lengths(biped)
    leg = ls + lt
    hip0 = h_ankle + leg
    p = shift * step
    ankle_st = np.array([0.0, h_ankle])
    ankle_sw = np.array([step, h_ankle + clearance])
    # lower the hip until both legs reach
    hz = hip0 - max(drop, 0.0)
    for a in (ankle_st, ankle_sw):
        dx = p - a[0]
        need = a[1] + np.sqrt(max((reach * leg) ** 2 - dx * dx, 0.0))
        if abs(dx) >= reach * leg:
            raise InfeasibleError(f"a step of {step:.2f} m is longer than the legs can reach",
                                  step=step, leg=leg)
        hz = min(hz, need)
    hip = np.array([p, hz])
    (ra, rk, rh), (sh, sk, sa) = LEG_ROLES[biped.name]
    # stance leg, from the ankle up: knee in front of the line ankle->hip
    knee = _two_link(ankle_st, hip, ls, lt, +1.0)
    shank, thigh = knee - ankle_st, hip - knee
    q3 = np.arctan2(-shank[0], shank[1])           # shank dir = (−sin q3, cos q3)
    phi = np.arctan2(-thigh[0], thigh[1])          # thigh dir = (−sin φ, cos φ), φ = q3 + q4
    q[biped.index(ra)], q[biped.index(rk)], q[biped.index(rh)] = q3, phi - q3, -phi
    # swing leg, from the hip down: knee in front of the line hip->ankle
    knee = _two_link(hip, ankle_sw, lt, ls, -1.0)
    thigh, shank = knee - hip, ankle_sw - knee
    q6 = np.arctan2(-thigh[0], -thigh[1])          # thigh dir = (−sin q6, −cos q6)
    psi = np.arctan2(-shank[0], -shank[1])         # shank dir, ψ = q6 + q7
    q[biped.index(sh)], q[biped.index(sk)], q[biped.index(sa)] = q6, psi - q6, -psi
    return q


def planted_accelerations(biped, q: Any, a: Any, v: Any = None, free: Any = None,
                          frame: str = "swing_sole") -> np.ndarray:
    """Accelerations (n,) that keep the swing sole planted (double support, a closed chain).

    The mechanism is rooted at the stance foot; in double support the swing sole must not
    move either: its spatial acceleration ``J(q) q̈ + J̇(q, q̇) q̇`` must vanish (6 equations).
    The accelerations of the ``free`` joints (default :data:`PLANTED_FREE`: the leg joints other
    than the stance ankle) are replaced by the minimum-norm least-squares solution of that
    condition; the other joints keep ``a``. Raises :class:`InfeasibleError` if the free joints
    cannot cancel the sole's acceleration (residual above 1e-9 relative), e.g. an unpowered
    foot-edge joint or, in the sagittal 14-link legs, an out-of-plane motion of the swing foot.
    """
    import pinocchio as pin

    q = np.asarray(biped._vec(q, "q (joint angles, rad)", batch=False))
    a = np.array(biped._vec(a, "a (joint accelerations, rad/s²)", batch=False))
    v = np.zeros(biped.n) if v is None else np.asarray(biped._vec(v, "v (joint velocities, rad/s)", batch=False))
    if free is None:
        free = PLANTED_FREE[biped.name]
    idx = np.array([biped.index(j) for j in free])
    m, d = biped.model, biped.data
    fid = m.getFrameId(frame)
    qp, vp = biped.to_pin_order(q), biped.to_pin_order(v)
    pin.forwardKinematics(m, d, qp, vp, np.zeros(biped.n))
    pin.updateFramePlacements(m, d)
    drift = pin.getFrameAcceleration(m, d, fid, pin.ReferenceFrame.LOCAL).vector
    J = biped.from_pin_order(pin.computeFrameJacobian(m, d, qp, fid, pin.ReferenceFrame.LOCAL))
    fixed = np.setdiff1d(np.arange(biped.n), idx)
    rhs = -(J[:, fixed] @ a[fixed] + drift)
    sol, *_ = np.linalg.lstsq(J[:, idx], rhs, rcond=None)
    a[idx] = sol
    resid = J @ a + drift
    scale = max(1.0, float(np.abs(J[:, fixed] @ a[fixed]).max()))
    if np.abs(resid).max() > 1e-9 * scale:
        raise InfeasibleError("the free joints cannot keep the swing sole planted with these "
                              "accelerations", residual=float(np.abs(resid).max()))
    return a
