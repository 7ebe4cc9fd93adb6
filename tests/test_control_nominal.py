"""The nominal half-step of the 20-link biped used by the control example."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.control.nominal import nominal_half_step
from screwzmp.errors import InvalidInputError
from screwzmp.models import load_biped


def test_velocities_and_accelerations_are_the_derivatives():
    nom = nominal_half_step()
    t = np.linspace(0.01, 0.74, 40)
    h = 1e-6
    q, v, a = nom(t)
    qp, vp, _ = nom(t + h)
    qm, vm, _ = nom(t - h)
    np.testing.assert_allclose((qp - qm) / (2 * h), v, atol=1e-7)
    np.testing.assert_allclose((vp - vm) / (2 * h), a, atol=1e-5)


def test_nominal_is_dynamically_balanced_in_the_middle_of_the_sole():
    b = load_biped("vukobratovic20")
    nom = nominal_half_step()
    t = np.linspace(0, nom.T, 76)
    q, v, a = nom(t)
    f, m = b.ground_wrench_many(q, v, a)
    x, y = -m[:, 1] / f[:, 2], m[:, 0] / f[:, 2]
    centre = 0.5 * (b.sole["toe"] - b.sole["heel"])
    assert np.mean(x) == pytest.approx(centre, abs=1e-4)
    assert np.mean(y) == pytest.approx(0.0, abs=1e-4)
    # at least 3.5 cm from every edge, all the time
    margin = np.minimum.reduce([x + b.sole["heel"], b.sole["toe"] - x,
                                0.5 * b.sole["width"] - np.abs(y)])
    assert margin.min() > 0.035
    assert np.all(f[:, 2] > 0)


def test_the_swing_foot_clears_the_ground_and_lands_at_the_end():
    b = load_biped("vukobratovic20")
    nom = nominal_half_step()
    q, _, _ = nom(np.linspace(0, nom.T, 16))
    z = np.array([b.link_placements(qq)["swing_sole"].translation[2] for qq in q])
    assert np.all(z[:-1] > 0.002) and abs(z[-1]) < 2e-3


def test_bad_durations():
    with pytest.raises(InvalidInputError):
        nominal_half_step(T=0.05)


def test_states_sample_the_nominal_evenly():
    """``states(n)``: the (q, v, a) at n evenly spaced instants of [0, T], as the analysis takes them."""
    nom = nominal_half_step()
    states = nom.states(5)
    q, v, a = nom(np.linspace(0.0, nom.half_step, 5))
    assert len(states) == 5
    for k, (qk, vk, ak) in enumerate(states):
        assert np.array_equal(qk, q[k]) and np.array_equal(vk, v[k]) and np.array_equal(ak, a[k])
