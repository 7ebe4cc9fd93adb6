"""The local controller with limited acceleration of one actuator (seed 000, eqs. 27.35-27.38).

Idea (seed 000, 27.3.1): the joint deviation (Δq, Δq̇) should return to zero like the
time-optimal double integrator (eq. 27.33) with |Δq̈| bounded by Ω, so that the inertial forces
do not push the ZMP out of the sole. With the actuator of eq. 27.34 sampled every Δt:

1. the wanted acceleration is u* (eq. 27.33 with Ω_max, Ω_min, see
   :func:`screwzmp.control.time_optimal.time_optimal_control`);
2. the current that produces it under the measured load deviation ΔP (second row of 27.34) is
   ``Δi* = (u* - a22 Δq̇ - f2 ΔP) / a23`` (eq. 27.35);
3. the current should reach Δi* within one sample: ``dΔi/dt = (Δi* - Δi)/Δt`` (eq. 27.36);
4. the third row of 27.34 then gives the input ``Δu = (dΔi/dt - a32 Δq̇ - a33 Δi) / b3``.

Expanding gives the law of eq. 27.37 with constant gains (d = a23 b3 Δt)::

    Δu = k1 Δq + k2 Δq̇ + k3 Δi + k4 ΔP + k5,
    k1 = 0,  k2 = -(a22 + a23 a32 Δt)/d,  k3 = -a23 (1 + a33 Δt)/d,  k4 = -f2/d,  k5 = u*/d.

Reading the seed: eq. 27.38 prints ``k2 = (-a22 - a33 Δt)/d``. That term is not dimensionally
consistent (a22 is 1/s, a33 Δt is a pure number) and differs from what eqs. 27.35-27.36 and the
third row of 27.34 give, ``-(a22 + a23 a32 Δt)/d`` (a23 a32 Δt is 1/s too): the seed's version
drops the back-EMF compensation. We implement the derived gain; ``k2_as_printed`` exposes the
printed one so the difference can be shown (tests/test_control_local.py simulates both).
k1..k4 are "local" (k4 uses the measured joint torque, the seed's force feedback ΔP_c^{i*});
k5 carries the time-optimal acceleration command.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from screwzmp.control.actuators import DcActuator
from screwzmp.control.time_optimal import proximate_time_optimal_control, time_optimal_control
from screwzmp.errors import InvalidInputError

__all__ = ["LocalGains", "local_control", "local_gains"]


@dataclass(frozen=True)
class LocalGains:
    """The constant gains of eq. 27.38 for one actuator and sampling period ``dt`` (s).

    ``k1`` (V/rad), ``k2`` (V·s/rad), ``k3`` (V/A), ``k4`` (V/(N·m)), and ``d = a23 b3 Δt``
    so that k5 = u*/d (V per rad/s²). ``k2_as_printed`` is the seed's printed (-a22 - a33 Δt)/d.
    """

    k1: float
    k2: float
    k3: float
    k4: float
    d: float
    dt: float
    k2_as_printed: float

    def k5(self, u_star):
        """k5 = u*/d (eq. 27.38) for the commanded acceleration u* (rad/s²)."""
        return np.asarray(u_star, dtype=float) / self.d


def local_gains(actuator: DcActuator, dt: float) -> LocalGains:
    """The gains of eq. 27.38 (with the derived k2, see the module text) for sampling ``dt``."""
    dt = float(dt)
    if not np.isfinite(dt) or dt <= 0:
        raise InvalidInputError("the control sampling period Δt must be a positive time (s)", dt=dt)
    a = actuator
    d = a.a23 * a.b3 * dt
    return LocalGains(
        k1=0.0,
        k2=-(a.a22 + a.a23 * a.a32 * dt) / d,
        k3=-a.a23 * (1.0 + a.a33 * dt) / d,
        k4=-a.f2 / d,
        d=d,
        dt=dt,
        k2_as_printed=(-a.a22 - a.a33 * dt) / d,
    )


def local_control(gains: LocalGains, dq, dq_dot, di, dP, omega, omega_min=None,
                  force_feedback: bool = True, printed_k2: bool = False,
                  law: str = "bang-bang", bandwidth: float = 25.0):
    """Δu of eq. 27.37 (V), broadcast over arrays.

    ``dq`` (rad), ``dq_dot`` (rad/s), ``di`` (A), ``dP`` (N·m) are the deviations from the
    nominal of the joint angle, velocity, rotor current and measured joint torque; ``omega`` is
    Ω_max > 0 (rad/s²), ``omega_min`` Ω_min < 0 (default -Ω_max). ``force_feedback=False``
    drops the k4 ΔP term; ``printed_k2=True`` uses the seed's printed k2 (for comparison only).
    ``law`` is ``"bang-bang"`` (eq. 27.33 as it stands) or ``"proximate"`` (the same switching
    parabola tracked without chattering, :func:`~screwzmp.control.time_optimal.
    proximate_time_optimal_control`, symmetric limits, natural frequency ``bandwidth`` near 0).
    """
    if law == "bang-bang":
        u_star = time_optimal_control(dq, dq_dot, omega, omega_min)
    elif law == "proximate":
        u_star = proximate_time_optimal_control(dq, dq_dot, omega, bandwidth)
    else:
        raise InvalidInputError('the law is "bang-bang" or "proximate"', law=law)
    k2 = gains.k2_as_printed if printed_k2 else gains.k2
    du = (gains.k1 * np.asarray(dq, float) + k2 * np.asarray(dq_dot, float)
          + gains.k3 * np.asarray(di, float) + gains.k5(u_star))
    if force_feedback:
        du = du + gains.k4 * np.asarray(dP, float)
    return du
