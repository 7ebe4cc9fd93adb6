"""The plant of the control example (seed 000, 27.3.3): the 20-link biped on a flat foot, driven
at the eight joints of Table 27.3 by the DC motors of eq. 27.34.

State ``x = (q, q̇, i)`` (24,): the angles (rad) and velocities (rad/s) of the eight actuated
joints and the motors' rotor currents (A), all in the **plant order** :attr:`HalfStepPlant.joints`
(the reduced pinocchio model's order: q4, q5, q6, q15, q16, q11, q12, q13; the simulation's
outputs use :data:`~screwzmp.control.simulation.ACTUATED_JOINTS` instead). Input ``u`` (8,)
motor voltages (V). Equations::

    (H_r(q) + diag J_m) q̈ = K_t i - B_m q̇ - h_r(q, q̇)          (mechanism + rotors, eq. 27.27)
    di/dt = a32 q̇ + a33 i + b3 u                                (armature, eq. 27.34 row 3)

``H_r``, ``h_r`` are those of the reduced model: the joints the seed leaves out of its subsystem
modelling are held at their nominal (constant) value by ideal servos, i.e. locked
(``pin.buildReducedModel``), and the unpowered foot-edge joints q1, q2 are at 0 while the foot
is flat. The motors' reflected inertias J_m enter as pinocchio's ``armature``; q̈ comes from
pinocchio's ABA. The torque the motor delivers to the links is ``P = K_t i - B_m q̇ - J_m q̈``
(row 2 of eq. 27.34 read as the rotor's torque balance, :mod:`~screwzmp.control.actuators`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pinocchio as pin
from scipy.linalg.lapack import dposv as _dposv

from screwzmp.control.actuators import ACTUATOR_OF_JOINT_20LINK, DcActuator
from screwzmp.errors import ModelError

__all__ = ["ACTUATED", "HalfStepPlant", "PrescribedPlant", "half_step_plant"]

#: The actuated joints of Table 27.3 (the simulation's output order).
ACTUATED = ("q4", "q5", "q6", "q11", "q12", "q13", "q15", "q16")


@dataclass(frozen=True, eq=False)
class HalfStepPlant:
    """The reduced pinocchio model with the motors (see the module text).

    ``joints`` (8,) names in plant order; ``seed_index`` (8,) their seed indices (0-based);
    ``full_index`` (8,) their indices in the full pinocchio q/v; ``q_locked`` the full pinocchio
    q holding the locked joints' values; ``actuators`` per joint; ``Jm``, ``Kt``, ``Bm`` (8,)
    reflected inertia (kg·m²), torque constant (N·m/A), viscous friction (N·m·s); ``a32``,
    ``a33``, ``b3`` (8,) the armature row of eq. 27.34; ``to_output`` (8,) indices that reorder a
    plant-order array into :data:`ACTUATED` order, ``from_output`` the inverse.
    """

    biped: object
    rmodel: pin.Model
    joints: tuple
    seed_index: np.ndarray
    full_index: np.ndarray
    q_locked: np.ndarray
    actuators: tuple
    Jm: np.ndarray
    Kt: np.ndarray
    Bm: np.ndarray
    a32: np.ndarray
    a33: np.ndarray
    b3: np.ndarray
    to_output: np.ndarray
    from_output: np.ndarray

    def __post_init__(self):
        D = np.diag
        object.__setattr__(self, "_W", np.block([[D(-self.Bm), D(self.Kt)], [D(self.a32), D(self.a33)]]))
        object.__setattr__(self, "_n", len(self.joints))
        object.__setattr__(self, "_aba", pin.aba)

    @property
    def n(self) -> int:
        """Number of actuated joints (8)."""
        return self._n

    def index(self, joint: str) -> int:
        """Plant-order index of ``joint`` (e.g. ``"q4"``)."""
        return self.joints.index(joint)

    def new_data(self) -> pin.Data:
        """A fresh pinocchio ``Data`` for the plant's reduced model (one per thread)."""
        return self.rmodel.createData()

    def acceleration(self, data: pin.Data, q: np.ndarray, v: np.ndarray, i: np.ndarray) -> np.ndarray:
        """q̈ (8,) rad/s² of the mechanism with its rotors under the motor torques ``K_t i - B_m q̇``."""
        return pin.aba(self.rmodel, data, q, v, self.Kt * i - self.Bm * v).copy()

    def derivative(self, data: pin.Data, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """ẋ (24,) for state ``x`` (24,) and voltages ``u`` (8,) (see the module text)."""
        return self.derivative_bu(data, x, self.b3 * u)

    def derivative_bu(self, data: pin.Data, x: np.ndarray, bu: np.ndarray) -> np.ndarray:
        """:meth:`derivative` with ``b3 u`` (8,) given (the integrator holds it over a step).
        One product ``W (q̇; i)`` gives both the motor torques ``K_t i - B_m q̇`` and the
        armature's ``a32 q̇ + a33 i``."""
        n = self._n
        v = x[n:2 * n]
        w = self._W @ x[n:]
        return np.concatenate((v, self._aba(self.rmodel, data, x[:n], v, w[:n]), w[n:] + bu))

    @property
    def W(self) -> np.ndarray:
        """(16, 16) ``[[-diag B_m, diag K_t], [diag a32, diag a33]]`` acting on (q̇; i)."""
        return self._W

    time_varying = False

    def rhs(self, data: pin.Data, x: np.ndarray, bu: np.ndarray, j: int = 0) -> np.ndarray:
        """:meth:`derivative_bu` (the time index ``j`` is not needed: the locks are constant)."""
        return self.derivative_bu(data, x, bu)

    def measure(self, data: pin.Data, x: np.ndarray, j: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """(q̈ (8,), P (8,)) at state ``x`` (24,): :meth:`acceleration` and :meth:`joint_torque`
        in one pass."""
        n = self._n
        tau = self._W[:n] @ x[n:]
        a = pin.aba(self.rmodel, data, x[:n], x[n:2 * n], tau).copy()
        return a, tau - self.Jm * a

    def joint_torque(self, v: np.ndarray, i: np.ndarray, a: np.ndarray) -> np.ndarray:
        """P (8,) N·m: the torque the motors deliver to the links, ``K_t i - B_m q̇ - J_m q̈``."""
        return self.Kt * i - self.Bm * v - self.Jm * a

    def currents_for(self, a: np.ndarray, v: np.ndarray, P: np.ndarray) -> np.ndarray:
        """The rotor currents (…, 8) that give acceleration ``a`` at velocity ``v`` under the
        load torque ``P`` (eq. 27.34 row 2 solved for i), batch over the leading axis."""
        return (a - np.array([x.a22 for x in self.actuators]) * v
                - np.array([x.f2 for x in self.actuators]) * P) / np.array([x.a23 for x in self.actuators])

    def full_configuration(self, q: np.ndarray) -> np.ndarray:
        """The full pinocchio q (locked joints at their values, q1 = q2 = 0) for plant angles q."""
        out = self.q_locked.copy()
        out[self.full_index] = q
        return out


def _actuator(j: str) -> DcActuator:
    return ACTUATOR_OF_JOINT_20LINK[j]


def half_step_plant(locked: tuple, biped=None) -> HalfStepPlant:
    """The plant of ``biped`` with the non-actuated joints locked at ``locked`` (20 seed-order
    angles, rad; a tuple so that the plant is cached). ``biped``: the 20-link
    :class:`~screwzmp.models.biped.Biped` (default ``load_biped("vukobratovic20")``).
    Cached (``half_step_plant.cache_clear()`` empties it)."""
    if biped is None:
        from screwzmp.models import load_biped

        biped = load_biped("vukobratovic20")
    return _half_step_plant(locked, biped)


half_step_plant.cache_clear = lambda: _half_step_plant.cache_clear()


@lru_cache(maxsize=8)
def _half_step_plant(locked: tuple, b) -> HalfStepPlant:
    m = b.model
    locked_values = np.asarray(locked, float)
    if locked_values.shape != (b.n,):  # pragma: no cover - internal use
        raise ModelError("the locked values are the 20 seed-order joint angles")
    act_seed = {b.index(j) for j in ACTUATED}
    lock_ids = [m.getJointId(f"q{k + 1}") for k in range(b.n) if k not in act_seed]
    q_full = b.to_pin_order(locked_values)
    rmodel = pin.buildReducedModel(m, lock_ids, q_full)
    rmodel.gravity = m.gravity
    if rmodel.nq != rmodel.nv or rmodel.nv != len(ACTUATED):  # pragma: no cover
        raise ModelError("the reduced model must have the eight revolute actuated joints only")
    order = sorted(ACTUATED, key=lambda j: rmodel.joints[rmodel.getJointId(j)].idx_v)
    joints = tuple(order)
    if [rmodel.joints[rmodel.getJointId(j)].idx_v for j in joints] != list(range(len(joints))):
        raise ModelError("unexpected reduced-model layout")  # pragma: no cover
    acts = tuple(_actuator(j) for j in joints)
    Jm = np.array([a.reflected_inertia for a in acts])
    rmodel.armature = Jm.copy()
    to_output = np.array([joints.index(j) for j in ACTUATED])
    from_output = np.array([ACTUATED.index(j) for j in joints])
    return HalfStepPlant(
        biped=b, rmodel=rmodel, joints=joints,
        seed_index=np.array([b.index(j) for j in joints]),
        full_index=np.array([m.joints[m.getJointId(j)].idx_v for j in joints]),
        q_locked=q_full, actuators=acts, Jm=Jm,
        Kt=np.array([a.torque_constant for a in acts]),
        Bm=np.array([a.viscous_friction for a in acts]),
        a32=np.array([a.a32 for a in acts]), a33=np.array([a.a33 for a in acts]),
        b3=np.array([a.b3 for a in acts]), to_output=to_output, from_output=from_output,
    )


class PrescribedPlant:
    """The plant of :class:`HalfStepPlant` when the nominal *moves* joints the seed leaves out of
    its subsystem modelling (the synthesised gait's lateral sway: q3, q8, q9, q14): those joints
    follow the nominal exactly (ideal servos), the eight actuated ones are free.

    Dynamics on the full 20-link model (armature J_m on the actuated joints): with the
    prescribed accelerations a_p and the free ones a_f, ``M_ff a_f = τ_f - (M_fp a_p + h)_f``,
    where ``(M_fp a_p + h)`` is pinocchio's RNEA at (q, q̇, a_f = 0, a_p) and M from CRBA — the
    standard hybrid (mixed forward/inverse) dynamics. The prescribed motion is sampled once on
    the half-sample grid ``t_j = j Δt/2`` (the RK4 stages' times). Other attributes as
    :class:`HalfStepPlant` (``base``); the controller's two-body model uses ``base.rmodel``
    (the prescribed joints at their t = 0 values — a model of the controller, not of the
    plant)."""

    time_varying = True

    def __init__(self, base: HalfStepPlant, nominal, dt: float, N: int):
        self.base = base
        b = base.biped
        fm = b.model.copy()
        arm = np.zeros(fm.nv)
        arm[base.full_index] = base.Jm
        fm.armature = arm
        self.model = fm
        t = np.arange(2 * N + 1) * (0.5 * dt)
        q, v, a = nominal(t)
        self.Qp, self.Vp, self.Ap = b.to_pin_order(q), b.to_pin_order(v), b.to_pin_order(a)
        fi = base.full_index
        self.Ap[:, fi] = 0.0
        self._fi = fi
        self._ix = np.ix_(fi, fi)

    def __getattr__(self, name):  # the constant parts: joints, motors, W, rmodel, …
        return getattr(self.base, name)

    def new_data(self) -> pin.Data:
        """A fresh pinocchio ``Data`` for the plant's model (one per thread)."""
        return self.model.createData()

    def _accel(self, data, x, tau, j):
        n = self.base.n
        fi = self._fi
        Q = self.Qp[j].copy()
        V = self.Vp[j].copy()
        Q[fi] = x[:n]
        V[fi] = x[n:2 * n]
        h = pin.rnea(self.model, data, Q, V, self.Ap[j])[fi]
        M = pin.crba(self.model, data, Q)[self._ix]
        _, a, info = _dposv(M, tau - h)    # Cholesky solve (M_ff is symmetric positive definite)
        if info != 0:  # pragma: no cover - a mass matrix is positive definite
            raise ModelError("the actuated joints' mass matrix is not positive definite")
        return a

    def rhs(self, data, x, bu, j) -> np.ndarray:
        """ẋ (24,) at half-grid time index ``j`` with ``b3 u`` held."""
        n = self.base.n
        w = self.base.W @ x[n:]
        return np.concatenate((x[n:2 * n], self._accel(data, x, w[:n], j), w[n:] + bu))

    def measure(self, data, x, j=0):
        """(q̈ (8,), P (8,)) at state ``x`` and half-grid index ``j``, the unactuated joints
        following the prescribed motion (as :meth:`HalfStepPlant.measure`)."""
        n = self.base.n
        w = self.base.W @ x[n:]
        a = self._accel(data, x, w[:n], j)
        return a, w[:n] - self.base.Jm * a

    def full_state(self, j, q, v, a):
        """Full pinocchio (q, v, a) at half-grid index ``j`` with the actuated ones given."""
        fi = self._fi
        Q, V, A = self.Qp[j].copy(), self.Vp[j].copy(), self.Ap[j].copy()
        Q[fi], V[fi], A[fi] = q, v, a
        return Q, V, A
