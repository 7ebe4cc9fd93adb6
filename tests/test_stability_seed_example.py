"""Seed 000, example 27.4.3: A_z^8* rebuilt from its ingredients, and Table 27.4 recomputed.

What the printed Table 27.4 supports, row by row (law 1, 2, 3 = complete feedback + ZMP, local
+ ZMP, local only):

* η = β_i (eq. 27.77) is consistent with G·V_o for every row of every law (|Δ| ≤ 0.2 %), and
  G⁻¹(G·V_o) recovers one V_o for laws 1 and 2: V_o ≈ (2.055, 0.6507, 0.4256, 0.1545, 0.7517,
  0.7395, 0.1814, 0.3552).
* That V_o agrees with the printed V_io list at entries 3-7 only; the printed 0.65 is V_20
  (the text labels it "V_30"), the printed "V_20 = 1.0399" fits no row, and V_80 is 0.355, not
  the printed 0.3291. With the printed list, G·V_o matches the printed product in rows 4 and 5
  only (the diagonal rows whose V_io the list prints right).
* Law 3, rows 2 and 7: the printed G rows lack the entries 0.172, 0.003 (row 2) and 0.198 (row
  7) that law 2 has, while the printed G·V_o and η equal law 2's: one of the two was copied or
  lost in extraction. Row 2 is insensitive (0.13 out of 1535), row 7 recomputes to -4.10
  instead of the printed -3.95.
* Every printed G·V_o entry is negative: the seed's verdict is "stable" for all three laws.
"""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.control.actuators import M1
from screwzmp.stability import seed_example as se
from screwzmp.stability.aggregation import aggregation_test, implied_level_constants
from screwzmp.stability.subsystems import composite_subsystem

V_IMPLIED = np.array([2.055, 0.6507, 0.4256, 0.1545, 0.7517, 0.7395, 0.1814, 0.3552])


def test_composite_matrix_rebuilt_exactly():
    s = composite_subsystem(se.COMPOSITE_C0, se.COMPOSITE_FN, se.COMPOSITE_D1, se.COMPOSITE_D2, M1)
    np.testing.assert_array_equal(s.A, se.A_Z8_PRINTED)
    # f_z and b_z: the printed six-row arrays minus their extra row, and f̄_c = f2(M1) in the
    # powered column where the extraction shows 0
    np.testing.assert_array_equal(s.F[:, 0], se.F_Z8_PRINTED[:5, 0])
    assert s.F[3, 1] == M1.f2 and se.F_Z8_PRINTED[3, 1] == 0.0
    np.testing.assert_array_equal(s.B, np.r_[se.B_Z8_PRINTED[:4], se.B_Z8_PRINTED[5]])


@pytest.mark.parametrize("law", [0, 1, 2])
def test_eta_is_beta_of_the_printed_product(law):
    res = aggregation_test(se.G_TABLE_27_4[law], V_IMPLIED)
    # η_i = -(G V_o)_i / V_io with the printed product and the implied levels
    eta = -se.GV0_TABLE_27_4[law] / V_IMPLIED
    np.testing.assert_allclose(eta, se.ETA_TABLE_27_4[law], rtol=2e-3)
    assert res.stable  # the seed's verdict: stable for every law


@pytest.mark.parametrize("law", [0, 1])
def test_printed_rows_are_consistent_for_laws_1_and_2(law):
    res = aggregation_test(se.G_TABLE_27_4[law], V_IMPLIED)
    np.testing.assert_allclose(res.GV0, se.GV0_TABLE_27_4[law], rtol=3e-3, atol=0.02)
    np.testing.assert_allclose(res.beta, se.ETA_TABLE_27_4[law], rtol=3e-3)
    v = implied_level_constants(se.G_TABLE_27_4[law], se.GV0_TABLE_27_4[law])
    np.testing.assert_allclose(v, V_IMPLIED, rtol=2e-3)


def test_law_3_rows_2_and_7_disagree_with_their_own_G():
    res = aggregation_test(se.G_TABLE_27_4[2], V_IMPLIED)
    agree = np.isclose(res.GV0, se.GV0_TABLE_27_4[2], rtol=3e-3, atol=0.02)
    assert agree.tolist() == [True, True, True, True, True, True, False, True]
    # row 2: the missing 0.172·V6 + 0.003·V7 = 0.13 is within the printing precision
    assert abs(res.GV0[1] - se.GV0_TABLE_27_4[2][1]) < 0.2
    assert res.GV0[6] == pytest.approx(-4.10, abs=0.01)
    # law 2's row 7 (with the 0.198 entry) gives the printed -3.95
    assert (se.G_TABLE_27_4[1][6] @ V_IMPLIED) == pytest.approx(-3.95, abs=0.01)


