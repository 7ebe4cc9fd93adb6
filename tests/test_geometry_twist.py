"""Twists and the frame-invariant power Wᵀ T (seed 001, section III)."""

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings

from screwzmp.errors import FrameMismatchError
from screwzmp.geometry import Twist, Wrench
from tests.geometry_strategies import frames, vec3

S = settings(deadline=None, max_examples=60)


@S
@given(vec3(10), vec3(10), vec3(3), vec3(3), frames(), frames())
def test_power_is_frame_invariant(f, m, w, v, A, B):
    W, T = Wrench(f, m), Twist(w, v)
    p = W.power(T)
    assert W.expressed_in(A).power(T.expressed_in(A)) == pytest.approx(p, rel=1e-9, abs=1e-9)
    # mixed frames are reconciled, not mixed silently
    assert W.expressed_in(A).power(T.expressed_in(B)) == pytest.approx(p, rel=1e-9, abs=1e-9)
    # the same number from the 6-vectors in pinocchio's order
    assert W.to_pin().vector @ T.to_pin().vector == pytest.approx(p, rel=1e-12, abs=1e-12)


@S
@given(vec3(10), vec3(2), vec3(3), vec3(3))
def test_power_of_a_point_force_is_force_dot_point_velocity(f, p, w, v):
    W = Wrench(f, np.cross(p, f))  # force f applied at p
    T = Twist(w, v)
    assert W.power(T) == pytest.approx(f @ T.velocity_at(p), rel=1e-9, abs=1e-9)


def test_orders_and_frames():
    T = Twist([1, 2, 3], [4, 5, 6])
    assert T.plucker().tolist() == [1, 2, 3, 4, 5, 6]  # (ω; v)
    assert T.to_pin().vector.tolist() == [4, 5, 6, 1, 2, 3]  # [v; ω]
    assert Twist.from_pin(T.to_pin()).plucker().tolist() == T.plucker().tolist()
    F = pin.SE3(np.eye(3), np.array([0.0, 0, 1]))
    with pytest.raises(FrameMismatchError):
        _ = T + T.expressed_in(F)
