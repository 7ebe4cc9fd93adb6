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
stance foot is the left one). The plan is then realised the way humanoids do it, by the legs
(:func:`_realise_legs`, whole-body inverse kinematics with pinocchio's Jacobians, solved at every
sample from the previous one; velocities and accelerations by the same Jacobians with the exact
drift terms, no numerical differentiation):

* the stance foot stays flat at the origin (q1 = q2 = 0); the swing sole follows the synergy's
  swing trajectory (the same step as the semi-inverse synthesis: lift-off flat at −S, landing
  flat at +S);
* the pelvis and the trunk stay upright (pelvis pitch −(q3 + q4 + q5) = 0, q9 = 0): the two
  joints the semi-inverse method uses to compensate are *not* used sagittally;
* the model's CoM (``pin.centerOfMass``, ``pin.jacobianCenterOfMass``) is on the plan: forward
  by the legs, at the constant height ``z_c`` the cart-table model assumes, and sideways by the
  trunk's frontal joint q10 — the 14-link model has no hip ab/adduction, so q10 is the only
  joint that moves the CoM sideways (the legs move in sagittal planes). The cart height is
  :data:`COM_DROP` below the synergy's CoM at the support exchange: with both legs straight
  there (as in the human synergy) the hip could not move while both feet are down, and the
  planned CoM crosses the exchange at ~1 m/s; so the robot walks with bent knees, as humanoids
  do.

The ZMP that this motion really produces is computed from the full multibody dynamics, exactly as
for the semi-inverse result (:func:`compare`). What the cart-table model leaves out is the
centroidal angular momentum: the swinging leg's and the frontally leaning trunk's
``L̇/(m g)`` is the whole difference (the CoM height is constant, its horizontal acceleration
exact), some 10 cm RMS. Kajita's two-stage correction (``corrections``) subtracts that error from
the previewed reference and plans again: one pass brings it to ~1.5 cm RMS, three to ~2 mm.

