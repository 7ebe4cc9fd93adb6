"""load_biped: the pinocchio models in the seed's numbering, their geometry, signs and dynamics."""

from __future__ import annotations

import threading

import numpy as np
import pinocchio as pin
import pytest

from screwzmp.errors import InvalidInputError, ModelError
from screwzmp.geometry import Wrench
from screwzmp.models import BIPED_NAMES, R0, ExternalWrench, load_biped, push

RNG = np.random.default_rng(20260)


def random_state(b, scale=0.6):
    return RNG.uniform(-scale, scale, b.n), RNG.normal(0, 1.5, b.n), RNG.normal(0, 3.0, b.n)


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_contract_attributes(name):
    b = load_biped(name)
    assert load_biped(name) is b
    assert b.joint_names == tuple(f"q{k}" for k in range(1, b.n + 1))
    assert b.total_mass == pytest.approx(70.53, abs=1e-9)
    assert b.powered.tolist() == [False, False] + [True] * (b.n - 2)
    assert b.sole["length"] == 0.24 and b.sole["width"] == 0.10
    assert b.urdf_path.name == f"{name}.urdf" and b.urdf_path.is_file()
    assert b.model.nq == b.n


def test_unknown_model():
    with pytest.raises(ModelError, match="no biped model called 'hrp4'"):
        load_biped("hrp4")


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_joint_positions_and_axes_as_the_table_reads(name):
    b = load_biped(name)
    joints, coms = b.table.reference_geometry()  # numpy from the table alone
    q0 = b.neutral()
    assert np.allclose(b.joint_positions(q0), joints, atol=1e-12)
    axes = np.array([R0 @ lk.axis for lk in b.table.links])
    assert np.allclose(b.joint_axes(q0), axes, atol=1e-12)
    masses = np.array([lk.mass for lk in b.table.links])
    assert np.allclose(b.com(q0), masses @ coms / masses.sum(), atol=1e-12)
    assert [j["position_reference"] for j in b.joints] == joints.tolist()


def test_roles_of_the_14_link_model():
    b = load_biped("vukobratovic14")
    assert b.roles == {
        "edge_frontal": 1, "edge_sagittal": 2, "stance_ankle": 3, "stance_knee": 4,
        "stance_hip": 5, "swing_hip": 6, "swing_knee": 7, "swing_ankle": 8,
        "trunk_sagittal": 9, "trunk_frontal": 10, "right_shoulder": 11, "right_elbow": 12,
        "left_shoulder": 13, "left_elbow": 14,
    }
    assert b.index("q9") == b.index(9) == b.index("trunk_sagittal") == 8
    with pytest.raises(ModelError):
        b.index("q15")
    with pytest.raises(ModelError):
        b.index("tail")


def test_roles_of_the_20_link_model():
    b = load_biped("vukobratovic20")
    assert b.roles["trunk_sagittal"] == 15 and b.roles["trunk_frontal"] == 16
    assert b.roles["stance_ankle_sagittal"] == 4 and b.roles["stance_hip_sagittal"] == 6
    assert b.roles["edge_frontal"] == 1 and b.roles["edge_sagittal"] == 2
    # pinocchio orders joints depth first (1-8, 15-20, 9-14): the converters undo it
    assert [b.model.names[i] for i in range(1, b.model.njoints)][8] == "q15"
    x = np.arange(b.n, dtype=float)
    assert np.array_equal(b.from_pin(b.to_pin(x)), x)
    assert b.to_pin(x)[8] == 14.0  # pinocchio's 9th coordinate is seed q15


def _tip_delta(b, joint, point):
    q = b.neutral()
    before = point(b, q)
    q[b.index(joint)] = 0.1
    return point(b, q) - before


def test_signs_of_the_angles():
    b = load_biped("vukobratovic14")
    def com(b, q):
        return b.com(q)

    def hip(b, q):
        return b.joint_positions(q)[4]

    def toe(b, q):
        return b.link_placements(q)["swing_sole"].translation

    def ankle(b, q):
        return b.joint_positions(q)[7]

    def head(b, q):
        return b.joint_positions(q)[10]

    def head20(b, q):
        return b.joint_positions(q)[16]

    assert _tip_delta(b, "q1", com)[1] < -0.01      # tips to the right
    assert _tip_delta(b, "q2", com)[0] < -0.01      # tips backwards
    assert _tip_delta(b, "q4", hip)[0] < -0.01      # knee flexion: hip goes back
    assert _tip_delta(b, "q8", toe)[2] < 0          # swing ankle: sole centre (ahead of it) goes down
    assert _tip_delta(b, "q6", ankle)[0] < -0.01    # swing hip extension: foot goes back
    assert _tip_delta(b, "q9", head)[0] < -0.01     # trunk leans back
    b20 = load_biped("vukobratovic20")
    assert _tip_delta(b20, "q15", head20)[0] < -0.01


