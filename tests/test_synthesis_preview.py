"""Kajita preview control, its whole-body realisation by the legs, and the same-way comparison
with the semi-inverse synthesis."""

import numpy as np
import pinocchio as pin
import pytest

from screwzmp.errors import InvalidInputError, SolverError
from screwzmp.models import load_biped
from screwzmp.synthesis import synthesize
from screwzmp.synthesis.preview import compare, preview_controller, preview_synthesize, zmp_tracking_error

LAWS = ("I", "II", "III", "IV", "V")


def test_cart_table_tracks_a_step_after_the_preview():
    c = preview_controller(0.8, 0.01)
    t = np.arange(600) * 0.01
    ref = np.where(t < 3.0, 0.0, 0.1)[:, None]
    xs, ps = c.run(ref)
    far = np.abs(t - 3.0) > 0.2
    assert np.max(np.abs(ps[far, 0] - ref[far, 0])) < 2e-3
    # the CoM moves before the step: that is the preview
    assert xs[np.searchsorted(t, 2.8), 0, 0] > 0.005


def test_riccati_closed_loop_stable():
    c = preview_controller(1.0, 0.01)
    Acl = c.A - np.outer(c.B, c.Gx)
    At = np.block([[np.ones((1, 1)), (c.C @ c.A)[None]], [np.zeros((3, 1)), c.A]])
    Bt = np.concatenate([[c.C @ c.B], c.B])[:, None]
    K = np.concatenate([[c.Gi], c.Gx])[None]
    assert np.max(np.abs(np.linalg.eigvals(At - Bt @ K))) < 1
    assert Acl.shape == (3, 3)


@pytest.fixture(scope="module")
def biped():
    return load_biped("vukobratovic14")


@pytest.fixture(scope="module")
def both(biped):
    # the preview realisation walks the human-angle synergy's swing foot: compare on that step
    return biped, synthesize(biped, "II", synergy="human-angles"), preview_synthesize(biped, "II")


@pytest.fixture(scope="module")
def laws(biped):
    return {law: preview_synthesize(biped, law, corrections=2) for law in LAWS}


def test_legs_carry_the_plan(both):
    """Whole-body IK: CoM on the plan at the cart height, stance foot flat, swing sole on the
    synergy's trajectory, pelvis and trunk upright; only the frontal trunk joint q10 moves."""
    b, s, p = both
    assert p.realise == "legs" and p.q.shape == (76, 14) and np.all(p.q[:, :2] == 0)
    c = b.com(p.q)
    assert np.allclose(c, p.com_plan, atol=1e-9)
    assert np.allclose(c[:, 2], p.zc)
    assert np.allclose(p.q[:, 2] + p.q[:, 3] + p.q[:, 4], 0.0, atol=1e-9)  # pelvis upright
    assert np.allclose(p.q[:, 8], 0.0, atol=1e-9)  # trunk upright on it
    assert np.all(p.q[:, [3, 6]] > np.deg2rad(15))  # knees bent forward, never straight
    for k in range(0, 76, 15):
        want = b.link_placements(s.q[k])["swing_sole"]  # same step: the synergy's swing sole
        got = b.link_placements(p.q[k])["swing_sole"]
        assert np.allclose(got.homogeneous, want.homogeneous, atol=1e-9)
    assert np.allclose(b.zmp_many(p.q, p.v, p.a).zmp, p.zmp, equal_nan=True)


def test_zmp_misses_by_the_angular_momentum_rate_only(both):
    """Two routes to the multibody ZMP: RNEA (p.zmp) and the centroidal form
    p = c − z_c c̈/g ∓ L̇/(m g) with pinocchio's centroidal momentum rate; and the realised CoM
    acceleration is the planned one (the cart-table ZMP of the plan)."""
    b, _, p = both
    m, d = b.model, b.data
    L = np.empty((len(p.t), 3))
    cdd = np.empty((len(p.t), 3))
    for k, (q, v, a) in enumerate(zip(p.q, p.v, p.a)):
        pin.computeCentroidalMomentumTimeVariation(m, d, b.to_pin(q), b.to_pin(v), b.to_pin(a))
        L[k], cdd[k] = d.dhg.angular, d.dhg.linear / b.total_mass
    g, mg = 9.81, 9.81 * b.total_mass
    c = b.com(p.q)
    assert np.max(np.abs(cdd[:, 2])) < 1e-9
    assert np.allclose(c[:, 0] - p.zc * cdd[:, 0] / g, p.zmp_cart[:, 0], atol=1e-9)
    assert np.allclose(c[:, 1] - p.zc * cdd[:, 1] / g, p.zmp_cart[:, 1], atol=1e-9)
    assert np.allclose(p.zmp_cart[:, 0] - L[:, 1] / mg, p.zmp[:, 0], atol=1e-9)
    assert np.allclose(p.zmp_cart[:, 1] + L[:, 0] / mg, p.zmp[:, 1], atol=1e-9)


