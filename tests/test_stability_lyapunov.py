"""Local feedback, stability degree, Lyapunov functions and regions (seed 000, 27.62-27.85)."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.control.actuators import M1, M2
from screwzmp.errors import InvalidInputError
from screwzmp.stability.lyapunov import (
    Constraint,
    closed_loop,
    condition_floor,
    level_constant,
    lyapunov_function,
    modal_lyapunov_function,
    place_gains,
    stability_degree,
)
from screwzmp.stability.subsystems import composite_subsystem, powered_subsystem


@pytest.mark.parametrize("act", [M1, M2])
def test_placed_poles_and_lyapunov_decay(act):
    s = powered_subsystem(act)
    poles = [-8.0, -12.0, -300.0]
    k = place_gains(s.A, s.B, poles)
    Acl = closed_loop(s.A, s.B, k)
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(Acl).real), np.sort(poles), rtol=1e-6)
    assert stability_degree(Acl) == pytest.approx(8.0)
    V = lyapunov_function(Acl)
    # H solves eq. 27.70 with G = G0 + 2γH (positive definite)
    G = -(Acl.T @ V.H + V.H @ Acl)
    assert np.all(np.linalg.eigvalsh(0.5 * (G + G.T)) > 0)
    # certified rate between the shift and the pole bound; V̇/V ≤ -rate on random states
    assert 0.95 * 8.0 - 1e-9 <= V.rate <= 8.0 + 1e-6
    x = np.random.default_rng(1).normal(size=(500, 3)) * [0.05, 0.5, 5.0]
    assert np.all(V.derivative_rate(x) <= -V.rate + 1e-9)
    # and along an actual trajectory of the closed loop
    from scipy.linalg import expm

    x0 = np.array([0.03, -0.1, 2.0])
    for t in (0.01, 0.1, 0.3):
        assert V(expm(Acl * t) @ x0) <= V(x0) * np.exp(-V.rate * t) * (1 + 1e-9)


def test_unstable_loop_has_no_lyapunov_function():
    s = composite_subsystem(9.0, 0.014, [0, 0, 0], [0, 0], M1)  # pendulum alone: unstable
    Acl = closed_loop(s.A, s.B, np.zeros(5))
    assert stability_degree(Acl) < 0
    with pytest.raises(InvalidInputError, match="not exponentially stable"):
        lyapunov_function(Acl)


def test_level_constant_is_the_largest_admissible_ellipsoid():
    rng = np.random.default_rng(3)
    L = rng.normal(size=(3, 3))
    H = L @ L.T + 0.5 * np.eye(3)
    cons = [Constraint(np.array([1.0, 0, 0]), 0.04, "Δq"),
            Constraint(np.array([0.0, 2.0, 0.1]), 1.5, "input")]
    V0, label = level_constant(H, cons)
    # sample the boundary V = V0: no constraint is exceeded, and the active one is touched
    z = rng.normal(size=(20000, 3))
    Linv = np.linalg.cholesky(np.linalg.inv(H))
    x = (z / np.linalg.norm(z, axis=1, keepdims=True)) @ Linv.T * V0
    np.testing.assert_allclose(np.einsum("ki,ij,kj->k", x, H, x), V0**2, rtol=1e-9)
    worst = max(np.max(np.abs(x @ c.c)) / c.bound for c in cons)
    assert 0.97 < worst <= 1.0 + 1e-9
    assert label in ("Δq", "input")
    with pytest.raises(InvalidInputError):
        level_constant(H, [Constraint(np.array([1.0, 0, 0]), -1.0, "bad")])


def test_balanced_solve_gives_the_same_h():
    s = composite_subsystem(0.882, 0.01387, [-80, -10, 0], [300, 100], M1)
    Acl = closed_loop(s.A, s.B, np.zeros(5))  # the seed's A_z^8* is Hurwitz by itself
    sc = np.array([0.01, 0.1, 0.077, 0.77, 60.0])
    G0 = np.diag(1 / sc**2)
    V1 = lyapunov_function(Acl, G0=G0)
    V2 = lyapunov_function(Acl, G0=G0, scales=sc)
    np.testing.assert_allclose(V2.H, V1.H, rtol=1e-6, atol=1e-9 * np.abs(V1.H).max())
    assert V2.rate == pytest.approx(V1.rate, rel=1e-6)


def test_the_condition_floor_bounds_every_lyapunov_matrix_and_is_one_for_a_normal_loop():
    rng = np.random.default_rng(3)
    # a normal (symmetric) Hurwitz loop: ‖e^{At}‖ ≤ 1, H = I is admissible, the floor is 1
    Q = np.linalg.qr(rng.normal(size=(4, 4)))[0]
    assert condition_floor(Q @ np.diag([-1.0, -2.0, -5.0, -9.0]) @ Q.T) == pytest.approx(1.0, abs=1e-9)
    # a strongly non-normal loop: every H it admits has cond(H) ≥ the floor > 1
    A = np.array([[-1.0, 400.0, 0.0], [0.0, -2.0, 50.0], [0.0, 0.0, -3.0]])
    s = np.array([1.0, 0.1, 3.0])
    floor = condition_floor(A, s)
    assert floor > 100
    from screwzmp.stability.lyapunov import scaled_condition
    for margin in (0.5, 0.05):
        H = lyapunov_function(A, margin=margin).H
        assert scaled_condition(H, s) >= floor * (1 - 1e-9)
    assert scaled_condition(modal_lyapunov_function(A).H, s) >= floor * (1 - 1e-9)
    assert condition_floor(np.array([[0.1]])) == float("inf")
