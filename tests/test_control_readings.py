"""The readings of eqs. 27.43-27.45 (issue 13): they coincide where the equations say they must
and differ where they should; the published gain curve is what the simulation gives."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.control import READINGS, HalfStepSettings, reading_options, simulate_half_step
from screwzmp.control.curves import K_ZMP_GRID, OMEGAS, SEED_CLAIM, curve_point, stored_curves
from screwzmp.errors import InvalidInputError

ARRAYS = ("q", "v", "zmp", "currents", "inputs", "zmp_input")


def _same(a, b, atol=0.0, arrays=ARRAYS):
    assert len(a.t) == len(b.t)
    for name in arrays:
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=atol, err_msg=name)


def test_at_zero_gain_the_measured_and_the_commanded_acceleration_coincide():
    """k_ZMP = 0: eq. 27.45 adds nothing, whichever Δq̈ enters eq. 27.43."""
    a = simulate_half_step(omega_max=3.0, k_zmp=0.0, acceleration="measured")
    b = simulate_half_step(omega_max=3.0, k_zmp=0.0, acceleration="commanded")
    _same(a, b)
    assert np.all(a.zmp_input == 0.0)


def test_at_unit_gain_keeping_or_dropping_the_local_input_coincide():
    """k_ZMP = 1: Δu^k + (u_needed - Δu^k) = u_needed = 1 · u_needed."""
    a = simulate_half_step(omega_max=5.0, k_zmp=1.0, local_on_compensating=True)
    b = simulate_half_step(omega_max=5.0, k_zmp=1.0, local_on_compensating=False)
    # the same total input; its ZMP part Δu_ZMP differs by the local Δu^k it replaces
    _same(a, b, atol=1e-9, arrays=("q", "v", "zmp", "currents", "inputs"))
    assert np.max(np.abs(a.zmp_input - b.zmp_input)) > 1e-3


def test_between_the_readings_differ():
    base = simulate_half_step(omega_max=3.0, k_zmp=0.5).summary()
    com = simulate_half_step(omega_max=3.0, k_zmp=0.5, acceleration="commanded").summary()
    nol = simulate_half_step(omega_max=3.0, k_zmp=0.5, local_on_compensating=False).summary()
    # the measured Δq̈ keeps the ankle's acceleration (an integrating effect): the ZMP is held
    # better and the ankle leaves its nominal further than with the commanded u* (≈ 0)
    assert com["mean_zmp_deviation"] > base["mean_zmp_deviation"] + 0.003
    assert com["ankle_drift"] < base["ankle_drift"]
    assert abs(nol["mean_zmp_deviation"] - base["mean_zmp_deviation"]) > 0.003


def test_without_its_local_law_the_compensating_ankle_gets_only_its_feed_forward_at_zero_gain():
    a = simulate_half_step(omega_max=3.0, k_zmp=0.0, local_on_compensating=False)
    b = simulate_half_step(omega_max=3.0, k_zmp=0.0)
    kc = list(a.joints).index("q4")
    np.testing.assert_allclose(a.d_inputs[:-1, kc], 0.0, atol=1e-9)
    assert np.max(np.abs(b.d_inputs[:, kc])) > 1e-3
    # the other joints keep their local law in both
    other = [k for k in range(8) if k != kc]
    assert np.max(np.abs(a.d_inputs[:, other])) > 1e-2


def test_the_literal_bang_bang_law_tips_the_foot_within_milliseconds_at_every_gain():
    for k in (0.0, 0.5, 1.0):
        r = simulate_half_step(omega_max=3.0, k_zmp=k, law="bang-bang")
        assert r.tipped and r.tip_time < 0.01
    assert not simulate_half_step(omega_max=3.0, k_zmp=0.5, law="proximate").tipped


def test_the_issue_figures_today():
    """Issue 13: 2.76 cm at k_ZMP = 0.5, Ω = 3; 0.23 cm at k_ZMP = 1 with 0.15 rad ankle drift."""
    p = curve_point("measured", 3.0, 0.5)
    assert p["mean_zmp_deviation"] == pytest.approx(0.0276, abs=5e-4) and not p["tipped"]
    q = curve_point("measured", 3.0, 1.0)
    assert q["mean_zmp_deviation"] == pytest.approx(0.0023, abs=3e-4)
    assert q["ankle_drift"] == pytest.approx(0.15, abs=0.01)


def test_the_stored_curves_are_the_simulation_s():
    """Recompute a few stored points (one per reading) — the lesson's plot is not stale."""
    data = stored_curves()["hand-made"]
    assert data["ks"] == list(K_ZMP_GRID) and data["omegas"] == list(OMEGAS)
    assert data["seed_claim"] == SEED_CLAIM
    assert set(data["readings"]) == set(READINGS)
    for name, om, k in (("measured", 5.0, 0.8), ("commanded", 3.0, 0.3), ("no-local", 7.0, 0.9),
                        ("bang-bang", 5.0, 0.5)):
        stored = data["readings"][name]["curves"][f"{om:g}"][list(K_ZMP_GRID).index(k)]
        fresh = curve_point(name, om, k)
        assert stored["tipped"] == fresh["tipped"]
        for key in ("mean_zmp_deviation", "ankle_drift"):
            assert stored[key] == pytest.approx(fresh[key], rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("kw", [{"acceleration": "guessed"}, {"law": "smooth"}])
def test_a_reading_that_does_not_exist_is_refused(kw):
    with pytest.raises(InvalidInputError):
        HalfStepSettings(**kw)
    with pytest.raises(InvalidInputError):
        reading_options("nonsense")


def test_the_seed_s_mark_on_the_stored_curves():
    from screwzmp.control.curves import seed_mark

    r = stored_curves()["hand-made"]["readings"]
    m = seed_mark(r["measured"]["curves"]["3"])
    assert m["at_seed_gain"]["mean_zmp_deviation"] > 0.02  # 2.76 cm at the seed's 0.5, not 1 cm
    assert 0.95 < m["reaches"]["k_zmp"] < 1.0 and m["reaches"]["interpolated"]
    assert m["ankle_there"] > 0.1  # the ankle gives up its tracking: the seed's "not affected much" fails
    c = seed_mark(r["commanded"]["curves"]["3"])
    assert c["reaches"] is None and c["best"]["mean_zmp_deviation"] > 0.02 and "never" in c["text"]
    b = seed_mark(r["bang-bang"]["curves"]["5"])
    assert b["reaches"] is None and b["best"] is None and "every run tips" in b["text"]
