"""Lesson 10's widgets: the gait replay and the humanoid lab — what their scenes show, and where."""

from __future__ import annotations

import numpy as np
import pytest
from meshcat.commands import SetProperty, SetTransform

from app.widgets import get_widget
from screwzmp.geometry import Wrench
from screwzmp.scenes.gaitlab import GAIT_SCALE
from screwzmp.scenes.wrench import wrench_layout

REPLAY = get_widget("gait_replay")
LAB = get_widget("humanoid_lab")


def _scene(cmds):
    """path → (last transform (4, 4) or None, visible)."""
    out = {}
    for c in cmds:
        p = c.path.lower()
        m, v = out.get(p, (None, True))
        if isinstance(c, SetTransform):
            m = np.asarray(c.matrix, float).reshape(4, 4)
        elif isinstance(c, SetProperty) and c.key == "visible":
            v = bool(c.value)
        out[p] = (m, v)
    return out


def _visible(scene, prefix):
    parts = [k for k in scene if k.startswith(prefix)]
    return bool(parts) and all(scene[k][1] for k in parts if k == prefix or k.count("/") == prefix.count("/"))


def _nums(out):
    return {n.id: n.value for n in out.numbers}


def test_replay_single_support_scene():
    from app.widgets.gait_replay import analysis

    t, rs, body = analysis("Gait")
    vals = REPLAY.validate({"t": 2.45}, {})
    out = REPLAY.update(vals, {})
    i = 2450
    sc = _scene(out.scene)
    # plate 2 carries the foot: its wrench glyph is shown, plate 1's hidden
    assert sc["/meshcat/walk/wrench/p1"][1] is True
    assert sc["/meshcat/walk/wrench/p0"][1] is False
    # the arrow starts at the screw axis point nearest to the CoP and points along the force
    r = rs[1]
    lay = wrench_layout(Wrench(r.force[i], r.moment[i]), GAIT_SCALE, near=r.cop[i])
    shaft = sc["/meshcat/walk/wrench/p1/shaft"][0]
    axis_dir = shaft[:3, 1] / np.linalg.norm(shaft[:3, 1])  # cylinders along local y (scaled)
    f = r.force[i] / np.linalg.norm(r.force[i])
    assert abs(axis_dir @ f) == pytest.approx(1.0, abs=1e-9)
    assert np.linalg.norm(lay.anchor - r.cop[i]) < 0.02  # the axis passes within 2 cm of the CoP
    # the whole-body ZMP marker is at plate 2's CoP (single support)
    zm = sc["/meshcat/walk/zmp/sphere"][0]
    np.testing.assert_allclose(zm[:2, 3], r.cop[i, :2], atol=1e-9)
    nums = _nums(out)
    assert nums["fz2"] == pytest.approx(r.normal_force[i])
    assert "single support on plate 2" in out.message
    # markers: 33, most visible at that time, the shoulders above 1 m
    markers = [k for k in sc if k.startswith("/meshcat/walk/markers/m") and k.endswith("/sphere")]
    assert len(markers) == 33
    assert sc["/meshcat/walk/markers/m0/sphere"][0][2, 3] > 1.0


def test_replay_double_support_zmp_between_the_cops():
    from app.widgets.gait_replay import analysis

    t, rs, body = analysis("Gait")
    pre = {p["id"]: p["values"] for p in REPLAY.preset_list({})}
    out = REPLAY.update(REPLAY.validate(pre["double"], {}), {})
    i = int(round(pre["double"]["t"] * 1000))
    assert body.double_support[i]
    sc = _scene(out.scene)
    assert sc["/meshcat/walk/wrench/p0"][1] and sc["/meshcat/walk/wrench/p1"][1]
    z = sc["/meshcat/walk/zmp/sphere"][0][:3, 3]
    a, b = rs[0].cop[i], rs[1].cop[i]
    s = (z - a)[:2] @ (b - a)[:2] / ((b - a)[:2] @ (b - a)[:2])
    assert 0 < s < 1
    assert np.linalg.norm((a + s * (b - a) - z)[:2]) < 1e-9
    assert "double support" in out.message
    assert [p.id for p in out.plots] == ["forces", "cop", "top"]


def test_replay_before_the_plates():
    out = REPLAY.update(REPLAY.validate({"t": 0.5}, {}), {})
    sc = _scene(out.scene)
    assert not sc["/meshcat/walk/wrench/p0"][1] and not sc["/meshcat/walk/wrench/p1"][1]
    assert sc["/meshcat/walk/zmp/sphere"][1] is False
    assert "no plate is loaded" in out.message