``realise="trunk"`` keeps the older, rejected realisation for comparison: the legs walk the
synergy unchanged and q9, q10 alone put the CoM on the plan; moving the CoM by turning the
37 kg upper body creates centroidal angular-momentum rates of the order of ``m g`` times
decimetres, and the multibody ZMP misses the law by 0.5-0.7 m.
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
           "zmp_tracking_error", "compare", "COM_DROP"]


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
    ``com_plan`` (N, 3) planned CoM (x, y, z_c) and ``zmp_cart`` (N, 3) the cart-table ZMP of
    the last plan (the one realised); ``repeatability`` (4,) residuals of (27.19) — not imposed
    here, reported; ``zc`` [m] the cart height (= the model's CoM height); ``realise`` "legs" or
    "trunk"; ``corrections`` the number of two-stage passes; ``passes`` one dict per plan
    (0 = plain preview control, then after each correction) with the ZMP error measured as in
    :func:`zmp_tracking_error` (``max``, ``rms`` [m] and their sagittal ``x_max``, ``x_rms`` and
    frontal ``y_max``, ``y_rms`` parts).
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
    realise: str = "legs"
    corrections: int = 0
    passes: tuple = ()
    method: str = "preview control"

    def to_dict(self) -> dict:
        return {"method": self.method, "t": self.t, "q": self.q, "v": self.v, "a": self.a,
                "zmp_reference": self.zmp_reference, "zmp": self.zmp, "zmp_error": self.zmp_error,
                "torques": self.torques, "powered": self.powered, "ground_force": self.ground_force,
                "ground_moment": self.ground_moment, "vertical_reaction": self.vertical_reaction,
                "friction_demand": self.friction_demand, "com_plan": self.com_plan,
                "zmp_cart": self.zmp_cart, "repeatability": self.repeatability, "zc": self.zc,
                "realise": self.realise, "corrections": self.corrections,
                "passes": list(self.passes), "law": self.law.as_dict()}


#: Default drop of the cart height below the CoM height of the prescribed synergy at the
#: support exchange [m]: the knees stay bent (with both legs straight at the exchange, as in the
#: human synergy, the hip could not move while both feet are down).
COM_DROP = 0.06


def preview_synthesize(biped=None, law="I", step_length: float = 0.6, half_step: float = 0.75,
                       rate: float = 100.0, swing_foot: str = "human", half_steps: int = 8,
                       pick: int = 5, preview: float = 1.6, Qe: float = 1.0, R: float = 1e-6,
                       com_height: float | None = None, realise: str = "legs",
                       corrections: int = 1,
                       progress: ProgressCallback | None = None) -> PreviewResult:
    """Generate the half-step with ZMP law ``law`` by preview control and realise it on the
    14-link biped (see the module text).

    ``rate`` must make ``half_step·rate`` an integer (the controller runs at the output rate).
    ``half_steps`` previewed from standing, ``pick`` the one returned (0-based, in the periodic
    regime). ``com_height`` z_c [m] (default: the synergy's CoM height at the exchange minus
    :data:`COM_DROP`). ``realise``: ``"legs"`` (whole-body inverse kinematics: feet on the step,
    pelvis and trunk upright, the legs carry the CoM; the humanoid practice) or ``"trunk"`` (the
    legs walk the synergy and the trunk joints q9, q10 alone place the CoM; kept to show why
    this is not done). ``corrections``: passes of Kajita's two-stage correction (0-5): the ZMP
    error of the realised motion, from the full multibody dynamics, is subtracted from the
    previewed reference and the plan is made again."""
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
    if realise not in ("legs", "trunk"):
        raise InvalidInputError('realise must be "legs" or "trunk"', realise=realise)
    if int(corrections) != corrections or not 0 <= corrections <= 5:
        raise InvalidInputError("corrections must be a whole number from 0 to 5", corrections=corrections)
    corrections = int(corrections)
    nS = int(round(nS))
    dt = 1.0 / rate
    report(progress, 0.0, "prescribing the leg synergy")
    syn = prescribed_synergy(biped, step_length, half_step, swing_foot)
    lw = zmp_law(law, half_step)
    lw.check_inside(biped.sole)
    t = np.arange(nS + 1) * dt
    Qs, Vs, As = syn.full(t, biped.n)
    if realise == "trunk":
        zc = float(np.mean(biped.com(Qs)[:, 2]))
    elif com_height is None:
        zc = float(biped.com(Qs[0])[2]) - COM_DROP
    else:
        zc = float(com_height)
        if not np.isfinite(zc) or not 0.5 <= zc <= float(biped.com(Qs[0])[2]):
            raise InvalidInputError("com_height must lie between 0.5 m and the CoM height of the "
                                    "synergy at the support exchange (the legs would not reach)",
                                    com_height=com_height)
    ctrl = preview_controller(zc, dt, preview, Qe, R)
    # the footstep plan, in the first half-step's world: stance feet at (kS, 0), (kS, w), ...
    w = float(biped.joint_positions(biped.neutral())[biped.index("swing_hip")][1])
    d0 = lw.displacement(t[:-1])  # (nS, 2) per half-step, in its stance foot's frame
    zref = lw(t)
    k0 = pick * nS
    sl = slice(k0, k0 + nS + 1)
    sgn_p = 1.0 if pick % 2 == 0 else -1.0
    foot_p = np.array([pick * step_length, 0.0 if pick % 2 == 0 else w])
    corr = np.zeros((nS, 2))  # two-stage correction of the reference, stance-foot frame
    passes = []
    share = 0.8 / (corrections + 1)
    for j in range(corrections + 1):
        lo = 0.05 + share * j
        d = d0 + corr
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
        report(progress, lo, "preview control of the cart-table model"
               + (f" (correction {j})" if j else ""))
        xs, pc = ctrl.run(pref, x0)
        com = xs[sl].copy()  # (nS+1, 2, 3), in the picked stance foot's frame
        com[:, 0, 0] -= foot_p[0]
        com[:, 1, 0] -= foot_p[1]
        com[:, 1, :] *= sgn_p
        zcart = np.zeros((nS + 1, 3))
        zcart[:, 0] = pc[sl, 0] - foot_p[0]
        zcart[:, 1] = sgn_p * (pc[sl, 1] - foot_p[1])
        if realise == "legs":
            report(progress, lo + 0.3 * share, "whole-body inverse kinematics: the legs carry the "
                   "planned centre of mass")
            Q, V, A = _realise_legs(biped, Qs, Vs, As, com, zc)
        else:
            report(progress, lo + 0.3 * share, "placing the trunk on the planned centre of mass")
            Q, V, A = _realise(biped, Qs, Vs, As, com)
        report(progress, lo + 0.7 * share, "multibody ZMP")
        zb = biped.zmp_many(Q, V, A)
        passes.append(_split_error(t, zb.zmp, zref, lw.breakpoints, half_step))
        if j < corrections:
            e = zb.zmp[:-1, :2] - zref[:-1, :2]
            if not np.all(np.isfinite(e)):
                raise SolverError("the realised preview-control motion lifts the stance foot (its "
                                  "vertical reaction vanishes): no ZMP to correct with")
            corr = corr - e
    report(progress, 0.9, "driving torques")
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
                         com_plan=plan, zmp_cart=zcart, repeatability=rep, zc=zc, law=lw,
                         realise=realise, corrections=corrections, passes=tuple(passes))


