"""Real humanoids of example-robot-data: two routes to the ground wrench, ZMP against the support
polygon from the soles' contact geometry, single and double support, squat / lean / push."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.errors import InvalidInputError, ModelError, ScrewZmpError
from screwzmp.humanoids import HUMANOIDS, load_humanoid
from screwzmp.humanoids.postures import lean, one_foot, plant, squat, squat_motion
from screwzmp.models import push
from screwzmp.zmp import explicit_zmp

NAMES = list(HUMANOIDS)


@pytest.fixture(scope="module", params=NAMES)
def robot(request):
    return load_humanoid(request.param)


@pytest.fixture(scope="module")
def talos():
    return load_humanoid("talos")


def test_free_flyer_models(robot):
    m = robot.model
    assert m.joints[1].shortname() == "JointModelFreeFlyer"
    assert robot.nq == robot.nv + 1 and len(robot.joint_names) == robot.nv - 6
    assert robot.total_mass > 20
    for side in ("left", "right"):
        P = robot.sole_patches[side]
        assert len(P) >= 4
        x, y = np.ptp(P[:, 0]), np.ptp(P[:, 1])
        assert 0.1 < x < 0.3 and 0.04 < y < 0.15  # a foot: longer than wide
    # the reference posture stands on both feet
    assert robot.soles_on_ground(robot.reference, tol=1e-3) == {"left": True, "right": True}


def test_talos_numbers(talos):
    assert talos.nq == 39 and round(talos.total_mass, 1) == 90.3
    P = talos.sole_patches["left"]
    assert np.ptp(P[:, 0]) == pytest.approx(0.211, abs=0.002)  # from the collision mesh
    assert np.ptp(P[:, 1]) == pytest.approx(0.124, abs=0.002)
    # half_sitting from the SRDF
    assert talos.reference[talos._jq["leg_left_4_joint"]] == pytest.approx(0.859395)


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), name=st.sampled_from(NAMES))
def test_two_routes_agree(seed, name):
    """RNEA's base wrench = rate of change of centroidal momentum − gravity (random states)."""
    h = load_humanoid(name)
    rng = np.random.default_rng(seed)
    q = pin.randomConfiguration(h.model, np.maximum(h.model.lowerPositionLimit, -3),
                                np.minimum(h.model.upperPositionLimit, 3))
    v, a = rng.normal(size=h.nv), rng.normal(size=h.nv) * 3
    w1, w2 = h.ground_wrench(q, v, a), h.ground_wrench_centroidal(q, v, a)
    scale = np.abs(w2.plucker()).max()
    np.testing.assert_allclose(w1.plucker(), w2.plucker(), atol=1e-10 * scale)
    F, M = h.ground_wrench_many(np.array([q, q]), np.array([v, v]), np.array([a, a]))
    np.testing.assert_allclose(F[1], w1.force, atol=1e-9 * scale)
    np.testing.assert_allclose(M[0], w1.moment, atol=1e-9 * scale)


def test_static_zmp_is_com_projection(robot):
    q = robot.reference
    r = robot.zmp(q)
    c = robot.com(q)
    np.testing.assert_allclose(r.zmp[:2], c[:2], atol=1e-12)
    assert r.normal_force == pytest.approx(robot.total_mass * 9.81)
    assert r.support.mode == "double" and r.inside and r.margin > 0.03
    np.testing.assert_allclose(r.cop, r.zmp)


def test_single_support(talos):
    """Lift the right foot (hip and knee): support = the left sole only."""
    q = talos.configuration({"leg_right_3_joint": -0.9, "leg_right_4_joint": 1.4})
    assert talos.soles_on_ground(q) == {"left": True, "right": False}
    poly = talos.support_polygon(q)
    assert poly.mode == "single" and list(poly.soles) == ["left_sole"]
    assert poly.area == pytest.approx(talos.support_polygon(talos.reference, "left").area, rel=1e-6)
    r = talos.zmp(q)
    # the CoM is between the feet, so standing on one foot it is outside: an imaginary ZMP
    assert not r.inside and r.izmp and r.margin < 0 and r.unbalanced_moment > 0
    assert r.support.contains(r.cop)[0] if hasattr(r.support, "contains") else True
    with pytest.raises(InvalidInputError, match="right sole"):
        talos.support_polygon(q, "right")


def test_squat_keeps_feet_planted_and_zmp(talos):
    for d in (0.0, 0.3, 0.6):
        q = squat(talos, d)
        assert talos.soles_on_ground(q, tol=1e-3) == {"left": True, "right": True}
        assert talos.zmp(q).inside
    assert talos.com(squat(talos, 0.6))[2] < talos.com(talos.reference)[2] - 0.05
    t, Q, V, A = squat_motion(talos, 0.4, 2.0, 101)
    b = talos.zmp_many(Q, V, A)
    assert b.valid.all() and b.inside.all()
    # going down fast the body accelerates downwards: less than its weight on the floor
    fn = b.normal_force
    W = talos.total_mass * 9.81
    assert fn.min() < W - 5 < W + 5 < fn.max()
    # the finite-difference velocities match the rate of the posture (the base moves)
    k = 30
    dq = pin.difference(talos.model, Q[k - 1], Q[k + 1]) / (t[k + 1] - t[k - 1])
    np.testing.assert_allclose(V[k], dq, atol=1e-9)