def test_printed_level_list_disagrees_where_documented():
    agree = np.isclose(se.V0_PRINTED, V_IMPLIED, rtol=3e-3)
    assert agree.tolist() == [False, False, True, True, True, True, True, False]
    res = aggregation_test(se.G_TABLE_27_4[0], se.V0_PRINTED)
    rows_ok = np.isclose(res.GV0, se.GV0_TABLE_27_4[0], rtol=3e-3, atol=0.02)
    assert rows_ok.tolist() == [False, False, False, True, True, False, False, False]
    assert res.stable  # even with the printed list, every row stays negative


def test_practical_stability_with_the_seeds_own_numbers():
    """Eq. 27.78 on the seed's printed H^i, the implied V_o and law 3 of Table 27.4: start with
    every joint at 1 % of its allowed deviation (at rest), stay within the allowed deviations,
    and be inside 10 % of them within the half-step T = 0.75 s.

    Finding: the seed's X̃_8 (H^8, V_80) reaches |Δq_N| = 0.036 rad, beyond the ±0.01 rad printed
    for the unpowered joint, while its ankle reach is only 0.0038 rad of ±0.077: the numbers fit
    if the two composite limits are swapped (unpowered ±0.077, ankle ±0.01)."""
    from screwzmp.stability.aggregation import practical_stability

    res = aggregation_test(se.G_TABLE_27_4[2], V_IMPLIED)
    H = [se.H_M1_PRINTED if a == "M1" else se.H_M2_PRINTED for a in se.ACTUATOR_OF_SUBSYSTEM[:7]]
    H.append(se.H8_PRINTED)
    reach8 = V_IMPLIED[7] * np.sqrt(np.diag(np.linalg.inv(se.H8_PRINTED)))
    assert reach8[0] == pytest.approx(0.0359, abs=5e-4) and reach8[2] == pytest.approx(0.00376, abs=5e-5)

    def boxes(dn, dc):
        inf = np.inf
        initial, allowed, final = [], [], []
        for i, d in enumerate(se.DEVIATIONS_PRINTED[:7]):
            initial.append([0.01 * d, 0, 0])
            allowed.append([d, inf, inf])
            final.append([0.1 * d, inf, inf])
        initial.append([0.01 * dn, 0, 0.01 * dc, 0, 0])
        allowed.append([dn, inf, dc, inf, inf])
        final.append([0.1 * dn, inf, 0.1 * dc, inf, inf])
        return initial, allowed, final

    dn, dc = se.DEVIATIONS_PRINTED[7]
    as_printed = practical_stability(res, H, *boxes(dn, dc), tau_s=0.75)
    assert as_printed.initial_inside and not as_printed.allowed_inside
    swapped = practical_stability(res, H, *boxes(dc, dn), tau_s=0.75)
    assert swapped.initial_inside and swapped.allowed_inside
    assert swapped.time_to_final < 0.75 and swapped.practically_stable


@pytest.fixture(scope="module")
def readings():
    from screwzmp.stability.seed_rereading import composite_reading

    return {c: composite_reading(c) for c in (0.882, 8.82)}


def test_the_printed_h8_was_computed_with_c0_0882(readings):
    """With c_o* = 0.882 there are local gains k and G = α·I (α ≈ 1: G = I) whose Lyapunov
    solution of eq. 27.70 is the printed H⁸ to its printed digits; with 8.82 no gains come
    closer than ~8 % — although 8.82 is the physical pendulum (ρ = 0.919 m, I_o = 12.5 kg·m²)
    and 0.882 would put the mass centre 9 cm above the foot edge."""
    r1, r2 = readings[0.882], readings[8.82]
    assert r1.max_relative_error < 0.01 < 0.05 < r2.max_relative_error
    assert r1.alpha == pytest.approx(1.0, abs=0.03)
    # the fitted H solves its own Lyapunov equation (independent residual check) and is the
    # printed one entry by entry
    A = se.A_Z8_PRINTED.copy()
    Acl = A - np.outer([0, 0, 0, 0, 2000.0], r1.gains)
    R = Acl.T @ r1.H + r1.H @ Acl + r1.alpha * np.eye(5)
    assert np.abs(R).max() < 1e-6 * np.abs(r1.H).max()
    d = np.sqrt(np.diag(se.H8_PRINTED))
    assert np.abs((r1.H - se.H8_PRINTED) / np.outer(d, d)).max() < 0.01
    assert np.all(r1.poles.real < 0)
    assert r1.rho == pytest.approx(0.0919, abs=1e-3) and r2.rho == pytest.approx(0.919, abs=1e-3)
    assert r2.I_o == pytest.approx(12.5, abs=0.1)


def test_the_printed_v80_does_not_follow_from_the_printed_bounds(readings):
    """Under either reading the largest level inside ±0.01 rad (unpowered) / ±0.077 rad (ankle)
    is 0.10-0.14, not the printed 0.3291 (or the 0.355 Table 27.4 implies): the printed level
    reaches |Δq_N| = 0.033-0.036 rad, beyond ±0.01."""
    for r in readings.values():
        assert 0.09 < r.V80_from_bounds < 0.15
        assert 0.033 < r.reach_printed["V80=0.3291"]["q_N"] < r.reach_printed["V80=0.3552"]["q_N"] < 0.037
