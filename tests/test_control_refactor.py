"""The split of the half-step simulation (issue 13) changed no result: the new plant /
integrator / measurement / controller against a frozen copy of the former single function
(tests/legacy_half_step.py), sample by sample, on the runs the lesson and the seed use."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.control import simulate_half_step
from tests import legacy_half_step as legacy

FIELDS = ("q", "v", "a", "zmp", "zmp_measured_deviation", "currents", "inputs", "torques",
          "sensors", "zmp_input", "normal_force", "friction_ratio", "margin")


@pytest.mark.parametrize("kw", [
    {},                                                   # the seed example, ZMP feedback
    {"zmp_feedback": False, "omega_max": 3.0},            # local only, no tipping
    {"zmp_feedback": False, "omega_max": 7.0},            # tips over the heel
    {"omega_max": 7.0, "k_zmp": 1.0},
    {"compensating_joint": "hip"},
    {"force_feedback": False, "zmp_feedback": False},
    {"disturbance": {"q15": -0.2, "q11": 0.05}, "k_zmp": 0.8},
])
def test_the_split_simulation_reproduces_the_former_one(kw):
    new = simulate_half_step(**kw)
    old = legacy.simulate_half_step(**kw)
    assert (new.tipped, new.tip_time, new.tip_edge) == (old.tipped, old.tip_time, old.tip_edge)
    np.testing.assert_array_equal(new.t, old.t)
    for name in FIELDS:
        a, b = getattr(new, name), getattr(old, name)
        scale = max(1.0, float(np.nanmax(np.abs(b))))
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9 * scale, err_msg=name)
    renamed = {"T": "half_step"}  # issue 16: the half-step's duration has one name
    for key, val in old.parameters.items():
        if key != "nominal":
            assert new.parameters[renamed.get(key, key)] == val, key


def test_the_intended_change_no_flat_foot_samples_after_tipping():
    """The former function went on integrating the flat-foot model after the ZMP had reached the
    heel when ``stop_on_tip=False`` (the ZMP then far beyond the heel: meaningless samples). The
    new one switches to the mechanism rotating about the heel (tests/test_control_tipping.py);
    up to the tip both agree."""
    old = legacy.simulate_half_step(zmp_feedback=False, omega_max=7.0, stop_on_tip=False)
    new = simulate_half_step(zmp_feedback=False, omega_max=7.0, stop_on_tip=False)
    assert old.tipped and len(old.t) == 751 and np.min(old.margin) < -0.05
    k = int(round(old.tip_time / 1e-3))
    np.testing.assert_allclose(new.q[: k + 1], old.q[: k + 1], atol=1e-12)
    assert np.min(new.margin) > -1e-9  # the centre of pressure never leaves the sole
