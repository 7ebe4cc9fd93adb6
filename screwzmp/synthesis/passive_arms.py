"""Passive arms in the semi-inverse synthesis (seed 000, introduction to section 27.2: "the
unpowered arm joints represent additional points where moments are known (zero)").

The seed's example keeps the arms fixed on the chest (Table 27.1, "the hands are fixed on the
chest"); :func:`~screwzmp.synthesis.semi_inverse.synthesize` does the same (``arms`` = fixed
angles). Here the four arm joints are unpowered instead: their driving torques vanish, four more
equations for four more unknown accelerations,

    ZMP:   (M_O − p × F)_x = (M_O − p × F)_y = 0        (27.14, two equations)
    arms:  P_shoulder,R = P_elbow,R = P_shoulder,L = P_elbow,L = 0   (eq. 27.27 rows),

six equations, affine in the six accelerations (trunk sagittal, frontal; the four arm joints),
with the legs prescribed. The boundary-value problem closes with the repeatability conditions
(27.19) under the mirror: the trunk's sagittal angle repeats, the frontal one changes sign, the
right arm's angles become the left arm's. It is solved by ``scipy.integrate.solve_bvp`` on the
full pinocchio model (each right-hand side: 7 RNEA per node, the affine map's value and columns),
from the fixed-arm solution.

In these models the arm joints turn about the body's forward axis (Table 27.1: ẽ = (±1, 0, 0)):
the arms can only swing sideways, not forwards and backwards as a walking person's do, so a
passive swing is driven by the frontal motion (the trunk's lateral lean and the sway).
:func:`passive_arm_effect` reports how much the trunk's compensation changes.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_bvp

from screwzmp.errors import SolverError

__all__ = ["passive_arm_effect", "synthesize_passive_arms"]


def _conditions(biped, syn, law, t, y, u):
    """The six conditions at times t (M,), states y (12, M), accelerations u (6, M) → (6, M)."""
    it = biped.index("trunk_sagittal")
    cols = np.arange(it, it + 6)
    Q, V, A = syn.full(t, biped.n)
    Q[:, cols], V[:, cols], A[:, cols] = y[:6].T, y[6:].T, u.T
    F, M = biped.ground_wrench_many(Q, V, A)
    p = law(t)
    m = M - np.cross(p, F)
    P = biped.inverse_dynamics(Q, V, A)
    return np.vstack([m[:, :2].T, P[:, cols[2:]].T])


def _rhs(biped, syn, law):
    def f(t, y):
        M = t.shape[0]
        g0 = _conditions(biped, syn, law, t, y, np.zeros((6, M)))
        G = np.empty((M, 6, 6))
        for i in range(6):
            e = np.zeros((6, M))
            e[i] = 1.0
            G[:, :, i] = (_conditions(biped, syn, law, t, y, e) - g0).T
        if not np.all(np.isfinite(G)) or not np.all(np.isfinite(g0)):
            raise SolverError("no periodic passive arm swing: the motion runs away (non-finite "
                              "accelerations)")
        try:
            u = np.linalg.solve(G, -g0.T[..., None])[..., 0].T
        except np.linalg.LinAlgError:
            raise SolverError("no periodic passive arm swing: the equations of the trunk and the "
                              "passive arms are singular here") from None
        return np.vstack([y[6:], u])
    return f


def _mirror(y):
    """State after the legs swap (y → −y): q9 same, q10 −, arms right ↔ left; same for rates."""
    out = np.empty_like(y)
    for off in (0, 6):
        out[off + 0] = y[off + 0]
        out[off + 1] = -y[off + 1]
        out[off + 2], out[off + 3] = y[off + 4], y[off + 5]
        out[off + 4], out[off + 5] = y[off + 2], y[off + 3]
    return out


def synthesize_passive_arms(fixed, nodes: int = 31, tol: float = 1e-3):
    """The half-step of ``fixed`` (a :class:`~screwzmp.synthesis.semi_inverse.SynthesisResult`
    with the arms fixed hanging) with passive arms instead. Returns ``(t, y)``: times (M,) and
    states (12, M) = (trunk sagittal, frontal, right shoulder, elbow, left shoulder, elbow, and
    their rates). Raises SolverError when no periodic passive swing exists."""
    from screwzmp.models import load_biped

    biped = load_biped(fixed.model)
    syn, law = fixed.synergy, fixed.law
    it = biped.index("trunk_sagittal")
    t = np.linspace(0.0, float(fixed.t[-1]), nodes)
    y0 = np.zeros((12, nodes))
    y0[:6] = np.array([np.interp(t, fixed.t, fixed.q[:, it + k]) for k in range(6)])
    y0[6:] = np.array([np.interp(t, fixed.t, fixed.v[:, it + k]) for k in range(6)])
    bc = lambda ya, yb: _mirror(yb) - ya  # noqa: E731
    try:
        sol = solve_bvp(_rhs(biped, syn, law), bc, t, y0, tol=tol, max_nodes=1000)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise SolverError("no periodic passive arm swing found for this gait", reason=str(exc)) from None
    if not sol.success:
        raise SolverError("no periodic passive arm swing found for this gait: " + sol.message)
    tt = np.asarray(fixed.t, dtype=float)
    return tt, sol.sol(tt)


def passive_arm_effect(fixed) -> dict:
    """How much passive arms change the trunk's compensation of the half-step ``fixed``: the
    largest change of the trunk's sagittal and frontal angles [rad], the arms' swing amplitude
    [rad], and ``offer``: True when the change exceeds 1° (then the passive swing is worth
    showing)."""
    from screwzmp.models import load_biped

    biped = load_biped(fixed.model)
    it = biped.index("trunk_sagittal")
    t, y = synthesize_passive_arms(fixed)
    d = y[:2].T - fixed.q[:, it:it + 2]
    change = np.max(np.abs(d), axis=0)
    return {"trunk_sagittal_change": float(change[0]), "trunk_frontal_change": float(change[1]),
            "arm_swing": float(np.max(np.abs(y[2:6]))), "offer": bool(np.max(change) > np.deg2rad(1.0)),
            "t": t, "trunk_passive": y[:2].T, "arms_passive": y[2:6].T}
