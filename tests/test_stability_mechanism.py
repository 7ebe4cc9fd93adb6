"""The nine-DOF sagittal mechanism with motors (seed 000, Fig. 27.25) against pinocchio's own
inverse dynamics and the pendulum formula (27.49)."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.control.nominal import nominal_half_step
from screwzmp.models import load_biped
from screwzmp.stability.mechanism import COMPOSITE_POWERED, UNPOWERED, SagittalMechanism


@pytest.fixture(scope="module")
def biped():
    return load_biped("vukobratovic20")


@pytest.fixture(scope="module")
def upright(biped):
    return SagittalMechanism(biped)


@pytest.fixture(scope="module")
def walking(biped):
    nom = nominal_half_step()
    q, v, a = nom(np.array([0.3]))
    return SagittalMechanism(biped, q[0], v[0], a[0])


@pytest.mark.parametrize("which", ["upright", "walking"])
def test_accelerations_satisfy_mechanism_and_motors(which, request, biped):
    """Route 1: the assembled linear solve. Route 2: pinocchio's RNEA (b.inverse_dynamics) on
    the resulting accelerations, and the motor equations of eq. 27.34."""
    m = request.getfixturevalue(which)
    rng = np.random.default_rng(7)
    for _ in range(5):
        dx = rng.normal(size=26) * np.tile([0.02, 0.2, 5.0], 9)[:26]
        x = m.x0 + dx
        acc, P = m.accelerations(x)
        qa, va, ia = m._split(x)
        q, v, a = m.q0.copy(), m.v0.copy(), m.a0.copy()
        q[m._a], v[m._a], a[m._a] = qa, va, acc
        tau = biped.inverse_dynamics(q, v, a)
        kN = biped.index(UNPOWERED)
        assert tau[kN] == pytest.approx(m.PN0, abs=1e-8)  # the unpowered joint: no extra torque
        np.testing.assert_allclose(tau[m._a[m._p]], P, rtol=1e-9, atol=1e-8)
        for r, j in enumerate(m.powered):
            act = m.actuators[j]
            k = m.active.index(j)
            assert acc[k] == pytest.approx(act.a22 * va[k] + act.a23 * ia[r] + act.f2 * P[r], abs=1e-9)


def test_nominal_is_an_equilibrium_of_the_deviation_model(upright, walking):
    for m in (upright, walking):
        acc, _ = m.nominal()
        np.testing.assert_allclose(acc, m.a0[m._a], atol=1e-9)


def test_pendulum_formula_matches_locked_linearisation(upright):
    """c_o* = Mgρ/(I_o + Mρ²) (eq. 27.49) against ∂q̈_N/∂q_N of the exact model with every
    other joint locked (the whole mechanism as one rigid pendulum)."""
    p = upright.pendulum()
    H = upright.biped.mass_matrix(upright.q0)
    assert p["I_about_joint"] == pytest.approx(H[1, 1])
    r = upright.biped.com(upright.q0) - upright.biped.joint_positions(upright.q0)[1]
    assert p["rho"] == pytest.approx(np.linalg.norm(r[[0, 2]]))  # axis of q2 is ±y
    c0 = p["M"] * 9.81 * p["rho"] / p["I_about_joint"]
    others = [j for j in upright.active if j not in (UNPOWERED, COMPOSITE_POWERED)]
    J, _ = upright.jacobian(locked=others)
    iN = upright.active.index(UNPOWERED)
    assert J[iN, upright.layout.q_idx[UNPOWERED]] == pytest.approx(c0, rel=2e-3)


def test_jacobian_is_step_independent_and_linear_in_currents(upright):
    J1, P1 = upright.jacobian(steps=(1e-6, 1e-6, 1e-3))
    J2, P2 = upright.jacobian(steps=(1e-5, 1e-5, 1.0))
    np.testing.assert_allclose(J1, J2, rtol=1e-4, atol=1e-6)
    np.testing.assert_allclose(P1, P2, rtol=1e-4, atol=1e-6)
    # the ankle current acts on the unpowered joint through its reaction torque only
    iN = upright.active.index(UNPOWERED)
    assert J1[iN, upright.layout.i_idx[COMPOSITE_POWERED]] < 0
