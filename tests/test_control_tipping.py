"""After the tip (stop_on_tip=False): the mechanism rotating about the sole's edge."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from screwzmp.control import simulate_half_step
from screwzmp.control.nominal import nominal_half_step
from screwzmp.control.simulation import plant_for
from screwzmp.control.tipping import EDGE_JOINT, edge_plant
from screwzmp.models import load_biped


@pytest.mark.parametrize("edge", list(EDGE_JOINT))
def test_at_zero_rotation_the_edge_model_is_the_flat_foot_model(edge):
    """Two routes for the same instant: the hinge model (foot not yet turned) and the flat-foot
    model (Biped.ground_wrench_pin) give the same ground wrench for the same motion; the hinge
    sits on the edge line on the ground."""
    pl = plant_for(nominal_half_step())
    ep = edge_plant(pl, edge)
    rng = np.random.default_rng(7)
    q = pl.q_locked[pl.full_index] + rng.normal(scale=0.1, size=8)
    v, a = rng.normal(size=8), rng.normal(size=8)
    qf = pl.full_configuration(q)
    vf, af = np.zeros_like(qf), np.zeros_like(qf)
    vf[pl.full_index], af[pl.full_index] = v, a
    F, M = pl.biped.ground_wrench_pin(qf, vf, af)
    f, m = ep.ground_wrench(ep.new_data(), np.r_[0.0, q, 0.0, v, np.zeros(8)], np.r_[0.0, a])
    np.testing.assert_allclose(f, F, atol=1e-9)
    np.testing.assert_allclose(m, M, atol=1e-9)
    assert ep.point[2] == 0.0
    # the motion's own acceleration: the hinge transmits no moment about its axis, so the
    # ground's centre of pressure is on the edge line
    y = np.r_[0.0, q, 0.0, v, np.ones(8)]
    acc, _ = ep.measure(ep.new_data(), y)
    f, m = ep.ground_wrench(ep.new_data(), y, acc)
    zmp = np.array([-m[1] / f[2], m[0] / f[2]])
    k = 0 if EDGE_JOINT[edge][0] == "q2" else 1
    assert zmp[k] == pytest.approx(ep.point[k], abs=1e-9)


def test_after_the_heel_is_reached_the_foot_rocks_on_it_and_lands_again():
    flat = simulate_half_step(zmp_feedback=False, omega_max=7.0)
    r = simulate_half_step(zmp_feedback=False, omega_max=7.0, stop_on_tip=False)
    b = load_biped("vukobratovic20")
    k = len(flat.t) - 1
    assert r.tipped and r.tip_edge == "heel" and r.tip_time == flat.tip_time
    np.testing.assert_allclose(r.q[:k], flat.q[:k], atol=1e-12)
    land = k + 1 + int(np.argmax(r.foot_angle[k + 1:] == 0.0))
    first = slice(k, land)
    assert land - k > 100
    # on the heel: the centre of pressure on the heel line, the ground pushes, the toe lifts
    np.testing.assert_allclose(r.zmp[first, 0], -b.sole["heel"], atol=1e-9)
    assert np.all(r.normal_force[first] > 0)
    assert np.all(r.foot_angle[first] >= 0) and np.max(r.foot_angle) > 1e-3
    assert np.all(r.foot_angle[:k] == 0)
    # q2 carries the rotation about the heel
    np.testing.assert_array_equal(r.q[first, 1], r.foot_angle[first])
    # it lands flat again (plastic impact) and the half-step goes on; the CoP never leaves the sole
    assert r.after_tip.startswith("on the heel from") and "landed flat again" in r.after_tip
    assert len(r.t) == 751 and np.min(r.margin) > -1e-9


def test_the_landing_impulse_acts_through_the_hinge_only():
    """Plastic landing: φ̇⁺ = 0 and M Δv is along the hinge's direction (the ground's impulse
    acts through the hinge alone), so the kinetic energy drops."""
    from screwzmp.control.simulation import _plastic_landing

    pl = plant_for(nominal_half_step())
    ep = edge_plant(pl, "heel")
    d = ep.new_data()
    rng = np.random.default_rng(4)
    y = np.r_[0.0, pl.q_locked[pl.full_index] + rng.normal(scale=0.05, size=8), -0.3,
              rng.normal(size=8), rng.normal(size=8)]
    x = _plastic_landing(ep, d, y)
    v_minus = y[9:18]
    v_plus = np.r_[0.0, x[8:16]]
    M = pin.crba(ep.rmodel, d, y[:9])
    impulse = M @ (v_plus - v_minus)
    np.testing.assert_allclose(impulse[1:], 0.0, atol=1e-9)
    assert v_plus @ M @ v_plus < v_minus @ M @ v_minus
    np.testing.assert_array_equal(x[:8], y[1:9])
    np.testing.assert_array_equal(x[16:], y[18:])


def test_the_hinge_model_conserves_energy_without_motors():
    """The edge model alone (motors' torques off: zero currents, no friction): RK4 at 1 ms for
    100 ms conserves kinetic + potential energy (pinocchio's own energy functions)."""
    pl = plant_for(nominal_half_step())
    ep = edge_plant(pl, "heel")
    rm = ep.rmodel.copy()
    rm.armature = np.zeros(rm.nv)
    d = rm.createData()
    q = np.r_[0.05, pl.q_locked[pl.full_index]]
    v = np.zeros(9)

    def f(y):
        return np.r_[y[9:], pin.aba(rm, d, y[:9], y[9:], np.zeros(9))]

    def energy(y):
        return pin.computeKineticEnergy(rm, d, y[:9], y[9:]) + pin.computePotentialEnergy(rm, d, y[:9])

    from screwzmp.control.integrator import rk4_step

    y = np.r_[q, v]
    e0 = energy(y)
    for _ in range(100):
        y = rk4_step(f, y, 1e-3)
    assert np.max(np.abs(y[9:])) > 0.1  # it moved
    assert abs(energy(y) - e0) < 1e-6 * abs(e0)
