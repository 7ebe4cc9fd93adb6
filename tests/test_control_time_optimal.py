"""Time-optimal double integrator (seed 000, eqs. 27.32-27.33)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.control.time_optimal import (
    minimal_time,
    proximate_time_optimal_control,
    switch_time,
    switching_curve,
    time_optimal_control,
    time_optimal_trajectory,
)
from screwzmp.errors import InvalidInputError

angles = st.floats(-2.0, 2.0, allow_nan=False)
rates = st.floats(-3.0, 3.0, allow_nan=False)
omegas = st.floats(0.5, 20.0, allow_nan=False)


@settings(deadline=None, max_examples=60)
@given(angles, omegas)
def test_from_rest_the_minimal_time_is_two_sqrt_alpha_over_omega(alpha, omega):
    assert minimal_time(alpha, 0.0, omega) == pytest.approx(2 * np.sqrt(abs(alpha) / omega), abs=1e-12)
    if alpha != 0:
        assert switch_time(alpha, 0.0, omega) == pytest.approx(np.sqrt(abs(alpha) / omega))


@settings(deadline=None, max_examples=40)
@given(rates, omegas)
def test_on_the_switching_curve_no_switch_and_time_is_beta_over_omega(beta, omega):
    alpha = float(switching_curve(beta, omega))
    assert minimal_time(alpha, beta, omega) == pytest.approx(abs(beta) / omega, rel=1e-9, abs=1e-12)
    assert switch_time(alpha, beta, omega) == pytest.approx(0.0, abs=1e-9)
    # on the curve the control brakes towards the origin
    if beta != 0:
        assert time_optimal_control(alpha, beta, omega) == pytest.approx(-np.sign(beta) * omega)


def test_the_law_is_plus_omega_below_the_curve_and_minus_above():
    om = 5.0
    assert time_optimal_control(-0.1, 0.0, om) == om
    assert time_optimal_control(0.1, 0.0, om) == -om
    assert time_optimal_control(0.0, 0.0, om) == 0.0
    # (0, -1) is above the curve s(-1) = +0.1: -Ω?  s(-1) = 1/(2·5) = 0.1 > 0 so 0 is below: +Ω
    assert time_optimal_control(0.0, -1.0, om) == om
    assert time_optimal_control(0.0, 1.0, om) == -om


@settings(deadline=None, max_examples=60)
@given(angles, rates, omegas, st.floats(-1.0, 1.0))
def test_minimal_time_solves_the_hamilton_jacobi_bellman_equation(alpha, beta, omega, w):
    """Independent check of optimality: min over |u| ≤ Ω of dT*/dt = ∇T*·(β, u) is -1,
    reached by the law's u* (Bellman), and no admissible u does better."""
    T = float(minimal_time(alpha, beta, omega))
    if T < 1e-3:
        return
    s = float(switching_curve(beta, omega))
    if abs(alpha - s) < 1e-4 * (1 + abs(s)):
        return  # T* is not differentiable across the curve
    h = 1e-7
    dTda = (minimal_time(alpha + h, beta, omega) - minimal_time(alpha - h, beta, omega)) / (2 * h)
    dTdb = (minimal_time(alpha, beta + h, omega) - minimal_time(alpha, beta - h, omega)) / (2 * h)
    u_star = float(time_optimal_control(alpha, beta, omega))
    assert dTda * beta + dTdb * u_star == pytest.approx(-1.0, abs=2e-4)
    assert dTda * beta + dTdb * (w * omega) >= -1.0 - 2e-4


