"""The ZMP construction glyph (seed 001 Fig. 6) draws construct_zmp's points, step by step."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp import scenes
from screwzmp.errors import InvalidInputError
from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import construct_zmp, explicit_zmp
from tests.helpers.scenes import transforms, visibility


@pytest.fixture(scope="module")
def result():
    f = np.array([12.0, 5.0, 30.0])
    w = Wrench(f, 0.5 * f + np.cross([0.1, 0.05, 0.4], f))
    ground = Plane([0.0, 0.0, 0.02], [np.sin(0.2), 0.05, np.cos(0.2)])
    return construct_zmp(w, ground)


def test_points_of_the_construction(result):
    s = scenes.Scale(newton=0.008, newton_metre=0.015, width=0.007)
    T = transforms(scenes.zmp_construction("c", result, s))
    np.testing.assert_allclose(T["/meshcat/c/P/sphere"][:3, 3], result.P, atol=1e-12)
    # l: an arrow from P to the ZMP
    shaft, head = T["/meshcat/c/l/shaft"], T["/meshcat/c/l/head"]
    tail = shaft[:3, 3] - 0.5 * shaft[:3, 1]
    tip = head[:3, 3] + 0.5 * head[:3, 1]
    np.testing.assert_allclose(tail, result.P, atol=1e-12)
    np.testing.assert_allclose(tip, result.zmp, atol=1e-12)
    # the explicit formula (seed 001 eq. 15) puts the ZMP at the same place
    np.testing.assert_allclose(result.zmp, explicit_zmp(result.wrench, result.ground), atol=1e-12)
    # the ZMP marker rests on the ground above the ZMP
    c = T["/meshcat/c/zmp/sphere"][:3, 3]
    off = c - result.zmp
    assert np.linalg.norm(np.cross(off, result.ground.normal)) < 1e-12 and off @ result.ground.normal > 0
    # W'_n's axis is the ground normal through P
    A = T["/meshcat/c/W_n/axis"]
    y = A[:3, 1] / np.linalg.norm(A[:3, 1])  # (scaled by the drawn length)
    assert abs(abs(y @ result.ground.normal) - 1) < 1e-12
    v = A[:3, 3] - result.P
    assert np.linalg.norm(v - (v @ result.ground.normal) * result.ground.normal) < 1e-12
    # the ground glyph is the construction's ground
    np.testing.assert_allclose(T["/meshcat/c/ground/slab"][:3, 2], result.ground.normal, atol=1e-12)


def test_steps_show_progressively(result):
    for step in range(5):
        vis = visibility(scenes.zmp_construction("c", result, step=step))
        for part, first in scenes.CONSTRUCTION_PARTS.items():
            assert vis[f"/meshcat/c/{part}"] == (step >= first), (step, part)
    with pytest.raises(InvalidInputError):
        scenes.zmp_construction("c", result, step=5)
    with pytest.raises(InvalidInputError):
        scenes.zmp_construction("c", object())


def test_labels(result):
    cmds = scenes.zmp_construction("c", result)
    texts = {c.lower()["path"]: c.lower()["value"] for c in cmds if c.lower().get("property") == "label"}
    assert texts["/meshcat/c/labels/P"] == "P" and texts["/meshcat/c/labels/zmp"] == "ZMP"
    assert texts["/meshcat/c/labels/l"] == "l"
    cmds = scenes.zmp_construction("c", result, labels=False)
    assert not any(c.lower().get("property") == "label" for c in cmds)
