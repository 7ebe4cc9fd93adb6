"""The zmp_feedback widget (lesson 8): two simulations side by side, the tipping report."""

from __future__ import annotations

import pytest

from app.widgets import get_widget


def _numbers(out):
    return {n.id: n.value for n in out.numbers}


def test_the_seed_example_local_tips_feedback_holds():
    w = get_widget("zmp_feedback")
    assert w.long
    calls = []
    out = w.update(w.validate({}, {}), {}, progress=lambda f, m: calls.append(f))
    n = _numbers(out)
    assert n["tipped_local"] > 0 and n["tipped_fb"] is None  # never tipped
    assert n["mean_dev_fb"] < n["mean_dev_local"]
    assert "tips over the heel" in out.message and "keeps its foot flat" in out.message
    assert calls and calls[-1] == 1.0
    assert {p.id for p in out.plots} == {"dq", "zmp"}


def test_moving_the_time_reuses_the_runs_and_moves_the_figures():
    w = get_widget("zmp_feedback")
    a = w.update(w.validate({"omega": 3.0, "time": 0.1}, {}), {})
    b = w.update(w.validate({"omega": 3.0, "time": 0.4}, {}), {})
    assert _numbers(a) == _numbers(b)
    assert a.scene != b.scene


def test_route(client):
    r = client.post("/api/widgets/zmp_feedback", json={"values": {"omega": 7.0, "k_zmp": 1.0}, "params": {}})
    assert r.status_code == 200
    n = {x["id"]: x["value"] for x in r.json()["numbers"]}
    assert n["tipped_fb"] is None and n["mean_dev_fb"] < 1.0  # cm
    r = client.post("/api/widgets/zmp_feedback", json={"values": {"joint": "knee"}, "params": {}})
    assert r.status_code == 422
