"""Plücker lines: construction, plane intersection, closest points, degenerate cases."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from screwzmp.errors import DegenerateGeometryError, FrameMismatchError, InvalidInputError
from screwzmp.geometry import Line, Plane
from tests.geometry_strategies import frames, planes, rel_close, unit3, vec3

S = settings(deadline=None, max_examples=60)


@S
@given(vec3(3.0), unit3(), st.floats(-5, 5))
def test_plucker_coordinates(p, d, t):
    L = Line.from_point_direction(p, d)
    m = L.moment
    assert abs(m @ L.direction) < 1e-12
    assert rel_close(m, np.cross(p + t * d, d), scale=3)  # any point of the line
    assert Line.from_plucker(L.plucker()) == L
    assert L.contains(p + t * d, tol=1e-9)
    assert rel_close(np.cross(L.direction, m), L.point)  # closest point to the origin


@S
@given(vec3(3.0), vec3(3.0))
def test_from_two_points(a, b):
    assume(np.linalg.norm(b - a) > 1e-3)
    L = Line.from_points(a, b)
    assert L.contains(a) and L.contains(b)
    assert rel_close(L.direction, (b - a) / np.linalg.norm(b - a))


@S
@given(vec3(2.0), unit3(), planes())
def test_plane_intersection(p, d, g):
    assume(abs(d @ g.normal) > 0.05)
    L = Line(p, d)
    x = L.intersect_plane(g)
    assert abs(g.signed_distance(x)) < 1e-9 * max(1, np.linalg.norm(x))
    assert L.distance_to_point(x) < 1e-9 * max(1, np.linalg.norm(x))


def test_parallel_line_and_plane():
    with pytest.raises(DegenerateGeometryError, match="parallel to the plane"):
        Line([0, 0, 1], [1, 0, 0]).intersect_plane(Plane.horizontal())


@S
@given(vec3(2.0), unit3(), vec3(2.0), unit3())
def test_closest_points_and_distance(p, d, q, e):
    assume(np.linalg.norm(np.cross(d, e)) > 0.05)
    A, B = Line(p, d), Line(q, e)
    a, b = A.closest_points(B)
    assert A.contains(a, 1e-9) and B.contains(b, 1e-9)
    # the connecting segment is perpendicular to both lines
    assert abs((b - a) @ d) < 1e-9 and abs((b - a) @ e) < 1e-9
    assert np.linalg.norm(b - a) == pytest.approx(A.distance(B), abs=1e-9)
    # nothing is closer: sample points on both lines
    ts = np.linspace(-3, 3, 13)
    pa, pb = A.at(ts), B.at(ts)
    dmin = np.linalg.norm(pa[:, None, :] - pb[None, :, :], axis=-1).min()
    assert A.distance(B) <= dmin + 1e-12


def test_parallel_and_skew_lines():
    A, B = Line([0, 0, 0], [1, 0, 0]), Line([0, 2, 0], [-1, 0, 0])
    with pytest.raises(DegenerateGeometryError, match="parallel"):
        A.closest_points(B)
    assert A.distance(B) == pytest.approx(2.0)
    assert A.is_parallel(B) and not A.same_axis(B)
    with pytest.raises(DegenerateGeometryError, match="skew"):
        Line([0, 0, 0], [1, 0, 0]).intersection(Line([0, 0, 1], [0, 1, 0]))
    assert Line([0, 0, 0], [1, 0, 0]).intersection(Line([2, -1, 0], [0, 1, 0])) == pytest.approx([2, 0, 0])
    assert Line([1, 1, 0], [0, 0, 1]) == Line([1, 1, 5], [0, 0, -3])  # undirected


def test_degenerate_and_bad_input():
    with pytest.raises(DegenerateGeometryError, match="zero vector"):
        Line([0, 0, 0], [0, 0, 0])
    with pytest.raises(DegenerateGeometryError, match="two equal points"):
        Line.from_points([1, 2, 3], [1, 2, 3])
    with pytest.raises(InvalidInputError):
        Line([0, 0, np.nan], [0, 0, 1])
    with pytest.raises(DegenerateGeometryError):
        Line.from_plucker([1, 0, 0, 1, 0, 0])  # d·m ≠ 0


@S
@given(vec3(2.0), unit3(), frames())
def test_frames(p, d, F):
    L = Line(p, d)
    assert L.expressed_in(F).in_world() == L
    # == compares the lines in space, so one line in two frames is equal to itself
    assert L.expressed_in(F) == L and L == L.expressed_in(F) and L.reversed().expressed_in(F) == L
    e = np.cross(d, [1.0, 0, 0]) if abs(d[0]) < 0.9 else np.cross(d, [0, 1.0, 0])
    assert Line(p + 0.1 * e / np.linalg.norm(e), d).expressed_in(F) != L  # a parallel line 0.1 m away
    with pytest.raises(FrameMismatchError):
        L.distance(L.expressed_in(F))


@S
@given(planes(), frames(), vec3(2.0))
def test_plane_frames_and_ground_frame(g, F, x):
    assert rel_close(g.expressed_in(F).in_world().normal, g.normal)
    gf = g.ground_frame()
    assert rel_close(gf.rotation[:, 2], g.normal) and np.linalg.det(gf.rotation) == pytest.approx(1)
    assert g.contains(g.project(x), 1e-9)


def test_plane_bad_normal():
    with pytest.raises(DegenerateGeometryError, match="ground normal must not be the zero vector"):
        Plane([0, 0, 0], [0, 0, 0])
    assert Plane.horizontal(0.5).signed_distance([0, 0, 1.0]) == pytest.approx(0.5)


def test_plucker_text_is_refused_with_a_sentence():
    from screwzmp.geometry import Twist, Wrench

    for make in (Line.from_plucker, Wrench.from_plucker, Twist.from_plucker):
        with pytest.raises(InvalidInputError, match="Plücker"):
            make("0 0 1 0 0 0")