def test_replay_route(client):
    r = client.post("/api/widgets/gait_replay", json={"values": {"t": 2.6}, "params": {}})
    assert r.status_code == 200, r.text
    r = client.post("/api/widgets/gait_replay", json={"values": {"t": 99.0}, "params": {}})
    assert r.status_code == 422


def test_lab_presets():
    got = {}
    for pid, _, vals in LAB.presets({}):
        out = LAB.update(LAB.validate(vals, {}), {})
        got[pid] = (_nums(out), out)
    assert got["stand"][0]["margin"] > 0.05 and got["stand"][0]["normal"] == pytest.approx(1.0)
    assert got["lean"][0]["margin"] > 0 and got["lean"][0]["zmp"][0] > got["stand"][0]["zmp"][0] + 0.05
    assert got["too_far"][0]["margin"] < 0 and got["too_far"][0]["unbalanced"] > 0
    assert got["push"][0]["zmp"][0] > got["stand"][0]["zmp"][0] + 0.05
    assert got["one_foot"][0]["margin"] < 0 and "single support" in got["one_foot"][1].message
    assert got["down"][0]["normal"] < 0.97 and got["bottom"][0]["normal"] > 1.05
    for nums, _ in got.values():
        assert nums["routes"] < 1e-8


def test_lab_scene_places_the_points():
    from screwzmp.humanoids import load_humanoid

    out = LAB.update(LAB.validate({"lean": 0.25}, {}), {})
    sc = _scene(out.scene)
    nums = _nums(out)
    # an imaginary ZMP: the pink marker shown at the ZMP, the blue one hidden, the CoP on the edge
    assert sc["/meshcat/analysis/izmp/sphere"][1] and not sc["/meshcat/analysis/zmp/sphere"][1]
    np.testing.assert_allclose(sc["/meshcat/analysis/izmp/sphere"][0][:2, 3], nums["zmp"], atol=1e-9)
    np.testing.assert_allclose(sc["/meshcat/analysis/cop/sphere"][0][:2, 3], nums["cop"], atol=1e-9)
    # the robot's feet are where the library puts them
    h = load_humanoid("talos")
    from app.widgets.humanoid_lab import _state

    q, _, _ = _state(h, LAB.validate({"lean": 0.25}, {}))
    X = h.link_placements(q)["leg_left_6_link"]
    np.testing.assert_allclose(sc["/meshcat/robot/leg_left_6_link"][0], X.homogeneous, atol=1e-9)


def test_lab_g1_and_route(client):
    r = client.post("/api/widgets/humanoid_lab", json={"values": {"robot": "g1", "squat": 0.4}, "params": {}})
    assert r.status_code == 200, r.text
    assert "g1: double support" in r.json()["message"]


def test_replay_skeleton_and_number_order():
    """The markers are joined into a stick figure (one line-segments object, by label), and the
    numbers come time, ZMP, then plate 1's, then plate 2's (the page keeps that order)."""
    from app.widgets.gait_replay import analysis
    from screwzmp.scenes.gaitlab import SKELETON, marker_skeleton

    t, rs, body = analysis("Gait")
    pre = {p["id"]: p["values"] for p in REPLAY.preset_list({})}
    out = REPLAY.update(REPLAY.validate(pre["double"], {}), {})
    sk = [c for c in out.scene if c.path.lower() == "/meshcat/walk/markers/skeleton"]
    assert sk, "no stick figure"
    frame = int(round(pre["double"]["t"] * t.marker_rate))
    cmd = marker_skeleton("walk", t, frame)[0]
    pts = np.asarray(cmd.object.geometry.position, float).T  # (2 × pairs, 3)
    labels = [s.upper() for s in t.marker_labels]
    pairs = [(a, b) for a, b in SKELETON if a in labels and b in labels]
    assert len(pts) == 2 * len(pairs) and len(pairs) >= 20
    # the first pair, right shoulder – right elbow, at that frame
    np.testing.assert_allclose(pts[0], t.markers[frame, labels.index("RSHO")], atol=1e-6)
    np.testing.assert_allclose(pts[1], t.markers[frame, labels.index("RELB")], atol=1e-6)
    ids = [n.id for n in out.numbers]
    assert ids == ["time", "zmp", "fz1", "cop1", "tn1", "tilt1", "fz2", "cop2", "tn2", "tilt2"]
    hidden = REPLAY.update(REPLAY.validate({**pre["double"], "markers": False}, {}), {})
    assert not [c for c in hidden.scene if "/markers/" in c.path.lower()]
