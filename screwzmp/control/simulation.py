"""Simulation of the 20-link biped in single support under the control of section 27.3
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
  and the edge, and the flat-foot model stops there (a flat-foot model beyond that instant
  would be pretending); with ``stop_on_tip=False`` the run goes on with the mechanism rotating
  about that edge (:mod:`~screwzmp.control.tipping`) and, when the sole slaps back onto the
  ground (a plastic impact through the hinge), flat-footed again — as many times as it happens.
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
  (default 1 ms), :func:`~screwzmp.control.integrator.rk4_step` (why, and the check against
  scipy's DOP853: that module).

The pieces: :mod:`~screwzmp.control.plant` (the reduced model with the motors, its state
derivative), :mod:`~screwzmp.control.integrator` (one RK4 step),
:mod:`~screwzmp.control.measurement` (the model's ground wrench, the ZMP, the sole's
``SupportPolygon``, the sensors), :mod:`~screwzmp.control.controller` (eqs. 27.33, 27.37,
27.40-27.45 in the chosen reading), :mod:`~screwzmp.control.settings` (the parameters and the
readings). :func:`simulate` puts them together; :func:`simulate_half_step` is the same with the
parameters as keywords.

Deviations are always "actual minus nominal": Δq, Δq̇, Δi, ΔP (joint torque), ΔR (sensors).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from screwzmp.checks import renamed
from screwzmp.control.controller import HalfStepController
from screwzmp.control.integrator import rk4_step
from screwzmp.control.measurement import StanceFootSensing, sensor_forces
from screwzmp.control.nominal import NominalHalfStep, nominal_half_step
from screwzmp.control.plant import HalfStepPlant, PrescribedPlant, half_step_plant
from screwzmp.control.settings import ACTUATED_JOINTS, COMPENSATING_JOINTS, HalfStepSettings
from screwzmp.control.tipping import EDGE_JOINT, FALL_ANGLE, edge_plant
from screwzmp.errors import InvalidInputError
from screwzmp.progress import report
from screwzmp.zmp.sensors import HUMAN_LAYOUT, SensorLayout

if TYPE_CHECKING:
    from screwzmp.models.biped import Biped

__all__ = [
    "ACTUATED_JOINTS",
    "COMPENSATING_JOINTS",
    "NominalSamples",
    "SimulationResult",
    "nominal_samples",
    "plant_for",
    "sensor_forces",
    "simulate",
    "simulate_half_step",
    "subsample_series",
]


@dataclass
class SimulationResult:
    """The outcome of :func:`simulate` (seed order for joint arrays, SI units).

    ``t`` (N,) s; ``q``, ``dq``, ``dq_dot`` (N, 20) angles and deviations from the nominal,
    ``v``, ``a`` (N, 20) the joint velocities and accelerations (rad/s, rad/s²);
    ``zmp`` (N, 3) the actual ZMP (world, on the ground), ``zmp_nominal`` (N, 3),
    ``zmp_deviation`` (N, 2) (Δx, Δy) actual minus nominal, ``zmp_measured_deviation`` (N, 2)
    from the sensors (eq. 27.39); ``margin`` (N,) signed distance from the ZMP to the sole's
    polygon (negative outside); ``currents``, ``inputs``, ``torques`` (N, 8) rotor current (A),
    motor voltage (V), joint torque (N·m) of :data:`ACTUATED_JOINTS`; ``d_currents``,
    ``d_inputs`` their deviations; ``zmp_input`` (N,) Δu_ZMP (V); ``sensors`` (N, 3) R_A, R_B,
    R_C (N); ``normal_force`` (N,); ``friction_ratio`` (N,) |f_xy|/f_z the contact must sustain
    (the foot is assumed not to slip: compare with the friction coefficient); ``tipped``,
    ``tip_time``, ``tip_edge``; ``parameters`` (dict). With ``stop_on_tip=False`` the run goes
    on after the tip with the foot rotating about that edge: ``foot_angle`` (N,) its rotation φ
    (rad, 0 while flat; also added to the hinge's column q2 or q1 of ``q``, ``dq`` — a rotation
    about the edge, not about O), ``after_tip`` why that phase ended; the ZMP then sits on the
    edge (margin ≈ 0).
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
    foot_angle: np.ndarray | None = None
    after_tip: str | None = None

    def summary(self) -> dict:
        """The figures the seed talks about: peak |Δq| of q4, q6, q15, their final values,
        peak and mean |ZMP deviation| (m), the smallest edge margin (m), tipped or not;
        ``ankle_drift`` = max |Δq4| (rad), the ankle's departure from its nominal."""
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
            "ankle_drift": float(np.max(np.abs(self.dq[:, 3]))),
        }

    def as_dict(self, every: int = 1) -> dict:
        """The result's arrays and scalars by name (the JSON answer of ``POST /api/control``).

        ``every`` > 1 keeps one sample in ``every`` of the time series, and the last one
        (:func:`subsample_series`); the ``summary`` is always that of the full run.
        """
        d = {k: getattr(self, k) for k in (
            "t", "q", "dq", "dq_dot", "v", "a", "zmp", "zmp_nominal", "zmp_deviation",
            "zmp_measured_deviation", "margin", "currents", "inputs", "torques", "d_currents",
            "d_inputs", "zmp_input", "sensors", "normal_force", "friction_ratio", "tipped",
            "tip_time", "tip_edge", "parameters", "foot_angle", "after_tip")}
        d["joints"] = list(self.joints)
        d["summary"] = self.summary()
        return subsample_series(d, len(self.t), every)


