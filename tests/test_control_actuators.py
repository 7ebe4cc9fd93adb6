"""DC-motor actuators of seed 000 (eq. 27.34, Table 27.3)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from screwzmp.control.actuators import (
    ACTUATOR_OF_JOINT_20LINK,
    M1,
    M2,
    SEED_9DOF_TO_20LINK,
    TABLE_27_3_JOINTS,
    actuator_for_joint,
)
from screwzmp.errors import InvalidInputError, ModelError


def test_table_27_3_as_printed():
    assert (M1.a22, M1.a23, M1.a32, M1.a33, M1.b3, M1.f2) == (-3.0, 0.13, -1e5, -450.0, 2000.0, -7e-4)
    assert (M2.a22, M2.a23, M2.a32, M2.a33, M2.b3, M2.f2) == (-1.928, 4.03, -6800.0, -264.0, 400.0, -0.179)
    assert TABLE_27_3_JOINTS["M1"] == (2, 3, 6, 7) and TABLE_27_3_JOINTS["M2"] == (4, 5, 8, 9)
    np.testing.assert_array_equal(M1.A, [[0, 1, 0], [0, -3.0, 0.13], [0, -1e5, -450.0]])
    np.testing.assert_array_equal(M2.b, [0, 0, 400.0])
    np.testing.assert_array_equal(M2.f, [0, -0.179, 0])


def test_the_seed_composite_subsystem_uses_m1_at_the_ankle():
    # seed 27.4.3: A_z^8* rows 4-5 are (.., -3, 0.13) and (.., -100000, -450), b_z = 2000 for
    # joint 2 of Fig. 27.25 (the stance ankle), i.e. q4 of the 20-link model
    assert SEED_9DOF_TO_20LINK[2] == "q4"
    assert actuator_for_joint("q4") is M1


def test_joint_assignment_of_the_20_link_model():
    m1 = sorted(j for j, a in ACTUATOR_OF_JOINT_20LINK.items() if a is M1)
    m2 = sorted(j for j, a in ACTUATOR_OF_JOINT_20LINK.items() if a is M2)
    assert m1 == ["q12", "q13", "q4", "q5"]
    assert m2 == ["q11", "q15", "q16", "q6"]
    assert actuator_for_joint("q3") is None and actuator_for_joint("q2") is None
    with pytest.raises(ModelError):
        actuator_for_joint("q21")
    with pytest.raises(ModelError):
        actuator_for_joint("q4", model="vukobratovic14")


@pytest.mark.parametrize("act", [M1, M2])
def test_physical_reading_reproduces_the_three_rows(act):
    rng = np.random.default_rng(1)
    x = rng.normal(size=(50, 3))
    P = rng.normal(scale=30, size=50)
    u = rng.normal(scale=5, size=50)
    xd = act.derivative(x, P, u)
    # J_m q̈ = -B q̇ + K_t i - P ;  L di/dt = u - R i - K_e q̇
    qdd = (-act.viscous_friction * x[:, 1] + act.torque_constant * x[:, 2] - P) / act.reflected_inertia
    didt = (u - act.resistance * x[:, 2] - act.back_emf_constant * x[:, 1]) / act.inductance
    np.testing.assert_allclose(xd[:, 0], x[:, 1])
    np.testing.assert_allclose(xd[:, 1], qdd, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(xd[:, 2], didt, rtol=1e-12, atol=1e-6)
    # the solved rows are inverses of the model
    np.testing.assert_allclose(act.current_for(xd[:, 1], x[:, 1], P), x[:, 2], atol=1e-9)
    np.testing.assert_allclose(act.torque(xd[:, 1], x[:, 1], x[:, 2]), P, atol=1e-6)
    np.testing.assert_allclose(act.input_for(xd[:, 2], x[:, 1], x[:, 2]), u, atol=1e-9)


@pytest.mark.parametrize("act", [M1, M2])
def test_free_actuator_is_stable_but_for_the_angle_integrator(act):
    p = act.poles()
    assert np.sum(np.abs(p) < 1e-9) == 1
    assert np.all(p[np.abs(p) > 1e-9].real < 0)


def test_bad_state_is_refused():
    with pytest.raises(InvalidInputError):
        M1.derivative([0.0, 1.0], 0.0, 0.0)


def test_armature_coupling_equals_the_actuator_rows_with_the_mechanism_torque():
    """Two routes: pinocchio ABA with the motors' reflected inertia as armature and the torque
    K_t i - B q̇, versus the actuator's second row with P = H q̈ + h from RNEA (no armature)."""
    from screwzmp.control.nominal import nominal_half_step
    from screwzmp.control.simulation import plant_for

    pl = plant_for(nominal_half_step())
    rm = pl.rmodel
    rd = rm.createData()
    rng = np.random.default_rng(3)
    qr = pin.neutral(rm) + rng.normal(scale=0.2, size=rm.nq)
    vr = rng.normal(scale=0.5, size=rm.nv)
    cur = rng.normal(scale=2.0, size=8)
    a = pl.acceleration(rd, qr, vr, cur)  # ABA with the armature, plant order
    fm = pl.biped.model
    qf = pl.full_configuration(qr)
    vf = np.zeros(fm.nv)
    af = np.zeros(fm.nv)
    vf[pl.full_index], af[pl.full_index] = vr, a
    P = pin.rnea(fm, fm.createData(), qf, vf, af)[pl.full_index]
    np.testing.assert_allclose(P, pl.joint_torque(vr, cur, a), rtol=1e-9, atol=1e-9)
    for k, j in enumerate(pl.joints):
        act = ACTUATOR_OF_JOINT_20LINK[j]
        row2 = act.a22 * vr[k] + act.a23 * cur[k] + act.f2 * P[k]
        assert a[k] == pytest.approx(row2, rel=1e-9, abs=1e-9)
