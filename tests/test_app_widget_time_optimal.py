"""The time_optimal widget (lesson 8): update() and its route."""

from __future__ import annotations

import pytest

from app.widgets import get_widget


def test_update_from_rest_shows_the_closed_form():
    w = get_widget("time_optimal")
    out = w.update(w.validate({"alpha": 0.2, "beta": 0.0, "omega": 5.0, "time": 0.25}, {}), {})
    nums = {n.id: n.value for n in out.numbers}
    assert nums["final_time"] == pytest.approx(0.4)
    assert nums["closed_form"] == pytest.approx(0.4)
    assert nums["switch_time"] == pytest.approx(0.2)
    assert nums["u"] == -5.0
    assert {p.id for p in out.plots} == {"phase", "time"} and out.scene


def test_on_the_curve_there_is_no_switch():
    w = get_widget("time_optimal")
    out = w.update(w.validate({"alpha": 0.1, "beta": -1.0, "omega": 5.0}, {}), {})
    assert "switching curve" in out.message
    assert {n.id: n.value for n in out.numbers}["switch_time"] == 0.0


def test_route_and_a_bad_value(client):
    r = client.post("/api/widgets/time_optimal", json={"values": {"omega": 2.0}, "params": {}})
    assert r.status_code == 200
    assert any(n["id"] == "final_time" for n in r.json()["numbers"])
    r = client.post("/api/widgets/time_optimal", json={"values": {"omega": 0.0}, "params": {}})
    assert r.status_code == 422 and "omega" in r.json()["detail"]


def test_the_sampled_literal_law_chatters_and_the_proximate_one_does_not():
    """The law choice overlays the 1 ms sampled realisation: the literal eq. 27.33 switches ±Ω
    sample after sample once at the origin; the proximate law settles on the same parabola."""
    w = get_widget("time_optimal")
    nums = {}
    for law in ("bang-bang", "proximate"):
        out = w.update(w.validate({"alpha": 0.13, "beta": 0.0, "omega": 5.0, "law": law}, {}), {})
        nums[law] = {n.id: n.value for n in out.numbers}
        phase = {p.id: p for p in out.plots}["phase"]
        sampled = [t for t in phase.data if t["name"].startswith("sampled")]
        assert len(sampled) == 1 and abs(sampled[0]["x"][0] - 0.13) < 1e-12
    assert nums["bang-bang"]["switches_after"] > 10
    assert nums["proximate"]["switches_after"] == 0
    exact = w.update(w.validate({"alpha": 0.13, "law": "exact"}, {}), {})
    assert "switches_after" not in {n.id for n in exact.numbers}