def test_velocities_and_accelerations_are_the_derivatives(biped):
    """Differential IK at the velocity and acceleration level integrates back to the positions
    and velocities (trapezoid rule), with an error that shrinks like dt² (consistent
    differentiation; the integral form tolerates the synergy's own acceleration steps)."""
    from scipy.integrate import cumulative_trapezoid

    errs = []
    for rate in (100.0, 200.0):
        p = preview_synthesize(biped, "I", rate=rate, corrections=0)
        ev = np.max(np.abs(p.q - p.q[0] - cumulative_trapezoid(p.v, p.t, axis=0, initial=0)))
        ea = np.max(np.abs(p.v - p.v[0] - cumulative_trapezoid(p.a, p.t, axis=0, initial=0)))
        errs.append((ev, ea))
    (v1, a1), (v2, a2) = errs
    assert v1 < 2e-3 and a1 < 0.1
    assert v2 < v1 / 3 and a2 < a1 / 3


def test_preview_by_the_legs_is_centimetre_accurate_after_one_correction(laws, both):
    """Per law, measured as the semi-inverse result: the plain cart-table plan misses by the
    angular-momentum rate (~10 cm RMS); one two-stage correction brings it below 2 cm RMS
    (sagittal below 1.5 cm), two below 6 mm RMS."""
    _, _, p2 = both
    assert p2.corrections == 1 and len(p2.passes) == 2
    for law, p in laws.items():
        e0, e1, e2 = p.passes
        assert 0.05 < e0["rms"] < 0.13 and e0["max"] < 0.3, law
        assert e1["rms"] < 0.02 and e1["max"] < 0.04 and e1["x_rms"] < 0.015, law
        assert e2["rms"] < 0.006 and e2["max"] < 0.015, law
        again = zmp_tracking_error(p.t, p.zmp, p.zmp_reference, p.law.breakpoints, half_step=0.75)
        assert np.isclose(again["rms"], e2["rms"]) and np.isclose(again["max"], e2["max"])
        assert np.allclose(p.vertical_reaction, 9.81 * 70.53, rtol=1e-3)  # constant CoM height
        assert np.ptp(p.q[:, 9]) < np.deg2rad(25)  # the frontal trunk lean


def test_both_measured_the_same_way(both):
    _, s, p = both
    cmp = compare(s, p)
    si, pc = cmp["semi_inverse"], cmp["preview_control"]
    assert si["samples"] == pc["samples"] and si["excluded"] == pc["excluded"] > 0
    assert si["max"] < 1e-3  # the semi-inverse method is exact in the ZMP
    assert si["rms"] < pc["rms"] < 0.02  # preview control is good, not exact
    again = zmp_tracking_error(p.t, p.zmp, p.zmp_reference, s.law.breakpoints, 0.05, 0.75)
    assert again == pc
    assert pc["rms"] == pytest.approx(p.passes[-1]["rms"])


def test_trunk_realisation_is_the_poor_one(biped, both):
    """The rejected realisation (legs on the synergy, the trunk moves the CoM) is still there to
    show why: its multibody ZMP misses by decimetres, the legs' by millimetres to centimetres."""
    _, _, legs = both
    p = preview_synthesize(biped, "II", realise="trunk", corrections=0)
    assert p.realise == "trunk"
    assert np.allclose(biped.com(p.q)[:, :2], p.com_plan[:, :2], atol=1e-9)
    assert p.passes[0]["rms"] > 0.1 and p.passes[0]["rms"] > 5 * legs.passes[-1]["rms"]


def test_bad_inputs():
    with pytest.raises(InvalidInputError, match="whole number"):
        preview_synthesize(None, "I", half_step=0.755)
    with pytest.raises(InvalidInputError, match="realise"):
        preview_synthesize(None, "I", realise="arms")
    for bad in (-1, 6, 1.5):
        with pytest.raises(InvalidInputError, match="corrections"):
            preview_synthesize(None, "I", corrections=bad)
    with pytest.raises(InvalidInputError, match="com_height"):
        preview_synthesize(None, "I", com_height=1.2)


def test_refuses_a_plan_the_legs_cannot_reach():
    """A long, slow step: the CoM lingers over the stance foot while the rear foot is still down
    far behind; the leg would have to stretch, and the library says so instead of answering."""
    with pytest.raises(SolverError, match="legs cannot carry"):
        preview_synthesize(None, "I", step_length=0.7, half_step=2.0, corrections=0)


def test_preview_reports_the_vertical_friction_moment(both):
    """M_V along the preview-control gait too (27.13/27.15): the vertical moment of the ground
    wrench about the motion's own multibody ZMP, checked by the seed's sum over links."""
    from screwzmp.models.link_sum import gravito_inertial_wrench

    b, _, p = both
    assert p.vertical_moment.shape == p.t.shape and "vertical_moment" in p.as_dict()
    for k in (5, 30, 60):
        f, m = gravito_inertial_wrench(b, p.q[k], p.v[k], p.a[k])
        f, m = -f, -m
        z = p.zmp[k]
        assert np.isclose(m[2] - (z[0] * f[1] - z[1] * f[0]), p.vertical_moment[k], atol=1e-8)
