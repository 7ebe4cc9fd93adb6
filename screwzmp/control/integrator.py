"""The integrator of the control simulation: one classical RK4 step under a held input.

Why a fixed-step RK4 (and not an adaptive scipy solver) for seed 000's example 27.3.3: the
control is sampled every Δt and held (zero-order hold), so the right-hand side jumps at every
sample; an adaptive solver would have to restart at each one (tests/test_control_integrator.py
does exactly that with scipy's DOP853 as the reference). One RK4 step per sample never straddles
a jump. The fastest modes of the closed system are the motors' electrical poles (|λ| ≲ 450 1/s,
:meth:`~screwzmp.control.actuators.DcActuator.poles`): with Δt = 1 ms, |λΔt| ≤ 0.45, well
inside RK4's stability region (|λΔt| < 2.78), local error ~ (λΔt)^5/120 ≈ 1e-4 of a fast
transient. The test holds RK4 against DOP853 (rtol 1e-10) over the seed example.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = ["rk4_step"]


def rk4_step(f: Callable[[np.ndarray], np.ndarray], x: np.ndarray, h: float,
             k1: np.ndarray | None = None, f_mid: Callable | None = None,
             f_end: Callable | None = None) -> np.ndarray:
    """One classical Runge-Kutta step of ``ẋ = f(x)`` (the input held inside ``f``) from ``x``
    over ``h``: ``x + h/6 (k1 + 2 k2 + 2 k3 + k4)``. ``k1 = f(x)`` may be passed when it is
    already known (the simulation measures it at the sample instant). For a right-hand side
    that depends on time, ``f`` is the one at the step's start, ``f_mid`` at its middle (stages
    2 and 3) and ``f_end`` at its end (stage 4)."""
    f_mid = f if f_mid is None else f_mid
    f_end = f if f_end is None else f_end
    if k1 is None:
        k1 = f(x)
    h2 = 0.5 * h
    k2 = f_mid(x + h2 * k1)
    k3 = f_mid(x + h2 * k2)
    k4 = f_end(x + h * k3)
    return x + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