def test_mass_matrix_is_in_seed_order():
    """H[q15, q15] of the 20-link model is the inertia of trunk + arms about the trunk axis."""
    b = load_biped("vukobratovic20")
    H = b.mass_matrix(b.neutral())
    joints, coms = b.table.reference_geometry()
    axis, p = R0 @ b.table.link(15).axis, joints[14]
    expected = 0.0
    for lk in b.table.links[15:]:  # links 16-20 ride on joint 15
        d = coms[lk.id - 1] - p
        I = R0 @ np.diag(lk.J) @ R0.T
        expected += axis @ I @ axis + lk.mass * (d @ d - (d @ axis) ** 2)
    assert H[14, 14] == pytest.approx(expected, rel=1e-12)
    assert np.allclose(H, H.T)
    assert np.all(np.linalg.eigvalsh(H) > 0)


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_inverse_dynamics_is_H_qdd_plus_h(name):
    b = load_biped(name)
    for _ in range(5):
        q, v, a = random_state(b)
        P = b.inverse_dynamics(q, v, a)
        assert np.allclose(P, b.mass_matrix(q) @ a + b.bias(q, v), rtol=1e-10, atol=1e-9)
    Q = RNG.uniform(-0.5, 0.5, (4, b.n))
    V, A = RNG.normal(size=(4, b.n)), RNG.normal(size=(4, b.n))
    batch = b.inverse_dynamics(Q, V, A)
    assert batch.shape == (4, b.n)
    assert np.allclose(batch[2], b.inverse_dynamics(Q[2], V[2], A[2]))


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_unpowered_torques_are_what_the_ground_must_give(name):
    """P1, P2 = moments of the ground wrench about the foot-edge axes (joint 1, joint 2 lines)."""
    b = load_biped(name)
    for _ in range(5):
        q, v, a = random_state(b)
        P = b.inverse_dynamics(q, v, a)
        w = b.ground_wrench(q, v, a)
        axes, pos = b.joint_axes(q), b.joint_positions(q)
        for k in (0, 1):
            assert P[k] == pytest.approx(w.moment_about(pos[k]) @ axes[k], rel=1e-10, abs=1e-9)


def test_ground_wrench_batch_equals_single():
    b = load_biped("vukobratovic20")
    Q = RNG.uniform(-0.5, 0.5, (6, b.n))
    V, A = RNG.normal(size=(6, b.n)), RNG.normal(size=(6, b.n))
    F, M = b.ground_wrench_many(Q, V, A)
    for k in range(6):
        w = b.ground_wrench(Q[k], V[k], A[k])
        assert np.allclose(F[k], w.force, rtol=1e-12, atol=1e-9)
        assert np.allclose(M[k], w.moment, rtol=1e-12, atol=1e-9)


def test_standing_still_the_ground_carries_the_weight():
    b = load_biped("vukobratovic14")
    w = b.ground_wrench(b.neutral())
    assert np.allclose(w.force, [0, 0, 70.53 * 9.81], atol=1e-9)
    # moment about the CoM's vertical is zero: the reaction passes through the CoM
    assert np.allclose(w.moment_about(b.com(b.neutral()))[:2], 0, atol=1e-9)


def test_external_wrench_enters_the_torques_as_jacobian_transpose():
    b = load_biped("vukobratovic14")
    q, v, a = random_state(b)
    ext = [push("link10", [30.0, -10.0, 5.0], [0.05, 0.1, 1.4]), ExternalWrench(12, Wrench([0, 0, -20.0], [1.0, 0, 0]))]
    P0 = b.inverse_dynamics(q, v, a)
    P1 = b.inverse_dynamics(q, v, a, external=ext)
    m, d = b.model, b.model.createData()
    qp = b.to_pin(q)
    pin.computeJointJacobians(m, d, qp)
    expected = P0.copy()
    for e in ext:
        jid = b._link_joint_id(e.link)
        J = pin.getJointJacobian(m, d, jid, pin.ReferenceFrame.WORLD)  # spatial, world, at O
        w = e.wrench
        expected -= b.from_pin(J.T @ np.concatenate([w.force, w.moment]))
    assert np.allclose(P1, expected, rtol=1e-10, atol=1e-9)
    # and the ground need not supply the external wrench
    g0, g1 = b.ground_wrench(q, v, a), b.ground_wrench(q, v, a, external=ext)
    tot_f = sum(e.wrench.force for e in ext)
    assert np.allclose(g0.force - g1.force, tot_f, atol=1e-9)


