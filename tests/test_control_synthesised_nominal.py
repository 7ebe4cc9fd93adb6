"""The simulation around the 20-link gait synthesised by the semi-inverse method (issue 13):
the interpolated nominal, the prescribed (ideal-servo) joints, and the seed's disturbance."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.control import simulate_half_step
from screwzmp.control.nominal import nominal_half_step, synthesised_half_step
from screwzmp.control.plant import PrescribedPlant
from screwzmp.control.simulation import plant_for


@pytest.fixture(scope="module")
def nominal():
    return synthesised_half_step()


def test_the_interpolated_nominal_passes_through_the_synthesised_samples(nominal):
    r = nominal.result
    q, v, a = nominal(r.t)
    np.testing.assert_allclose(q, r.q, atol=1e-12)
    np.testing.assert_allclose(v, r.v, atol=1e-9)
    np.testing.assert_allclose(a, r.a, atol=1e-6)
    assert nominal.T == pytest.approx(0.75) and nominal.describe()["kind"] == "synthesised"


def test_hybrid_dynamics_equal_the_reduced_model_when_nothing_is_prescribed_to_move():
    """Two routes: the full model with the non-actuated joints prescribed (here held still: the
    hand-made nominal keeps them constant) against pinocchio's ABA on the reduced model."""
    nom = nominal_half_step()
    base = plant_for(nom)
    pp = PrescribedPlant(base, nom, 1e-3, 10)
    rng = np.random.default_rng(2)
    x = np.r_[base.q_locked[base.full_index] + rng.normal(scale=0.1, size=8), rng.normal(size=8),
              rng.normal(scale=3.0, size=8)]
    bu = rng.normal(size=8)
    np.testing.assert_allclose(pp.rhs(pp.new_data(), x, bu, 3), base.rhs(base.new_data(), x, bu),
                               rtol=1e-9, atol=1e-9)


def test_undisturbed_the_biped_follows_the_synthesised_gait(nominal):
    r = simulate_half_step(disturbance={}, zmp_feedback=False, nominal=nominal)
    assert not r.tipped and len(r.t) == 751
    assert np.max(np.abs(r.dq)) < 2e-4
    assert np.max(np.abs(r.zmp_deviation)) < 2e-3
    # the lateral sway is prescribed: q3 follows the synthesis
    q3 = nominal(r.t)[0][:, 2]
    assert np.ptp(q3) > 0.05 and np.max(np.abs(r.q[:, 2] - q3)) < 1e-12


def test_the_seed_disturbance_around_the_synthesised_gait(nominal):
    """With the ZMP at the ankle (law I) the heel is only 6 cm away: local control alone tips
    at once; k_ZMP = 1 holds the ZMP within a few mm (the ankle drifting by ~0.15 rad)."""
    local = simulate_half_step(zmp_feedback=False, omega_max=3.0, nominal=nominal)
    assert local.tipped and local.tip_edge == "heel" and local.tip_time < 0.02
    strong = simulate_half_step(omega_max=3.0, k_zmp=1.0, nominal=nominal)
    s = strong.summary()
    assert not strong.tipped and s["mean_zmp_deviation"] < 0.005 and 0.1 < s["ankle_drift"] < 0.2


def test_the_stored_curve_of_the_synthesised_nominal_is_the_simulation_s(nominal):
    from screwzmp.control.curves import K_ZMP_GRID, curve_point, stored_curves

    data = stored_curves()["synthesised"]
    assert data["nominal"]["kind"] == "synthesised"
    for om, k in ((3.0, 0.9), (5.0, 1.0)):
        stored = data["readings"]["measured"]["curves"][f"{om:g}"][list(K_ZMP_GRID).index(k)]
        fresh = curve_point("measured", om, k, nominal)
        assert stored["tipped"] == fresh["tipped"]
        assert stored["mean_zmp_deviation"] == pytest.approx(fresh["mean_zmp_deviation"], rel=1e-6)
