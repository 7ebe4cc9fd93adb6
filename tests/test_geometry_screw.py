"""Screws (seed 001 §III): an undirected axis plus a pitch; equality as the seed defines it."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from screwzmp.errors import InvalidInputError
from screwzmp.geometry import Line, Screw
from tests.geometry_strategies import frames, unit3, vec3

S = settings(deadline=None, max_examples=60)
pitches = st.floats(-2.0, 2.0)


@S
@given(unit3(), vec3(2.0), pitches, st.floats(-5, 5), frames())
def test_equality_is_the_seeds(w, r, lam, t, F):
    s = Screw(w, r, lam)
    assert s == Screw(-w, r, lam)  # S(ω, r, λ) == S(−ω, r, λ): the axis is undirected
    assert s == Screw(w, r + t * w, lam)  # any point of the axis
    assert s == s.expressed_in(F) and s.expressed_in(F) == s  # a screw is a thing in space
    assert s != Screw(w, r, lam + 0.01)  # another pitch
    e = np.cross(w, [1.0, 0, 0]) if abs(w[0]) < 0.9 else np.cross(w, [0, 1.0, 0])
    assert s != Screw(w, r + 0.01 * e / np.linalg.norm(e), lam)  # a parallel axis 1 cm away


@S
@given(unit3(), vec3(2.0), vec3(2.0), unit3())
def test_pure_moment_screws_have_only_a_direction(w, r1, r2, u):
    """λ = ∞ (eq. 4): a moment is a free vector, so only the axis direction matters."""
    assert Screw(w, r1, math.inf) == Screw(-w, r2, -math.inf)
    assume(np.linalg.norm(np.cross(w, u)) > 1e-3)
    assert Screw(w, r1, math.inf) != Screw(u, r1, math.inf)
    assert Screw(w, r1, math.inf) != Screw(w, r1, 1e6)  # a huge finite pitch is not a moment


@S
@given(unit3(), vec3(2.0), pitches)
def test_unit_plucker_is_eq_2_and_4(w, r, lam):
    x = Screw(w, r, lam).unit_plucker()
    assert np.allclose(x, np.r_[np.cross(r, w) + lam * w, w])  # eq. 2 with v = 1, (m; f)
    assert np.allclose(Screw(w, r, math.inf).unit_plucker(), np.r_[w, 0, 0, 0])  # eq. 4, v* = 1
    s = Screw.on_axis(Line(r, w), lam)
    assert s == Screw(w, r, lam) and s.axis == Line(r, -w)


@pytest.mark.parametrize("pitch", [float("nan"), "steep", None])
def test_bad_pitch(pitch):
    with pytest.raises(InvalidInputError, match="pitch"):
        Screw([0, 0, 1], [0, 0, 0], pitch)
