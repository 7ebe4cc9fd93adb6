"""The ZMP of a moving biped (seed 000 eqs. 27.2-27.7): statics, pushes, batches, errors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from screwzmp.errors import GroundPullsError
from screwzmp.geometry import Plane
from screwzmp.models import BIPED_NAMES, load_biped, push
from screwzmp.models.support import SupportPolygon

G = 9.81
M = 70.53


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_static_posture_zmp_is_the_com_projection(name):
    b = load_biped(name)

    @settings(deadline=None, max_examples=40)
    @given(arrays(np.float64, b.n, elements=st.floats(-1.0, 1.0)))
    def check(q):
        r = b.zmp(q)
        c = b.com(q)
        assert np.allclose(r.zmp, [c[0], c[1], 0.0], atol=1e-12)
        assert r.normal_force == pytest.approx(M * G, rel=1e-12)
        s = b.static_equilibrium(q)
        assert np.allclose(s.projection, r.zmp, atol=1e-12) and s.inside == r.inside

    check()


def test_static_zmp_from_the_unpowered_torques():
    """With the foot flat (q1 = q2 = 0) and no motion: x_ZMP = P2/R_z, y_ZMP = P1/R_z."""
    b = load_biped("vukobratovic14")
    rng = np.random.default_rng(7)
    for _ in range(10):
        q = rng.uniform(-0.7, 0.7, b.n)
        q[:2] = 0.0
        r = b.zmp(q)
        P = r.torques
        assert r.zmp[0] == pytest.approx(P[1] / r.normal_force, abs=1e-12)
        assert r.zmp[1] == pytest.approx(P[0] / r.normal_force, abs=1e-12)


def test_zmp_at_the_origin_means_no_demand_on_the_unpowered_joints():
    """Push sideways at the CoM height just enough to bring the ZMP to O: then the foot-edge
    joints q1, q2 need no torque (the seed's balanced gait keeps them at rest)."""
    b = load_biped("vukobratovic14")
    q = b.neutral()
    c = b.com(q)
    f_y = -M * G * c[1] / c[2]  # y_ZMP = c_y + h f_y / (m g) = 0
    r = b.zmp(q, external=[push("link10", [0.0, f_y, 0.0], c)])
    assert np.allclose(r.zmp, 0.0, atol=1e-12)
    assert np.allclose(r.torques[:2], 0.0, atol=1e-9)
    assert abs(b.zmp(q).torques[0]) > 50.0  # without the push the ground must hold 93 N m


@pytest.mark.parametrize("fx, h", [(50.0, 1.4), (-120.0, 1.0), (20.0, 0.5)])
def test_horizontal_push_moves_the_zmp_as_statics_predicts(fx, h):
    b = load_biped("vukobratovic14")
    q = b.neutral()
    c = b.com(q)
    r0 = b.zmp(q)
    r = b.zmp(q, external=[push("link10", [fx, 0.0, 0.0], [0.0, c[1], h])])
    assert r.zmp[0] - r0.zmp[0] == pytest.approx(fx * h / (M * G), rel=1e-12)
    assert r.zmp[1] == pytest.approx(r0.zmp[1], abs=1e-12)
    assert r.ground_wrench.force[0] == pytest.approx(-fx)


def test_vertical_load_moves_the_zmp_towards_it():
    b = load_biped("vukobratovic14")
    q = b.neutral()
    c = b.com(q)
    F, p = 200.0, np.array([0.10, 0.0, 1.5])
    r = b.zmp(q, external=[push("link12", [0, 0, -F], p)])
    expected = (M * G * c[:2] + F * p[:2]) / (M * G + F)
    assert np.allclose(r.zmp[:2], expected, atol=1e-12)
    assert r.normal_force == pytest.approx(M * G + F)


def test_forward_acceleration_of_the_body_moves_the_zmp_back():
    """d'Alembert: accelerating forward (ankle torque pushes the body forward) needs the ZMP
    behind the CoM projection."""
    b = load_biped("vukobratovic14")
    q = b.neutral()
    a = np.zeros(b.n)
    a[b.index("edge_sagittal")] = -1.0  # whole body tips forward, accelerating forward
    r = b.zmp(q, None, a)
    assert r.zmp[0] < b.com(q)[0] - 0.01


def test_batch_equals_single_and_flags_invalid_samples():
    b = load_biped("vukobratovic20")
    rng = np.random.default_rng(3)
    N = 12
    Q = rng.uniform(-0.3, 0.3, (N, b.n))
    V = rng.normal(0, 1, (N, b.n))
    A = rng.normal(0, 2, (N, b.n))
    A[5] = 0.0
    A[5, b.index("edge_sagittal")] = 0.0
    # sample 7: the whole body accelerates downward faster than g -> the ground would pull
    A[7] = 0.0
    A[7, b.index("stance_knee")] = 400.0
    Q[7] = 0.0
    Q[7, b.index("stance_knee")] = 1.0
    batch = b.zmp_many(Q, V, A)
    assert batch.zmp.shape == (N, 3) and batch.margin.shape == (N,)
    for k in range(N):
        if not batch.valid[k]:
            with pytest.raises(GroundPullsError):
                b.zmp(Q[k], V[k], A[k])
            continue
        r = b.zmp(Q[k], V[k], A[k])
        assert np.allclose(batch.zmp[k], r.zmp, rtol=1e-12, atol=1e-12)
        assert batch.margin[k] == pytest.approx(r.margin, abs=1e-12)
        assert batch.inside[k] == r.inside
        assert batch.unbalanced_moment[k] == pytest.approx(r.unbalanced_moment, abs=1e-9)
    assert not batch.valid[7] and np.isnan(batch.zmp[7]).all()


def test_ground_pulls_is_an_error_with_a_message():
    b = load_biped("vukobratovic14")
    q = b.neutral()
    q[b.index("stance_knee")] = 1.0
    a = np.zeros(b.n)
    a[b.index("stance_knee")] = 400.0
    with pytest.raises(GroundPullsError, match="pull"):
        b.zmp(q, None, a)


def test_tilted_ground_and_double_support():
    b = load_biped("vukobratovic14")
    q = b.neutral()
    tilted = Plane([0, 0, 0], [0.1, 0.0, 1.0])
    r = b.zmp(q, ground=tilted)
    assert r.support is None and r.inside is None
    w = r.ground_wrench
    # on the tilted plane the moment about the ZMP is along the plane's normal
    m = w.moment_about(r.zmp)
    n = tilted.normal
    assert np.linalg.norm(m - (m @ n) * n) < 1e-9
    assert abs((r.zmp - tilted.point) @ n) < 1e-12
    r2 = b.zmp(q, support="double")
    assert r2.support.mode == "double" and r2.inside
    poly = SupportPolygon.from_points([[-1, -1], [1, -1], [1, 1], [-1, 1]])
    assert b.zmp(q, support=poly).margin == pytest.approx(1.0 - 0.135)


def test_result_to_dict_is_plain_json():
    import json

    b = load_biped("vukobratovic20")
    d = b.zmp(b.neutral(), support="double").as_dict()
    json.dumps(d)
    assert set(d) >= {"zmp", "ground_wrench", "cop", "support", "margin", "inside", "unbalanced_moment"}
