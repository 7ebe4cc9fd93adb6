"""Two independent routes to the ground wrench and the ZMP of a moving biped agree.

Route A: pinocchio's RNEA, the spatial force through joint q1 (Biped.ground_wrench), then
seed 001's construction / explicit eq. 15. Route B: the seed's own D'Alembert sum over links,
Σ OC_i × (F_i + G_i) + M_i (eq. 27.2), with kinematics, masses and inertias from the table
alone (numpy, no pinocchio), then eq. 27.7.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from screwzmp.geometry import Wrench
from screwzmp.models import BIPED_NAMES, ExternalWrench, load_biped, push
from screwzmp.models.link_sum import gravito_inertial_wrench, link_terms, zmp_by_link_sum
from screwzmp.zmp import construct_zmp, explicit_zmp

REL = 1e-9


def states(n):
    ang = arrays(np.float64, n, elements=st.floats(-0.8, 0.8))
    vel = arrays(np.float64, n, elements=st.floats(-3.0, 3.0))
    acc = arrays(np.float64, n, elements=st.floats(-6.0, 6.0))
    return st.tuples(ang, vel, acc)


def _close(x, y, rel=REL):
    scale = max(np.abs(x).max(), np.abs(y).max(), 1.0)
    return np.abs(x - y).max() <= rel * scale


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_two_routes_to_the_ground_wrench_and_the_zmp(name):
    b = load_biped(name)

    @settings(deadline=None, max_examples=150)
    @given(states(b.n))
    def check(s):
        q, v, a = s
        w = b.ground_wrench(q, v, a)
        f, m = gravito_inertial_wrench(b, q, v, a)
        assert _close(w.force, -f) and _close(w.moment, -m)
        if w.force[2] > 1e-3 * np.linalg.norm(w.force):  # the ZMP exists
            za = explicit_zmp(w)
            zb = zmp_by_link_sum(b, q, v, a)
            zc = construct_zmp(w).zmp
            scale = max(1.0, np.linalg.norm(za))
            assert np.linalg.norm(za - zb) <= REL * scale
            assert np.linalg.norm(za - zc) <= REL * scale

    check()


@settings(deadline=None, max_examples=50)
@given(states(14), arrays(np.float64, 3, elements=st.floats(-80, 80)),
       arrays(np.float64, 3, elements=st.floats(-1.0, 1.0)))
def test_two_routes_with_a_push(s, force, where):
    b = load_biped("vukobratovic14")
    q, v, a = s
    point = b.joint_positions(q)[9] + 0.3 * where
    ext = [push("link10", force, point), ExternalWrench("link3", Wrench([0, 0, 10.0], [0.5, -0.2, 0]))]
    w = b.ground_wrench(q, v, a, external=ext)  # RNEA with fext
    f, m = gravito_inertial_wrench(b, q, v, a, external=ext)
    assert _close(w.force, -f) and _close(w.moment, -m)
    F, M = b.ground_wrench_many(q[None], v[None], a[None], external=ext)  # superposition
    assert _close(F[0], w.force) and _close(M[0], w.moment)


def test_link_terms_at_rest_are_the_weights():
    b = load_biped("vukobratovic14")
    t = link_terms(b, b.neutral())
    assert np.allclose(t["F"], 0) and np.allclose(t["M"], 0)
    masses = np.array([lk.mass for lk in b.table.links])
    assert np.allclose(t["G"][:, 2], -9.81 * masses)
    joints, coms = b.table.reference_geometry()
    assert np.allclose(t["OC"], coms, atol=1e-12)


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_table_kinematics_equal_pinocchio_forward_kinematics(name):
    """The numpy recursion from the table (no pinocchio) and pinocchio on the URDF agree."""
    import pinocchio as pin

    from screwzmp.models.link_sum import link_kinematics

    b = load_biped(name)
    rng = np.random.default_rng(8)
    q, v, a = rng.uniform(-1, 1, b.n), rng.normal(0, 2, b.n), rng.normal(0, 4, b.n)
    k = link_kinematics(b, q, v, a)
    m, d = b.model, b.model.createData()
    pin.forwardKinematics(m, d, b.to_pin(q), b.to_pin(v), b.to_pin(a))
    for i in range(b.n):
        X = d.oMi[b.joint_id(i + 1)]
        assert np.allclose(k["R"][i], X.rotation, atol=1e-12)
        assert np.allclose(k["p"][i], X.translation, atol=1e-12)
        assert np.allclose(k["omega"][i], X.rotation @ d.v[b.joint_id(i + 1)].angular, atol=1e-10)
        assert np.allclose(k["epsilon"][i], X.rotation @ d.a[b.joint_id(i + 1)].angular, atol=1e-10)


def test_batch_route_b_equals_route_a_along_a_trajectory():
    b = load_biped("vukobratovic20")
    rng = np.random.default_rng(9)
    N = 200
    Q, V, A = rng.uniform(-0.6, 0.6, (N, b.n)), rng.normal(0, 1, (N, b.n)), rng.normal(0, 2, (N, b.n))
    f, m = gravito_inertial_wrench(b, Q, V, A)
    F, M = b.ground_wrench_many(Q, V, A)
    assert f.shape == (N, 3)
    assert np.abs(F + f).max() <= REL * np.abs(F).max()
    assert np.abs(M + m).max() <= REL * np.abs(M).max()
