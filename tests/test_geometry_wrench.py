"""Wrench: orders of the 6-vectors, frames (dual adjoint), screws, intensities, Fig. 2."""

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.errors import DegenerateGeometryError, FrameMismatchError, InvalidInputError
from screwzmp.geometry import Screw, Wrench
from tests.geometry_strategies import frames, rel_close, unit3, vec3

S = settings(deadline=None, max_examples=60)


def wrenches(scale=10.0):
    return st.builds(Wrench, vec3(scale, 1e-3), vec3(scale))


def test_orders_are_stated_and_kept():
    w = Wrench([1, 2, 3], [4, 5, 6])
    assert w.plucker().tolist() == [4, 5, 6, 1, 2, 3]  # (m; f)
    assert w.to_pin().vector.tolist() == [1, 2, 3, 4, 5, 6]  # [f; τ]
    assert Wrench.from_plucker([4, 5, 6, 1, 2, 3]).force.tolist() == [1, 2, 3]
    assert Wrench.from_pin(pin.Force(np.array([1.0, 2, 3]), np.array([4.0, 5, 6]))).moment.tolist() == [4, 5, 6]


@S
@given(wrenches(), frames())
def test_round_trips(w, F):
    assert np.array_equal(Wrench.from_plucker(w.plucker()).plucker(), w.plucker())
    assert np.array_equal(Wrench.from_pin(w.to_pin()).plucker(), w.plucker())
    s, v = w.screw(), w.intensity
    assert Wrench.on_screw(s, v).isclose(w, rtol=1e-9, atol=1e-9)
    assert math.isclose(w.intensity_on(s), v, rel_tol=1e-9)
    # Plücker → pin → (screw, intensity) in another frame → back
    wf = Wrench.from_pin(w.expressed_in(F).to_pin(), frame=F)
    assert Wrench.on_screw(wf.screw(), wf.intensity).in_world().isclose(w, rtol=1e-9, atol=1e-9)


@S
@given(wrenches(), frames())
def test_dual_adjoint_matches_the_textbook_formula(w, F):
    wf = w.expressed_in(F)
    R, t = F.rotation, F.translation
    # independent route: f_w = R f_F, m_w = R m_F + t × R f_F
    assert rel_close(R @ wf.force, w.force)
    assert rel_close(R @ wf.moment + np.cross(t, R @ wf.force), w.moment, scale=10)
    assert wf.in_world().isclose(w)


@S
@given(wrenches(), frames(), vec3(3.0))
def test_moment_about_a_point(w, F, p):
    wf = w.expressed_in(F)
    # the moment about a point does not depend on the frame used to compute it
    pw = F.act(p)
    assert rel_close(F.rotation @ wf.moment_about(p), w.moment_about(pw), scale=10)
    assert rel_close(w.about(pw).moment, w.moment_about(pw), scale=10)


@S
@given(wrenches(), frames())
def test_screw_axis_and_pitch_are_frame_invariant(w, F):
    s_world = w.screw()
    s_frame = w.expressed_in(F).screw()
    assert s_frame.in_world() == s_world
    assert math.isclose(w.expressed_in(F).pitch, w.pitch, rel_tol=1e-9, abs_tol=1e-9)
    assert math.isclose(w.expressed_in(F).intensity, w.intensity, rel_tol=1e-12)


@S
@given(unit3(), vec3(2.0), st.floats(-1, 1), st.floats(0.1, 100))
def test_on_screw_is_eq_2(omega, r, lam, v):
    w = Wrench.on_screw(Screw(omega, r, lam), v)
    assert rel_close(w.force, v * omega)
    assert rel_close(w.moment, v * (np.cross(r, omega) + lam * omega), scale=10)
    assert math.isclose(w.pitch, lam, abs_tol=1e-9)
    # the undirected axis: the same screw with -ω gives the opposite intensity for the same wrench
    assert Screw(omega, r, lam) == Screw(-omega, r, lam)
    assert math.isclose(w.intensity_on(Screw(-omega, r, lam)), -v, rel_tol=1e-9)


