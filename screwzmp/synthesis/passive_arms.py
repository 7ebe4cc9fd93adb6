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
from the fixed-arm solution, cut at the law's jumps and at the landing into pieces solved
together (a multipoint problem: collocation across a jump of the right-hand side does not
converge).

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


def _cuts(fixed) -> np.ndarray:
    """Where the right-hand side jumps: the ZMP law's breakpoints and, with double support, the
    landing (the swing foot's acceleration jumps there); with 0 and T/2 at the ends."""
    T = float(fixed.t[-1])
    inner = [float(b) for b in fixed.law.breakpoints if 1e-9 < b < T - 1e-9]
    T_ss = float(getattr(fixed.law, "single_support", T))
    if 1e-9 < T_ss < T - 1e-9:
        inner.append(T_ss)
    return np.unique(np.concatenate([[0.0], inner, [T]]))


def synthesize_passive_arms(fixed, nodes: int = 31, tol: float = 1e-3):
    """The half-step of ``fixed`` (a :class:`~screwzmp.synthesis.semi_inverse.SynthesisResult`
    with the arms fixed hanging) with passive arms instead. Returns ``(t, y)``: the result's
    sample times (N,) and states (12, N) = (trunk sagittal, frontal, right shoulder, elbow, left
    shoulder, elbow, and their rates). Raises SolverError when no periodic passive swing exists.

    The right-hand side jumps where the ZMP law jumps (laws II-V) and, with double support, at
    the landing; collocation across a jump would refine its mesh without end. So the half-step
    is cut there into K pieces, each on its own normalised time τ ∈ [0, 1], and solved as one
    boundary-value problem of 12 K states (``scipy.integrate.solve_bvp``): the state continuous
    at every cut, mirrored (27.19) from the end of the last piece to the start of the first.
    ``nodes``: the initial mesh of the whole half-step, shared among the pieces by duration."""
    from screwzmp.models import load_biped

    biped = load_biped(fixed.model)
    syn, law = fixed.synergy, fixed.law
    it = biped.index("trunk_sagittal")
    cuts = _cuts(fixed)
    K = len(cuts) - 1
    lo, h = cuts[:-1], np.diff(cuts)
    T = float(cuts[-1])
    base = _rhs(biped, syn, law)
    # inside a piece the law keeps the piece's own value: times kept 1e-9 s off the cuts
    eps = 1e-9

    def times(k, tau):
        return np.clip(lo[k] + tau * h[k], lo[k] + eps, lo[k] + h[k] - eps)

    def split(Y):
        return np.concatenate([Y[12 * k:12 * k + 12] for k in range(K)], axis=1)

    def join(d, M):
        return np.concatenate([h[k] * d[:, k * M:(k + 1) * M] for k in range(K)], axis=0)

    def f(tau, Y):
        t_all = np.concatenate([times(k, tau) for k in range(K)])
        return join(base(t_all, split(Y)), tau.shape[0])

    def jac(tau, Y):
        """Block-diagonal ∂f/∂Y (12K, 12K, M): the pieces do not interact, so 12 forward
        differences (each perturbing the same state of every piece) give every block."""
        M = tau.shape[0]
        t_all = np.concatenate([times(k, tau) for k in range(K)])
        y_all = split(Y)
        f0 = base(t_all, y_all)
        J = np.zeros((12 * K, 12 * K, M))
        for i in range(12):
            step = 1e-7 * np.maximum(1.0, np.abs(y_all[i]))
            yp = y_all.copy()
            yp[i] += step
            col = (base(t_all, yp) - f0) / step
            for k in range(K):
                J[12 * k:12 * k + 12, 12 * k + i] = h[k] * col[:, k * M:(k + 1) * M]
        return J

    def bc(ya, yb):
        r = [yb[12 * k:12 * k + 12] - ya[12 * (k + 1):12 * (k + 1) + 12] for k in range(K - 1)]
        r.append(_mirror(yb[12 * (K - 1):]) - ya[:12])
        return np.concatenate(r)

    m = max(5, int(np.ceil(nodes / K)))
    tau = np.linspace(0.0, 1.0, m)
    Y0 = np.zeros((12 * K, m))
    for k in range(K):
        tk = times(k, tau)
        Y0[12 * k:12 * k + 6] = [np.interp(tk, fixed.t, fixed.q[:, it + j]) for j in range(6)]
        Y0[12 * k + 6:12 * k + 12] = [np.interp(tk, fixed.t, fixed.v[:, it + j]) for j in range(6)]
    try:
        sol = solve_bvp(f, bc, tau, Y0, fun_jac=jac, tol=tol, max_nodes=1000)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise SolverError("no periodic passive arm swing found for this gait", reason=str(exc)) from None
    if not sol.success:
        raise SolverError("no periodic passive arm swing found for this gait: " + sol.message)
    tt = np.asarray(fixed.t, dtype=float)
    # a sample on a cut belongs to the later piece (right-continuous law); T/2 to the last
    piece = np.clip(np.searchsorted(cuts, tt, side="right") - 1, 0, K - 1)
    y = np.empty((12, len(tt)))
    for k in range(K):
        sel = piece == k
        if np.any(sel):
            y[:, sel] = sol.sol(np.clip((tt[sel] - lo[k]) / h[k], 0.0, 1.0))[12 * k:12 * k + 12]
    if T <= 0:  # pragma: no cover - a half-step has a duration
        raise SolverError("internal: empty half-step")
    return tt, y


def passive_arm_effect(fixed) -> dict:
    """How much passive arms change the trunk's compensation of the half-step ``fixed``: the
    largest change of the trunk's sagittal and frontal angles [rad], the arms' swing amplitude
    [rad], and ``offer``: True when the change exceeds 1° (then the passive swing is worth
    showing); with the passive motion at the result's samples: ``trunk_passive`` (N, 2),
    ``arms_passive`` (N, 4) [rad] and ``rates_passive`` (N, 6) [rad/s] (trunk, then arms)."""
    from screwzmp.models import load_biped

    biped = load_biped(fixed.model)
    it = biped.index("trunk_sagittal")
    t, y = synthesize_passive_arms(fixed)
    d = y[:2].T - fixed.q[:, it:it + 2]
    change = np.max(np.abs(d), axis=0)
    return {"trunk_sagittal_change": float(change[0]), "trunk_frontal_change": float(change[1]),
            "arm_swing": float(np.max(np.abs(y[2:6]))), "offer": bool(np.max(change) > np.deg2rad(1.0)),
            "t": t, "trunk_passive": y[:2].T, "arms_passive": y[2:6].T, "rates_passive": y[6:].T}
