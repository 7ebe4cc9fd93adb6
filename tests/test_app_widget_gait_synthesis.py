"""The lesson-6 widget: update() directly and through the widget route."""

from __future__ import annotations

import numpy as np

from app.widgets import get_widget
from screwzmp.models import load_biped
from screwzmp.synthesis import synthesize, walk

W = get_widget("gait_synthesis")


def _numbers(out):
    return {n.id: n.value for n in out.numbers}


def _transforms(out):
    """path → 4×4 world matrix of every set_transform in the scene."""
    out_ = {}
    for c in out.scene:
        if type(c).__name__ == "SetTransform":
            d = c.lower()
            out_[d["path"]] = np.array(d["matrix"], float).reshape(4, 4).T
    return out_


def test_widget_is_long_and_agrees_with_the_library():
    assert W.long
    seen = []
    vals = W.validate({"law": "II", "time": 0.4, "preview": True}, {})
    out = W.update(vals, {}, progress=lambda f, m: seen.append(f))
    assert seen and seen[-1] >= 0.9
    nums = _numbers(out)
    r = synthesize(None, "II")
    k = int(np.argmin(np.abs(r.t - 0.4)))
    assert np.allclose(nums["trunk_now"], np.rad2deg(r.q[k, 8:10]))
    assert nums["zmp_err_semi"] < 1.0  # mm
    assert nums["hip_ratio"] >= 0.5
    assert nums["cmp_prev"][1] > nums["cmp_semi"][1]
    assert nums["cmp_prev"][1] < 20 < nums["cmp_plain"][1]  # mm: one correction, then none
    assert "correction" in out.message
    plain = _numbers(W.update(W.validate({"law": "II", "time": 0.4, "passes": "0"}, {}), {}))
    assert np.allclose(plain["cmp_prev"], plain["cmp_plain"]) and plain["cmp_prev"][1] > 50
    assert [p.id for p in out.plots] == ["trunk", "hip", "zmpx", "zmpy"] and out.scene and out.legend


def test_the_walk_is_drawn_on_the_left_foot_in_the_second_half_step():
    """20-link, double support, t = 1.0 s (half-step 1, the left foot in support): the figure's
    stance foot is drawn on the left footprint 0.4 m ahead, mirrored; the ZMP marker is where the
    library's walk puts it."""
    vals = W.validate({"law": "I", "time": 1.0, "preview": True, "model": "vukobratovic20",
                       "double": True, "step": 0.4}, {})
    out = W.update(vals, {})
    b = load_biped("vukobratovic20")
    w = walk(synthesize(b, "I", step_length=0.4, double_support_fraction=0.2), 4)
    k = int(np.argmin(np.abs(w.t - 1.0)))
    assert w.step[k] == 1 and w.stance_side[k] == "left"
    tf = _transforms(out)
    M = tf["/meshcat/semi/biped/link2"]  # the stance foot's link (its frame at the ankle edge)
    M0 = b.link_placements(w.q[k])["link2"].homogeneous
    assert np.allclose(M[:3, 3], [M0[0, 3] + 0.4, 0.27 - M0[1, 3], M0[2, 3]], atol=1e-9)
    assert np.isclose(np.linalg.det(M[:3, :3]), 1.0)
    assert np.allclose(tf["/meshcat/semi/zmp/sphere"][:2, 3], w.zmp[k, :2], atol=1e-9)
    nums = _numbers(out)
    assert np.all(np.abs(nums["q9_range"]) <= 5) and np.all(np.abs(nums["q10_range"]) <= 5)
    assert "preview control is shown" in out.message.lower()


def test_route_and_refusal(client):
    r = client.post("/api/widgets/gait_synthesis", json={"values": {"law": "I", "time": 0.2}, "params": {}})
    assert r.status_code == 200 and not r.json().get("error")
    r = client.post("/api/widgets/gait_synthesis", json={"values": {"law": "VI"}, "params": {}})
    assert r.status_code == 422


def test_a_time_move_is_answered_from_the_server_cache_and_equals_the_worker_answer(client):
    """The first update of a gait computes in a worker and its syntheses are copied back to the
    server process; a time-slider move then needs no worker, and its answer is the one the
    worker gives for the same values (the two routes agree)."""
    from app.widgets.gait_synthesis import CACHE
    from app.workers import get_pool

    pool = get_pool()
    body = {"values": {"law": "II", "step": 0.5, "half": 0.7, "time": 0.1}, "params": {}}
    CACHE.clear()
    done = pool.stats["done"]
    r = client.post("/api/widgets/gait_synthesis", json=body)
    assert r.status_code == 200 and not r.json()["error"], r.text
    assert pool.stats["done"] == done + 1
    keys = W.module.cache_keys(W.validate(body["values"], {}), {})
    assert len(keys) == 2 and all(k in CACHE for k in keys)  # semi-inverse and preview control
    moved = {**body, "values": {**body["values"], "time": 0.9}}
    quick = client.post("/api/widgets/gait_synthesis", json=moved).json()
    assert pool.stats["done"] == done + 1  # no worker for a time move
    CACHE.clear()
    slow = client.post("/api/widgets/gait_synthesis", json=moved).json()
    assert pool.stats["done"] == done + 2
    for k in ("numbers", "plots", "message", "error", "values"):
        assert quick[k] == slow[k], k


def test_the_double_support_transfer_is_the_one_picked():
    """Double support with the linear transfer: the walk's prescribed ZMP (the grey marker) is
    the library's linear law at that instant, and the message names the transfer."""
    vals = W.validate({"law": "I", "time": 0.7, "preview": False, "double": True, "step": 0.4,
                       "transfer": "linear"}, {})
    out = W.update(vals, {})
    w = walk(synthesize(None, "I", step_length=0.4, double_support_fraction=0.2, transfer="linear"), 4)
    k = int(np.argmin(np.abs(w.t - 0.7)))
    assert w.phase[k] == "double" and "linear transfer" in out.message
    tf = _transforms(out)
    law_key = [p for p in tf if p.startswith("/meshcat/semi/law")][0]
    assert np.allclose(tf[law_key][:2, 3], w.zmp_reference[k, :2], atol=1e-9)
    smooth = walk(synthesize(None, "I", step_length=0.4, double_support_fraction=0.2), 4)
    assert not np.allclose(smooth.zmp_reference[k, :2], w.zmp_reference[k, :2], atol=1e-3)


def test_passive_arms_swing_in_the_walk():
    """With the arms passive the walk's trunk and arm joints are the passive solution (the library's
    passive_arm_effect), the fixed-arm trunk is plotted beside it, and the numbers say how much
    the trunk's compensation changes (more than 1° frontally: why it is offered)."""
    from screwzmp.synthesis.passive_arms import passive_arm_effect

    vals = W.validate({"law": "I", "time": 0.4, "preview": False, "step": 0.4, "arms": True}, {})
    out = W.update(vals, {})
    r = synthesize(None, "I", step_length=0.4)
    e = passive_arm_effect(r)
    k = int(np.argmin(np.abs(r.t - 0.4)))
    nums = _numbers(out)
    assert np.allclose(nums["trunk_now"], np.rad2deg(e["trunk_passive"][k]))
    assert np.allclose(nums["arms_effect"], np.rad2deg([e["trunk_sagittal_change"], e["trunk_frontal_change"],
                                                        e["arm_swing"]]))
    assert nums["arms_effect"][1] > 1.0 and "Passive arms swing" in out.message
    names = [d.get("name", "") for d in out.plots[0].data]
    assert any("arms fixed" in n for n in names)
