"""Double-support force distribution (eqs. 27.20-27.26)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.errors import InfeasibleError, InvalidInputError
from screwzmp.synthesis.double_support import Foot, distribute, distribute_many, enveloping_polygon

FA, FB = Foot((0.06, 0.0)), Foot((0.66, 0.27))


def _check(r, p, f):
    fa, fb = r.forces()
    assert np.allclose(fa + fb, f, atol=1e-9)  # sums to the total reaction
    # each foot a pure force at its own pressure centre (27.20); together they reproduce the ZMP:
    # the moment of both about the ZMP vanishes (27.26)
    pz = np.array([*p, 0.0])
    m = np.cross(np.array([*r.p_a, 0]) - pz, fa) + np.cross(np.array([*r.p_b, 0]) - pz, fb)
    assert np.allclose(m, 0, atol=1e-7 * np.linalg.norm(f))
    assert FA.contains(r.p_a, 1e-7) and FB.contains(r.p_b, 1e-7)
    la, lb = np.linalg.norm(r.l_a), np.linalg.norm(r.l_b)
    if la > 1e-6 and lb > 1e-6:
        assert np.isclose(r.R_a / r.R_b, lb / la, rtol=1e-6)  # 27.22
        if np.linalg.norm(f[:2]) > 1e-9:
            assert np.isclose(np.linalg.norm(r.T_a) / np.linalg.norm(r.T_b), lb / la, rtol=1e-6)  # 27.23
    if r.R_a > 1e-9:
        assert np.isclose(np.linalg.norm(r.T_a) / r.R_a, np.linalg.norm(f[:2]) / f[2])  # same cone ratio


def test_zmp_on_segment_uses_the_sole_centres():
    p = 0.3 * FA.center + 0.7 * FB.center
    f = np.array([20.0, -5.0, 690.0])
    r = distribute(p, f, FA, FB, 0.5)
    assert r.at_centres and np.allclose(r.p_a, FA.center) and np.allclose(r.p_b, FB.center)
    assert np.isclose(r.R_a, 0.3 * 690) and np.isclose(r.R_b, 0.7 * 690)
    _check(r, p, f)


@settings(deadline=None, max_examples=40)
@given(st.floats(0, 1), st.floats(0, 1), st.floats(0, 1), st.floats(-80, 80), st.floats(-80, 80))
def test_any_zmp_in_the_enveloping_polygon(u, v, w, tx, ty):
    poly = enveloping_polygon(FA, FB)
    # a random point of the hull: convex combination of a point of each sole
    a = FA.corners()[0] * (1 - u) + FA.corners()[2] * u
    b = FB.corners()[1] * (1 - v) + FB.corners()[3] * v
    p = w * a + (1 - w) * b
    f = np.array([tx, ty, 700.0])
    r = distribute(p, f, FA, FB, 0.6)
    _check(r, p, f)
    assert len(poly) >= 4


def test_refusals_with_reasons():
    with pytest.raises(InfeasibleError, match="outside the enveloping polygon"):
        distribute((1.0, 0.0), (0, 0, 700), FA, FB)
    with pytest.raises(InfeasibleError, match="friction cone"):
        distribute((0.3, 0.1), (500, 0, 700), FA, FB, mu=0.5)
    with pytest.raises(InfeasibleError, match="cannot pull"):
        distribute((0.3, 0.1), (0, 0, -10), FA, FB)


def test_batch_matches_single():
    rng = np.random.default_rng(1)
    P = 0.5 * (FA.center + FB.center) + rng.normal(size=(20, 2)) * 0.05
    F = np.column_stack([rng.normal(size=(20, 2)) * 30, np.full(20, 700.0)])
    out = distribute_many(P, F, FA, FB, 0.6)
    for k in range(20):
        if out["ok"][k]:
            r = distribute(P[k], F[k], FA, FB, 0.6)
            assert np.isclose(out["R_a"][k], r.R_a) and np.allclose(out["T_b"][k], r.T_b)
        else:
            assert out["reason"][k]


def test_a_zmp_off_the_ground_is_refused_not_projected():
    r = distribute((0.3, 0.1, 0.0), (0, 0, 700), FA, FB)
    assert np.allclose(r.zmp, (0.3, 0.1))
    with pytest.raises(InvalidInputError, match="on the ground"):
        distribute((0.3, 0.1, 0.5), (0, 0, 700), FA, FB)
    with pytest.raises(InvalidInputError, match="on the ground"):
        distribute_many([[0.3, 0.1, 0.0], [0.3, 0.1, 0.2]], [[0, 0, 700]] * 2, FA, FB)


@pytest.mark.parametrize("kw", [dict(center=(1e308, 0.0)), dict(center=(0.0, -2e3)),
                                dict(center=(0.5, 0.0), length=1e308), dict(center=(0.5, 0.0), width=50.0)])
def test_absurd_feet_are_refused_with_a_reason(kw):
    with pytest.raises(InvalidInputError, match="foot|sole"):
        Foot(**kw)


@pytest.mark.parametrize("d", [0.0, 0.03, -0.04])
def test_the_shares_are_continuous_in_the_zmp_no_jump_at_the_centres(d):
    """Our choice (the seed is silent beyond the centres): the pressure centres move as little
    as the loads allow, so R_a(s) is continuous; at s ≤ 0 foot a carries everything."""
    AB = FB.center - FA.center
    n = np.array([-AB[1], AB[0]]) / np.linalg.norm(AB)
    s = np.linspace(-0.2, 1.2, 561)
    P = FA.center + s[:, None] * AB + d * n
    F = np.tile([50.0, 0.0, 700.0], (len(s), 1))
    out = distribute_many(P, F, FA, FB, 0.6)
    ok = out["ok"]
    Ra = out["R_a"][ok]
    assert ok.sum() > 100
    # neighbouring samples (Δs = 0.0025) never differ by more than a lever-rule step
    steps = np.abs(np.diff(Ra))[np.diff(np.flatnonzero(ok)) == 1]
    assert steps.max() < 700 * 0.0025 * 1.5 + 1e-9
    inside_a = ok & (s <= 0)
    assert np.allclose(out["R_a"][inside_a], 700.0) and np.allclose(out["R_b"][inside_a], 0.0)
    for k in np.flatnonzero(ok)[::20]:
        _check(distribute(P[k], F[k], FA, FB, 0.6), P[k], F[k])
