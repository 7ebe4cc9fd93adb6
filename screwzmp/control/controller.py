"""The sampled controller of the half-step simulation (seed 000, eqs. 27.33, 27.37, 27.40-27.45):
local law with limited acceleration on every actuated joint plus the global ZMP feedback on the
compensating joint, in one of the readings of :mod:`~screwzmp.control.settings`.

Per sample (deviations = actual minus nominal, plant order of
:class:`~screwzmp.control.plant.HalfStepPlant`):

1. u* (rad/s²) — the time-optimal law (eq. 27.33, literal or proximate) with the bound Ω_max;
2. Δu = k2 Δq̇ + k3 Δi + k4 ΔP + u*/d (V) — eq. 27.37 with the gains of eq. 27.38
   (:func:`~screwzmp.control.local.local_gains`, derived k2);
3. if the ZMP feedback acts: the two-body model of Fig. 27.20 at the present state with O =
   the nominal ZMP (:func:`~screwzmp.control.zmp_feedback.two_body_model`, the subtree
   beyond joint k from pinocchio's CRBA in the world convention), M_ZMP from the sensors'
   displacement (eq. 27.39), ΔP_ZMP (eq. 27.40), Δu_ZMP (eqs. 27.42-27.45,
   :func:`~screwzmp.control.zmp_feedback.zmp_input`) with Δq̈ and Δu^k as the reading says.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from screwzmp.control.local import local_gains
from screwzmp.control.plant import HalfStepPlant
from screwzmp.control.settings import HalfStepSettings
from screwzmp.control.time_optimal import time_optimal_control
from screwzmp.control.zmp_feedback import two_body_gain, zmp_input

__all__ = ["HalfStepController", "ProximateLaw"]


class ProximateLaw:
    """The proximate time-optimal law (:func:`~screwzmp.control.time_optimal.
    proximate_time_optimal_control`) with its per-joint constants computed once: Ω (8,),
    ``bandwidth`` (8,) rad/s, ``margin``. ``__call__(Δq, Δq̇)`` → u* (8,) rad/s²."""

    def __init__(self, omega, bandwidth, margin: float = 0.9):
        om = np.asarray(omega, float)
        kp = np.asarray(bandwidth, float) ** 2
        kv = np.sqrt(2 * kp / margin)
        self.om, self.kv = om, kv
        self.lin = om / kp              # the linear zone |e| ≤ Ω/k_p
        self.kpv = kp / kv
        self.two_m_om = 2 * margin * om
        self.om_kv = om / kv
        self._neg_kpv, self._neg_om = -self.kpv, -om   # negations once, not per sample

    def __call__(self, a, b):
        """u* (8,) rad/s² for the errors ``a`` = Δq (rad) and ``b`` = Δq̇ (rad/s), (8,) each:
        the proximate time-optimal law, saturated at ±Ω."""
        absa = np.abs(a)
        far = -np.sign(a) * (np.sqrt(self.two_m_om * absa) - self.om_kv)
        v_ref = np.where(absa <= self.lin, self._neg_kpv * a, far)
        return np.minimum(np.maximum(self.kv * (v_ref - b), self._neg_om), self.om)


class HalfStepController:
    """The control law for ``plant`` under ``settings`` (see the module text)."""

    def __init__(self, plant: HalfStepPlant, settings: HalfStepSettings):
        st = settings
        self.plant = plant
        self.settings = st
        n = plant.n
        gains = [local_gains(a, st.dt) for a in plant.actuators]
        self.k2 = np.array([g.k2 for g in gains])
        self.k3 = np.array([g.k3 for g in gains])
        self.k4 = np.array([g.k4 for g in gains]) if st.force_feedback else np.zeros(n)
        self.d = np.array([g.d for g in gains])
        self.inv_d = 1.0 / self.d
        self.kc = plant.index(st.compensating_joint_name)
        # seed 27.3.3: Ω_max is varied "for i = 4 (ankle) and i = 15 (trunk)"; others: omega_other
        om = np.full(n, st.omega_max if st.omega_other is None else st.omega_other)
        om[[plant.index("q4"), plant.index("q15")]] = st.omega_max
        bw = np.full(n, st.bandwidth)
        self.active = st.feedback_active
        if self.active:
            bw[self.kc] = st.compensating_bandwidth
        self.omega = om
        self.bandwidth = bw
        self._proximate = ProximateLaw(om, bw) if st.law == "proximate" else None
        self.act_c = plant.actuators[self.kc]
        rm = plant.rmodel
        self._jid_c = rm.getJointId(st.compensating_joint_name)
        b = plant.biped
        self._axis_local = np.asarray(b.table.link(int(st.compensating_joint_name[1:])).axis, float)
        self._data = rm.createData()
        self._dqd_prev = None
        # no local law on joint k whenever it is the ZMP feedback's joint (also at k_ZMP = 0)
        self.local_on_k = st.local_on_compensating or not st.zmp_feedback

    def command(self, dq: np.ndarray, dqd: np.ndarray) -> np.ndarray:
        """u* (8,) rad/s² of eq. 27.33 (literal or proximate)."""
        if self._proximate is not None:
            return self._proximate(dq, dqd)
        return time_optimal_control(dq, dqd, self.omega)

    def two_body(self, q: np.ndarray, zmp_point: np.ndarray) -> tuple[float, float, np.ndarray]:
        """(gain 1/(1 + κ/J*), J* (kg·m²), world axis (3,)) of the two-body model of Fig. 27.20
        for the compensating joint at plant angles ``q``, O = ``zmp_point`` (3,)."""
        d = self._data
        pin.crba(self.plant.rmodel, d, q, pin.Convention.WORLD)
        j = self._jid_c
        Y = d.oYcrb[j]
        M = d.oMi[j]
        axis = M.rotation @ self._axis_local
        # oYcrb: the subtree's spatial inertia in the world; .lever its mass centre, .inertia
        # its rotational inertia about that centre
        gain, J = two_body_gain(axis, M.translation, Y.mass, Y.lever, Y.inertia, zmp_point)
        return gain, J, axis

    def __call__(self, q, dq, dqd, di, dP, fz: float, measured_deviation, zmp_point):
        """The input deviation Δu (8,) V for this sample and its ZMP part Δu_ZMP (V).

        ``q`` (8,) plant angles; ``dq``, ``dqd``, ``di``, ``dP`` (8,) deviations; ``fz`` (N) the
        vertical reaction; ``measured_deviation`` (2,) eq. 27.39's (Δx, Δy) (m); ``zmp_point``
        (3,) the nominal ZMP O. Keeps Δq̇ for the next sample's backward difference."""
        ustar = self.command(dq, dqd)
        du = self.k2 * dqd + self.k3 * di + self.k4 * dP + ustar * self.inv_d
        kc = self.kc
        if not self.local_on_k:
            du[kc] = 0.0
        uz = 0.0
        prev = dqd if self._dqd_prev is None else self._dqd_prev
        self._dqd_prev = dqd
        if self.active and fz > 0:
            st = self.settings
            gain, J, a = self.two_body(q, zmp_point)
            dx, dy = measured_deviation[0], measured_deviation[1]
            Mz = fz * (-a[0] * dy + a[1] * dx)                          # zmp_moment
            dPz = Mz * gain                                             # eq. 27.40
            if st.acceleration == "measured":
                dqdd = (dqd[kc] - prev[kc]) / st.dt                     # eq. 27.43, printed
            else:
                dqdd = float(ustar[kc]) if self.local_on_k else 0.0    # the commanded one
            uz = float(zmp_input(self.act_c, st.dt, float(dqd[kc]), dqdd, float(di[kc]),
                                 float(dP[kc]), dPz, float(du[kc]), J, st.k_zmp))
            du[kc] += uz
        return du, uz

