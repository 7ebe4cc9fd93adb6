"""Realising a planned centre-of-mass trajectory on the 14-link biped: the second step of
:func:`screwzmp.synthesis.preview.preview_synthesize`.

:func:`realise_by_legs` is whole-body inverse kinematics with pinocchio's Jacobians (the humanoid
practice: the legs carry the CoM, pelvis and trunk upright); :func:`realise_by_trunk` keeps the
legs on the synergy and moves only the trunk joints (kept to show why it is not done).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from screwzmp.errors import SolverError

__all__ = ["realise_by_legs", "realise_by_trunk"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_MAX_NEWTON = 50


def realise_by_legs(biped, Qs, Vs, As, com, zc):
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
        pin.forwardKinematics(m, d, biped.to_pin_order(Qs[k]), biped.to_pin_order(Vs[k]), biped.to_pin_order(As[k]))
        S_pose.append(pin.updateFramePlacement(m, d, fs).copy())
        S_vel[k] = pin.getFrameVelocity(m, d, fs, _LWA).vector
        S_acc[k] = pin.getFrameClassicalAcceleration(m, d, fs, _LWA).vector
    rows = [0, 2, 4]  # x, z, ω_y

    def jac(qp):
        pin.computeJointJacobians(m, d, qp)
        c = pin.centerOfMass(m, d, qp, False)
        Jc = biped.from_pin_order(pin.jacobianCenterOfMass(m, d, qp, False))
        Js = biped.from_pin_order(pin.getFrameJacobian(m, d, fs, _LWA))
        return c, np.vstack([Js[rows], Jc, lin])[:, cols]

    def residual(q, c, target_c, Mt):
        M = pin.updateFramePlacement(m, d, fs)
        ep = Mt.translation - M.translation
        er = pin.log3(Mt.rotation @ M.rotation.T)
        return np.concatenate([[ep[0], ep[2], er[1]], target_c - c, -lin @ q])

    def solve(q, target_c, Mt, where):
        for _ in range(_MAX_NEWTON):
            qp = biped.to_pin_order(q)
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
        qp = biped.to_pin_order(q)
        _, J = jac(qp)
        if np.linalg.cond(J) > 1e8:
            raise SolverError("the legs cannot carry the planned centre of mass here (a leg is "
                              "stretched straight: its Jacobian is singular)", time_index=k)
        v = np.zeros(biped.n)
        v[cols] = np.linalg.solve(J, np.concatenate([S_vel[k][rows], com[k, :, 1], [0.0, 0.0, 0.0]]))
        vp = biped.to_pin_order(v)
        pin.forwardKinematics(m, d, qp, vp, zero)
        sd = pin.getFrameClassicalAcceleration(m, d, fs, _LWA).vector
        pin.centerOfMass(m, d, qp, vp, zero)
        cd = d.acom[0]
        rhs = np.concatenate([S_acc[k][rows] - sd[rows], com[k, :, 2] - cd[:2], [-cd[2], 0.0, 0.0]])
        a = np.zeros(biped.n)
        a[cols] = np.linalg.solve(J, rhs)
        Q[k], V[k], A[k] = q, v, a
    return Q, V, A


def realise_by_trunk(biped, Q, V, A, com):
    """(``realise="trunk"``, for comparison only.) Trunk angles, rates and accelerations (q9, q10) that put the model's
    CoM on ``com`` (N, 2 axes, 3 = position, velocity, acceleration) horizontally; legs as given."""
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
            qp = biped.to_pin_order(q)
            c = pin.centerOfMass(m, d, qp)[:2]
            r = c - target
            if np.max(np.abs(r)) < 1e-12:
                break
            J = biped.from_pin_order(pin.jacobianCenterOfMass(m, d, qp))[:2][:, cols]
            q[cols] -= np.linalg.solve(J, r)
            if np.any(np.abs(q[cols]) > np.deg2rad(80)):
                raise SolverError("the trunk cannot carry the planned centre of mass (it would lean "
                                  "by more than 80°)", time_index=k)
        else:
            raise SolverError("placing the trunk on the planned centre of mass did not converge",
                              time_index=k)
        x = q[cols]
        qp = biped.to_pin_order(q)
        J = biped.from_pin_order(pin.jacobianCenterOfMass(m, d, qp))
        Jx = J[:2][:, cols]
        v = V[k].copy()
        v[cols] = 0.0
        vel = np.linalg.solve(Jx, com[k, :, 1] - J[:2] @ v)
        v[cols] = vel
        a = A[k].copy()
        a[cols] = 0.0
        pin.centerOfMass(m, d, qp, biped.to_pin_order(v), biped.to_pin_order(a))
        drift = d.acom[0][:2]
        a[cols] = np.linalg.solve(Jx, com[k, :, 2] - drift)
        Q[k], V[k], A[k] = q, v, a
    return Q, V, A


