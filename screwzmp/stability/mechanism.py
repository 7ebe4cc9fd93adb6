"""The nine-DOF sagittal mechanism of the stability example, with its motors (seed 000, 27.4.3,
Fig. 27.25), built on the 20-link model (Table 27.2) by freezing the inactive DOFs.

The mechanism (eq. 27.46, ``P = H(q) q̈ + h(q, q̇)``, from pinocchio through
:class:`screwzmp.models.Biped`) is joined with the DC motors of eq. 27.34 at the eight powered
joints, and the unpowered joint q2 (rotation about the foot edge in the sagittal plane) has no
torque beyond its nominal one. For a state ``x`` of the nine angles and velocities and the eight rotor
currents, the accelerations and joint torques solve the linear system

    powered j:   q̈_j - f2_j P_j = a22_j q̇_j + a23_j i_j      (motor, eq. 27.34, row 2)
    every joint: P = H_aa q̈_a + H_af q̈_f + h                  (mechanism, eq. 27.46)
    unpowered:   P_N = P_N°

(``a`` the nine active joints, ``f`` the frozen ones following their nominal; more precisely
``P_N = P_N°``, the nominal's own ground moment about the edge, zero for a nominal whose ZMP is
on the joint axis). This is the exact
"true system" against which the decoupled subsystems are compared: the coupling of subsystem
``i`` is whatever its exact state derivative has beyond ``A_i x_i + b_i u_i``.

Subsystem order (seed 000, text after eq. 27.85; :data:`screwzmp.control.actuators.SEED_9DOF_TO_20LINK`):
S1..S7 = q5 (stance knee, M1), q6 (stance hip, M2), q11 (swing hip, M2), q12 (swing knee, M1),
q13 (swing ankle, M1), q16 (trunk frontal, M2), q15 (trunk sagittal, M2), and the composite
S8* = q2 (unpowered) + q4 (stance ankle, M1). The state vector is the stack
``x = (x_1, …, x_7, x_8)`` with ``x_j = (Δq, Δq̇, Δi_R)`` and ``x_8 = (Δq2, Δq̇2, Δq4, Δq̇4, Δi_R4)``:
26 numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import pinocchio as pin

from screwzmp.control.actuators import DcActuator, actuator_for_joint
from screwzmp.errors import InvalidInputError, ModelError

__all__ = ["COMPOSITE_POWERED", "POWERED_ORDER", "UNPOWERED", "SagittalMechanism"]

#: the powered joints of subsystems S1..S7 (20-link numbering), seed order of 27.4.3.
POWERED_ORDER = ("q5", "q6", "q11", "q12", "q13", "q16", "q15")
#: the unpowered joint of the composite subsystem and its powered partner (the stance ankle).
UNPOWERED = "q2"
COMPOSITE_POWERED = "q4"


@dataclass(frozen=True)
class _Layout:
    """Where each joint's angle, velocity and current sit in the 26-state vector."""

    q_idx: dict
    v_idx: dict
    i_idx: dict
    blocks: tuple  # (start, stop) of each subsystem's states


def _layout() -> _Layout:
    q_idx, v_idx, i_idx, blocks = {}, {}, {}, []
    k = 0
    for j in POWERED_ORDER:
        q_idx[j], v_idx[j], i_idx[j] = k, k + 1, k + 2
        blocks.append((k, k + 3))
        k += 3
    q_idx[UNPOWERED], v_idx[UNPOWERED] = k, k + 1
    q_idx[COMPOSITE_POWERED], v_idx[COMPOSITE_POWERED], i_idx[COMPOSITE_POWERED] = k + 2, k + 3, k + 4
    blocks.append((k, k + 5))
    return _Layout(q_idx, v_idx, i_idx, tuple(blocks))