def _split_error(t, zmp, zref, breakpoints, half_step) -> dict:
    """:func:`zmp_tracking_error` of the whole horizontal error and of its x and y parts."""
    out = zmp_tracking_error(t, zmp, zref, breakpoints, half_step=half_step)
    for axis, i in (("x", 0), ("y", 1)):
        z = np.array(zref, dtype=float)
        z[:, i] = zmp[:, i]
        part = zmp_tracking_error(t, z, zref, breakpoints, half_step=half_step)
        out[f"{axis}_max"], out[f"{axis}_rms"] = part["max"], part["rms"]
    return out


_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_MAX_NEWTON = 50


def _realise_legs(biped, Qs, Vs, As, com, zc):
    """Whole-body inverse kinematics of the preview plan (positions, velocities, accelerations).

    Unknowns: q3 … q10 (stance ankle, knee, hip; swing hip, knee, ankle; trunk q9, q10); the
    foot edge q1 = q2 = 0 (stance foot flat at the origin) and the arms (q11-q14 = 0) are fixed.
    Eight tasks, a square system:

    * the swing sole's placement (x, z and pitch; its y, roll and yaw cannot change in this
      sagittal leg chain) follows the synergy's ``Qs`` — the same swing trajectory, lifting off
      flat at −S and landing flat at +S;
    * the whole-body CoM (pinocchio ``centerOfMass`` / ``jacobianCenterOfMass``) is on the plan
      ``com`` (N, 2, 3) horizontally (x by the legs, y by the trunk's frontal joint q10, the only
      joint that moves the CoM sideways) and at the cart height ``zc``;
    * the pelvis upright (its pitch −(q3 + q4 + q5) = 0) and the trunk upright on it (q9 = 0).

    Positions: damped least-squares Newton (λ = 1e-9) from the previous sample (the first sample
    by continuation from the synergy's posture); a knee flexion that Newton steps across zero is
    reflected (the knee bends forward only). Velocities and accelerations: the same square
    Jacobian, ``J q̇ = ẋ`` and ``J q̈ = ẍ − J̇ q̇`` with the sole's and the CoM's exact
    drift (pinocchio, zero joint acceleration) — no numerical differentiation, so the multibody
    ZMP sees exactly the planned CoM acceleration."""
    m, d = biped.model, biped.data
    fs = m.getFrameId("swing_sole")
    cols = np.array([biped.index(r) for r in ("stance_ankle", "stance_knee", "stance_hip", "swing_hip",
                                               "swing_knee", "swing_ankle", "trunk_sagittal",
                                               "trunk_frontal")])
    i_knees = [biped.index("stance_knee"), biped.index("swing_knee")]
    lin = np.zeros((2, biped.n))
    lin[0, cols[:3]] = 1.0  # pelvis pitch (upright: q3 + q4 + q5 = 0)
    lin[1, biped.index("trunk_sagittal")] = 1.0  # trunk upright on the pelvis
    N = Qs.shape[0]
    # the swing sole's target placement, velocity and classical acceleration (world axes)
    S_pose, S_vel, S_acc = [], np.empty((N, 6)), np.empty((N, 6))
    for k in range(N):
        pin.forwardKinematics(m, d, biped.to_pin(Qs[k]), biped.to_pin(Vs[k]), biped.to_pin(As[k]))
        S_pose.append(pin.updateFramePlacement(m, d, fs).copy())
        S_vel[k] = pin.getFrameVelocity(m, d, fs, _LWA).vector
        S_acc[k] = pin.getFrameClassicalAcceleration(m, d, fs, _LWA).vector
    rows = [0, 2, 4]  # x, z, ω_y

    def jac(qp):
        pin.computeJointJacobians(m, d, qp)
        c = pin.centerOfMass(m, d, qp, False)
        Jc = biped.from_pin(pin.jacobianCenterOfMass(m, d, qp, False))
        Js = biped.from_pin(pin.getFrameJacobian(m, d, fs, _LWA))
        return c, np.vstack([Js[rows], Jc, lin])[:, cols]

    def residual(q, c, target_c, Mt):
        M = pin.updateFramePlacement(m, d, fs)
        ep = Mt.translation - M.translation
        er = pin.log3(Mt.rotation @ M.rotation.T)
        return np.concatenate([[ep[0], ep[2], er[1]], target_c - c, -lin @ q])

    def solve(q, target_c, Mt, where):
        for _ in range(_MAX_NEWTON):
            qp = biped.to_pin(q)
            c, J = jac(qp)
            e = residual(q, c, target_c, Mt)
            if np.max(np.abs(e)) < 1e-12:
                return q
            q = q.copy()
            q[cols] += J.T @ np.linalg.solve(J @ J.T + 1e-18 * np.eye(8), e)
            q[i_knees] = np.abs(q[i_knees])
        raise SolverError("the legs cannot carry the planned centre of mass here (inverse "
                          "kinematics did not converge: a leg would have to stretch beyond its "
                          "length); try a shorter step or a lower com_height",
                          time_index=where, residual=float(np.max(np.abs(e))))

    Q, V, A = Qs.copy(), Vs.copy(), As.copy()
    Q[:, 8:] = V[:, 8:] = A[:, 8:] = 0.0
    # continuation from the synergy's first posture to the first target
    q = Q[0].copy()
    c0 = biped.com(q)
    for s in np.linspace(0.05, 1.0, 20):
        target = (1 - s) * c0 + s * np.array([com[0, 0, 0], com[0, 1, 0], zc])
        q = solve(q, target, S_pose[0], 0)
    zero = np.zeros(m.nv)
    for k in range(N):
        q = solve(q, np.array([com[k, 0, 0], com[k, 1, 0], zc]), S_pose[k], k)
        qp = biped.to_pin(q)
        _, J = jac(qp)
        if np.linalg.cond(J) > 1e8:
            raise SolverError("the legs cannot carry the planned centre of mass here (a leg is "
                              "stretched straight: its Jacobian is singular)", time_index=k)
        v = np.zeros(biped.n)
        v[cols] = np.linalg.solve(J, np.concatenate([S_vel[k][rows], com[k, :, 1], [0.0, 0.0, 0.0]]))
        vp = biped.to_pin(v)
        pin.forwardKinematics(m, d, qp, vp, zero)
        sd = pin.getFrameClassicalAcceleration(m, d, fs, _LWA).vector
        pin.centerOfMass(m, d, qp, vp, zero)
        cd = d.acom[0]
        rhs = np.concatenate([S_acc[k][rows] - sd[rows], com[k, :, 2] - cd[:2], [-cd[2], 0.0, 0.0]])
        a = np.zeros(biped.n)
        a[cols] = np.linalg.solve(J, rhs)
        Q[k], V[k], A[k] = q, v, a
    return Q, V, A


def _realise(biped, Q, V, A, com):
    """(``realise="trunk"``, for comparison only.) Trunk angles, rates and accelerations (q9, q10) that put the model's CoM on ``com``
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
