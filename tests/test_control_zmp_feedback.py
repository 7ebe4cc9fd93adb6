"""Global ZMP feedback (seed 000, eqs. 27.40-27.45): the two-body model of Fig. 27.20 against
pinocchio, the sign of the correction on the 20-link biped, and the actuator input."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.control.actuators import M1, M2
from screwzmp.control.zmp_feedback import (
    two_body_model,
    zmp_correction_torque,
    zmp_input,
    zmp_moment,
)
from screwzmp.errors import DegenerateGeometryError

coord = st.floats(-0.5, 0.5, allow_nan=False)


@settings(deadline=None, max_examples=40)
@given(coord, coord, st.floats(0.05, 1.0), coord, coord, st.floats(0.1, 1.0),
       st.floats(1.0, 80.0), st.floats(-200, 200))
def test_eq_27_40_gives_the_ground_moment_change_computed_by_pinocchio(ox, kx, L, cx, cy, cz, m, M):
    """Build the two-body system in pinocchio: joint k (axis y) at height L above the ground,
    the upper body beyond it. With q̇ = 0 and no gravity, the torque ΔP of eq. 27.40 must change
    the moment the ground supplies about O by exactly M_ZMP (the lower body does not move)."""
    O = np.array([ox, 0.0, 0.0])
    pk = np.array([kx, 0.0, L])
    com_local = np.array([cx, cy, cz])
    I_c = np.diag([0.3, 0.2, 0.1]) * m / 30
    model = pin.Model()
    jid = model.addJoint(0, pin.JointModelRY(), pin.SE3(np.eye(3), pk), "k")
    model.appendBodyToJoint(jid, pin.Inertia(m, com_local, I_c), pin.SE3.Identity())
    model.gravity = pin.Motion.Zero()
    data = model.createData()
    tb = two_body_model([0, 1, 0], pk, m, pk + com_local, I_c, O)
    dP = float(zmp_correction_torque(M, tb))
    q, v = np.zeros(1), np.zeros(1)
    a = pin.aba(model, data, q, v, np.array([dP]))
    assert a[0] == pytest.approx(dP / tb.J, rel=1e-9, abs=1e-12)
    pin.rnea(model, data, q, v, a)
    # the wrench the joint transmits to the upper body, world frame, moment about O
    f = pin.SE3(np.eye(3), pk).act(data.f[jid])
    moment_O = f.angular + np.cross(-O, f.linear)
    assert moment_O[1] == pytest.approx(M, rel=1e-8, abs=1e-8)
    assert tb.kappa == pytest.approx(m * ((pk - O)[[0, 2]] @ com_local[[0, 2]]))


def test_the_seed_denominator_with_angles():
    # planar: O at the origin, k at L above it tilted by α, C at ℓ from k tilted by φ
    L, ell, alpha, phi, m, Jc = 0.9, 0.35, 0.1, -0.3, 30.0, 1.2
    pk = L * np.array([np.sin(alpha), 0, np.cos(alpha)])
    c = pk + ell * np.array([np.sin(phi), 0, np.cos(phi)])
    tb = two_body_model([0, 1, 0], pk, m, c, np.diag([Jc, Jc, Jc]), np.zeros(3))
    J = Jc + m * ell**2
    seed = 1 + m * ell * L * np.cos(phi) * np.cos(alpha) / J + m * ell * L * np.sin(phi) * np.sin(alpha) / J
    assert 1 / tb.gain == pytest.approx(seed)
    assert tb.cos_phi_alpha == pytest.approx(np.cos(phi - alpha))


def test_correction_moves_the_biped_zmp_back():
    """On the 20-link biped: accelerate the stance ankle alone by ΔP_ZMP/J* (all else frozen).
    The ZMP must move by -Δx, i.e. back to the nominal point, to first order."""
    from screwzmp.control.nominal import nominal_half_step
    from screwzmp.models import load_biped

    b = load_biped("vukobratovic20")
    q, v, a = nominal_half_step()(np.array([0.3]))
    q, v, a = q[0], v[0] * 0, a[0] * 0  # a static posture: the two-body model is then exact
    w0 = b.ground_wrench(q, v, a)
    zmp0 = np.array([-w0.moment[1] / w0.force[2], w0.moment[0] / w0.force[2]])
    k = b.index("q4")
    axis = b.joint_axes(q)[k]
    pk = b.joint_positions(q)[k]
    m, d = b.model, b.data
    pin.forwardKinematics(m, d, b.to_pin(q))
    pin.crba(m, d, b.to_pin(q))
    jid = m.getJointId("q4")
    Y = d.oMi[jid].act(d.Ycrb[jid])
    tb = two_body_model(axis, pk, Y.mass, Y.lever, Y.inertia, np.r_[zmp0, 0.0])
    dx = np.array([0.01, 0.004])  # the ZMP "is" 1 cm ahead and 4 mm left of where it should be
    Mz = zmp_moment(axis, w0.force[2], dx)
    dP = float(zmp_correction_torque(Mz, tb))
    a1 = np.zeros(b.n)
    a1[k] = dP / tb.J
    w1 = b.ground_wrench(q, v, a1)
    zmp1 = np.array([-w1.moment[1] / w1.force[2], w1.moment[0] / w1.force[2]])
    # the ankle (axis -y) acts on x only; the vertical force changes a little too (second order)
    assert (zmp1 - zmp0)[0] == pytest.approx(-dx[0], rel=0.05)


def test_zmp_moment_sign_and_broadcast():
    a = np.array([0.0, -1.0, 0.0])
    assert zmp_moment(a, 700.0, [0.01, 0.0]) == pytest.approx(-7.0)
    out = zmp_moment([1.0, 0, 0], np.array([700.0, 600.0]), np.array([[0.0, 0.01], [0.0, -0.01]]))
    np.testing.assert_allclose(out, [-7.0, 6.0])


@pytest.mark.parametrize("act", [M1, M2])
def test_zmp_input_realises_eqs_27_42_to_27_45(act):
    dt, dqd, dqdd, di, dP, dPz, du, J = 1e-3, 0.1, 0.5, 0.2, 3.0, 12.0, 0.7, 60.0
    assert zmp_input(act, dt, dqd, dqdd, di, dP, dPz, du, J, 0.0) == 0.0
    full = zmp_input(act, dt, dqd, dqdd, di, dP, dPz, du, J, 1.0)
    total = du + full
    # with k = 1 the total input makes the current rate reach i* of eq. 27.42 in one sample
    i_star = (dqdd + dPz / J - act.a22 * dqd - act.f2 * (dP + dPz)) / act.a23
    di_dt = act.a32 * dqd + act.a33 * di + act.b3 * total
    assert di_dt == pytest.approx((i_star - di) / dt, rel=1e-12)
    half = zmp_input(act, dt, dqd, dqdd, di, dP, dPz, du, J, 0.5)
    assert half == pytest.approx(0.5 * full)


def test_degenerate_axis():
    with pytest.raises(DegenerateGeometryError):
        two_body_model([0, 0, 0], np.zeros(3), 1.0, np.ones(3), np.eye(3), np.zeros(3))


@pytest.mark.parametrize("joint", ["q4", "q6"])
def test_two_body_of_a_biped_is_the_subtree_the_joint_carries(joint):
    """two_body_of (the seed figure's numbers) equals the model built by hand from pinocchio's
    composite inertia of the joint's subtree, at a posture of the nominal half-step."""
    from screwzmp.control.nominal import nominal_half_step
    from screwzmp.control.zmp_feedback import two_body_of
    from screwzmp.models import load_biped

    b = load_biped("vukobratovic20")
    q = nominal_half_step()(np.array([0.3]))[0][0]
    o = np.array([0.02, -0.01, 0.0])
    k = b.index(joint)
    m, d = b.model, b.data
    pin.forwardKinematics(m, d, b.to_pin(q))
    pin.crba(m, d, b.to_pin(q))
    jid = m.getJointId(joint)
    Y = d.oMi[jid].act(d.Ycrb[jid])
    want = two_body_model(b.joint_axes(q)[k], b.joint_positions(q)[k], Y.mass, Y.lever, Y.inertia, o)
    got = two_body_of(b, q, joint, o)
    for f in ("m", "J", "ell", "L", "kappa", "gain"):
        assert getattr(got, f) == pytest.approx(getattr(want, f), rel=1e-9, abs=1e-12), f
    assert got.m < b.total_mass
