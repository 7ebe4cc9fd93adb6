"""Kajita preview control and the same-way comparison with the semi-inverse synthesis."""

import numpy as np
import pytest

from screwzmp.errors import InvalidInputError
from screwzmp.models import load_biped
from screwzmp.synthesis import synthesize
from screwzmp.synthesis.preview import compare, preview_controller, preview_synthesize, zmp_tracking_error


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
def both():
    b = load_biped("vukobratovic14")
    return b, synthesize(b, "II"), preview_synthesize(b, "II")


def test_preview_realised_on_the_model(both):
    b, _, p = both
    assert np.allclose(b.com(p.q)[:, :2], p.com_plan[:, :2], atol=1e-9)
    z = b.zmp_many(p.q, p.v, p.a).zmp
    assert np.allclose(z, p.zmp, equal_nan=True)
    assert p.q.shape == (76, 14) and np.all(p.q[:, :2] == 0)


def test_both_measured_the_same_way(both):
    _, s, p = both
    cmp = compare(s, p)
    si, pc = cmp["semi_inverse"], cmp["preview_control"]
    assert si["samples"] == pc["samples"] and si["excluded"] == pc["excluded"] > 0
    assert si["max"] < 1e-3  # the semi-inverse method is exact in the ZMP
    assert pc["rms"] > si["rms"]  # the cart-table model ignores angular momentum and z motion
    again = zmp_tracking_error(p.t, p.zmp, p.zmp_reference, s.law.breakpoints, 0.05, 0.75)
    assert again == pc


def test_bad_rate():
    with pytest.raises(InvalidInputError, match="whole number"):
        preview_synthesize(None, "I", half_step=0.755)
