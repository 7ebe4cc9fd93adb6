"""FROZEN COPY (tests only) of screwzmp/control/simulation.py before the split of issue 13:
the reference that tests/test_control_refactor.py holds the new plant/integrator/measurement
against. Do not edit.

Simulation of the 20-link biped in single support under the control of section 27.3
(seed 000, example 27.3.3): DC motors, local control with limited acceleration, global ZMP
feedback, and a unilateral foot contact whose ZMP is watched.

The model
---------
* **Mechanism**: ``load_biped("vukobratovic20")`` (Table 27.2), rigid-body dynamics by
  pinocchio's ABA.
* **Stance foot**: held flat on the ground by a *unilateral* contact. While the ZMP is strictly
  inside the sole and the normal force pushes, the contact can supply any moment and the
  unpowered joints q1, q2 stay at 0 (locked). The moment the ZMP reaches the sole's edge (or the
  foot would have to be pulled down), the foot can no longer stay flat: the mechanism starts to
  rotate about that edge (seed Figs. 27.3b, 27.4). The simulation reports ``tipped``, the time
  and the edge, and stops there: a flat-foot model beyond that instant would be pretending.
* **Actuators**: the eight joints of Table 27.3 (stance ankle q4, knee q5, hip q6; swing hip
  q11, knee q12, ankle q13; trunk q16, q15) are driven by the DC motors M1/M2 of eq. 27.34
  (:mod:`~screwzmp.control.actuators`): each adds its reflected rotor inertia to the mass matrix
  (pinocchio ``armature``) and the torque ``K_t i - B_m q̇``; the rotor currents are states.
  The other powered joints, which the seed leaves out of the subsystem modelling, are held at
  their (constant) nominal by ideal servos: they are locked in a reduced pinocchio model.
* **Control**, sampled every Δt with zero-order hold: nominal feed-forward u°(t) (the voltage
  that makes the motor follow the nominal in the nominal regime) plus the local law of eq. 27.37
  on each actuator (:mod:`~screwzmp.control.local`, time-optimal acceleration command with the
  bound Ω_max, the measured joint torque as force feedback), plus — optionally — the global ZMP
  feedback of eqs. 27.40-27.45 on the compensating joint (stance ankle q4 or stance hip q6)
  using the ZMP displacement measured by the three sole sensors A, B, C (eq. 27.39,
  :func:`screwzmp.zmp.sensors.three_sensor_deviation`, layout
  :data:`screwzmp.zmp.sensors.HUMAN_LAYOUT`). Sensors are read at the sample instants.
* **Integration**: classical fixed-step RK4 with the step equal to the sampling period Δt
  (default 1 ms). Justification: the control is piecewise constant on exactly these intervals,
  so a fixed step never straddles a control jump; the fastest modes of the closed system are the
  motors' electrical poles (|λ| ≲ 450 1/s, :meth:`DcActuator.poles`), so |λ Δt| ≤ 0.45, well
  inside RK4's stability region (|λΔt| < 2.78) with a local error of order (λΔt)^5/120 ≈ 1e-4
  of a fast transient. Checked against scipy's adaptive DOP853 (rtol 1e-10) under the same
  sampled inputs over 300 ms of the seed example: angles agree to 3e-9 rad, velocities to
  1e-6 rad/s, currents to 3e-3 A of 90 A (tests/test_control_simulation.py).

Deviations are always "actual minus nominal": Δq, Δq̇, Δi, ΔP (joint torque), ΔR (sensors).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import pinocchio as pin

from screwzmp.control.actuators import ACTUATOR_OF_JOINT_20LINK
from screwzmp.control.local import local_gains
from screwzmp.control.nominal import NominalHalfStep, nominal_half_step
from screwzmp.control.time_optimal import _proximate, time_optimal_control
from screwzmp.control.zmp_feedback import two_body_model, zmp_input, zmp_moment
from screwzmp.errors import InvalidInputError, ModelError
from screwzmp.progress import report
from screwzmp.zmp.sensors import HUMAN_LAYOUT, SensorLayout, three_sensor_deviation

__all__ = [
    "ACTUATED_JOINTS",
    "COMPENSATING_JOINTS",
    "SimulationResult",
    "sensor_forces",
    "simulate_half_step",
]

#: The actuated joints of the simulation (Table 27.3), in the order of the current/input arrays.
ACTUATED_JOINTS = ("q4", "q5", "q6", "q11", "q12", "q13", "q15", "q16")
#: The joints that may compensate the ZMP (seed Fig. 27.20).
COMPENSATING_JOINTS = {"ankle": "q4", "hip": "q6"}


def sensor_forces(force, moment, layout: SensorLayout = HUMAN_LAYOUT) -> np.ndarray:
    """The vertical forces (R_A, R_B, R_C) (N) that three sole sensors of ``layout`` (sole frame =
    world with origin under the ankle, foot flat) read under the ground wrench (``force`` (…, 3),
    ``moment`` about the origin (…, 3), world): the statically determinate solution of
    ``R_A + R_B + R_C = f_z``, ``Σ y_i R_i = m_x``, ``-Σ x_i R_i = m_y``. Returns (…, 3)."""
    f = np.asarray(force, dtype=float)
    m = np.asarray(moment, dtype=float)
    P = layout.positions()
    A = np.array([np.ones(3), P[:, 1], -P[:, 0]])
    rhs = np.stack([f[..., 2], m[..., 0], m[..., 1]], axis=-1)
    return np.linalg.solve(A, rhs[..., None])[..., 0] if rhs.ndim > 1 else np.linalg.solve(A, rhs)


@dataclass
class SimulationResult:
    """The outcome of :func:`simulate_half_step` (seed order for joint arrays, SI units).

    ``t`` (N,) s; ``q``, ``dq``, ``dq_dot`` (N, 20) angles and deviations from the nominal,
    ``v``, ``a`` (N, 20) the joint velocities and accelerations (rad/s, rad/s²);
    ``zmp`` (N, 3) the actual ZMP (world, on the ground), ``zmp_nominal`` (N, 3),
    ``zmp_deviation`` (N, 2) (Δx, Δy) actual minus nominal, ``zmp_measured_deviation`` (N, 2)
    from the sensors (eq. 27.39); ``margin`` (N,) distance from the ZMP to the nearest sole edge
    (negative outside); ``currents``, ``inputs``, ``torques`` (N, 8) rotor current (A), motor
    voltage (V), joint torque (N·m) of :data:`ACTUATED_JOINTS`; ``d_currents``, ``d_inputs``
    their deviations; ``zmp_input`` (N,) Δu_ZMP (V); ``sensors`` (N, 3) R_A, R_B, R_C (N);
    ``normal_force`` (N,); ``friction_ratio`` (N,) |f_xy|/f_z the contact must sustain (the
    foot is assumed not to slip: compare with the friction coefficient); ``tipped``,
    ``tip_time``, ``tip_edge``; ``parameters`` (dict).
    """

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    dq_dot: np.ndarray
    v: np.ndarray
    a: np.ndarray
    zmp: np.ndarray
    zmp_nominal: np.ndarray
    zmp_deviation: np.ndarray
    zmp_measured_deviation: np.ndarray
    margin: np.ndarray
    currents: np.ndarray
    inputs: np.ndarray
    torques: np.ndarray
    d_currents: np.ndarray
    d_inputs: np.ndarray
    zmp_input: np.ndarray
    sensors: np.ndarray
    normal_force: np.ndarray
    friction_ratio: np.ndarray
    tipped: bool
    tip_time: float | None
    tip_edge: str | None
    parameters: dict = field(default_factory=dict)
    joints: tuple = ACTUATED_JOINTS

    def summary(self) -> dict:
        """The figures the seed talks about: peak |Δq| of q4, q6, q15, their final values,
        peak and mean |ZMP deviation| (m), the smallest edge margin (m), tipped or not."""
        idx = {j: int(j[1:]) - 1 for j in ("q4", "q6", "q15")}
        dev = np.linalg.norm(self.zmp_deviation, axis=1)
        return {
            "tipped": self.tipped,
            "tip_time": self.tip_time,
            "tip_edge": self.tip_edge,
            "duration": float(self.t[-1]),
            "max_abs_dq": {j: float(np.max(np.abs(self.dq[:, k]))) for j, k in idx.items()},
            "final_dq": {j: float(self.dq[-1, k]) for j, k in idx.items()},
            "max_zmp_deviation": float(np.max(dev)),
            "mean_zmp_deviation": float(np.mean(dev)),
            "max_abs_dx": float(np.max(np.abs(self.zmp_deviation[:, 0]))),
            "min_margin": float(np.min(self.margin)),
            "max_friction_ratio": float(np.max(self.friction_ratio)),
        }

    def as_dict(self) -> dict:
        d = {k: getattr(self, k) for k in (
            "t", "q", "dq", "dq_dot", "v", "a", "zmp", "zmp_nominal", "zmp_deviation",
            "zmp_measured_deviation", "margin", "currents", "inputs", "torques", "d_currents",
            "d_inputs", "zmp_input", "sensors", "normal_force", "friction_ratio", "tipped", "tip_time", "tip_edge",
            "parameters")}
        d["joints"] = list(self.joints)
        d["summary"] = self.summary()
        return d


@dataclass(frozen=True)
class _Plant:
    """The reduced pinocchio model (actuated joints free, the rest locked at the nominal's
    constant values) and the index maps."""

    biped: object
    rmodel: pin.Model
    free_seed: np.ndarray      # (8,) seed indices of the actuated joints
    r_idx: np.ndarray          # (8,) their indices in the reduced q/v
    full_idx: np.ndarray       # (8,) their indices in the full pinocchio q/v
    q_locked_pin: np.ndarray   # full pinocchio q with the locked values
    Jm: np.ndarray
    Kt: np.ndarray
    Bm: np.ndarray
    a32: np.ndarray
    a33: np.ndarray
    b3: np.ndarray


@lru_cache(maxsize=8)
def _plant(nominal: NominalHalfStep) -> _Plant:
    from screwzmp.models import load_biped

    b = load_biped("vukobratovic20")
    m = b.model
    q0, _, _ = nominal(np.array([0.0]))
    locked_values = q0[0]
    free_seed = np.array([b.index(j) for j in ACTUATED_JOINTS])
    lock_ids = [m.getJointId(f"q{k + 1}") for k in range(b.n) if k not in set(free_seed.tolist())]
    q_full_pin = b.to_pin(locked_values)
    rmodel = pin.buildReducedModel(m, lock_ids, q_full_pin)
    rmodel.gravity = m.gravity
    r_idx = np.array([rmodel.joints[rmodel.getJointId(j)].idx_v for j in ACTUATED_JOINTS])
    full_idx = np.array([m.joints[m.getJointId(j)].idx_v for j in ACTUATED_JOINTS])
    acts = [ACTUATOR_OF_JOINT_20LINK[j] for j in ACTUATED_JOINTS]
    Jm = np.array([a.reflected_inertia for a in acts])
    arm = np.zeros(rmodel.nv)
    arm[r_idx] = Jm
    rmodel.armature = arm
    return _Plant(
        b, rmodel, free_seed, r_idx, full_idx, q_full_pin, Jm,
        np.array([a.torque_constant for a in acts]), np.array([a.viscous_friction for a in acts]),
        np.array([a.a32 for a in acts]), np.array([a.a33 for a in acts]), np.array([a.b3 for a in acts]),
    )


def _check(name, value, lo, hi, unit=""):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number", **{name: repr(value)}) from None
    if not (np.isfinite(v) and lo <= v <= hi):
        raise InvalidInputError(f"{name} must be between {lo} and {hi}{unit}", **{name: value})
    return v


def simulate_half_step(
    model: str = "vukobratovic20",
    disturbance: dict | None = None,
    omega_max: float = 5.0,
    omega_other: float | None = None,
    zmp_feedback: bool = True,
    k_zmp: float = 0.5,
    compensating_joint: str = "ankle",
    T: float = 0.75,
    dt: float = 1e-3,
    law: str = "proximate",
    bandwidth: float = 25.0,
    compensating_bandwidth: float = 3.0,
    force_feedback: bool = True,
    layout: SensorLayout = HUMAN_LAYOUT,
    stop_on_tip: bool = True,
    nominal: NominalHalfStep | None = None,
    progress=None,
) -> SimulationResult:
    """Simulate one single-support half-step of the 20-link biped (seed 000, example 27.3.3).

    ``disturbance``: initial angle deviations ``{"q15": 0.2}`` (rad, the default: the trunk
    leans back 0.2 rad; the nominal velocities and currents are kept). ``omega_max`` Ω_max
    (rad/s²) of the ankle q4 and the trunk q15 (the joints the seed varies), ``omega_other``
    that of the other actuated joints (default: the same). ``zmp_feedback``/``k_zmp``/``compensating_joint``
    ("ankle" = q4 or "hip" = q6): the global control of eqs. 27.40-27.45. ``T`` the half-step
    (s), ``dt`` the sampling and integration step (s). ``law``: ``"proximate"`` (default: the
    time-optimal switching parabola realised without chattering) or ``"bang-bang"`` (eq. 27.33
    literally, which chatters at the sampling rate); ``bandwidth`` its linear-zone natural
    frequency (rad/s) for every joint but the compensating one, which gets
    ``compensating_bandwidth`` (soft, default 3 rad/s) while the ZMP feedback is on: with a
    stiff local loop the ankle would refuse the accelerations the ZMP feedback asks of it.
    ``force_feedback``: the k4 ΔP term of eq. 27.37. ``stop_on_tip``: stop when the ZMP reaches
    the sole's edge (the flat-foot model ends there). ``progress(fraction, message)`` is called
    every 5 % (may raise Cancelled).
    """
    if model != "vukobratovic20":
        raise ModelError("the control example of seed 000 (27.3.3) uses the 20-link model "
                         "'vukobratovic20'", model=model)
    omega_max = _check("omega_max", omega_max, 0.1, 100.0, " rad/s²")
    omega_other = omega_max if omega_other is None else _check("omega_other", omega_other, 0.1, 100.0,
                                                                " rad/s²")
    k_zmp = _check("k_zmp", k_zmp, 0.0, 2.0)
    T = _check("T", T, 0.2, 3.0, " s")
    dt = _check("dt", dt, 1e-4, 5e-3, " s")
    bandwidth = _check("bandwidth", bandwidth, 1.0, 200.0, " rad/s")
    compensating_bandwidth = _check("compensating_bandwidth", compensating_bandwidth, 0.5, 200.0,
                                    " rad/s")
    if compensating_joint not in COMPENSATING_JOINTS:
        raise InvalidInputError('the compensating joint is "ankle" (q4) or "hip" (q6)',
                                compensating_joint=compensating_joint)
    if law not in ("proximate", "bang-bang"):
        raise InvalidInputError('the law is "proximate" or "bang-bang"', law=law)
    disturbance = {"q15": 0.2} if disturbance is None else dict(disturbance)
    for j, val in disturbance.items():
        if j not in ACTUATED_JOINTS:
            raise InvalidInputError(
                "a disturbance is an initial deviation of an actuated joint: "
                + ", ".join(ACTUATED_JOINTS), joint=j)
        _check(f"disturbance {j}", val, -0.6, 0.6, " rad")
    nominal = nominal_half_step(T) if nominal is None else nominal
    if abs(nominal.T - T) > 1e-12:
        raise InvalidInputError("the nominal's duration differs from T", T=T, nominal_T=nominal.T)

    pl = _plant(nominal)
    b = pl.biped
    fm, fd = b.model, b.model.createData()
    rm, rd = pl.rmodel, pl.rmodel.createData()
    acts = [ACTUATOR_OF_JOINT_20LINK[j] for j in ACTUATED_JOINTS]
    gains = [local_gains(a, dt) for a in acts]
    k2 = np.array([g.k2 for g in gains])
    k3 = np.array([g.k3 for g in gains])
    k4 = np.array([g.k4 for g in gains]) if force_feedback else np.zeros(8)
    dgain = np.array([g.d for g in gains])
    kc = ACTUATED_JOINTS.index(COMPENSATING_JOINTS[compensating_joint])
    bw = np.full(8, bandwidth)
    # seed 27.3.3: Ω_max is varied "for i = 4 (ankle) and i = 15 (trunk)"; the others get omega_other
    omega_vec = np.full(8, omega_other)
    omega_vec[[ACTUATED_JOINTS.index("q4"), ACTUATED_JOINTS.index("q15")]] = omega_max
    if zmp_feedback and k_zmp > 0:
        bw[kc] = compensating_bandwidth
    act_c = acts[kc]
    jid_c = fm.getJointId(COMPENSATING_JOINTS[compensating_joint])
    axis_c_local = np.asarray(b.table.link(int(COMPENSATING_JOINTS[compensating_joint][1:])).axis, float)
    j1 = b.model.getJointId("q1")
    R1 = fm.jointPlacements[j1].rotation.copy()  # q1 = q2 = 0 while the foot is flat
    p1 = fm.jointPlacements[j1].translation.copy()

    # ---- nominal on the sample grid ------------------------------------------------------
    N = int(round(T / dt))
    t = np.arange(N + 1) * dt
    qn, vn, an = nominal(t)
    fs = pl.free_seed
    Pn = b.inverse_dynamics(qn, vn, an)[:, fs]                 # mechanism torque (N·m)
    a22 = np.array([a.a22 for a in acts])
    a23 = np.array([a.a23 for a in acts])
    f2 = np.array([a.f2 for a in acts])
    i_n = (an[:, fs] - a22 * vn[:, fs] - f2 * Pn) / a23          # eq. 27.34, row 2
    # feed-forward: on [t_k, t_k+1] the current should go from i°_k to i°_k+1 (row 3, midpoint)
    vmid = 0.5 * (vn[1:, fs] + vn[:-1, fs])
    imid = 0.5 * (i_n[1:] + i_n[:-1])
    u_n = ((i_n[1:] - i_n[:-1]) / dt - pl.a32 * vmid - pl.a33 * imid) / pl.b3
    u_n = np.vstack([u_n, u_n[-1:]])
    fw, mw = b.ground_wrench_many(qn, vn, an)
    zmp_n = np.stack([-mw[:, 1] / fw[:, 2], mw[:, 0] / fw[:, 2], np.zeros(N + 1)], axis=1)
    Rn = sensor_forces(fw, mw, layout)
    # the sensors' statics (fz, mx, my) -> (R_A, R_B, R_C), and eq. 27.39 as a linear map
    # (ΔR_A, ΔR_B, ΔR_C) -> R_z (Δx, Δy) whose coefficients are read off G's formula
    # (screwzmp.zmp.sensors.three_sensor_deviation) once, so the loop stays cheap
    P3 = layout.positions()
    S_inv = np.linalg.inv(np.array([np.ones(3), P3[:, 1], -P3[:, 0]]))
    E = np.eye(3)
    D39 = three_sensor_deviation(E[0], E[1], E[2], np.ones(3), layout)[:, :2].T  # (2, 3)

    # ---- state ----------------------------------------------------------------------------
    qr = pin.neutral(rm)
    qr[pl.r_idx] = qn[0, fs]
    for j, val in disturbance.items():
        qr[pl.r_idx[ACTUATED_JOINTS.index(j)]] += float(val)
    vr = np.zeros(rm.nv)
    vr[pl.r_idx] = vn[0, fs]
    cur = i_n[0].copy()
    ri = pl.r_idx
    Jm, Kt, Bm, a32, a33, b3 = pl.Jm, pl.Kt, pl.Bm, pl.a32, pl.a33, pl.b3

    if rm.nq != rm.nv:  # pragma: no cover - every joint of the seed's models is revolute
        raise ModelError("the reduced model must have revolute joints only")
    tau = np.zeros(rm.nv)
    aba = pin.aba

    def accel(q, v, i):
        tau[ri] = Kt * i - Bm * v[ri]
        return aba(rm, rd, q, v, tau).copy()

    # ---- outputs ----------------------------------------------------------------------------
    out_q = qn.copy()
    out_v = vn.copy()
    out_a = an.copy()
    zmp = np.empty((N + 1, 3))
    zmp_meas = np.empty((N + 1, 2))
    margin = np.empty(N + 1)
    cur_o = np.empty((N + 1, 8))
    u_o = np.empty((N + 1, 8))
    tq_o = np.empty((N + 1, 8))
    uz_o = np.zeros(N + 1)
    sens_o = np.empty((N + 1, 3))
    fz_o = np.empty(N + 1)
    mu_o = np.empty(N + 1)
    sole = b.sole
    x_lo, x_hi, y_hi = -sole["heel"], sole["toe"], 0.5 * sole["width"]
    qfull = pl.q_locked_pin.copy()
    vfull = np.zeros(fm.nv)
    afull = np.zeros(fm.nv)
    tipped, t_tip, edge = False, None, None
    dqd_prev = vr[ri] - vn[0, fs]
    last = N
    step_report = max(1, N // 20)

    for k in range(N + 1):
        # -- measure: acceleration, joint torques, ground wrench, ZMP, sensors ----------------
        a = accel(qr, vr, cur)
        P = Kt * cur - Bm * vr[ri] - Jm * a[ri]               # torque delivered to the links
        qfull[pl.full_idx] = qr[ri]
        vfull[pl.full_idx] = vr[ri]
        afull[pl.full_idx] = a[ri]
        pin.rnea(fm, fd, qfull, vfull, afull)
        f6 = fd.f[j1].vector
        force = R1 @ f6[:3]
        moment = R1 @ f6[3:] + (p1[1] * force[2] - p1[2] * force[1],
                                p1[2] * force[0] - p1[0] * force[2],
                                p1[0] * force[1] - p1[1] * force[0])
        fz = force[2]
        fz_o[k] = fz
        mu_o[k] = np.hypot(force[0], force[1]) / fz if fz > 0 else np.inf
        out_q[k, fs] = qr[ri]
        out_v[k, fs] = vr[ri]
        out_a[k, fs] = a[ri]
        cur_o[k] = cur
        tq_o[k] = P
        Rs = S_inv @ np.array((fz, moment[0], moment[1]))
        sens_o[k] = Rs
        if fz > 0:
            zx, zy = -moment[1] / fz, moment[0] / fz
            margin[k] = min(zx - x_lo, x_hi - zx, y_hi - zy, zy + y_hi)
            zmp_meas[k] = (D39 @ (Rs - Rn[k])) / fz                      # eq. 27.39
        else:
            zx = zy = np.nan
            margin[k] = -np.inf
            zmp_meas[k] = np.nan
        zmp[k] = (zx, zy, 0.0)
        if margin[k] <= 0 and not tipped:
            tipped, t_tip = True, float(t[k])
            if not fz > 0:
                edge = "lift-off (the ground would have to pull)"
            else:
                d = {"heel": zx - x_lo, "toe": x_hi - zx, "outer (right) edge": zy + y_hi,
                     "inner (left) edge": y_hi - zy}
                edge = min(d, key=d.get)
            if stop_on_tip:
                last = k
                u_o[k] = u_n[k]
                break
        if k == N:
            u_o[k] = u_n[k]
            break
        # -- control (eq. 27.37 + 27.45) -------------------------------------------------------
        dq = qr[ri] - qn[k, fs]
        dqd = vr[ri] - vn[k, fs]
        di = cur - i_n[k]
        dP = P - Pn[k]
        if law == "proximate":
            ustar = _proximate(dq, dqd, omega_vec, bw)
        else:
            ustar = time_optimal_control(dq, dqd, omega_vec)
        du = k2 * dqd + k3 * di + k4 * dP + ustar / dgain
        if zmp_feedback and fz > 0 and k_zmp > 0:
            # the two-body model of Fig. 27.20 at the present state, O = nominal ZMP
            # (pinocchio's rnea leaves data.oMi alone; crba gives the subtree inertia Ycrb)
            pin.crba(fm, fd, qfull)
            pin.forwardKinematics(fm, fd, qfull)
            Mk = fd.oMi[jid_c]
            Y = Mk.act(fd.Ycrb[jid_c])
            axis = Mk.rotation @ axis_c_local
            tb = two_body_model(axis, Mk.translation, Y.mass, Y.lever, Y.inertia, zmp_n[k])
            Mz = zmp_moment(axis, fz, zmp_meas[k])
            dPz = Mz * tb.gain                                              # eq. 27.40
            dqdd = (dqd[kc] - dqd_prev[kc]) / dt
            uz = zmp_input(act_c, dt, dqd[kc], dqdd, di[kc], dP[kc], dPz, du[kc], tb.J, k_zmp)
            du[kc] += uz
            uz_o[k] = uz
        dqd_prev = dqd
        u = u_n[k] + du
        u_o[k] = u
        # -- integrate one sample (RK4, zero-order hold) --------------------------------------
        # (revolute joints only: q integrates as q + v h)
        h = dt
        i1 = a32 * vr[ri] + a33 * cur + b3 * u
        v2 = vr + a * (h / 2)
        c2 = cur + i1 * (h / 2)
        a2 = accel(qr + vr * (h / 2), v2, c2)
        i2 = a32 * v2[ri] + a33 * c2 + b3 * u
        v3 = vr + a2 * (h / 2)
        c3 = cur + i2 * (h / 2)
        a3 = accel(qr + v2 * (h / 2), v3, c3)
        i3 = a32 * v3[ri] + a33 * c3 + b3 * u
        v4 = vr + a3 * h
        c4 = cur + i3 * h
        a4 = accel(qr + v3 * h, v4, c4)
        i4 = a32 * v4[ri] + a33 * c4 + b3 * u
        qr = qr + (vr + 2 * v2 + 2 * v3 + v4) * (h / 6)
        vr = vr + (a + 2 * a2 + 2 * a3 + a4) * (h / 6)
        cur = cur + (i1 + 2 * i2 + 2 * i3 + i4) * (h / 6)
        if not np.all(np.isfinite(vr)):
            raise InvalidInputError("the simulation diverged (non-finite state)", t=float(t[k]))
        if k % step_report == 0:
            report(progress, k / N, f"t = {t[k]:.3f} s of {T:.2f} s")

    n_out = last + 1
    sl = slice(0, n_out)
    res = SimulationResult(
        t=t[sl], q=out_q[sl], dq=out_q[sl] - qn[sl], dq_dot=out_v[sl] - vn[sl],
        v=out_v[sl], a=out_a[sl], zmp=zmp[sl],
        zmp_nominal=zmp_n[sl], zmp_deviation=zmp[sl, :2] - zmp_n[sl, :2],
        zmp_measured_deviation=zmp_meas[sl], margin=margin[sl], currents=cur_o[sl],
        inputs=u_o[sl], torques=tq_o[sl], d_currents=cur_o[sl] - i_n[sl],
        d_inputs=u_o[sl] - u_n[sl], zmp_input=uz_o[sl], sensors=sens_o[sl],
        normal_force=fz_o[sl], friction_ratio=mu_o[sl], tipped=tipped, tip_time=t_tip, tip_edge=edge,
        parameters={
            "model": model, "disturbance": disturbance, "omega_max": omega_max,
            "omega_other": omega_other,
            "zmp_feedback": bool(zmp_feedback), "k_zmp": k_zmp,
            "compensating_joint": compensating_joint,
            "compensating_joint_name": COMPENSATING_JOINTS[compensating_joint], "T": T, "dt": dt,
            "law": law, "bandwidth": bandwidth,
            "compensating_bandwidth": compensating_bandwidth, "force_feedback": bool(force_feedback),
            "sensor_layout": {"d1": layout.d1, "d2": layout.d2, "s": layout.s},
            "sole": {"x_min": x_lo, "x_max": x_hi, "y_min": -y_hi, "y_max": y_hi},
            "nominal": {"gamma": nominal.gamma, "p": nominal.p, "X": nominal.X,
                        "swing": nominal.swing},
        },
    )
    report(progress, 1.0, "tipped" if tipped else "done")
    return res
