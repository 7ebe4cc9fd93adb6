"""The moving-hip synergy (screwzmp.synthesis.pelvis_synergy): the legs of both bipeds follow the
prescribed pelvis and swing foot exactly (checked with pinocchio's kinematics, an independent
route), the derivatives are exact, the hip keeps moving through the exchange, and the pattern
repeats after the legs swap."""

import numpy as np
import pinocchio as pin
import pytest

from screwzmp.errors import InfeasibleError, InvalidInputError
from screwzmp.models import R0, load_biped
from screwzmp.synthesis.pelvis_synergy import pelvis_synergy

MODELS = ("vukobratovic14", "vukobratovic20")
TOP = {14: ("stance_hip", "swing_ankle"), 20: ("stance_hip_frontal", "swing_ankle_frontal")}
# q_i(0) = q_j(T/2): the legs swap roles (same meaning of the angles after the mirror y → −y)
SWAP = {14: ((2, 7), (3, 6), (4, 5)), 20: ((2, 13), (3, 12), (4, 11), (5, 10), (6, 9), (7, 8))}


@pytest.fixture(scope="module", params=[(m, f) for m in MODELS for f in (0.0, 0.2)],
                ids=lambda p: f"{p[0]}-ds{p[1]}")
def case(request):
    name, dsf = request.param
    b = load_biped(name)
    return b, pelvis_synergy(b, 0.4, 0.75, dsf)


def test_the_legs_follow_the_pelvis_and_the_swing_foot(case):
    b, s = case
    top, swa = TOP[b.n]
    t = np.linspace(0.0, s.half_step, 41)
    q, _, _ = s.full(t, b.n)
    P, W = s.hip(t)[0], s.swing_ankle(t)[0]
    for k in range(len(t)):
        pl = b.link_placements(q[k])
        jp = b.joint_positions(q[k])
        assert np.allclose(pl["stance_sole"].rotation, np.eye(3), atol=1e-12)
        assert np.allclose(pl["stance_sole"].translation[2], 0, atol=1e-12)
        assert np.allclose(pl["swing_sole"].rotation, np.eye(3), atol=1e-12)  # flat swing foot
        assert np.allclose(jp[b.index(top)], P[k], atol=1e-12)
        assert np.allclose(jp[b.index(swa)], W[k], atol=1e-12)
        # pelvis level: the pelvis link's frame is the reference one
        assert np.allclose(b.data.oMi[b.joint_id(top)].rotation, R0, atol=1e-12)
    # both feet flat on the ground S apart at lift-off and at the end of the half-cycle
    for tk, dx in ((0.0, -0.4), (s.half_step, 0.4)):
        pl = b.link_placements(s.full([tk], b.n)[0][0])
        d = pl["swing_sole"].translation - pl["stance_sole"].translation
        assert abs(d[0] - dx) < 1e-12 and abs(d[2]) < 1e-12


def test_derivatives_are_exact(case):
    b, s = case
    h = 1e-6
    t = np.array([0.05, 0.2, 0.37, 0.5, 0.58, 0.7]) * s.half_step / 0.75
    t = t[np.abs(t - s.single_support) > 1e-3]  # the swing foot's acceleration jumps at landing
    q, v, a = s.evaluate(t)
    qp, vp, _ = s.evaluate(t + h)
    qm, vm, _ = s.evaluate(t - h)
    assert np.allclose((qp - qm) / (2 * h), v, atol=1e-7)
    assert np.allclose((vp - vm) / (2 * h), a, atol=1e-5 * max(1.0, np.abs(a).max()))


def test_the_hip_keeps_moving_through_the_exchange(case):
    """The stance hip's forward speed (pinocchio's joint velocity, world) at the exchange is at
    least half its mean over the half-cycle, and within 30 % of it by default."""
    b, s = case
    top = TOP[b.n][0]
    t = np.linspace(0.0, s.half_step, 151)
    q, v, _ = s.full(t, b.n)
    m, d = b.model, b.data
    j = b.joint_id(top)
    vx = []
    for k in range(len(t)):
        pin.forwardKinematics(m, d, b.to_pin(q[k]), b.to_pin(v[k]))
        vx.append(pin.getVelocity(m, d, j, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear[0])
    vx = np.array(vx)
    mean = np.trapezoid(vx, t) / s.half_step
    assert np.isclose(mean, 0.4 / s.half_step, rtol=1e-6)  # it travels one step per half-cycle
    assert vx[0] >= 0.5 * mean and vx[-1] >= 0.5 * mean
    assert abs(vx[0] / mean - 1) <= 0.3 + 1e-9
    assert np.isclose(vx[0] / mean, s.hip_speed_ratio())


def test_the_pattern_repeats_after_the_swap(case):
    b, s = case
    q, v, a = s.evaluate([0.0, s.half_step])
    for i, j in SWAP[b.n]:
        assert abs(q[0, i] - q[1, j]) < 1e-12 and abs(q[0, j] - q[1, i]) < 1e-12
        assert abs(v[0, i] - v[1, j]) < 1e-9 and abs(v[0, j] - v[1, i]) < 1e-9


def test_knees_flex_in_double_support_and_at_the_exchange(case):
    b, s = case
    k = b.index("stance_knee")
    t = np.linspace(0.0, s.half_step, 151)
    q, _, _ = s.evaluate(t)
    assert np.all(q[:, k] > np.deg2rad(3))
    assert q[0, k] > q[np.argmin(np.abs(t - 0.5 * s.single_support)), k]  # more bent than mid-stance


def test_20_link_sways_towards_the_stance_foot():
    b = load_biped("vukobratovic20")
    s = pelvis_synergy(b, 0.4, 0.75)
    assert 0.02 < s.sway < 0.1
    y = s.hip(np.array([0.0, 0.375, 0.75]))[0][:, 1]
    assert abs(y[0]) < 1e-12 and np.isclose(y[1], -s.sway) and abs(y[2]) < 1e-12
    q, _, _ = s.evaluate([0.375])
    assert q[0, 2] > 0 and np.isclose(q[0, 7], -q[0, 2])  # ankle tilts, hip undoes it


def test_refusals():
    b14 = load_biped("vukobratovic14")
    with pytest.raises(InvalidInputError, match="cannot sway"):
        pelvis_synergy(b14, sway=0.03)
    with pytest.raises(InvalidInputError, match="double_support_fraction"):
        pelvis_synergy(b14, double_support_fraction=0.6)
    with pytest.raises(InvalidInputError, match="hip_speed_variation"):
        pelvis_synergy(b14, hip_speed_variation=1.5)
    with pytest.raises(InfeasibleError, match="stretch|reach"):
        pelvis_synergy(b14, 0.8, 0.75, knee_exchange=np.deg2rad(5))
