"""The aggregation test G·V_o < 0 and the shrinkage estimate (seed 000, eqs. 27.74-27.78)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm

from screwzmp.errors import InvalidInputError
from screwzmp.stability.aggregation import (
    aggregation_matrix,
    aggregation_test,
    practical_stability,
)


@st.composite
def metzler_systems(draw):
    m = draw(st.integers(2, 5))
    rng = np.random.default_rng(draw(st.integers(0, 2**31)))
    Pi = rng.uniform(1.0, 50.0, m)
    xi = rng.uniform(0.0, 1.0, (m, m)) * draw(st.floats(0.0, 20.0))
    V0 = rng.uniform(0.1, 3.0, m)
    return aggregation_matrix(Pi, xi), V0


@settings(deadline=None, max_examples=40)
@given(metzler_systems())
def test_shrinkage_bounds_the_comparison_system(system):
    """If G·V_o < 0, the comparison system ż = G z from z(0) = V_o (the worst case of
    dV/dt ≤ G V) stays below V_o e^{-βt} (eq. 27.76); if it fails, β ≤ 0."""
    G, V0 = system
    res = aggregation_test(G, V0)
    assert res.stable == bool(np.all(G @ V0 < 0))
    # β is a result only when the test passes (eq. 27.76 bounds nothing otherwise); β_i keep
    # their signs either way
    assert (res.shrinkage_rate is not None) == res.stable
    assert res.shrinkage_rate is None or res.shrinkage_rate > 0
    np.testing.assert_allclose(res.beta, -(G @ V0) / V0)
    assert np.all((res.beta <= 0) == (G @ V0 >= 0))
    if res.stable:
        for t in (0.01, 0.05, 0.2, 1.0):
            z = expm(G * t) @ V0
            assert np.max(z / V0) <= np.exp(-res.shrinkage_rate * t) * (1 + 1e-9) + 1e-12
        assert "proven" in res.verdict.lower() or "stable" in res.verdict.lower()
    else:
        assert "NOT PROVEN" in res.verdict and "not mean" in res.verdict


def test_a_failed_test_says_not_proven_not_unstable():
    G = np.array([[-1.0, 2.0], [2.0, -1.0]])
    res = aggregation_test(G, [1.0, 1.0])
    assert not res.stable and res.failing == (1, 2)
    assert "NOT PROVEN" in res.verdict and "unstable" in res.verdict  # "does not mean ... unstable"
    # with smaller coupling the same diagonal passes
    assert aggregation_test([[-1.0, 0.5], [0.5, -1.0]], [1.0, 1.0]).stable


@pytest.mark.parametrize(
    "G,V0,word",
    [
        ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], [1, 1], "square"),
        ([[-1.0, 0.0], [0.0, -1.0]], [1.0, 0.0], "positive"),
        ([[-1.0, 0.0], [0.0, -1.0]], [1.0, -2.0], "positive"),
        ([[-1.0, 0.0], [0.0, -1.0]], [1.0], "one level"),
        ([[-1.0, -0.1], [0.0, -1.0]], [1.0, 1.0], "≥ 0"),
        ([[-1.0, np.nan], [0.0, -1.0]], [1.0, 1.0], "finite"),
    ],
)
def test_bad_input_is_refused_with_a_message(G, V0, word):
    with pytest.raises(InvalidInputError) as e:
        aggregation_test(G, V0)
    assert word in e.value.message


def test_practical_stability_on_boxes():
    G = np.array([[-10.0, 1.0], [1.0, -5.0]])
    V0 = np.array([1.0, 1.0])
    res = aggregation_test(G, V0)
    H = [np.eye(1), np.eye(1)]
    # start inside half of the region, allowed region = X̃(0), final box 10 % of it
    ps = practical_stability(res, H, [[0.5], [0.5]], [[1.0], [1.0]], [[0.1], [0.1]], tau_s=1.0)
    assert ps.initial_inside and ps.allowed_inside and ps.r0 == pytest.approx(0.5)
    assert ps.time_to_final == pytest.approx(np.log(5.0) / res.shrinkage_rate)
    assert ps.practically_stable
    late = practical_stability(res, H, [[0.5], [0.5]], [[1.0], [1.0]], [[0.1], [0.1]], tau_s=0.1)
    assert not late.final_inside and not late.practically_stable
    outside = practical_stability(res, H, [[1.5], [0.5]], [[2.0], [2.0]], [[0.1], [0.1]], tau_s=9)
    assert not outside.initial_inside


def test_best_proven_levels_pass_fit_and_shrink_least():
    """When G is Hurwitz but the largest regions fail, the linear programme's levels pass with a
    margin, stay inside the largest ones and shrink the worst subsystem no more than the
    Perron vector does; a non-Hurwitz G gives None."""
    from screwzmp.stability.aggregation import best_proven_levels, largest_proven_levels

    G = np.array([[-1.0, 50.0, 0.0], [0.001, -2.0, 0.5], [0.0, 0.1, -3.0]])
    Vmax = np.array([1.0, 1.0, 1.0])
    assert not aggregation_test(G, Vmax).stable
    V = best_proven_levels(G, Vmax)
    P = largest_proven_levels(G, Vmax)
    assert V is not None and P is not None
    assert np.all(G @ V < 0) and np.all(V <= Vmax * (1 + 1e-12)) and np.all(V > 0)
    assert aggregation_test(G, V).stable and aggregation_test(G, V).shrinkage_rate > 0
    assert np.min(V / Vmax) >= np.min(P / Vmax) * (1 - 1e-9)
    assert best_proven_levels(np.array([[-1.0, 3.0], [3.0, -1.0]]), np.ones(2)) is None
