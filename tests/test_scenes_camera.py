"""The camera commands (meshcat 0.3.2: set_property on /Cameras/default/rotated/<object>)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp import scenes
from screwzmp.errors import InvalidInputError

pt = st.lists(st.floats(-5, 5, allow_nan=False), min_size=3, max_size=3)


@settings(deadline=None, max_examples=30)
@given(eye=pt, target=pt)
def test_look_at_round_trip(eye, target):
    if np.linalg.norm(np.subtract(eye, target)) < 1e-3:
        return
    cmds = scenes.camera_look_at(eye, target)
    assert {c.lower()["path"] for c in cmds} == {scenes.CAMERA_PATH}
    e, t = scenes.camera_eye_from_commands(cmds)
    np.testing.assert_allclose(e, eye, atol=1e-12)
    np.testing.assert_allclose(t, target, atol=1e-12)


def test_camera_coordinates_are_y_up():
    # meshcat's default camera: position (3, 1, 0) in its (three.js y-up) frame = world (3, 0, 1)
    cmds = scenes.camera_look_at([3, 0, 1], [0, 0, 0])
    assert cmds[0].lower()["value"] == [3.0, 1.0, 0.0]


@settings(deadline=None, max_examples=20)
@given(pts=st.lists(pt, min_size=1, max_size=8))
def test_frame_keeps_the_points_in_view(pts):
    p = np.array(pts)
    eye, target = scenes.camera_eye_from_commands(scenes.camera_frame(p))
    d = (target - eye) / np.linalg.norm(target - eye)
    half = math.radians(75 / 2)
    for q in p:
        v = q - eye
        assert v @ d > 0
        assert math.acos(np.clip(v @ d / np.linalg.norm(v), -1, 1)) <= half + 1e-9


def test_bad_camera():
    with pytest.raises(InvalidInputError):
        scenes.camera_look_at([1, 1, 1], [1, 1, 1])
    with pytest.raises(InvalidInputError):
        scenes.camera_frame(np.zeros((0, 3)))
    with pytest.raises(InvalidInputError):
        scenes.viewer_style(background="pink")
    props = {(c.lower()["path"], c.lower()["property"]): c.lower()["value"]
             for c in scenes.viewer_style(grid=False, axes=False)}
    assert props[("/Grid", "visible")] is False and props[("/Axes", "visible")] is False
