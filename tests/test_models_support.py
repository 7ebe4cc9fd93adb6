"""Support polygons, balance margin, CoP and the imaginary ZMP (seed 000, 27.1.3)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.errors import DegenerateGeometryError, InvalidInputError
from screwzmp.models import load_biped, push
from screwzmp.models.support import SupportPolygon, assess, convex_polygon, support_polygon

RECT = SupportPolygon.from_points([[0, 0], [2, 0], [2, 1], [0, 1]])
coord = st.floats(-3.0, 4.0, allow_nan=False)


@settings(deadline=None, max_examples=200)
@given(coord, coord)
def test_signed_distance_of_a_rectangle(x, y):
    d = RECT.signed_distance([x, y])[0]
    if 0 <= x <= 2 and 0 <= y <= 1:
        assert d == pytest.approx(min(x, 2 - x, y, 1 - y), abs=1e-12)
    else:
        dx = max(0 - x, 0, x - 2)
        dy = max(0 - y, 0, y - 1)
        assert d == pytest.approx(-np.hypot(dx, dy), abs=1e-12)
    c = RECT.nearest_boundary_point([x, y])[0]
    assert 0 <= c[0] <= 2 and 0 <= c[1] <= 1
    assert np.hypot(c[0] - x, c[1] - y) == pytest.approx(abs(d), abs=1e-12)


def test_hull_is_counter_clockwise_and_rejects_a_line():
    v = convex_polygon([[0, 0], [1, 1], [1, 0], [0, 1], [0.5, 0.5]])
    assert len(v) == 4
    assert RECT.area == pytest.approx(2.0)
    x, y = v[:, 0], v[:, 1]
    assert 0.5 * (x @ np.roll(y, -1) - y @ np.roll(x, -1)) > 0
    with pytest.raises(DegenerateGeometryError, match="collinear"):
        convex_polygon([[0, 0], [1, 1], [2, 2]])


def test_single_and_double_support_of_the_biped():
    b = load_biped("vukobratovic14")
    single = support_polygon(b, mode="single")
    assert single.area == pytest.approx(0.24 * 0.10)
    assert np.allclose(np.sort(single.vertices[:, 0]), [-0.06, -0.06, 0.18, 0.18])
    q = b.neutral()
    double = b.support_polygon(q, mode="double")
    given_ = b.support_polygon(mode="double", swing_sole=(0.0, 0.27, 0.0))
    assert double.area == pytest.approx(0.24 * 0.37)
    assert np.allclose(np.sort(double.vertices, axis=0), np.sort(given_.vertices, axis=0), atol=1e-12)
    # a step: swing foot 0.6 m ahead, turned 0.3 rad: hull of 8 corners, bigger than both soles
    step = b.support_polygon(mode="double", swing_sole=(0.6, 0.25, 0.3))
    assert step.area > 2 * single.area
    assert np.all(step.contains(np.vstack([step.soles["stance_sole"], step.soles["swing_sole"]])))


def test_double_support_needs_the_swing_foot_on_the_ground():
    b = load_biped("vukobratovic14")
    q = b.neutral()
    q[b.index("swing_knee")] = 0.8
    with pytest.raises(InvalidInputError, match="off the ground"):
        b.support_polygon(q, mode="double")
    with pytest.raises(InvalidInputError, match="single"):
        b.support_polygon(q, mode="triple")


def test_inside_the_zmp_is_the_cop():
    b = load_biped("vukobratovic14")
    r = b.zmp(b.neutral(), support="double")
    assert r.inside and not r.izmp
    assert np.allclose(r.cop, r.zmp) and r.unbalanced_moment == 0.0
    assert r.margin == pytest.approx(0.06)  # nearest edge: the heels, 0.06 m behind O


def test_outside_the_point_is_an_imaginary_zmp():
    """Single support on the right foot with the body centred between the feet: the ZMP
    (0.135 m to the left) leaves the 0.10 m wide sole; the CoP stays on its left edge and the
    unbalanced moment R_z d tips the body about that edge."""
    b = load_biped("vukobratovic14")
    r = b.zmp(b.neutral(), support="single")
    assert not r.inside and r.izmp
    assert r.margin == pytest.approx(-(0.135 - 0.05))
    assert np.allclose(r.cop, [0.0, 0.05, 0.0], atol=1e-12)
    Rz = r.ground_wrench.force[2]
    assert r.unbalanced_moment == pytest.approx(Rz * 0.085)
    # the unbalanced moment is the ground force's horizontal moment about the CoP
    m = r.ground_wrench.moment_about(r.cop)
    assert np.allclose(r.unbalanced_moment_vector[:2], m[:2], atol=1e-9)
    assert np.linalg.norm(m[:2]) == pytest.approx(r.unbalanced_moment, rel=1e-12)
    # it equals the torque the unpowered frontal joint q1 would need at the foot edge
    assert abs(r.torques[0]) == pytest.approx(Rz * 0.135, rel=1e-12)


def test_a_push_makes_an_izmp_in_double_support():
    b = load_biped("vukobratovic14")
    q = b.neutral()
    r = b.zmp(q, external=[push("link10", [200.0, 0, 0], [0, 0.135, 1.45])], support="double")
    assert not r.inside
    d = r.zmp[0] - 0.18
    assert r.margin == pytest.approx(-d) and r.cop[0] == pytest.approx(0.18)
    assert r.unbalanced_moment == pytest.approx(r.normal_force * d)


def test_assess_batch_matches_single():
    pts = np.array([[0.5, 0.5, 0], [3.0, 0.5, 0], [-1.0, -1.0, 0]])
    f = np.array([[0, 0, 100.0], [10, 0, 200.0], [0, 5, 50.0]])
    batch = assess(RECT, pts, f)
    for k in range(3):
        one = assess(RECT, pts[k], f[k])
        assert one.inside == batch.inside[k] and one.margin == pytest.approx(batch.margin[k])
        assert np.allclose(one.cop, batch.cop[k])
    assert batch.unbalanced_moment[1] == pytest.approx(200.0 * 1.0)
    assert batch.unbalanced_moment[2] == pytest.approx(50.0 * np.sqrt(2))


def test_static_equilibrium_of_postures():
    b = load_biped("vukobratovic14")
    q = b.neutral()
    assert b.static_equilibrium(q, mode="double").inside
    assert not b.static_equilibrium(q, mode="single").inside
    # lean the whole body over the stance foot with the frontal foot-edge joint: balanced on one foot
    q1 = np.arctan2(0.135, b.com(q)[2])  # tip right until the CoM is above O
    q[b.index("edge_frontal")] = q1
    s = b.static_equilibrium(q, mode="single")
    assert s.inside and abs(s.projection[1]) < 1e-12


def test_nonsense_points_get_a_sentence():
    with pytest.raises(InvalidInputError, match="support points"):
        convex_polygon("abc")
    with pytest.raises(InvalidInputError, match="points"):
        SupportPolygon.from_points([[0, 0], [1, 0], [0, 1]]).signed_distance([[0, 0], [1]])
    with pytest.raises(InvalidInputError, match="swing_sole"):
        support_polygon(load_biped("vukobratovic14"), mode="double", swing_sole="left")
