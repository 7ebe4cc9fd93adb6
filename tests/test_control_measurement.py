"""What the stance foot measures in the control simulation: the margin from the support
polygon's half-planes, and the tipping instant against the ZMP of the model's own ground
wrench reaching the sole's edge."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.control import simulate_half_step
from screwzmp.control.measurement import StanceFootSensing
from screwzmp.models import load_biped
from screwzmp.models.support import SupportPolygon, support_polygon

pts = st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=4, max_size=9)


@settings(max_examples=60, deadline=None)
@given(pts, st.lists(st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5)), min_size=1, max_size=20))
def test_half_plane_margin_is_the_signed_distance_inside_and_negative_outside(corners, probes):
    try:
        poly = SupportPolygon.from_points(np.array(corners))
    except Exception:
        return  # collinear corners span no polygon
    if poly.area < 1e-3:
        return
    n, c = poly.half_planes()
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0)
    p = np.array(probes)
    hp = np.min(c[None, :] - p @ n.T, axis=1)
    sd = poly.signed_distance(p)
    inside = sd > 1e-9
    np.testing.assert_allclose(hp[inside], sd[inside], atol=1e-9)
    assert np.all(hp[sd < -1e-9] < 0)


def test_the_foot_tips_exactly_when_the_zmp_of_the_ground_wrench_reaches_the_heel():
    """Independent route: the model's ground wrench (seed order, Biped.ground_wrench) of every
    simulated sample, its ZMP, the support polygon's signed distance."""
    b = load_biped("vukobratovic20")
    poly = support_polygon(b, mode="single")
    for kw in ({"omega_max": 7.0, "zmp_feedback": False}, {"omega_max": 7.0, "k_zmp": 0.5},
               {"omega_max": 3.0, "zmp_feedback": False}):
        r = simulate_half_step(**kw)
        z = []
        for q, v, a in zip(r.q, r.v, r.a):
            w = b.ground_wrench(q, v, a)
            z.append((-w.moment[1] / w.force[2], w.moment[0] / w.force[2]))
        margin = poly.signed_distance(np.array(z))
        np.testing.assert_allclose(margin, r.margin, atol=1e-9)
        if r.tipped:
            assert np.all(margin[:-1] > 0) and margin[-1] <= 0
            assert r.tip_edge == "heel" and z[-1][0] <= -b.sole["heel"] + 1e-12
        else:
            assert np.all(margin > 0) and len(r.t) == 751


def test_edges_are_named_by_their_side():
    s = StanceFootSensing(load_biped("vukobratovic20"))
    sole = s.biped.sole
    assert s.edge((-sole["heel"] - 0.01, 0.0), 700.0) == "heel"
    assert s.edge((sole["toe"] + 0.01, 0.0), 700.0) == "toe"
    assert s.edge((0.05, -0.06), 700.0) == "outer (right) edge"
    assert s.edge((0.05, 0.06), 700.0) == "inner (left) edge"
    assert s.edge((0.05, 0.0), -1.0).startswith("lift-off")