def test_lean_moves_zmp_forward_then_out(talos):
    xs, inside = [], []
    for a in (0.0, 0.05, 0.1, 0.2):
        r = talos.zmp(lean(talos, a))
        xs.append(r.zmp[0])
        inside.append(r.inside)
    assert np.all(np.diff(xs) > 0.02)  # forward (+x) as the robot leans forward
    assert inside[:3] == [True, True, True] and inside[3] is False


def test_push_on_torso(talos):
    q = talos.reference
    p = talos.frame_placement(q, "torso_2_link").translation + [0, 0, 0.3]
    r0 = talos.zmp(q)
    r = talos.zmp(q, external=[push("torso_2_link", [60.0, 0, 0], p)])
    # the ground also takes the push: Δ(ZMP x) = F h / (m g) for a horizontal push at height h
    dx = 60.0 * p[2] / (talos.total_mass * 9.81)
    assert r.zmp[0] - r0.zmp[0] == pytest.approx(dx, rel=1e-9)
    np.testing.assert_allclose(r.ground_wrench.force, r0.ground_wrench.force - [60.0, 0, 0])
    # route 2 with the same push
    w2 = talos.ground_wrench_centroidal(q, external=[push("torso_2_link", [60.0, 0, 0], p)])
    np.testing.assert_allclose(explicit_zmp(w2), r.zmp, atol=1e-12)


def test_plant_and_state_by_name(talos):
    q = talos.configuration({"leg_left_4_joint": 1.0}, base_position=[0.1, 0.2, 1.0],
                            base_rpy=[0, 0, 0.3])
    assert q[talos._jq["leg_left_4_joint"]] == 1.0 and np.allclose(q[:3], [0.1, 0.2, 1.0])
    qp = plant(talos, q, "left")
    S = talos.frame_placement(qp, "left_sole_link")
    S0 = talos.frame_placement(talos.reference, "left_sole_link")
    assert S.isApprox(S0, 1e-12)
    v = talos.velocity({"leg_left_4_joint": 0.5}, base_linear=[1.0, 0, 0], q=q)
    R = pin.Quaternion(q[3:7]).matrix()
    np.testing.assert_allclose(R @ v[:3], [1.0, 0, 0], atol=1e-12)
    with pytest.raises(InvalidInputError, match="no joint 'knee'"):
        talos.configuration({"knee": 1.0})
    with pytest.raises(InvalidInputError, match="outside the joint's range"):
        talos.configuration({"leg_left_4_joint": 5.0})
    with pytest.raises(ScrewZmpError):
        talos.configuration({"leg_left_4_joint": float("nan")})
    with pytest.raises(ModelError):
        load_humanoid("asimo")


def test_acceleration_in_world_axes(talos):
    """A base that only falls freely (a = g, world): the ground has nothing to supply."""
    q = talos.configuration(base_rpy=[0.2, -0.1, 0.5], base_position=[0, 0, 1.5])
    v = talos.velocity(base_linear=[0.3, 0.1, -1.0], base_angular=[0, 0, 0], q=q)
    a = talos.acceleration(base_linear=[0, 0, -9.81], q=q, v=v)
    w = talos.ground_wrench(q, v, a)
    np.testing.assert_allclose(w.force, 0.0, atol=1e-9)
    np.testing.assert_allclose(w.moment, 0.0, atol=1e-8)


def test_postures_on_every_robot(robot):
    """Squat and lean keep both soles planted; one_foot lifts the right one (both robots)."""
    for q in (squat(robot, 0.4), lean(robot, 0.05)):
        assert robot.soles_on_ground(q, tol=2e-3) == {"left": True, "right": True}
    assert robot.com(squat(robot, 0.4))[2] < robot.com(robot.reference)[2] - 0.005
    x = [robot.zmp(lean(robot, a)).zmp[0] for a in (0.0, 0.05)]
    assert x[1] > x[0] + 0.01
    q = one_foot(robot, 0.5)
    assert robot.soles_on_ground(q) == {"left": True, "right": False}
    assert robot.support_polygon(q).mode == "single"


def test_joint_values_by_name():
    """``joint_values(q)`` reads back what ``configuration(joints)`` wrote, by joint name."""
    h = load_humanoid("talos")
    name = h.joint_names[3]
    q = h.configuration({name: 0.2})
    values = h.joint_values(q)
    assert set(values) == set(h.joint_names) and values[name] == pytest.approx(0.2)
