"""Frames: pinocchio SE3 poses as frame tags, their validation and the point/vector maps."""

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings

from screwzmp.errors import FrameMismatchError, InvalidInputError
from screwzmp.geometry import Wrench, as_frame, frame_from, same_frame
from screwzmp.geometry.frames import (
    point_from_world,
    point_to_world,
    require_same_frame,
    vector_from_world,
    vector_to_world,
)
from tests.geometry_strategies import frames, vec3

S = settings(deadline=None, max_examples=40)


@S
@given(frames(), vec3(3.0), vec3(3.0))
def test_maps_are_R_p_plus_t_and_batch_like_single(F, p, v):
    R, t = F.rotation, F.translation
    assert np.allclose(point_to_world(F, p), R @ p + t) and np.allclose(point_to_world(F, p), F.act(p))
    assert np.allclose(vector_to_world(F, v), R @ v)
    assert np.allclose(point_from_world(F, point_to_world(F, p)), p)
    assert np.allclose(vector_from_world(F, vector_to_world(F, v)), v)
    P = np.stack([p, v, p + v])  # (N, 3) in, (N, 3) out, row by row the same
    assert np.allclose(point_to_world(F, P), [R @ x + t for x in P])
    assert np.allclose(vector_from_world(F, P), [R.T @ x for x in P])
    # a 4x4 matrix is the same frame as the SE3 it came from
    assert same_frame(as_frame(F.homogeneous), F)


def test_world_identity_and_comparison():
    assert same_frame(None, None) and same_frame(pin.SE3.Identity(), None)
    assert not same_frame(frame_from(translation=[0, 0, 1e-6]), None)
    with pytest.raises(FrameMismatchError, match="world frame.*origin"):
        require_same_frame(None, frame_from(translation=[1, 2, 3]), "two wrenches")
    F = frame_from(pin.utils.rotate("z", 0.3), [1, 0, 0])
    with pytest.raises(FrameMismatchError, match="convert one first"):
        Wrench([0, 0, 1]) + Wrench([0, 0, 1], frame=F)


@pytest.mark.parametrize(
    "bad, message",
    [
        (np.diag([1.0, 1.0, -1.0, 1.0]), "determinant \\+1"),  # a reflection is no pose
        (np.diag([2.0, 1.0, 1.0, 1.0]), "orthonormal"),
        (np.full((4, 4), np.nan), "finite"),
        (np.eye(3), "4x4"),
        ("world", "SE3 pose or a 4x4 matrix"),
    ],
)
def test_bad_frames_are_refused(bad, message):
    with pytest.raises(InvalidInputError, match=message):
        as_frame(bad)
    with pytest.raises(InvalidInputError):
        Wrench([0, 0, 1], frame=bad)