def subsample_series(series: dict, n: int, every: int) -> dict:
    """Thin the time series of ``series`` for an answer: one sample in ``every``.

    The time series are the NumPy arrays of ``series`` whose first axis has length ``n`` (one
    row per sample); they keep samples 0, ``every``, 2 ``every``, ... and always the last one
    (``n - 1``), so a thinned series still ends where the run ends. Every other value is kept
    as it is; ``every`` = 1 keeps all samples. Returns a new dict with the same keys (``series``
    is not modified).
    """
    out = dict(series)
    if every > 1:
        idx = np.unique(np.r_[np.arange(0, n, every), n - 1])
        for key, val in series.items():
            if isinstance(val, np.ndarray) and val.shape[:1] == (n,):
                out[key] = val[idx]
    return out


def plant_for(nominal, biped=None) -> HalfStepPlant:
    """The plant of ``biped`` (default ``load_biped("vukobratovic20")``) whose locked joints
    hold the nominal's values at t = 0."""
    q0, _, _ = nominal(np.array([0.0]))
    return half_step_plant(tuple(float(x) for x in q0[0]), biped)


@dataclass(frozen=True)
class NominalSamples:
    """The nominal on the sample grid ``t`` (N+1,): ``q``, ``v``, ``a`` (N+1, 20) seed order;
    in plant order (N+1, 8): ``q_p``, ``v_p``, ``torque`` P° (N·m, inverse dynamics),
    ``current`` i° (eq. 27.34 row 2), ``input`` u° (V, the feed-forward: on [t_k, t_k+1] the
    current goes from i°_k to i°_k+1, row 3 at the midpoint); ``zmp`` (N+1, 3) nominal ZMP,
    ``sensors`` (N+1, 3) nominal readings R°_A, R°_B, R°_C."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    q_p: np.ndarray
    v_p: np.ndarray
    torque: np.ndarray
    current: np.ndarray
    input: np.ndarray
    zmp: np.ndarray
    sensors: np.ndarray


def nominal_samples(plant: HalfStepPlant, nominal, dt: float, layout: SensorLayout) -> NominalSamples:
    """Sample ``nominal`` every ``dt`` over its duration and derive the nominal inputs.

    The samples of the last few (plant, nominal, dt, layout) are kept (read-only arrays): the
    inverse dynamics and ground wrenches of 751 nominal states cost ~16 ms, a tenth of a whole
    run, and the gain curves run the same nominal 36 times."""
    try:
        return _nominal_samples_cached(plant, nominal, float(dt), layout)
    except TypeError:  # an unhashable nominal or layout: no cache
        return _nominal_samples(plant, nominal, dt, layout)


@lru_cache(maxsize=8)
def _nominal_samples_cached(plant, nominal, dt, layout) -> NominalSamples:
    out = _nominal_samples(plant, nominal, dt, layout)
    for f in fields(out):
        getattr(out, f.name).setflags(write=False)
    return out


def _nominal_samples(plant: HalfStepPlant, nominal, dt: float, layout: SensorLayout) -> NominalSamples:
    b = plant.biped
    N = int(round(nominal.half_step / dt))
    t = np.arange(N + 1) * dt
    qn, vn, an = nominal(t)
    si = plant.seed_index
    Pn = b.inverse_dynamics(qn, vn, an)[:, si]
    i_n = plant.currents_for(an[:, si], vn[:, si], Pn)
    vmid = 0.5 * (vn[1:, si] + vn[:-1, si])
    imid = 0.5 * (i_n[1:] + i_n[:-1])
    u_n = ((i_n[1:] - i_n[:-1]) / dt - plant.a32 * vmid - plant.a33 * imid) / plant.b3
    u_n = np.vstack([u_n, u_n[-1:]])
    fw, mw = b.ground_wrench_many(qn, vn, an)
    zmp_n = np.stack([-mw[:, 1] / fw[:, 2], mw[:, 0] / fw[:, 2], np.zeros(N + 1)], axis=1)
    return NominalSamples(t, qn, vn, an, qn[:, si], vn[:, si], Pn, i_n, u_n, zmp_n,
                          sensor_forces(fw, mw, layout))


@dataclass
class _Run:
    """One half-step run: its settings, plant, sensing, nominal samples and controller, and
    the per-sample outputs the phases fill in place (state X, acceleration A, input u, ZMP,
    measured ZMP deviation, ZMP input, sensor readings, ground force, the foot's rotation
    about an edge and the joint that carries it)."""

    st: HalfStepSettings
    plant: HalfStepPlant
    sensing: StanceFootSensing
    nom: NominalSamples
    ctrl: HalfStepController
    progress: object
    X: np.ndarray
    A: np.ndarray
    u_o: np.ndarray
    zmp: np.ndarray
    zmp_meas: np.ndarray
    uz_o: np.ndarray
    sens_o: np.ndarray
    force_o: np.ndarray
    foot: np.ndarray
    foot_joint: np.ndarray

    @property
    def N(self) -> int:
        """The number of control periods (samples 0..N)."""
        return len(self.nom.t) - 1


def _start(st: HalfStepSettings, nominal, progress) -> _Run:
    """The plant (prescribing the joints outside Table 27.3 when the nominal moves them), the
    sensing, the nominal samples, the controller and the empty outputs."""
    plant = plant_for(nominal, st.biped)
    sensing = StanceFootSensing(plant.biped, st.layout)
    nom = nominal_samples(plant, nominal, st.dt, st.layout)
    ctrl = HalfStepController(plant, st)
    n = plant.n
    N = len(nom.t) - 1
    others = np.setdiff1d(np.arange(plant.biped.n), plant.seed_index)
    if np.max(np.ptp(nom.q[:, others], axis=0)) > 1e-9:
        # the nominal moves joints outside Table 27.3 (the synthesised gait's lateral sway):
        # prescribe them instead of locking them
        plant = PrescribedPlant(plant, nominal, st.dt, N)
    return _Run(st, plant, sensing, nom, ctrl, progress, np.empty((N + 1, 3 * n)),
                np.empty((N + 1, n)), np.empty((N + 1, n)), np.zeros((N + 1, 3)),
                np.empty((N + 1, 2)), np.zeros(N + 1), np.empty((N + 1, 3)), np.empty((N + 1, 3)),
                np.zeros(N + 1), np.full(N + 1, -1))


def _flat_phase(run: _Run, k_start: int, x: np.ndarray):
    """The flat-foot phase from sample ``k_start`` at state ``x`` (24,): measure (acceleration,
    joint torques, ground wrench, ZMP, sensors), control (eq. 27.37 + 27.45), integrate one
    sample (RK4, zero-order hold; k1 is the measured derivative). Returns (last sample, the
    edge the ZMP reached or None, the state there)."""
    plant, nom, st = run.plant, run.nom, run.st
    X, A, u_o, zmp, zmp_meas, uz_o = run.X, run.A, run.u_o, run.zmp, run.zmp_meas, run.uz_o
    sens_o, force_o, sensing, ctrl, progress = run.sens_o, run.force_o, run.sensing, run.ctrl, run.progress
    n, N, dt = plant.n, run.N, st.dt
    tv = plant.time_varying
    xn = np.hstack((nom.q_p, nom.v_p, nom.current))
    qf = plant.q_locked.copy()
    vf = np.zeros_like(qf)
    af = np.zeros_like(qf)
    fi = plant.full_index
    rd = plant.new_data()
    step_report = max(1, N // 20)
    deriv = plant.derivative_bu
    rhs = plant.rhs
    W_arm = plant.W[n:]          # (8, 16): a32 q̇ + a33 i from (q̇; i)
    b3 = plant.b3
    read = sensing.read
    for k in range(k_start, N + 1):
        X[k] = x
        q, v = x[:n], x[n:2 * n]
        a, P = plant.measure(rd, x, 2 * k)
        A[k] = a
        if tv:
            Qf, Vf, Af = plant.full_state(2 * k, q, v, a)
        else:
            qf[fi], vf[fi], af[fi] = q, v, a
            Qf, Vf, Af = qf, vf, af
        r = read(Qf, Vf, Af, nom.sensors[k])
        zmp[k, :2] = r.zmp
        zmp_meas[k] = r.measured_deviation
        sens_o[k] = r.sensors
        force_o[k] = r.force
        if r.margin <= 0:
            u_o[k] = nom.input[k]
            return k, sensing.edge(r.zmp, r.fz), x
        if k == N:
            u_o[k] = nom.input[k]
            return k, None, x
        dx = x - xn[k]
        du, uz = ctrl(q, dx[:n], dx[n:2 * n], dx[2 * n:], P - nom.torque[k],
                      r.fz, r.measured_deviation, nom.zmp[k])
        u = nom.input[k] + du
        u_o[k] = u
        uz_o[k] = uz
        bu = b3 * u
        k1 = np.concatenate((v, a, W_arm @ x[n:] + bu))
        if tv:
            j = 2 * k
            x = rk4_step(lambda y: rhs(rd, y, bu, j), x, dt, k1, lambda y: rhs(rd, y, bu, j + 1),
                         lambda y: rhs(rd, y, bu, j + 2))
        else:
            x = rk4_step(lambda y: deriv(rd, y, bu), x, dt, k1)
        if not math.isfinite(x @ x):
            raise InvalidInputError("the simulation diverged (non-finite state)", t=float(nom.t[k]))
        if k % step_report == 0:
            report(progress, k / N, f"t = {nom.t[k]:.3f} s of {st.half_step:.2f} s")
    return N, None, x  # pragma: no cover - the loop returns


def simulate(settings: HalfStepSettings, nominal=None, progress=None) -> SimulationResult:
    """Simulate one single-support half-step of the 20-link biped (seed 000, example 27.3.3)
    under ``settings`` (:class:`~screwzmp.control.settings.HalfStepSettings`; its ``model``, a
    :class:`~screwzmp.models.biped.Biped` or a name, is the mechanism simulated) around
    ``nominal`` (default: :func:`~screwzmp.control.nominal.nominal_half_step` of duration T;
    any object with ``T``, ``__call__(t) -> (q, v, a)`` (N, 20) and ``describe()``).
    ``progress(fraction, message)`` is called every 5 % (may raise Cancelled).

    Phases: flat foot (:func:`_flat_phase`); when the ZMP reaches an edge, either the end
    (``stop_on_tip``) or the foot rotating about that edge (:func:`_on_the_edge`) until it
    lands flat again (then flat foot again), falls, lifts off or the half-step ends."""
    st = settings
    nominal = nominal_half_step(st.half_step) if nominal is None else nominal
    if abs(nominal.half_step - st.half_step) > 1e-12:
        raise InvalidInputError("the nominal's duration differs from the half-step's",
                                half_step=st.half_step, nominal_half_step=nominal.half_step)
    run = _start(st, nominal, progress)
    plant, nom, N = run.plant, run.nom, run.N
    # initial state (plant order): disturbed angles, nominal velocities and currents
    q0 = nom.q_p[0].copy()
    for j, val in st.disturbance.items():
        q0[plant.index(j)] += val
    x = np.concatenate((q0, nom.v_p[0], nom.current[0]))
    tipped, t_tip, edge = False, None, None
    events = []
    k_start = 0
    while True:
        last, reached, x = _flat_phase(run, k_start, x)
        if reached is None:
            break
        if not tipped:
            tipped, t_tip, edge = True, float(nom.t[last]), reached
        if st.stop_on_tip or reached not in EDGE_JOINT:
            break
        k_edge = last
        last, why, landed = _on_the_edge(run, reached, x, last)
        run.foot_joint[k_edge:last + 1] = plant.biped.index(EDGE_JOINT[reached][0])
        events.append(f"on the {reached} from {nom.t[k_edge]:.3f} s: {why}")
        if landed is None or last >= N:
            break
        x, k_start = landed, last + 1
    res = _finish(run, nominal, last + 1, tipped, t_tip, edge)
    res.after_tip = "; ".join(events) if events else None
    report(progress, 1.0, "tipped" if tipped else "done")
    return res


def _finish(run: _Run, nominal, m: int, tipped, t_tip, edge) -> SimulationResult:
    """The result of the first ``m`` samples, the foot's rotation added to the edge's joint."""
    n = run.plant.n
    Xs = run.X[:m]
    Q, V, I = Xs[:, :n], Xs[:, n:2 * n], Xs[:, 2 * n:]
    tq = run.plant.joint_torque(V, I, run.A[:m])
    res = _result(run.plant, run.nom, run.st, nominal, run.sensing, m, Q, V, run.A, I, run.u_o,
                  tq, run.zmp, run.zmp_meas, run.uz_o, run.sens_o, run.force_o, tipped, t_tip, edge)
    foot, foot_joint = run.foot, run.foot_joint
    res.foot_angle = foot[:m]
    on = np.nonzero(foot_joint[:m] >= 0)[0]
    res.q[on, foot_joint[on]] += foot[on]
    res.dq[on, foot_joint[on]] += foot[on]
    return res


def _on_the_edge(run: _Run, edge: str, x: np.ndarray, k0: int) -> tuple[int, str, np.ndarray | None]:
    """Go on from the tip sample ``k0`` (flat-foot state ``x``) with the mechanism rotating about
    ``edge`` (:mod:`~screwzmp.control.tipping`), same controller; fill the outputs in place.
    Returns (last sample, why the edge phase ended, the flat-foot state after a landing or
    None)."""
    plant, nom, st, sensing, ctrl = run.plant, run.nom, run.st, run.sensing, run.ctrl
    X, A, u_o, zmp, zmp_meas, uz_o = run.X, run.A, run.u_o, run.zmp, run.zmp_meas, run.uz_o
    sens_o, force_o, foot, progress = run.sens_o, run.force_o, run.foot, run.progress
    if plant.time_varying:  # after the tip, the prescribed joints stay where they were
        plant = half_step_plant(tuple(float(v) for v in nom.q[k0]), plant.biped)
    ep = edge_plant(plant, edge)
    ed = ep.new_data()
    y = ep.flat_state(x)
    n = plant.n
    N = len(nom.t) - 1
    deriv = ep.derivative_bu
    b3 = plant.b3
    xn = np.hstack((nom.q_p, nom.v_p, nom.current))
    why = "the half-step ended with the foot on its edge"
    landed = None
    k = k0
    for k in range(k0, N + 1):
        if k > k0 and ep.lift_sign * y[0] < 0:
            why = (f"the foot landed flat again at t = {nom.t[k]:.3f} s (plastic impact, "
                   "flat foot again)")
            landed = _plastic_landing(ep, ed, y)
            k -= 1
            break
        if abs(y[0]) > FALL_ANGLE:
            why = f"the foot turned beyond {FALL_ANGLE} rad at t = {nom.t[k]:.3f} s: the biped falls"
            k -= 1
            break
        a9, P = ep.measure(ed, y)
        force, moment = ep.ground_wrench(ed, y, a9)
        r = sensing.reading(force, moment, nom.sensors[k])
        if not r.fz > 0:
            why = f"the foot left the ground at t = {nom.t[k]:.3f} s"
            k -= 1
            break
        if r.margin < -1e-9:
            why = (f"the centre of pressure left the {edge} at a corner at t = {nom.t[k]:.3f} s: "
                   "the foot would turn about that corner (not modelled, the run ends)")
            k -= 1
            break
        xs = np.concatenate((y[1:9], y[10:18], y[18:]))
        X[k], A[k], foot[k] = xs, a9[1:], y[0]
        zmp[k, :2] = r.zmp
        zmp_meas[k] = r.measured_deviation
        sens_o[k] = r.sensors
        force_o[k] = r.force
        if k == N:
            u_o[k] = nom.input[k]
            break
        dx = xs - xn[k]
        du, uz = ctrl(xs[:n], dx[:n], dx[n:2 * n], dx[2 * n:], P - nom.torque[k], r.fz,
                      r.measured_deviation, nom.zmp[k])
        u = nom.input[k] + du
        u_o[k], uz_o[k] = u, uz
        bu = b3 * u
        y = rk4_step(lambda z: deriv(ed, z, bu), y, st.dt)
        if not math.isfinite(y @ y):
            raise InvalidInputError("the simulation diverged (non-finite state)", t=float(nom.t[k]))
        if k % max(1, N // 20) == 0:
            report(progress, k / N, f"on the {edge}: t = {nom.t[k]:.3f} s")
    u_o[k] = nom.input[k] if k == N else u_o[k]
    return k, why, landed


def _plastic_landing(ep, data, y) -> np.ndarray:
    """The flat-foot state (24,) just after the sole slaps back onto the ground: a plastic
    impact that stops the hinge (φ̇⁺ = 0) with the impulse the ground gives through it; the
    velocities jump by ``Δv = -M⁻¹ e₀ φ̇⁻ / (M⁻¹)₀₀`` (M the edge model's mass matrix with the
    rotors, e₀ the hinge's direction), angles and currents are continuous (φ → 0)."""
    M = pin.crba(ep.rmodel, data, y[:9])
    w = np.linalg.solve(M, np.eye(9)[0])
    v = y[9:18] - w * (y[9] / w[0])
    return np.concatenate((y[1:9], v[1:], y[18:]))


def _result(plant, nom, st, nominal, sensing, m, Q, V, A, cur_o, u_o, tq_o, zmp, zmp_meas, uz_o,
            sens_o, force_o, tipped, t_tip, edge) -> SimulationResult:
    """Assemble the outputs of the first ``m`` samples (plant order → seed and output order)."""
    sl = slice(0, m)
    si, out = plant.seed_index, plant.to_output
    q, v, a = nom.q[sl].copy(), nom.v[sl].copy(), nom.a[sl].copy()
    q[:, si], v[:, si], a[:, si] = Q[sl], V[sl], A[sl]
    fz = force_o[sl, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        mu = np.where(fz > 0, np.hypot(force_o[sl, 0], force_o[sl, 1]) / fz, np.inf)
    zmp = zmp[sl]
    zmp[~(fz > 0)] = np.nan
    cur, inp = cur_o[sl][:, out], u_o[sl][:, out]
    tq_o = tq_o[sl]
    sole = plant.biped.sole
    params = st.as_dict()
    params["sensor_layout"] = params.pop("layout")
    params["sole"] = {"x_min": -sole["heel"], "x_max": sole["toe"], "y_min": -0.5 * sole["width"],
                      "y_max": 0.5 * sole["width"]}
    params["nominal"] = nominal.describe() if hasattr(nominal, "describe") else {"kind": type(nominal).__name__}
    return SimulationResult(
        t=nom.t[sl].copy(), q=q, dq=q - nom.q[sl], dq_dot=v - nom.v[sl], v=v, a=a, zmp=zmp,
        zmp_nominal=nom.zmp[sl].copy(), zmp_deviation=zmp[:, :2] - nom.zmp[sl, :2],
        zmp_measured_deviation=zmp_meas[sl], margin=sensing.margins(zmp), currents=cur,
        inputs=inp, torques=tq_o[:, out], d_currents=cur - nom.current[sl][:, out],
        d_inputs=inp - nom.input[sl][:, out], zmp_input=uz_o[sl], sensors=sens_o[sl],
        normal_force=fz, friction_ratio=mu, tipped=tipped, tip_time=t_tip, tip_edge=edge,
        parameters=params,
    )


def simulate_half_step(
    model: str | Biped = "vukobratovic20",
    disturbance: dict | None = None,
    omega_max: float = 5.0,
    omega_other: float | None = None,
    zmp_feedback: bool = True,
    k_zmp: float = 0.5,
    compensating_joint: str = "ankle",
    half_step: float = 0.75,
    dt: float = 1e-3,
    law: str = "proximate",
    bandwidth: float = 25.0,
    compensating_bandwidth: float = 3.0,
    force_feedback: bool = True,
    layout: SensorLayout = HUMAN_LAYOUT,
    stop_on_tip: bool = True,
    nominal: NominalHalfStep | None = None,
    progress=None,
    acceleration: str = "measured",
    local_on_compensating: bool = True,
    T: float | None = None,
) -> SimulationResult:
    """:func:`simulate` with the fields of :class:`~screwzmp.control.settings.HalfStepSettings`
    as keywords (their meaning is documented there; ``disturbance=None`` is the seed's
    ``{"q15": 0.2}``). ``model`` is the 20-link biped, as everywhere in the library a
    :class:`~screwzmp.models.biped.Biped` or, for convenience, its name (resolved with
    :func:`~screwzmp.models.biped.load_biped`). ``half_step`` is the settings' ``T``, the
    half-step's duration (s); ``T=`` is its deprecated old name."""
    half_step = renamed(half_step, T, "half_step", "T", 0.75)
    st = HalfStepSettings(
        model=model, disturbance={"q15": 0.2} if disturbance is None else disturbance,
        omega_max=omega_max, omega_other=omega_other, zmp_feedback=zmp_feedback, k_zmp=k_zmp,
        compensating_joint=compensating_joint, half_step=half_step, dt=dt, law=law, acceleration=acceleration,
        local_on_compensating=local_on_compensating, bandwidth=bandwidth,
        compensating_bandwidth=compensating_bandwidth, force_feedback=force_feedback,
        layout=layout, stop_on_tip=stop_on_tip)
    return simulate(st, nominal, progress)