@pytest.mark.parametrize(
    "bad, message",
    [
        (np.zeros(13), "must have 14 numbers"),
        (np.r_[np.zeros(13), np.nan], "finite numbers only; q14"),
        ("abc", "must be a list of 14 numbers"),
        (np.zeros((2, 3, 14)), "must have 14 numbers"),
    ],
)
def test_bad_states_are_refused_with_a_message(bad, message):
    b = load_biped("vukobratovic14")
    with pytest.raises(InvalidInputError, match=message):
        b.inverse_dynamics(bad)
    with pytest.raises(InvalidInputError):
        b.ground_wrench(np.zeros(14), bad if np.ndim(bad) == 1 else np.zeros(3))


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_finite_but_absurd_states_say_that_they_overflow():
    """v = 1e200 rad/s is finite, so it passes the input checks, but v² overflows inside RNEA:
    the answer must say so (it said "force must contain finite numbers only")."""
    b = load_biped("vukobratovic14")
    q, v = b.neutral(), np.full(14, 1e200)
    for call in (lambda: b.inverse_dynamics(q, v), lambda: b.ground_wrench(q, v), lambda: b.zmp(q, v)):
        with pytest.raises(InvalidInputError, match="overflows"):
            call()
    V = np.zeros((3, 14))
    V[2] = 1e200
    with pytest.raises(InvalidInputError, match="sample 2: .*overflows"):
        b.ground_wrench_many(np.zeros((3, 14)), V)
    with pytest.raises(InvalidInputError, match="sample 2: .*overflows"):
        b.inverse_dynamics(np.zeros((3, 14)), V)


def test_bad_external_link():
    b = load_biped("vukobratovic14")
    with pytest.raises(ModelError, match="no link 'tail'"):
        b.inverse_dynamics(b.neutral(), external=[push("tail", [1, 0, 0], [0, 0, 1])])
    with pytest.raises(ModelError):
        b.ground_wrench_many(np.zeros((2, 14)), external=[push(99, [1, 0, 0], [0, 0, 1])])


def test_link_placements_and_soles():
    b = load_biped("vukobratovic20")
    X = b.link_placements(b.neutral())
    assert {"ground", "stance_sole", "swing_sole", "link1", "link20"} <= set(X)
    assert np.allclose(X["stance_sole"].translation, [0.06, 0, 0], atol=1e-12)
    assert np.allclose(X["swing_sole"].translation, [0.06, 0.27, 0], atol=1e-12)
    assert np.allclose(X["stance_sole"].rotation, np.eye(3), atol=1e-12)
    assert np.allclose(X["link5"].rotation, R0, atol=1e-12)


def test_trimesh_scene_in_a_posture():
    b = load_biped("vukobratovic14")
    q = b.neutral()
    q[b.index("stance_knee")] = 0.6
    lo, hi = b.trimesh_scene(q).bounds
    assert hi[2] < b.trimesh_scene().bounds[1][2] - 0.02  # bending the knee lowers the head


def test_thread_local_data():
    b = load_biped("vukobratovic20")
    states = [random_state(b) for _ in range(4)]
    expected = [b.inverse_dynamics(*s) for s in states]
    results = [None] * 4

    def work(k):
        for _ in range(200):
            results[k] = b.inverse_dynamics(*states[k])

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r, e in zip(results, expected):
        assert np.array_equal(r, e)


def test_public_pinocchio_joint_ids():
    b = load_biped("vukobratovic20")
    assert b.joint_id("q15") == b.model.getJointId("q15") == b.joint_id("trunk_sagittal") == b.joint_ids[14]
    assert [b.model.names[int(j)] for j in b.joint_ids] == list(b.joint_names)


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_every_link_frame_points_down_in_the_reference_posture(name):
    """The table reading: at q = 0 every link frame is the world turned by pi about x (z down)."""
    b = load_biped(name)
    X = b.link_placements(b.neutral())
    for k in range(1, b.n + 1):
        assert np.allclose(X[f"link{k}"].rotation, R0, atol=1e-12), k
    # and r~_{i,i} points from the mass centre to the own joint, in that frame
    joints, coms = b.table.reference_geometry()
    for lk in b.table.links:
        assert np.allclose(coms[lk.id - 1] + R0 @ lk.r_own, joints[lk.id - 1], atol=1e-15)


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_forward_dynamics_works_with_the_massless_links(name):
    """The seed's zero-mass links need no fake mass: ABA gives H^-1 (P - h) (no leaf is massless)."""
    b = load_biped(name)
    q, v, a = random_state(b)
    P = b.inverse_dynamics(q, v, a)
    qdd = b.from_pin(pin.aba(b.model, b.data, b.to_pin(q), b.to_pin(v), b.to_pin(P)))
    assert np.allclose(qdd, a, rtol=1e-7, atol=1e-7)
    assert np.all(np.isfinite(qdd))
