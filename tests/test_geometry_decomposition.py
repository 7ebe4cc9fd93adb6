"""DEC1-3 and Theorems 1-3 of seed 001: feasible cases sum back, uniqueness as the seed says,
infeasible cases are refused naming the failed condition (and the general linear solve agrees)."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from screwzmp.errors import DecompositionError
from screwzmp.geometry import (
    Line,
    Screw,
    Wrench,
    dec1,
    dec2,
    dec3,
    decompose,
    theorem1,
    theorem2,
    theorem3,
    theorem3_moment_direction,
)
from tests.geometry_strategies import frames, unit3, vec3

S = settings(deadline=None, max_examples=25)


def _in_plane(d, u, a):
    """A unit direction in the plane of d and u at angle a from d."""
    u = u - (u @ d) * d
    u /= np.linalg.norm(u)
    return np.cos(a) * d + np.sin(a) * u


def _check(res, w):
    assert res.total().isclose(w, rtol=1e-8, atol=1e-8)
    for c, s, v in zip(res.components, res.screws, res.intensities):
        assert Wrench.on_screw(s, v).isclose(c)


angles = st.floats(0.3, 2.8)


@S
@given(vec3(2), unit3(), unit3(), angles, angles, st.floats(-50, 50), frames())
def test_dec1_concurrent(p, d, u, a1, a2, v, F):
    assume(abs(np.cross(d, u)).max() > 0.2 and abs(a1 - a2) > 0.2)
    assume(abs(v) > 1e-3)
    w = Wrench.on_screw(Screw(d, p, 0.0), v).expressed_in(F)
    l1, l2 = Line(p, _in_plane(d, u, a1)), Line(p, _in_plane(d, u, -a2))
    res = dec1(w, l1, l2)
    _check(res, w)
    assert res.unique and res.case == "concurrent"
    gen = decompose(w, Screw.on_axis(l1, 0.0), Screw.on_axis(l2, 0.0))
    assert np.allclose(gen.intensities, res.intensities, rtol=1e-7, atol=1e-7)  # unique
    # move one axis off the meeting point: refused
    with pytest.raises(DecompositionError) as e:
        dec1(w, l1, Line(p + 0.3 * np.cross(d, u) / np.linalg.norm(np.cross(d, u)), l2.direction))
    assert e.value.condition == "concurrent"
    # tilt a direction out of the plane: refused, and no decomposition exists at all
    l3 = Line(p, _in_plane(d, u, a1) + 0.5 * np.cross(d, u) / np.linalg.norm(np.cross(d, u)))
    with pytest.raises(DecompositionError) as e:
        dec1(w, l3, l2)
    assert e.value.condition == "coplanar_directions"
    with pytest.raises(DecompositionError):
        decompose(w, Screw.on_axis(l3, 0.0), Screw.on_axis(l2, 0.0))


@S
@given(vec3(2), unit3(), unit3(), st.floats(0.1, 1), st.floats(-1, 1), st.floats(1, 50))
def test_dec1_parallel(p, d, u, s1, s2, v):
    n = np.cross(d, u)
    assume(np.linalg.norm(n) > 0.2 and abs(s1 - s2) > 0.05)
    side = np.cross(n, d) / np.linalg.norm(np.cross(n, d))
    w = Wrench.on_screw(Screw(d, p, 0.0), v)
    res = dec1(w, Line(p + s1 * side, d), Line(p + s2 * side, -d))
    _check(res, w)
    assert res.unique and res.case == "parallel"
    with pytest.raises(DecompositionError) as e:
        dec1(w, Line(p + s1 * side, d), Line(p + s2 * side + 0.2 * n / np.linalg.norm(n), d))
    assert e.value.condition == "coplanar"


def test_dec1_coinciding_axes_is_not_unique_and_refuses_non_pure_force():
    w = Wrench.on_screw(Screw([0, 0, 1], [1, 0, 0], 0.0), 4.0)
    res = dec1(w, Line([1, 0, 3], [0, 0, 1]), Line([1, 0, -2], [0, 0, -1]))
    _check(res, w)
    assert not res.unique and "any split" in res.why
    with pytest.raises(DecompositionError, match="is a general wrench .*pitch") as e:
        dec1(Wrench([0, 0, 1], [0, 0, 1]), Line([0, 0, 0], [0, 0, 1]), Line([0, 0, 0], [1, 0, 0]))
    assert e.value.condition == "pure_force"
    with pytest.raises(DecompositionError, match="is a pure force") as e:
        dec2(Wrench([0, 0, 1]), [1, 0, 0], [0, 1, 0])
    assert e.value.condition == "pure_moment"


@S
@given(unit3(), unit3(), angles, angles, st.floats(-20, 20), vec3(2), vec3(2))
def test_dec2(d, u, a1, a2, vs, r1, r2):
    assume(abs(np.cross(d, u)).max() > 0.2 and abs(a1 - a2) > 0.2 and abs(vs) > 1e-3)
    w = Wrench([0, 0, 0], vs * d)
    res = dec2(w, Line(r1, _in_plane(d, u, a1)), Line(r2, _in_plane(d, u, -a2)))  # positions irrelevant
    _check(res, w)
    assert res.unique and all(res.pseudo)
    par = dec2(w, d, -d)
    _check(par, w)
    assert not par.unique
    with pytest.raises(DecompositionError) as e:
        dec2(w, u, u)
    assert e.value.condition == "parallel"


@S
@given(vec3(2), unit3(), vec3(1), st.floats(-50, 50), frames())
def test_dec3(p, d, off, v, F):
    r_perp = off - (off @ d) * d
    assume(np.linalg.norm(r_perp) > 0.05 and abs(v) > 1e-3)
    w = Wrench.on_screw(Screw(d, p, 0.0), v).expressed_in(F)
    wl = Wrench.on_screw(Screw(d, p, 0.0), v)
    lf = Line(p + off, d)
    mdir = np.cross(d, r_perp)
    res = dec3(wl, lf, mdir)
    _check(res, wl)
    # |F'| = |F| and M' = −r ∧ F (seed 001 DEC3, Fig. 5)
    assert np.allclose(res.components[0].force, wl.force)
    assert np.allclose(res.components[1].moment, -np.cross(off, wl.force), atol=1e-9)
    _check(dec3(w, lf.expressed_in(F), mdir @ F.rotation), w)  # same in another frame
    with pytest.raises(DecompositionError) as e:
        dec3(wl, lf, d)
    assert e.value.condition == "perpendicular"
    with pytest.raises(DecompositionError) as e:
        dec3(wl, Line(p, mdir), mdir)
    assert e.value.condition == "parallel"


@st.composite
def general_wrenches(draw):
    d = draw(unit3())
    r = draw(vec3(2))
    lam = draw(st.floats(-0.5, 0.5).filter(lambda x: abs(x) > 1e-3))
    v = draw(st.floats(1, 100))
    return Wrench.on_screw(Screw(d, r, lam), v), d, r, lam, v


@S
@given(general_wrenches(), st.floats(-3, 3), vec3(2), st.booleans())
def test_theorem1(g, t, rm, flip):
    w, d, r, lam, v = g
    sgn = -1 if flip else 1
    res = theorem1(w, Line(r + t * d, sgn * d), Line(rm, d))
    _check(res, w)
    assert res.intensities[0] == pytest.approx(sgn * v) and res.intensities[1] == pytest.approx(lam * v)
    with pytest.raises(DecompositionError) as e:
        theorem1(w, Line(r + 0.2 * np.cross(d, [1, 2, 3]) / np.linalg.norm(np.cross(d, [1, 2, 3])), d), d)
    assert e.value.condition == "force_axis_coincides"


@S
@given(general_wrenches(), unit3(), angles, angles, st.floats(-2, 2))
def test_theorem2(g, u, a1, a2, t):
    w, d, r, lam, v = g
    assume(abs(np.cross(d, u)).max() > 0.2 and abs(a1 - a2) > 0.2)
    P = r + t * d
    s1, s2 = Screw(_in_plane(d, u, a1), P, lam), Screw(_in_plane(d, u, -a2), P, lam)
    res = theorem2(w, s1, s2)
    _check(res, w)
    assert res.unique
    # appendix eq. 16: v'_1 = vα, v'_2 = vβ with ω = α ω'_1 + β ω'_2
    ab = np.linalg.lstsq(np.column_stack([s1.omega, s2.omega]), d, rcond=None)[0]
    assert np.allclose(res.intensities, v * ab, rtol=1e-7, atol=1e-7)
    with pytest.raises(DecompositionError) as e:
        theorem2(w, Screw(s1.omega, P, lam + 0.1), s2)
    assert e.value.condition == "pitches"


def test_theorem2_converse_is_false_and_says_so():
    """DEC3 splits a pure force onto screws of pitches 0 and ∞: Theorem 2 refuses (its
    conditions are sufficient only), the general solve finds it."""
    w = Wrench.on_screw(Screw([0, 0, 1], [0, 0, 0], 0.0), 10.0)
    sf, sm = Screw([0, 0, 1], [1, 0, 0], 0.0), Screw.pure_moment([0, 1, 0])
    with pytest.raises(DecompositionError, match="sufficient only") as e:
        theorem2(w, sf, sm)
    assert e.value.condition == "pitches"
    _check(decompose(w, sf, sm), w)


@S
@given(general_wrenches(), vec3(1), unit3(), frames())
def test_theorem3_condition_7(g, off, other, F):
    w, d, r, lam, v = g
    lf = Line(r + off, d)
    c = theorem3_moment_direction(w, lf)
    res = theorem3(w, lf, c)
    _check(res, w)
    assert res.intensities[0] == pytest.approx(v)
    assert res.intensities[1] == pytest.approx(v * np.linalg.norm(c))  # eq. 9
    _check(theorem3(w.expressed_in(F), lf.expressed_in(F), c @ F.rotation), w.expressed_in(F))
    # any other moment direction is refused — and really has no solution
    assume(np.linalg.norm(np.cross(c / np.linalg.norm(c), other)) > 1e-3)
    with pytest.raises(DecompositionError) as e:
        theorem3(w, lf, other)
    assert e.value.condition == "condition_7"
    with pytest.raises(DecompositionError):
        decompose(w, Screw.on_axis(lf, 0.0), Screw.pure_moment(other))
    with pytest.raises(DecompositionError) as e:
        e_perp = np.cross(d, [0.3, -0.5, 0.8])
        theorem3(w, Line(r, e_perp / np.linalg.norm(e_perp) + 0.1 * d), c)
    assert e.value.condition == "parallel"


def test_theorem3_is_remark_5():
    """Remark 5: translating the ground force along l cancels m'_⊥ (a ZMP-like example)."""
    w = Wrench.on_screw(Screw([0.1, 0, 1], [0, 0, 0.5], 0.05), 500.0)
    c = theorem3_moment_direction(w, Line([0.3, 0.2, 0], [0.1, 0, 1]))
    assert np.linalg.norm(c) > 0
    assert math.isfinite(theorem3(w, Line([0.3, 0.2, 0], [0.1, 0, 1]), c).intensities[1])
