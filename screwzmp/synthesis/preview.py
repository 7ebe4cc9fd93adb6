"""Beyond the seed: Kajita's ZMP preview control (cart-table model) on the same biped, step and
ZMP law, for comparison with the semi-inverse synthesis.

Kajita et al., "Biped walking pattern generation by using preview control of zero-moment point"
(ICRA 2003), with the integral-action servo of Katayama et al. (1985):

* cart-table model, per horizontal axis: state ``x = (c, ċ, c̈)`` of the centre of mass at the
  constant height ``z_c``, input the jerk ``u``; ``x_{k+1} = A x_k + B u_k`` (exact
  discretisation, step ``dt``); ZMP ``p_k = C x_k``, ``C = [1, 0, −z_c/g]``;
* cost ``Σ Q_e e_k² + R u_k²`` with ``e = p − p_ref`` on the system augmented by the summed
  error; Riccati equation by ``scipy.linalg.solve_discrete_are``; the control
  ``u_k = −G_i Σ e − G_x x_k − Σ_{j=1}^{N_L} G_d(j) p_ref(k + j)`` previews ``N_L dt`` seconds.

On the biped: the ZMP reference of several half-steps (each the chosen law under its own stance
foot, feet ``S`` apart, alternating sides, mirrored law ``dy``) is previewed from standing; one
half-step in the periodic regime is cut out and expressed in the model's frame (mirrored when its
stance foot is the left one). The legs walk the same prescribed synergy as the semi-inverse
synthesis; the trunk joints q9, q10 are chosen at every sample so that the *model's* centre of
mass follows the planned one horizontally (position, velocity and acceleration solved exactly
with pinocchio's centre-of-mass Jacobian and drift). The ZMP that this motion really produces is
then computed from the full multibody dynamics, exactly as for the semi-inverse result
(:func:`compare`): the cart-table model ignores the legs' and trunk's own dynamics, the vertical
motion of the centre of mass and the angular momentum, and that is what the comparison shows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.linalg import solve_discrete_are

from screwzmp.errors import InvalidInputError, SolverError
from screwzmp.progress import ProgressCallback, report
from screwzmp.synthesis.synergy import prescribed_synergy
from screwzmp.synthesis.zmp_laws import zmp_law

__all__ = ["PreviewController", "preview_controller", "PreviewResult", "preview_synthesize",
           "zmp_tracking_error", "compare"]


@dataclass(frozen=True)
class PreviewController:
    """Discrete cart-table preview servo: matrices ``A`` (3,3), ``B`` (3,), ``C`` (3,), gains
    ``Gi`` (scalar), ``Gx`` (3,), ``Gd`` (N_L,), ``dt`` [s], ``zc`` [m]."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    Gi: float
    Gx: np.ndarray
    Gd: np.ndarray
    dt: float
    zc: float

    def run(self, pref: np.ndarray, x0=None) -> tuple[np.ndarray, np.ndarray]:
        """Track ``pref`` (K, m) for m axes at once; returns CoM states (K, m, 3) and the
        cart-table ZMP (K, m). The reference is held at its last value beyond the end."""
        pref = np.asarray(pref, dtype=float)
        K, m = pref.shape
        NL = len(self.Gd)
        ext = np.vstack([pref, np.repeat(pref[-1:], NL + 1, axis=0)])
        x = np.zeros((m, 3)) if x0 is None else np.array(x0, dtype=float)
        if x0 is None:
            x[:, 0] = pref[0]
        xs = np.empty((K, m, 3))
        ps = np.empty((K, m))
        esum = np.zeros(m)
        for k in range(K):
            p = x @ self.C
            xs[k], ps[k] = x, p
            esum += p - pref[k]
            u = -self.Gi * esum - x @ self.Gx - self.Gd @ ext[k + 1:k + 1 + NL]
            x = x @ self.A.T + np.outer(u, self.B)
        return xs, ps