class SagittalMechanism:
    """The 9-DOF sagittal mechanism with motors around one nominal state (see the module text).

    ``biped``: the 20-link :class:`screwzmp.models.Biped`; ``q0, v0, a0`` (20,) the nominal
    angles, velocities and accelerations of all twenty joints (default: the upright posture at
    rest). The unpowered joint keeps the nominal generalised force ``P_N°`` that the nominal
    motion needs (the ground moment about the foot edge; zero when the nominal ZMP is on the
    joint axis) and receives no deviation torque, ``ΔP_N = 0``; the nominal currents follow
    from eq. 27.34 (:meth:`DcActuator.current_for`).
    """

    def __init__(self, biped, q0=None, v0=None, a0=None,
                 actuators: dict[str, DcActuator] | None = None) -> None:
        if biped.n != 20:
            raise ModelError("the stability example is built on the 20-link model (vukobratovic20)",
                             model=biped.name)
        self.biped = biped
        self.layout = _layout()
        self.active = list(POWERED_ORDER) + [UNPOWERED, COMPOSITE_POWERED]
        self.powered = list(POWERED_ORDER) + [COMPOSITE_POWERED]
        self.actuators = {}
        for j in self.powered:
            act = (actuators or {}).get(j) or actuator_for_joint(j)
            if act is None:
                raise ModelError(f"no actuator for joint {j}", joint=j)
            self.actuators[j] = act
        n = biped.n
        self._a = np.array([biped.index(j) for j in self.active])
        self._f = np.array([k for k in range(n) if k not in set(self._a.tolist())])
        self._N = self.active.index(UNPOWERED)
        self._p = np.array([self.active.index(j) for j in self.powered])
        acts = [self.actuators[j] for j in self.powered]
        self._a22 = np.array([a.a22 for a in acts])
        self._a23 = np.array([a.a23 for a in acts])
        self._f2 = np.array([a.f2 for a in acts])
        self.q0 = np.zeros(n) if q0 is None else biped._vec(q0, "q0", batch=False).copy()
        self.v0 = np.zeros(n) if v0 is None else biped._vec(v0, "v0", batch=False).copy()
        a0 = np.zeros(n) if a0 is None else biped._vec(a0, "a0", batch=False).copy()
        # the unpowered joint keeps its nominal generalised force (zero when the nominal ZMP is
        # at the joint, e.g. standing upright); deviations add no torque there: ΔP_N = 0
        kN = biped.index(UNPOWERED)
        self.a0 = a0
        P0 = biped.mass_matrix(self.q0) @ a0 + biped.bias(self.q0, self.v0)
        self.PN0 = float(P0[kN])
        self.P0 = P0[self._a[self._p]]
        va = self.v0[self._a[self._p]]
        aa = a0[self._a[self._p]]
        self.i0 = np.array([act.current_for(aa[r], va[r], self.P0[r]) for r, act in enumerate(acts)])
        self.x0 = self.state_from(self.q0[self._a], self.v0[self._a], self.i0)
        # fast paths: pinocchio indices and positions in the 26-state vector
        L = self.layout
        self._pa = biped._iq[self._a]
        self._pf = biped._iq[self._f]
        self._q0p = biped.to_pin(self.q0)
        self._v0p = biped.to_pin(self.v0)
        self._af0 = self.a0[self._f]
        self._xq = np.array([L.q_idx[j] for j in self.active])
        self._xv = np.array([L.v_idx[j] for j in self.active])
        self._xi = np.array([L.i_idx[j] for j in self.powered])

    # -- state bookkeeping ----------------------------------------------------------------
    def state_from(self, q_active, v_active, i_powered) -> np.ndarray:
        """The 26-state vector from the nine active angles/velocities (order ``self.active``)
        and the eight currents (order ``self.powered``)."""
        L = self.layout
        x = np.zeros(26)
        for r, j in enumerate(self.active):
            x[L.q_idx[j]] = q_active[r]
            x[L.v_idx[j]] = v_active[r]
        for r, j in enumerate(self.powered):
            x[L.i_idx[j]] = i_powered[r]
        return x

    def _split(self, x):
        L = self.layout
        q = np.array([x[..., L.q_idx[j]] for j in self.active])
        v = np.array([x[..., L.v_idx[j]] for j in self.active])
        i = np.array([x[..., L.i_idx[j]] for j in self.powered])
        return q, v, i

    # -- the exact mechanism + motors --------------------------------------------------------
    def accelerations(self, x, locked: Sequence[str] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Exact joint accelerations (9,) of the active joints and torques (8,) of the powered
        joints for the full state ``x`` (26,) (see the module text).

        ``locked``: active joints held at their nominal acceleration (servos assumed
        infinitely stiff, the seed's "all other joints frozen" of eq. 27.40); their torques
        are whatever that takes."""
        x = np.asarray(x, dtype=float)
        if x.shape != (26,):
            raise InvalidInputError("the mechanism state has 26 numbers", shape=list(x.shape))
        acc, P = self.accelerations_many(x[None], locked)
        return acc[0], P[0]

    def accelerations_many(self, X, locked: Sequence[str] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Batch form of :meth:`accelerations`: (N, 26) → (N, 9), (N, 8). Pinocchio's crba and
        nle run once per state (they are not batched); everything else is vectorised."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if X.ndim != 2 or X.shape[1] != 26 or not np.all(np.isfinite(X)):
            raise InvalidInputError("mechanism states are (N, 26) finite numbers", shape=list(X.shape))
        n = X.shape[0]
        qp = np.tile(self._q0p, (n, 1))
        vp = np.tile(self._v0p, (n, 1))
        qp[:, self._pa] = X[:, self._xq]
        vp[:, self._pa] = X[:, self._xv]
        model, data = self.biped.model, self.biped.data
        Hp = np.empty((n, model.nv, model.nv))
        hp = np.empty((n, model.nv))
        for k in range(n):
            Hp[k] = pin.crba(model, data, qp[k])
            hp[k] = pin.nle(model, data, qp[k], vp[k])
        Hp = np.triu(Hp) + np.swapaxes(np.triu(Hp, 1), 1, 2)
        Haa = Hp[:, self._pa][:, :, self._pa]
        base = Hp[:, self._pa][:, :, self._pf] @ self._af0 + hp[:, self._pa]
        p = self._p
        M = Haa.copy()
        rhs = -base
        rhs[:, self._N] += self.PN0
        # powered rows: q̈_j - f2_j (Haa q̈)_j = a22 v + a23 i + f2 base_j
        M[:, p] = np.eye(9)[p] - self._f2[:, None] * Haa[:, p]
        rhs[:, p] = (self._a22 * X[:, self._xv[p]] + self._a23 * X[:, self._xi]
                     + self._f2 * base[:, p])
        if locked:
            lk = np.array([self.active.index(j) for j in locked])
            fr = np.setdiff1d(np.arange(9), lk)
            acc = np.empty((n, 9))
            acc[:, lk] = self.a0[self._a[lk]]
            r = rhs[:, fr] - M[:, fr][:, :, lk] @ self.a0[self._a[lk]]
            acc[:, fr] = np.linalg.solve(M[:, fr][:, :, fr], r[..., None])[..., 0]
        else:
            acc = np.linalg.solve(M, rhs[..., None])[..., 0]
        P = np.einsum("nij,nj->ni", Haa[:, p], acc) + base[:, p]
        return acc, P

    def nominal(self) -> tuple[np.ndarray, np.ndarray]:
        """Accelerations (9,) and torques (8,) at the nominal state."""
        return self.accelerations(self.x0)

    # -- geometry of the pendulum (eqs. 27.49, 27.40) -----------------------------------------
    def pendulum(self) -> dict:
        """The whole mechanism as an inverted pendulum about the unpowered joint (eq. 27.49):
        ``M`` total mass (kg), ``rho`` distance from the joint to the mass centre perpendicular
        to its axis (m), ``I_about_joint`` = I_o + Mρ² = H_NN (the rigid body's inertia about
        the joint axis, kg·m²), ``I_o``."""
        b = self.biped
        kN = b.index(UNPOWERED)
        H = b.mass_matrix(self.q0)
        p = b.joint_positions(self.q0)[kN]
        axis = b.joint_axes(self.q0)[kN]
        r = b.com(self.q0) - p
        r_perp = r - (r @ axis) * axis
        rho = float(np.linalg.norm(r_perp))
        M = b.total_mass
        J = float(H[kN, kN])
        return {"M": M, "rho": rho, "I_about_joint": J, "I_o": J - M * rho**2}

    def ankle_compensation(self) -> dict:
        """The quantities of eq. 27.40 for ZMP compensation by the stance ankle (Fig. 27.20b):
        the upper body (everything above the ankle) of mass ``m``, its mass centre at ``ell``
        from the ankle, the ankle at height ``L`` above the ground, and ``J_star`` its inertia
        about the ankle axis (all other joints frozen). ``gamma`` = m ℓ L cos φ cos α / J* with
        the upright reading φ = α = 0 (the seed does not define its angles further)."""
        b = self.biped
        k = b.index(COMPOSITE_POWERED)
        H = b.mass_matrix(self.q0)
        pos = b.joint_positions(self.q0)
        foot = sum(b.links[i]["mass"] for i in range(k))  # links before the ankle: foot, edge
        m = b.total_mass - foot
        # upper-body mass centre: the whole CoM minus the foot's share
        com_all = b.com(self.q0) * b.total_mass
        foot_com = sum(np.asarray(b.links[i]["com_reference"]) * b.links[i]["mass"] for i in range(k))
        c_up = (com_all - foot_com) / m
        ell = float(np.linalg.norm(c_up - pos[k]))
        L = float(pos[k][2])
        J = float(H[k, k])
        return {"m": m, "ell": ell, "L": L, "J_star": J, "gamma": m * ell * L / J}

    # -- linearisation --------------------------------------------------------------------
    def jacobian(self, steps: Sequence[float] = (1e-6, 1e-6, 1e-3),
                 locked: Sequence[str] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Central-difference Jacobians of the accelerations (9, 26) and torques (8, 26) with
        respect to the 26 state deviations at the nominal. ``steps`` for angles (rad),
        velocities (rad/s) and currents (A); ``locked`` as in :meth:`accelerations`."""
        L = self.layout
        h = np.zeros(26)
        for j in self.active:
            h[L.q_idx[j]], h[L.v_idx[j]] = steps[0], steps[1]
        for j in self.powered:
            h[L.i_idx[j]] = steps[2]
        E = np.diag(h)
        # all 52 perturbed states in one batch (one pinocchio pass per state, no Python loop
        # around the motor and unpowered-joint equations)
        acc, P = self.accelerations_many(self.x0 + np.vstack([E, -E]), locked)
        Ja = ((acc[:26] - acc[26:]) / (2 * h[:, None])).T
        JP = ((P[:26] - P[26:]) / (2 * h[:, None])).T
        return Ja, JP
