"""Time-optimal return of a double integrator with bounded acceleration (seed 000, 27.32-27.33).

The deviation of one joint from its nominal, with the joint acceleration as the input, is the
double integrator (seed 000, eq. 27.32)::

    Δq̇₁ = Δq₂,   Δq̇₂ = u,   |u| ≤ Ω,   (Δq₁, Δq₂)(0) = (α, β).

The control that brings the state to (0, 0) in the least time is bang-bang with at most one
switch (eq. 27.33). The switching curve is the union of the two parabolas that reach the origin
with u = ±Ω::

    Δq₁ = s(Δq₂) = -Δq₂ |Δq₂| / (2Ω)

and the law is u = +Ω below the curve (Δq₁ < s(Δq₂)) or on its branch Δq₂ < 0, u = -Ω above it
or on its branch Δq₂ > 0, and u = 0 at the origin.

Reading the seed: eq. 27.33 as printed has ``Δq₁ < Δq₂|Δq₂|/(2Ω)`` for u = +Ω, without the minus
sign; its own equality cases (``Δq₁ = Δq₂²/(2Ω) ∧ Δq₂ ≤ 0``) and the law as it is reused in
eq. 27.37 (``Δq < -0.5 Δq̇|Δq̇|/Ω``) both carry the minus sign, which is also the only reading
under which the trajectories reach the origin. We implement the law with the minus sign.

Minimal time (closed form): with σ = +1 above the curve (first arc u = -Ω) and σ = -1 below,
and a = Ω::

    T* = σβ/a + 2 sqrt(σα/a + β²/(2a²)),    t_switch = σβ/a + sqrt(σα/a + β²/(2a²)),

so from (α, 0) it is T* = 2 sqrt(|α|/Ω), and from a point on the curve T* = |β|/Ω.

Units: Δq in rad, Δq₂ in rad/s, Ω in rad/s², times in s. All functions broadcast over arrays.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from screwzmp.checks import finite_array
from screwzmp.errors import InvalidInputError

__all__ = [
    "TimeOptimalTrajectory",
    "minimal_time",
    "proximate_time_optimal_control",
    "sampled_trajectory",
    "switch_time",
    "switching_curve",
    "switching_curve_through",
    "time_optimal_control",
    "time_optimal_trajectory",
]


def _omega(omega) -> np.ndarray:
    om = np.asarray(omega, dtype=float)
    if not np.all(np.isfinite(om)) or np.any(om <= 0):
        raise InvalidInputError(
            "the acceleration bound Ω must be a finite positive number (rad/s²)", omega=omega
        )
    return om


def switching_curve(dq_dot, omega):
    """The switching curve s(Δq₂) = -Δq₂|Δq₂|/(2Ω) of eq. 27.33 (rad), broadcast over arrays."""
    b = finite_array(dq_dot, "dq_dot")
    return -b * np.abs(b) / (2.0 * _omega(omega))


def switching_curve_through(dq: float, dq_dot: float, omega: float, n: int = 101) -> tuple[np.ndarray, np.ndarray]:
    """The switching curve of eq. 27.33 over the part of the phase plane a return from (α, β) =
    (``dq`` rad, ``dq_dot`` rad/s) with the bound Ω = ``omega`` (rad/s²) crosses: ``(Δq (n,),
    Δq̇ (n,))`` with Δq̇ over ±1.2·max(|β|, √(2Ω|α|), 10⁻³). InvalidInputError when that range
    overflows floating point."""
    with np.errstate(over="ignore", invalid="ignore"):
        vmax = max(abs(dq_dot), float(np.sqrt(2 * omega * abs(dq))), 1e-3) * 1.2
        v = np.linspace(-vmax, vmax, n)
        curve = -v * np.abs(v) / (2.0 * omega)
    if not (np.all(np.isfinite(v)) and np.all(np.isfinite(curve))):
        raise InvalidInputError("the switching curve through (α, β) overflows floating point: "
                                "use physical magnitudes", dq=dq, dq_dot=dq_dot, omega=omega)
    return switching_curve(v, omega), v


def _side(dq, dq_dot, omega) -> np.ndarray:
    """σ: +1 where the first arc is u = -Ω (above the curve, or on its branch Δq₂ > 0), -1 where
    it is u = +Ω, 0 at the origin."""
    a = finite_array(dq, "dq")
    b = finite_array(dq_dot, "dq_dot")
    om = _omega(omega)
    s = -b * np.abs(b) / (2.0 * om)
    # relative tolerance so that points computed on the curve count as on it
    tol = 1e-12 * (np.abs(a) + np.abs(s) + 1e-300)
    diff = a - s
    side = np.where(diff > tol, 1.0, np.where(diff < -tol, -1.0, np.sign(b)))
    return np.where((a == 0) & (b == 0), 0.0, side)


def time_optimal_control(dq, dq_dot, omega, omega_min=None):
    """The time-optimal acceleration u*(Δq, Δq̇) of eq. 27.33 (rad/s²), zero at the origin.

    ``omega`` is Ω > 0, the bound used in the switching curve. Where the law says +Ω the value
    is ``omega``; where it says -Ω it is ``omega_min`` (< 0, default ``-omega``): eq. 27.37 allows
    different limits Ω_min and Ω_max while keeping Ω in the switching condition.
    """
    om = _omega(omega)
    lo = -om if omega_min is None else np.asarray(omega_min, dtype=float)
    if np.any(lo >= 0):
        raise InvalidInputError("Ω_min must be negative", omega_min=omega_min)
    side = _side(dq, dq_dot, om)
    return np.where(side > 0, lo, np.where(side < 0, om, 0.0))


def minimal_time(dq, dq_dot, omega):
    """The least time T* (s) from (α, β) = (Δq, Δq̇) to (0, 0) with |u| ≤ Ω (closed form)."""
    a = finite_array(dq, "dq")
    b = finite_array(dq_dot, "dq_dot")
    om = _omega(omega)
    sig = _side(a, b, om)
    rad = np.maximum(sig * a / om + b * b / (2 * om * om), 0.0)
    rad = np.where(_on_curve(a, b, om), 0.0, rad)
    return np.where(sig == 0, 0.0, sig * b / om + 2.0 * np.sqrt(rad))


def _on_curve(a, b, om) -> np.ndarray:
    s = -b * np.abs(b) / (2.0 * om)
    return np.abs(a - s) <= 1e-12 * (np.abs(a) + np.abs(s) + 1e-300)


def switch_time(dq, dq_dot, omega):
    """The time (s) at which the time-optimal trajectory reaches the switching curve and the
    control changes sign; 0 if it starts on the curve (no switch at all)."""
    a = finite_array(dq, "dq")
    b = finite_array(dq_dot, "dq_dot")
    om = _omega(omega)
    sig = _side(a, b, om)
    rad = np.maximum(sig * a / om + b * b / (2 * om * om), 0.0)
    ts = np.maximum(sig * b / om + np.sqrt(rad), 0.0)
    return np.where((sig == 0) | _on_curve(a, b, om), 0.0, ts)


@dataclass(frozen=True)
class TimeOptimalTrajectory:
    """A sampled time-optimal trajectory: ``t`` (N,), ``dq`` (N,), ``dq_dot`` (N,), ``u`` (N,)
    (the control on [t_k, t_{k+1}); 0 after the final time), ``switch_time`` and ``final_time``
    (s), ``omega`` (rad/s²)."""

    t: np.ndarray
    dq: np.ndarray
    dq_dot: np.ndarray
    u: np.ndarray
    switch_time: float
    final_time: float
    omega: float

    def as_dict(self) -> dict:
        """The trajectory as JSON: t (s), Δq (rad), Δq̇ (rad/s), u (rad/s²) and the switching data."""
        return {
            "t": self.t,
            "dq": self.dq,
            "dq_dot": self.dq_dot,
            "u": self.u,
            "switch_time": self.switch_time,
            "final_time": self.final_time,
            "omega": self.omega,
        }


def time_optimal_trajectory(alpha: float, beta: float, omega: float, n: int = 201,
                            t_end: float | None = None) -> TimeOptimalTrajectory:
    """The exact time-optimal trajectory from (α, β) to (0, 0) (seed 000, eqs. 27.32-27.33).

    Two parabolic arcs in closed form: u₁ = -σΩ on [0, t_s], u₂ = +σΩ on [t_s, T*], rest after.
    ``n`` samples (≥ 2) on [0, t_end] with ``t_end = T*`` by default (longer shows the rest).
    """
    a = float(finite_array(alpha, "dq"))
    b = float(finite_array(beta, "dq_dot"))
    om = float(_omega(omega))
    if not (isinstance(n, (int, np.integer)) and 2 <= n <= 100_000):
        raise InvalidInputError("the number of samples n must be an integer from 2 to 100000", n=n)
    sig = float(_side(a, b, om))
    with np.errstate(over="ignore", invalid="ignore"):
        T = float(minimal_time(a, b, om))
        ts = float(switch_time(a, b, om))
    if not (np.isfinite(T) and np.isfinite(ts)):
        raise InvalidInputError(
            "the return time T* overflows: (α, β) is too far from the origin for this Ω "
            "(α/Ω or β²/Ω² exceeds floating point)", dq=a, dq_dot=b, omega=om)
    if t_end is None:
        t_end = T
    t_end = float(finite_array(t_end, "t_end"))
    if t_end < 0:
        raise InvalidInputError("t_end must not be negative", t_end=t_end)
    t = np.linspace(0.0, t_end, n)
    u1, u2 = -sig * om, sig * om
    if bool(_on_curve(a, b, om)):
        u2 = u1  # already on the curve: one braking arc, no switch
    with np.errstate(over="ignore", invalid="ignore"):  # overflow is refused just below
        # state at the switch
        q_s = a + b * ts + 0.5 * u1 * ts**2
        v_s = b + u1 * ts
        t1 = np.minimum(t, ts)
        t2 = np.clip(t - ts, 0.0, T - ts)
        dq = np.where(t <= ts, a + b * t1 + 0.5 * u1 * t1**2, q_s + v_s * t2 + 0.5 * u2 * t2**2)
        dq_dot = np.where(t <= ts, b + u1 * t1, v_s + u2 * t2)
    u = np.where(t < ts, u1, np.where(t < T, u2, 0.0))
    done = t >= T
    dq = np.where(done, 0.0, dq)
    dq_dot = np.where(done, 0.0, dq_dot)
    if not (np.all(np.isfinite(dq)) and np.all(np.isfinite(dq_dot))):
        raise InvalidInputError(
            "the trajectory from (α, β) overflows floating point: use physical magnitudes",
            dq=a, dq_dot=b, omega=om)
    return TimeOptimalTrajectory(t, dq, dq_dot, u, ts, T, om)


def proximate_time_optimal_control(dq, dq_dot, omega, bandwidth: float = 25.0,
                                   margin: float = 0.9):
    """A sampled-data realisation of eq. 27.33 that does not chatter (rad/s²).

    The pure law switches between ±Ω at every sample once the state is near the switching curve
    or the origin; on a biped every such switch of a stance joint throws the ZMP by J·2Ω/R_z
    (tens of cm for the ankle). The "proximate time-optimal" law (Workman 1987) keeps the
    seed's switching parabola but tracks it with a velocity loop, and is linear near the origin::

        u = sat_Ω( k_v (v_ref(Δq) - Δq̇) ),
        v_ref(e) = -(k_p/k_v) e                              for |e| ≤ Ω/k_p,
        v_ref(e) = -sign(e) (sqrt(2 margin Ω |e|) - Ω/k_v)   otherwise,

    with k_p = bandwidth², k_v = sqrt(2 k_p / margin) (C¹ junction). Far from the origin it is
    bang-bang with the deceleration parabola of Ω·margin; near it a linear loop with natural
    frequency ``bandwidth`` (rad/s) and damping 1/sqrt(2 margin). ``margin`` in (0, 1].
    """
    a = finite_array(dq, "dq")
    b = finite_array(dq_dot, "dq_dot")
    om = _omega(omega)
    bandwidth = np.asarray(bandwidth, dtype=float)
    if not (0 < margin <= 1) or not np.all(np.isfinite(bandwidth) & (bandwidth > 0)):
        raise InvalidInputError("the proximate law needs 0 < margin ≤ 1 and a positive bandwidth",
                                margin=margin, bandwidth=bandwidth)
    return _proximate(a, b, om, bandwidth, margin)


def _proximate(a, b, om, bandwidth, margin=0.9):
    """The proximate law without input checks (the simulation's inner loop)."""
    kp = bandwidth * bandwidth
    kv = np.sqrt(2 * kp / margin)
    absa = np.abs(a)
    far = -np.sign(a) * (np.sqrt(2 * margin * om * absa) - om / kv)
    v_ref = np.where(absa <= om / kp, -(kp / kv) * a, far)
    return np.clip(kv * (v_ref - b), -om, om)


def sampled_trajectory(alpha: float, beta: float, omega: float, law: str = "bang-bang",
                       dt: float = 1e-3, t_end: float = 1.0, bandwidth: float = 25.0):
    """The double integrator Δq̈ = u (eq. 27.32) under a *sampled* law: u is computed from the
    state every ``dt`` (s) and held (zero-order hold; exact integration in between), as a
    controller does. ``law``: ``"bang-bang"`` (eq. 27.33 literally: once the state reaches the
    origin's neighbourhood it switches ±Ω at every sample — chattering of amplitude ~Ω dt²)
    or ``"proximate"`` (:func:`proximate_time_optimal_control`, ``bandwidth`` rad/s).
    Returns ``(t (N,), dq (N,), dq_dot (N,), u (N,))`` (u[k] held on [t_k, t_k+1))."""
    a = float(finite_array(alpha, "dq"))
    b = float(finite_array(beta, "dq_dot"))
    om = float(_omega(omega))
    if law not in ("bang-bang", "proximate"):
        raise InvalidInputError('the law is "bang-bang" or "proximate"', law=law)
    if not (np.isfinite(dt) and 1e-5 <= dt <= 0.1 and np.isfinite(t_end) and 0 < t_end <= 20
            and t_end / dt <= 200_000):
        raise InvalidInputError("the sampling needs 1e-5 ≤ dt ≤ 0.1 s and 0 < t_end ≤ 20 s",
                                dt=dt, t_end=t_end)
    n = int(round(t_end / dt)) + 1
    q, v, u = np.empty(n), np.empty(n), np.empty(n)
    q[0], v[0] = a, b
    for k in range(n):
        if law == "bang-bang":
            u[k] = float(time_optimal_control(q[k], v[k], om))
        else:
            u[k] = float(_proximate(np.array(q[k]), np.array(v[k]), om, bandwidth))
        if k + 1 < n:
            q[k + 1] = q[k] + v[k] * dt + 0.5 * u[k] * dt * dt
            v[k + 1] = v[k] + u[k] * dt
    return np.arange(n) * dt, q, v, u
