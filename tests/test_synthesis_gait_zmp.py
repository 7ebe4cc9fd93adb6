"""The half-cycle ZMP reference (screwzmp.synthesis.gait_zmp): the single-support law, then the
double-support transfer from the rear to the front foot, continuous at both boundaries."""

import numpy as np
import pytest

from screwzmp.errors import InvalidInputError
from screwzmp.synthesis.gait_zmp import TRANSFERS, GaitZmp
from screwzmp.synthesis.zmp_laws import seed_law


@pytest.mark.parametrize("transfer", list(TRANSFERS))
def test_transfer_is_continuous_and_ends_on_the_front_foot(transfer):
    law = GaitZmp(seed_law("V", 0.6), 0.15, 0.4, 0.27, transfer)
    assert np.isclose(law.half_step, 0.75)
    eps = 1e-9
    before, after = law([0.6 - eps, 0.6 + eps])
    assert np.allclose(before, after, atol=1e-6)  # no jump into double support
    assert np.allclose(law([0.75])[0, :2], law.p_next)
    # the next half-step starts where this one ends: its law at 0, mirrored about the front foot
    p0 = law([0.0])[0, :2]
    assert np.allclose(law.p_next, [0.4 + p0[0], 0.27 - p0[1]])
    assert list(law.phase([0.3, 0.6, 0.61])) == ["single", "single", "double"]


@pytest.mark.parametrize("transfer", list(TRANSFERS))
def test_transfer_derivatives(transfer):
    law = GaitZmp(seed_law("I", 0.6), 0.15, 0.4, 0.27, transfer)
    t = np.array([0.62, 0.66, 0.7, 0.74])
    h = 1e-6
    d1 = (law.transfer_point(t + h) - law.transfer_point(t - h)) / (2 * h)
    d2 = (law.transfer_point(t + h, 1) - law.transfer_point(t - h, 1)) / (2 * h)
    assert np.allclose(d1, law.transfer_point(t, 1), atol=1e-6)
    assert np.allclose(d2, law.transfer_point(t, 2), atol=1e-4)
    if transfer != "linear":  # C¹: the rate vanishes at both boundaries, as the law's does
        assert np.allclose(law.transfer_point(np.array([0.6, 0.75]), 1), 0.0, atol=1e-12)


def test_without_double_support_it_is_the_seed_law():
    single = seed_law("II", 0.75)
    law = GaitZmp(single, 0.0, 0.6, 0.27)
    t = np.linspace(0, 0.75, 76)
    assert np.array_equal(law(t), single(t)) and "double" not in law.as_dict()


def test_bad_transfer():
    with pytest.raises(InvalidInputError, match="transfer"):
        GaitZmp(seed_law("I", 0.6), 0.15, 0.4, 0.27, "jump")
