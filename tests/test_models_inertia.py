"""Inertia of point masses (seed 002, derivation 3) equals pinocchio's."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from screwzmp.models import load_biped
from screwzmp.models.inertia import point_mass_angular_momentum, point_mass_inertia, skew


@settings(deadline=None, max_examples=60)
@given(arrays(np.float64, 5, elements=st.floats(0.1, 10.0)),
       arrays(np.float64, (5, 3), elements=st.floats(-2.0, 2.0)),
       arrays(np.float64, 3, elements=st.floats(-5.0, 5.0)))
def test_point_masses_match_pinocchio_and_the_definition(m, p, w):
    I = point_mass_inertia(m, p)
    total = pin.Inertia.Zero()
    for mi, pi in zip(m, p):
        total += pin.Inertia(float(mi), pi, np.zeros((3, 3)))
    assert total.mass == pytest.approx(m.sum())
    assert np.allclose(I, total.inertia, rtol=1e-10, atol=1e-10)  # pinocchio: about the CoM
    assert np.allclose(I @ w, point_mass_angular_momentum(m, p, w), rtol=1e-10, atol=1e-9)
    assert np.allclose(skew(p[0]) @ w, np.cross(p[0], w))


def test_biped_reduced_to_point_masses_matches_ccrba():
    """The link masses at their mass centres: Σ m_i p̂_i p̂_iᵀ about the CoM = the angular block
    of pinocchio's centroidal composite inertia of the model with every J set to zero."""
    b = load_biped("vukobratovic20")
    model = b.model.copy()
    for j in range(1, model.njoints):
        I = model.inertias[j]
        model.inertias[j] = pin.Inertia(I.mass, I.lever, np.zeros((3, 3)))
    data = model.createData()
    rng = np.random.default_rng(11)
    from screwzmp.models.link_sum import link_terms

    masses = np.array([lk.mass for lk in b.table.links])
    for _ in range(5):
        q = rng.uniform(-0.8, 0.8, b.n)
        pin.ccrba(model, data, b.to_pin(q), np.zeros(b.n))
        OC = link_terms(b, q)["OC"]
        I = point_mass_inertia(masses, OC)
        assert np.allclose(I, data.Ig.inertia, rtol=1e-10, atol=1e-12)


def test_point_mass_arguments_are_checked():
    from screwzmp.errors import InvalidInputError

    with pytest.raises(InvalidInputError, match="about"):
        point_mass_inertia([1.0], [[0, 0, 1]], about=[1, 2])
    with pytest.raises(InvalidInputError, match="masses"):
        point_mass_inertia("one kilo", [[0, 0, 1]])
    assert np.allclose(point_mass_inertia([2.0], [[0, 0, 1]], about=[0, 0, 0]), np.diag([2.0, 2.0, 0.0]))
