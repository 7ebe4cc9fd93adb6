"""The linear inverted pendulum and the capture point (screwzmp.models.lipm)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from screwzmp.errors import InvalidInputError
from screwzmp.models.lipm import capture_point, cop_for_acceleration, lipm_state, omega, recover


@settings(deadline=None, max_examples=30)
@given(st.floats(-0.3, 0.3), st.floats(-1.5, 1.5), st.floats(-0.2, 0.2), st.floats(0.5, 1.5))
def test_closed_form_matches_the_ode(c0, v0, p, z_c):
    """Route 1: the cosh/sinh solution; route 2: scipy integrates c̈ = g/z_c (c − p)."""
    t = np.linspace(0, 1.2, 25)
    c, v, a = lipm_state(t, c0, v0, p, z_c)
    sol = solve_ivp(lambda _, y: [y[1], 9.81 / z_c * (y[0] - p)], (0, 1.2), [c0, v0], t_eval=t,
                    rtol=1e-11, atol=1e-12)
    assert np.allclose(c, sol.y[0], atol=1e-7) and np.allclose(v, sol.y[1], atol=1e-7)
    # the cart-table ZMP of that motion is the CoP it was driven with
    assert np.allclose(cop_for_acceleration(c, a, z_c), p, atol=1e-9)


@settings(deadline=None, max_examples=30)
@given(st.floats(-0.3, 0.3), st.floats(-1.5, 1.5), st.floats(0.5, 1.5))
def test_cop_on_the_capture_point_stops_the_body(c0, v0, z_c):
    xi = float(capture_point(c0, v0, z_c))
    t = np.linspace(0, 2.5, 6)   # (longer: cosh ωt − sinh ωt loses digits)
    c, v, _ = lipm_state(t, c0, v0, xi, z_c)
    assert np.allclose(c + v / omega(z_c), xi, atol=1e-9)      # ξ stays put
    assert abs(c[-1] - xi) < 0.01 * abs(v0) + 1e-9 and abs(v[-1]) < 0.01 * abs(v0) + 1e-9   # e^{−ωt}


def test_the_ankle_alone_stops_pushes_up_to_omega_times_the_toe():
    w = omega(1.0)
    v_max = w * 0.18                                     # ξ(0) = v0/ω reaches the toe
    assert recover(0.99 * v_max).outcome == "rest"
    assert recover(1.01 * v_max).outcome == "falls forward"
    assert recover(-0.99 * w * 0.06).outcome == "rest"
    assert recover(-1.01 * w * 0.06).outcome == "falls backward"


def test_strictly_inside_is_not_sufficient_and_not_necessary():
    # the CoP held 1 cm behind the toe, strictly inside the sole, and the body falls
    r = recover(0.7, strategy="fixed", cop=0.17)
    assert r.strictly_inside and r.outcome == "falls forward" and np.isfinite(r.fall_time)
    assert np.all((r.p > -0.06) & (r.p < 0.18))
    # a point foot has no interior at all, and a step to the capture point stops the body
    r = recover(0.8, sole=(0.0, 0.0), step_time=0.3)
    assert not r.strictly_inside and r.outcome == "rest"
    assert np.isclose(r.rest_at, r.phases[1].foot) and abs(r.v[-1]) < 0.01


def test_a_step_short_of_the_capture_point_falls_forward_and_a_long_one_backward():
    base = recover(1.0, step_time=0.35)
    xi = base.phases[1].foot
    assert base.outcome == "rest"
    assert recover(1.0, step_time=0.35, step_to=xi - 0.25).outcome == "falls forward"
    assert recover(1.0, step_time=0.35, step_to=xi + 0.10).outcome == "falls backward"
    # within the sole the ankle absorbs the error: the CoP moves to the capture point instead
    r = recover(1.0, step_time=0.35, step_to=xi - 0.05)
    assert r.outcome == "rest" and np.isclose(r.rest_at, xi)


def test_bad_input_is_refused():
    with pytest.raises(InvalidInputError, match="z_c"):
        omega(0.0)
    with pytest.raises(InvalidInputError, match="heel"):
        recover(0.3, sole=(0.1, -0.1))
    with pytest.raises(InvalidInputError, match="step"):
        recover(0.3, step_time=5.0)
