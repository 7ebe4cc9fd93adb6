"""Powered, pendulum and composite subsystems and the whole system (seed 000, 27.47-27.59)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.control.actuators import M1, M2
from screwzmp.errors import InvalidInputError
from screwzmp.stability.subsystems import (
    GRAVITY,
    actuator_terms,
    composite_subsystem,
    pendulum_constants,
    pendulum_subsystem,
    powered_subsystem,
    whole_system,
)

finite = st.floats(-1e3, 1e3, allow_nan=False)


def test_powered_subsystem_is_the_actuator_model():
    s = powered_subsystem(M2, "q6")
    np.testing.assert_array_equal(s.A, M2.A)
    np.testing.assert_array_equal(s.F[:, 0], M2.f)
    np.testing.assert_array_equal(s.B, M2.b)
    assert actuator_terms(M2) == actuator_terms(
        dict(a22=-1.928, a23=4.03, a32=-6800, a33=-264, b=400, f=-0.179)
    )


def test_pendulum_constants_match_the_pendulum_equation():
    M, I, rho = 70.53, 8.0, 0.95
    c0, fn = pendulum_constants(M, I, rho)
    J = I + M * rho**2
    assert c0 == pytest.approx(M * GRAVITY * rho / J) and fn == pytest.approx(1 / J)
    A, f = pendulum_subsystem(c0, fn)
    # the linearised pendulum: q̈ = c0 q + fn P, unstable with rate sqrt(c0)
    assert np.max(np.linalg.eigvals(A).real) == pytest.approx(np.sqrt(c0))
    with pytest.raises(InvalidInputError):
        pendulum_constants(-1.0, I, rho)


@settings(deadline=None, max_examples=30)
@given(
    st.lists(finite, min_size=5, max_size=5),
    st.lists(finite, min_size=2, max_size=2),
    st.lists(finite, min_size=3, max_size=3),
    st.lists(finite, min_size=2, max_size=2),
)
def test_composite_model_is_exact_whatever_d1_d2(x, P, d1, d2):
    """A_z* x + F_z P* = A_z x + F_z P with P* of eq. 27.55: D1, D2 only move terms."""
    x, P = np.array(x), np.array(P)
    c0, fn = 0.882, 0.01387
    s = composite_subsystem(c0, fn, d1, d2, M1)
    s0 = composite_subsystem(c0, fn, [0, 0, 0], [0, 0], M1)
    P_star = np.array([P[0] - np.dot(d1, x[2:]) / fn, P[1] - np.dot(d2, x[:2]) / M1.f2])
    np.testing.assert_allclose(s.A @ x + s.F @ P_star, s0.A @ x + s0.F @ P, rtol=1e-9, atol=1e-6)


def test_whole_system_is_block_diagonal():
    subs = [powered_subsystem(M1, "q5"), powered_subsystem(M2, "q6"),
            composite_subsystem(0.882, 0.01387, [-80, -10, 0], [300, 100], M1)]
    A, F, B = whole_system(subs)
    assert A.shape == (11, 11) and F.shape == (11, 4) and B.shape == (11, 3)
    np.testing.assert_array_equal(A[6:, 6:], subs[2].A)
    assert np.all(A[:3, 3:] == 0) and np.all(A[6:, :6] == 0)
    np.testing.assert_array_equal(B[:, 2], np.r_[np.zeros(6), subs[2].B])


def test_bad_composite_input():
    with pytest.raises(InvalidInputError, match="d1"):
        composite_subsystem(0.8, 0.01, [1, 2], [3, 4], M1)
    with pytest.raises(InvalidInputError, match="term"):
        composite_subsystem(0.8, 0.01, [1, 2, 3], [3, 4], {"a22": 1})
    with pytest.raises(InvalidInputError):
        composite_subsystem(0.8, 0.0, [1, 2, 3], [3, 4], M1)
