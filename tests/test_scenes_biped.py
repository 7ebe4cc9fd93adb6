"""The biped glyph: URDF visuals placed by pinocchio agree with yourdfpy's own kinematics."""

from __future__ import annotations

import numpy as np
import pytest
import umsgpack

from screwzmp import scenes
from screwzmp.errors import InvalidInputError
from screwzmp.models import BIPED_NAMES, load_biped
from tests.helpers.scenes import transforms


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_visuals_world_placement_matches_yourdfpy(name):
    b = load_biped(name)
    rng = np.random.default_rng(3)
    q = rng.uniform(-0.4, 0.4, b.n)
    T = transforms(scenes.biped("robot", b, q))
    u = b.urdf()
    u.update_cfg({jn: float(x) for jn, x in zip(b.joint_names, q)})
    visuals = scenes.urdf_visuals(b)
    assert len(visuals) >= b.n // 2
    for link, i, kind, params, origin, color, alpha in visuals:
        ours = T[f"/meshcat/robot/{link}"] @ T[f"/meshcat/robot/{link}/v{i}"]
        theirs = u.get_transform(link) @ origin
        if kind == "cylinder":  # meshcat cylinders are along y, URDF's along z: y -> z
            ours = ours @ np.array([[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1.0]])
        np.testing.assert_allclose(ours, theirs, atol=1e-9, err_msg=f"{link} visual {i}")


def test_posture_is_only_transforms_and_stands_on_the_ground():
    b = load_biped("vukobratovic14")
    cmds = scenes.biped_posture("robot", b, b.neutral())
    assert {c.lower()["type"] for c in cmds} == {"set_transform"}
    T = transforms(cmds)
    assert len(T) == len({v[0] for v in scenes.urdf_visuals(b)})
    # the upright figure: the stance foot's visual box rests on z = 0
    full = transforms(scenes.biped("robot", b))
    foot = [v for v in scenes.urdf_visuals(b) if v[0] == "link2"][0]
    M = full["/meshcat/robot/link2"] @ full["/meshcat/robot/link2/v0"]
    half = np.abs(M[:3, :3]) @ (np.array(foot[3]) / 2)
    assert abs(M[2, 3] - half[2]) < 2e-3
    with pytest.raises(InvalidInputError):
        scenes.biped_posture("robot", b, np.zeros(b.n + 1))


def test_animation_keyframes():
    b = load_biped("vukobratovic14")
    t = np.linspace(0.0, 1.5, 16)
    Q = np.outer(np.sin(2 * np.pi * t / 1.5), 0.2 * np.ones(b.n))
    (cmd,) = scenes.biped_animation("robot", b, t, Q, loop=True)
    d = cmd.lower()
    assert d["type"] == "set_animation" and d["options"]["repetitions"] >= 1000
    umsgpack.packb(d)  # plain numbers only
    clips = {a["path"]: a["clip"] for a in d["animations"]}
    link = "/meshcat/robot/link4"
    assert clips[link]["fps"] == 1  # key times are seconds
    pos = [tr for tr in clips[link]["tracks"] if tr["name"] == ".position"][0]
    assert [k["time"] for k in pos["keys"]] == pytest.approx(t)
    last = b.link_placements(Q[-1])["link4"].translation
    assert pos["keys"][-1]["value"] == pytest.approx(list(last), abs=1e-12)
    zmp = np.column_stack([0.05 * np.sin(t), np.zeros_like(t), np.zeros_like(t)])
    (cmd,) = scenes.biped_animation("robot", b, t, Q, points={"zmp": zmp})
    clips = {a["path"]: a["clip"] for a in cmd.lower()["animations"]}
    keys = clips["/meshcat/zmp"]["tracks"][0]["keys"]
    np.testing.assert_allclose([k["value"] for k in keys], zmp, atol=1e-15)
    with pytest.raises(InvalidInputError):
        scenes.biped_animation("robot", b, t, Q, points={"zmp": zmp[:3]})
    with pytest.raises(InvalidInputError):
        scenes.biped_animation("robot", b, [0.0, 0.0], np.zeros((2, b.n)))
    with pytest.raises(InvalidInputError):
        scenes.biped_animation("robot", b, t, Q[:, :3])
    with pytest.raises(InvalidInputError):
        scenes.biped_animation("robot", b, [0.0, 1.0], [[0.0] * b.n, [0.0]])


def test_stop_animation():
    (cmd,) = scenes.stop_animation()
    d = cmd.lower()
    assert d["type"] == "set_animation" and d["animations"] == [] and d["options"]["play"] is False


def test_com_marker():
    b = load_biped("vukobratovic14")
    c = b.com(b.neutral())
    T = transforms(scenes.com_marker("com", c))
    np.testing.assert_allclose(T["/meshcat/com/sphere"][:3, 3], c, atol=1e-12)
    P = T["/meshcat/com/plumb"]
    np.testing.assert_allclose(P[:3, 3] - 0.5 * P[:3, 1], [c[0], c[1], 0.0], atol=1e-12)