def test_pure_force_pure_moment_and_pseudo_intensity():
    f = Wrench.on_screw(Screw([0, 0, 1], [1, 2, 0], 0.0), 5.0)
    assert f.kind == "pure force" and f.pitch == pytest.approx(0.0, abs=1e-15)
    m = Wrench([0, 0, 0], [0, 3, 4])
    assert m.kind == "pure moment" and m.pitch == math.inf
    assert m.intensity == 0.0 and m.pseudo_intensity == pytest.approx(5.0)
    s = m.screw()
    assert s.is_pure_moment and s == Screw([0, -0.6, -0.8], [7, 7, 7], math.inf)  # position-free
    assert Wrench.on_screw(s, 5.0).isclose(m)
    assert Wrench([1, 0, 0], [1, 1, 0]).kind == "general"
    assert Wrench([0, 0, 0], [0, 0, 0]).kind == "zero"
    with pytest.raises(DegenerateGeometryError):
        Wrench([0, 0, 0], [0, 0, 0]).screw()


def test_fig2_numbers():
    """Seed 001 Fig. 2: |F| = 35 N, |M| = 2.4 Nm, 'and (thus) λ = −0.07 m'."""
    omega = np.array([0.3, -0.2, 0.93])
    omega /= np.linalg.norm(omega)
    F, M = 35.0 * omega, -2.4 * omega  # moment against the force: negative pitch
    r = np.array([0.4, 0.1, -0.2])  # expressed about a point off the axis
    w = Wrench(F, M + np.cross(r, F))
    assert np.linalg.norm(w.force) == pytest.approx(35.0)
    assert w.intensity == pytest.approx(35.0)
    assert abs(w.pitch * w.intensity) == pytest.approx(2.4)  # |M| along the axis
    assert w.pitch == pytest.approx(-2.4 / 35.0) and round(w.pitch, 2) == -0.07
    assert w.screw().axis.contains(r)
    assert w.kind == "general"


def test_frames_do_not_mix_silently():
    F = pin.SE3(np.eye(3), np.array([1.0, 0, 0]))
    a, b = Wrench([0, 0, 1], [0, 0, 0]), Wrench([0, 0, 1], [0, 0, 0], frame=F)
    with pytest.raises(FrameMismatchError, match="convert one first"):
        _ = a + b
    tot = Wrench.total([a, b])
    assert tot.isclose(Wrench([0, 0, 2], [0, -1, 0]))
    assert (b + b).frame is not None


@pytest.mark.parametrize("bad", [[1, 2], [1, np.nan, 3], [np.inf, 0, 0], "abc"])
def test_bad_input(bad):
    with pytest.raises(InvalidInputError):
        Wrench(bad, [0, 0, 0])


@S
@given(wrenches(), frames(), frames(), vec3(2.0))
def test_frame_tagged_points(w, A, B, p):
    from screwzmp.geometry import Point

    P = Point(p, frame=A)
    # the moment about a tagged point does not depend on the frames of the wrench or the point
    expected = w.moment_about(P.in_world().coords)
    assert rel_close(B.rotation @ w.expressed_in(B).moment_about(P), expected, scale=10)
    assert P.expressed_in(B).isclose(P)
    with pytest.raises(FrameMismatchError):
        _ = P - Point(p)


@S
@given(wrenches(), st.floats(0, 290))
def test_screw_of_a_scaled_wrench_does_not_overflow(w, k):
    """The axis and pitch do not change when the wrench is scaled, even by 1e290 (where |f|²
    overflows); a force at or below FORCE_ATOL is no force at all."""
    s = 10.0**k
    big = Wrench(s * w.force, s * w.moment)
    assert big.screw() == w.screw()
    assert math.isclose(big.pitch, w.pitch, rel_tol=1e-9, abs_tol=1e-12)
    assert math.isclose(big.intensity, s * w.intensity, rel_tol=1e-12)
    assert big.kind == w.kind


def test_a_negligible_force_alone_is_the_zero_wrench():
    w = Wrench([0, 0, 1e-13])
    assert w.kind == "zero" and w.intensity == 0.0
    with pytest.raises(DegenerateGeometryError, match="zero wrench"):
        w.screw()
