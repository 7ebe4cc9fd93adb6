"""The prescribed synergy (screwzmp.synthesis.synergy): mapping, signs, exchange, clearance."""

import numpy as np
import pytest

from screwzmp.errors import InvalidInputError
from screwzmp.models import load_biped
from screwzmp.synthesis.synergy import human_likeness, prescribed_synergy


@pytest.fixture(scope="module")
def biped():
    return load_biped("vukobratovic14")


@pytest.fixture(scope="module")
def syn(biped):
    return prescribed_synergy(biped, 0.6, 0.75)


def _feet(biped, q):
    P = biped.link_placements(q)
    return P["stance_sole"], P["swing_sole"]


def test_stance_foot_flat_and_unpowered_joints_zero(syn):
    q, v, a = syn.evaluate(np.linspace(0, 0.75, 31))
    assert np.all(q[:, :2] == 0) and np.all(v[:, :2] == 0) and np.all(a[:, :2] == 0)


def test_feet_flat_on_ground_S_apart_at_both_ends(biped, syn):
    for t, x in ((0.0, -0.6), (0.75, 0.6)):
        q, _, _ = syn.full([t], biped.n)
        st, sw = _feet(biped, q[0])
        assert np.allclose(st.rotation, np.eye(3), atol=1e-12)
        assert np.allclose(sw.rotation, np.eye(3), atol=1e-9)  # swing sole flat
        d = sw.translation - st.translation
        assert abs(d[0] - x) < 1e-9 and abs(d[2]) < 1e-9


def test_swing_foot_at_rest_at_lift_off_and_landing(biped, syn):
    dt = 1e-5
    for t0, t1 in ((0.0, dt), (0.75 - dt, 0.75)):
        q, _, _ = syn.full([t0, t1], biped.n)
        p0 = _feet(biped, q[0])[1].translation
        p1 = _feet(biped, q[1])[1].translation
        assert np.linalg.norm(p1 - p0) / dt < 2e-3  # m/s: at rest (first order in dt)


def test_repeatability_of_the_legs_after_the_swap(syn):
    """q3..q5 at 0 = q8..q6 at T/2 and back (same meaning of the axes, see the model's table)."""
    q, v, _ = syn.evaluate([0.0, 0.75])
    for i, j in ((2, 7), (3, 6), (4, 5)):
        assert abs(q[0, i] - q[1, j]) < 1e-9 and abs(q[0, j] - q[1, i]) < 1e-9
        assert abs(v[0, i] - v[1, j]) < 1e-7 and abs(v[0, j] - v[1, i]) < 1e-7


def test_signs_follow_the_human_data(biped, syn):
    """Mid-stance: stance knee flexed (q4 > 0, + = flexion); mid-swing: swing knee flexed
    ~60° (q7 > 0); early stance: hip flexed (q5 = −θ < 0: + is extension)."""
    q, _, _ = syn.evaluate([0.05, 0.3])
    assert q[0, 4] < 0  # stance thigh forward at heel strike → hip extension negative
    assert q[1, 6] > np.deg2rad(45)  # swing knee flexion
    assert q[0, 3] > 0


def test_derivatives_are_exact(syn):
    t = np.linspace(0.01, 0.74, 7301)
    q, v, a = syn.evaluate(t)
    h = t[1] - t[0]
    assert np.allclose(np.gradient(q, h, axis=0)[2:-2], v[2:-2], atol=2e-4 * np.abs(v).max())
    # C² bumps: their jerk jumps where they end, so a central difference errs by ~h·Δjerk there
    assert np.allclose(np.gradient(v, h, axis=0)[2:-2], a[2:-2], atol=3e-3 * np.abs(a).max())


def test_swing_foot_clears_ground_and_human_like(syn):
    assert syn.clearance > 0
    hl = human_likeness(syn)
    assert hl["stance_knee"] < 2 and hl["swing_knee"] < 2
    assert hl["stance_hip"] < 3 and hl["swing_hip"] < 3
    assert hl["stance_ankle_foot_flat"] < 6
    assert max(abs(v) for v in syn.corrections.values()) < np.deg2rad(15)
    assert np.max(np.abs(syn.exchange_residual)) < 1e-9


def test_step_length_scales(biped):
    for S in (0.45, 0.7):
        s = prescribed_synergy(biped, S, 0.75)
        q, _, _ = s.full([0.75], biped.n)
        st, sw = _feet(biped, q[0])
        assert abs(sw.translation[0] - st.translation[0] - S) < 1e-9


def test_bad_parameters(biped):
    with pytest.raises(InvalidInputError, match="step_length"):
        prescribed_synergy(biped, 1.5)
    with pytest.raises(InvalidInputError, match="half_step"):
        prescribed_synergy(biped, 0.6, float("nan"))
    with pytest.raises(InvalidInputError, match="14-link"):
        prescribed_synergy(load_biped("vukobratovic20"))


def test_short_slow_step_gets_the_late_swing_lift(biped):
    """S = 0.3 m over 1.5 s: the human curves alone would graze the ground before landing; the
    swing thigh and knee are flexed together in late swing until every sole corner clears."""
    s = prescribed_synergy(biped, 0.3, 1.5)
    assert s.corrections["swing_knee_clearance"] > 0
    assert s.clearance >= 0.002 - 1e-9
    q, _, _ = s.full([1.5], biped.n)
    st, sw = _feet(biped, q[0])
    assert abs(sw.translation[0] - st.translation[0] - 0.3) < 1e-9 and abs(sw.translation[2]) < 1e-9