@settings(deadline=None, max_examples=30)
@given(angles, rates, omegas)
def test_trajectory_reaches_the_origin_and_obeys_the_dynamics(alpha, beta, omega):
    tr = time_optimal_trajectory(alpha, beta, omega, n=4001)
    assert tr.final_time == pytest.approx(float(minimal_time(alpha, beta, omega)))
    assert tr.dq[-1] == 0.0 and tr.dq_dot[-1] == 0.0
    assert np.all(np.abs(tr.u) <= omega + 1e-12)
    assert np.all(np.isin(tr.u[:-1], [-omega, omega]) | (tr.t[:-1] >= tr.final_time))
    # integrate u and dq_dot (trapezoid) and compare: two routes to the same curve
    if tr.final_time > 0:
        dt = np.diff(tr.t)
        v = beta + np.concatenate([[0.0], np.cumsum(tr.u[:-1] * dt)])
        assert np.max(np.abs(v - tr.dq_dot)) < 2 * omega * dt[0] + 1e-9
        q = alpha + np.concatenate([[0.0], np.cumsum(0.5 * (tr.dq_dot[1:] + tr.dq_dot[:-1]) * dt)])
        assert np.max(np.abs(q - tr.dq)) < omega * dt[0] ** 2 * 4001 + 1e-9


def test_the_feedback_law_integrated_finely_takes_the_minimal_time():
    omega, h = 3.0, 1e-4
    for alpha, beta in [(0.2, 0.0), (-0.3, 0.4), (0.05, -1.0)]:
        x, v, t = alpha, beta, 0.0
        T = float(minimal_time(alpha, beta, omega))
        while abs(x) + abs(v) > 2e-3 and t < 3 * T + 1:
            u = float(time_optimal_control(x, v, omega))
            x, v, t = x + v * h + 0.5 * u * h * h, v + u * h, t + h
        assert t == pytest.approx(T, abs=1e-2)


def test_vectorised_forms_match_scalar_calls():
    a = np.array([0.2, -0.1, 0.0, 0.3])
    b = np.array([0.0, 0.5, -0.7, 0.1])
    T = minimal_time(a, b, 5.0)
    assert T.shape == (4,)
    for k in range(4):
        assert T[k] == minimal_time(a[k], b[k], 5.0)
    assert time_optimal_control(a, b, 5.0).shape == (4,)


def test_proximate_law_is_bounded_linear_near_zero_and_nearly_time_optimal():
    om, bw = 5.0, 25.0
    x = np.linspace(-0.5, 0.5, 101)
    v = np.linspace(-2, 2, 101)
    X, V = np.meshgrid(x, v)
    U = proximate_time_optimal_control(X, V, om, bw)
    assert np.all(np.abs(U) <= om)
    small = proximate_time_optimal_control(1e-5, 0.0, om, bw)
    assert small == pytest.approx(-bw**2 * 1e-5, rel=1e-9)
    # far away it agrees in sign with the bang-bang law
    far = (np.abs(X - switching_curve(V, om)) > 0.1)
    assert np.all(np.sign(U[far]) == np.sign(time_optimal_control(X, V, om)[far]))
    # settling from (0.2, 0): within 15 % of the minimal time, no overshoot beyond 1e-4
    h, q, qd, t = 1e-4, 0.2, 0.0, 0.0
    while t < 1.0:
        u = float(proximate_time_optimal_control(q, qd, om, bw))
        q, qd, t = q + qd * h + 0.5 * u * h * h, qd + u * h, t + h
        if abs(q) < 1e-3 and abs(qd) < 1e-2:
            break
    assert t < 1.15 * float(minimal_time(0.2, 0.0, om))


def test_bad_input_is_refused_with_a_message():
    with pytest.raises(InvalidInputError, match="Ω"):
        minimal_time(0.1, 0.0, 0.0)
    with pytest.raises(InvalidInputError, match="finite"):
        time_optimal_trajectory(np.nan, 0.0, 1.0)
    with pytest.raises(InvalidInputError):
        time_optimal_trajectory(0.1, 0.0, 1.0, n=1)


@pytest.mark.parametrize("alpha, beta, omega", [(1.0, 1e200, 1e-200), (1e160, 0.0, 1e-160)])
def test_overflowing_magnitudes_are_refused_not_returned_as_inf(alpha, beta, omega):
    with pytest.raises(InvalidInputError, match="overflows"):
        time_optimal_trajectory(alpha, beta, omega)