def preview_controller(zc: float, dt: float = 0.01, preview: float = 1.6, Qe: float = 1.0,
                       R: float = 1e-6, g: float = 9.81) -> PreviewController:
    """The preview servo of Kajita (2003) for a cart at height ``zc`` [m], sampled every ``dt``
    [s], previewing ``preview`` seconds, weights ``Qe`` (ZMP error) and ``R`` (jerk)."""
    for name, v in (("zc", zc), ("dt", dt), ("preview", preview), ("Qe", Qe), ("R", R)):
        if not np.isfinite(v) or v <= 0:
            raise InvalidInputError(f"preview control: {name} must be positive", **{name: v})
    A = np.array([[1.0, dt, dt * dt / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([dt**3 / 6, dt * dt / 2, dt])
    C = np.array([1.0, 0.0, -zc / g])
    At = np.zeros((4, 4))
    At[0, 0] = 1.0
    At[0, 1:] = C @ A
    At[1:, 1:] = A
    Bt = np.concatenate([[C @ B], B])[:, None]
    Qt = np.zeros((4, 4))
    Qt[0, 0] = Qe
    try:
        P = solve_discrete_are(At, Bt, Qt, np.array([[R]]))
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise SolverError("the preview controller's Riccati equation has no stabilising solution",
                          reason=str(exc)) from None
    S = float(R + (Bt.T @ P @ Bt)[0, 0])
    Kt = (Bt.T @ P @ At) / S
    Gi, Gx = float(Kt[0, 0]), Kt[0, 1:].copy()
    Ac = At - Bt @ Kt
    NL = int(round(preview / dt))
    I1 = np.array([1.0, 0, 0, 0])[:, None]
    X = -Ac.T @ P @ I1
    Gd = np.empty(NL)
    Gd[0] = -Gi
    for j in range(1, NL):
        Gd[j] = float((Bt.T @ X)[0, 0]) / S
        X = Ac.T @ X
    return PreviewController(A, B, C, Gi, Gx, Gd, dt, float(zc))


@dataclass(frozen=True)
class PreviewResult:
    """A half-step generated by preview control and realised on the biped (seed order, SI).

    ``t``, ``q``, ``v``, ``a``, ``zmp_reference``, ``zmp`` (full multibody), ``zmp_error``,
    ``torques``, ``ground_force``, ``ground_moment``, ``vertical_reaction``,
    ``friction_demand`` as :class:`~screwzmp.synthesis.semi_inverse.SynthesisResult`;
    ``com_plan`` (N, 3) planned CoM (x, y, z_c) and ``zmp_cart`` (N, 3) the cart-table ZMP;
    ``repeatability`` (4,) residuals of (27.19) — not imposed here, reported; ``zc`` [m].
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    zmp_reference: np.ndarray
    zmp: np.ndarray
    zmp_error: np.ndarray
    torques: np.ndarray
    powered: np.ndarray
    ground_force: np.ndarray
    ground_moment: np.ndarray
    vertical_reaction: np.ndarray
    friction_demand: np.ndarray
    com_plan: np.ndarray
    zmp_cart: np.ndarray
    repeatability: np.ndarray
    zc: float
    law: object
    method: str = "preview control"

    def to_dict(self) -> dict:
        return {"method": self.method, "t": self.t, "q": self.q, "v": self.v, "a": self.a,
                "zmp_reference": self.zmp_reference, "zmp": self.zmp, "zmp_error": self.zmp_error,
                "torques": self.torques, "powered": self.powered, "ground_force": self.ground_force,
                "ground_moment": self.ground_moment, "vertical_reaction": self.vertical_reaction,
                "friction_demand": self.friction_demand, "com_plan": self.com_plan,
                "zmp_cart": self.zmp_cart, "repeatability": self.repeatability, "zc": self.zc,
                "law": self.law.as_dict()}


def preview_synthesize(biped=None, law="I", step_length: float = 0.6, half_step: float = 0.75,
                       rate: float = 100.0, swing_foot: str = "human", half_steps: int = 8,
                       pick: int = 5, preview: float = 1.6, Qe: float = 1.0, R: float = 1e-6,
                       progress: ProgressCallback | None = None) -> PreviewResult:
    """Generate the half-step with ZMP law ``law`` by preview control and realise it on the
    14-link biped (see the module text). ``rate`` must make ``half_step·rate`` an integer (the
    controller runs at the output rate). ``half_steps`` previewed from standing, ``pick`` the one
    returned (0-based, in the periodic regime)."""
    if biped is None:
        from screwzmp.models import load_biped

        biped = load_biped("vukobratovic14")
    if not np.isfinite(rate) or not 10.0 <= rate <= 1000.0:
        raise InvalidInputError("rate must be between 10 and 1000 samples per second", rate=rate)
    nS = half_step * rate
    if abs(nS - round(nS)) > 1e-9:
        raise InvalidInputError("for preview control the half-step must be a whole number of samples",
                                half_step=half_step, rate=rate)
    if not (2 <= pick < half_steps - 2):
        raise InvalidInputError("pick a half-step with at least two before and after it",
                                pick=pick, half_steps=half_steps)
    nS = int(round(nS))
    dt = 1.0 / rate
    report(progress, 0.0, "prescribing the leg synergy")
    syn = prescribed_synergy(biped, step_length, half_step, swing_foot)
    lw = zmp_law(law, half_step)
    lw.check_inside(biped.sole)
    t = np.arange(nS + 1) * dt
    Q, V, A = syn.full(t, biped.n)
    zc = float(np.mean(biped.com(Q)[:, 2]))
    ctrl = preview_controller(zc, dt, preview, Qe, R)
    # the footstep plan, in the first half-step's world: stance feet at (kS, 0), (kS, w), ...
    w = float(biped.joint_positions(biped.neutral())[biped.index("swing_hip")][1])
    d = lw.displacement(t[:-1])  # (nS, 2) per half-step
    pref = []
    for k in range(half_steps):
        sgn = 1.0 if k % 2 == 0 else -1.0
        foot = np.array([k * step_length, 0.0 if k % 2 == 0 else w])
        pref.append(foot + lw.nominal * np.array([1, sgn]) + d * np.array([1.0, sgn]))
    pref = np.vstack(pref + [pref[-1][-1:]])
    # standing start: CoM midway between the first two feet laterally
    x0 = np.zeros((2, 3))
    x0[0, 0] = pref[0, 0]
    x0[1, 0] = 0.5 * w
    report(progress, 0.2, "preview control of the cart-table model")
    xs, pc = ctrl.run(pref, x0)
    k0 = pick * nS
    sl = slice(k0, k0 + nS + 1)
    sgn = 1.0 if pick % 2 == 0 else -1.0
    foot = np.array([pick * step_length, 0.0 if pick % 2 == 0 else w])
    com = xs[sl].copy()  # (nS+1, 2, 3)
    com[:, 0, 0] -= foot[0]
    com[:, 1, 0] -= foot[1]
    com[:, 1, :] *= sgn
    zref = lw(t)
    zcart = np.zeros((nS + 1, 3))
    zcart[:, 0] = pc[sl, 0] - foot[0]
    zcart[:, 1] = sgn * (pc[sl, 1] - foot[1])
    report(progress, 0.4, "placing the trunk on the planned centre of mass")
    Q, V, A = _realise(biped, Q, V, A, com)
    report(progress, 0.8, "multibody ZMP and driving torques")
    zb = biped.zmp_many(Q, V, A)
    err = np.linalg.norm(zb.zmp[:, :2] - zref[:, :2], axis=1)
    P = biped.inverse_dynamics(Q, V, A)
    F = zb.forces
    x = np.array([Q[:, 8], Q[:, 9], V[:, 8], V[:, 9]]).T
    rep = np.array([x[-1, 0] - x[0, 0], -x[-1, 1] - x[0, 1], x[-1, 2] - x[0, 2], -x[-1, 3] - x[0, 3]])
    plan = np.column_stack([com[:, 0, 0], com[:, 1, 0], np.full(nS + 1, zc)])
    report(progress, 1.0, "done")
    return PreviewResult(t=t, q=Q, v=V, a=A, zmp_reference=zref, zmp=zb.zmp, zmp_error=err,
                         torques=P, powered=np.asarray(biped.powered).copy(), ground_force=F,
                         ground_moment=zb.moments, vertical_reaction=F[:, 2],
                         friction_demand=np.linalg.norm(F[:, :2], axis=1) / F[:, 2],
                         com_plan=plan, zmp_cart=zcart, repeatability=rep, zc=zc, law=lw)


def _realise(biped, Q, V, A, com):
    """Trunk angles, rates and accelerations (q9, q10) that put the model's CoM on ``com``
    (N, 2 axes, 3 = position, velocity, acceleration) horizontally; legs as given."""
    m, d = biped.model, biped.data
    i9, i10 = biped.index("trunk_sagittal"), biped.index("trunk_frontal")
    cols = [i9, i10]
    Q, V, A = Q.copy(), V.copy(), A.copy()
    x = np.zeros(2)
    for k in range(Q.shape[0]):
        target = com[k, :, 0]
        q = Q[k].copy()
        q[cols] = x
        for _ in range(30):
            qp = biped.to_pin(q)
            c = pin.centerOfMass(m, d, qp)[:2]
            r = c - target
            if np.max(np.abs(r)) < 1e-12:
                break
            J = biped.from_pin(pin.jacobianCenterOfMass(m, d, qp))[:2][:, cols]
            q[cols] -= np.linalg.solve(J, r)
            if np.any(np.abs(q[cols]) > np.deg2rad(80)):
                raise SolverError("the trunk cannot carry the planned centre of mass (it would lean "
                                  "by more than 80°)", time_index=k)
        else:
            raise SolverError("placing the trunk on the planned centre of mass did not converge",
                              time_index=k)
        x = q[cols]
        qp = biped.to_pin(q)
        J = biped.from_pin(pin.jacobianCenterOfMass(m, d, qp))
        Jx = J[:2][:, cols]
        v = V[k].copy()
        v[cols] = 0.0
        vel = np.linalg.solve(Jx, com[k, :, 1] - J[:2] @ v)
        v[cols] = vel
        a = A[k].copy()
        a[cols] = 0.0
        pin.centerOfMass(m, d, qp, biped.to_pin(v), biped.to_pin(a))
        drift = d.acom[0][:2]
        a[cols] = np.linalg.solve(Jx, com[k, :, 2] - drift)
        Q[k], V[k], A[k] = q, v, a
    return Q, V, A


def zmp_tracking_error(t, zmp, zmp_reference, breakpoints, margin: float = 0.05,
                       half_step: float | None = None) -> dict:
    """Max and RMS distance [m] of ``zmp`` (N, 3) from ``zmp_reference``, measured the same way
    for every method: samples within ``margin`` seconds of a jump of the reference (the law's
    breakpoints and, when ``half_step`` is given, both support exchanges at 0 and T/2) are left
    out, because no finite-acceleration motion can follow a step of the ZMP there. Returns
    ``{"max", "rms", "samples", "excluded", "margin"}``."""
    t = np.asarray(t, float)
    e = np.linalg.norm(np.asarray(zmp)[:, :2] - np.asarray(zmp_reference)[:, :2], axis=1)
    jumps = list(np.asarray(breakpoints, float))
    if half_step is not None:
        jumps += [0.0, float(half_step)]
    keep = np.ones(len(t), bool)
    for j in jumps:
        keep &= np.abs(t - j) > margin - 1e-12
    ek = e[keep]
    return {"max": float(np.max(ek)) if ek.size else float("nan"),
            "rms": float(np.sqrt(np.mean(ek**2))) if ek.size else float("nan"),
            "samples": int(keep.sum()), "excluded": int((~keep).sum()), "margin": margin}


def compare(semi, prev, margin: float = 0.05) -> dict:
    """Both methods measured the same way (:func:`zmp_tracking_error`) against the same law."""
    T2 = float(semi.t[-1])
    bps = semi.law.breakpoints
    return {"semi_inverse": zmp_tracking_error(semi.t, semi.zmp, semi.zmp_reference, bps, margin, T2),
            "preview_control": zmp_tracking_error(prev.t, prev.zmp, prev.zmp_reference, bps, margin, T2)}
