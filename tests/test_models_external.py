"""External wrenches: pushes, frame-tagged wrenches, their sum."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from screwzmp.errors import InvalidInputError
from screwzmp.geometry import Wrench
from screwzmp.models import ExternalWrench, load_biped, push, total_external


def test_push_is_a_force_through_its_point():
    e = push("link10", [10.0, 0.0, 0.0], [0.0, 0.2, 1.4])
    assert np.allclose(e.wrench.force, [10, 0, 0])
    assert np.allclose(e.wrench.moment_about([0.0, 0.2, 1.4]), 0.0)
    with pytest.raises(InvalidInputError):
        push("link10", [np.nan, 0, 0], [0, 0, 1])
    with pytest.raises(InvalidInputError):
        ExternalWrench("link10", ([1, 0, 0], [0, 0, 0]))
    with pytest.raises(InvalidInputError):
        ExternalWrench(True, Wrench([1, 0, 0]))


def test_the_zmp_does_not_depend_on_the_frame_of_the_push():
    b = load_biped("vukobratovic14")
    q = np.random.default_rng(2).uniform(-0.4, 0.4, b.n)
    world = push("link10", [40.0, -20.0, 10.0], [0.05, 0.1, 1.3])
    frame = b.link_placements(q)["link10"]
    local = ExternalWrench("link10", world.wrench.expressed_in(frame))
    assert local.wrench.frame is not None
    r1, r2 = b.zmp(q, external=[world]), b.zmp(q, external=[local])
    assert np.allclose(r1.zmp, r2.zmp, atol=1e-12)
    assert np.allclose(b.inverse_dynamics(q, external=[world]), b.inverse_dynamics(q, external=[local]), atol=1e-9)
    other = pin.SE3(pin.utils.rotate("z", 0.7), np.array([1.0, -2.0, 0.5]))
    r3 = b.zmp(q, external=[ExternalWrench("link10", world.wrench.expressed_in(other))])
    assert np.allclose(r1.zmp, r3.zmp, atol=1e-12)


def test_total_external():
    f, m = total_external([push(3, [1, 2, 3], [0, 0, 1]), push(4, [-1, 0, 0], [0, 1, 0])])
    assert np.allclose(f, [0, 2, 3])
    assert np.allclose(m, np.cross([0, 0, 1], [1, 2, 3]) + np.cross([0, 1, 0], [-1, 0, 0]))
    assert np.allclose(total_external(None)[0], 0)
    with pytest.raises(InvalidInputError):
        total_external([Wrench([1, 0, 0])])


def test_reharob_style_wires_carry_weight_and_move_the_zmp():
    """Seed 000, 27.5.4: wires pulling up on the trunk reduce the ground reaction; pulling along
    the CoM's vertical keeps the ZMP, pulling off it moves the ZMP as statics predicts."""
    from screwzmp.models import wire

    b = load_biped("vukobratovic14")
    q = b.neutral()
    c = b.com(q)
    W = b.total_mass * 9.81
    r0 = b.zmp(q)
    up = wire("link10", [c[0], c[1], 1.4], [c[0], c[1], 3.0], 0.3 * W)
    r = b.zmp(q, external=[up])
    assert r.normal_force == pytest.approx(0.7 * W)
    assert np.allclose(r.zmp, r0.zmp, atol=1e-12)
    side = wire("link10", [0.1, c[1], 1.4], [0.1, c[1], 3.0], 0.3 * W)  # 0.1 m ahead of the CoM
    r = b.zmp(q, external=[side])
    assert r.zmp[0] == pytest.approx((W * c[0] - 0.3 * W * 0.1) / (0.7 * W))
    with pytest.raises(InvalidInputError, match="only pull"):
        wire("link10", [0, 0, 1], [0, 0, 2], -5.0)
    with pytest.raises(InvalidInputError, match="anchor"):
        wire("link10", [0, 0, 1], [0, 0, 1], 5.0)


def test_a_wire_tension_must_be_a_number():
    from screwzmp.models import wire

    with pytest.raises(InvalidInputError, match="tension"):
        wire(3, [0, 0, 1], [0, 0, 2], "tight")
    with pytest.raises(InvalidInputError, match="only pull"):
        wire(3, [0, 0, 1], [0, 0, 2], -1.0)
