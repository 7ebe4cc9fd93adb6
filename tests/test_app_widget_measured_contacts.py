"""Lesson 5 widgets: measured_contacts, force_sensors, force_plate (update() and the route)."""

import numpy as np
import pytest

from app.widgets import get_widget


def _numbers(out):
    return {n.id: n.value for n in out.numbers}


def test_measured_contacts_states():
    w = get_widget("measured_contacts")
    n = _numbers(w.update(w.validate({}, {}), {}))
    assert n["zmp"] == pytest.approx([0.032, 0.0, 0.0]) and n["cop"] == pytest.approx([0.04, 0, 0])
    assert np.allclose(n["eq15"], n["zmp"])
    d = _numbers(w.update(w.validate({"mode": "double", "f1": 400, "f2": 200}, {}), {}))
    assert d["double"] == pytest.approx(d["zmp"]) and d["zmp"][1] == pytest.approx(-0.11 / 3)
    out = w.update(w.validate({"f1": 0, "f2": 0, "f3": 0}, {}), {})
    assert out.error and out.error_kind and out.scene and not out.numbers


def test_force_sensors_states():
    w = get_widget("force_sensors")
    n = _numbers(w.update(w.validate({}, {}), {}))
    assert n["zmp"][:2] == pytest.approx([0.03, 0.04 * 100 / 600])
    assert n["deviation"] == pytest.approx(n["zmp"][:2])
    s = _numbers(w.update(w.validate({"sensor": "six", "fx": 20, "fz": 500, "my": -10, "mx": 0, "dz": 0.05}, {}), {}))
    assert s["cop"][0] == pytest.approx(0.018) and s["naive"][0] == pytest.approx(0.02)


def test_force_plate_and_routes(client):
    w = get_widget("force_plate")
    n = _numbers(w.update(w.validate({"view": "difference"}, {}), {"step": 5}))
    assert n["n"] == 6000 and n["maxdiff"] < 1e-6
    r = client.post("/api/widgets/force_plate", json={"values": {"view": "stabilogram"}, "params": {}})
    assert r.status_code == 200 and r.json()["plots"]
    r = client.post("/api/widgets/measured_contacts", json={"values": {"f1": 0, "f2": 0, "f3": 0}, "params": {}})
    assert r.status_code == 200 and "zero" in r.json()["error"]
    r = client.post("/api/widgets/force_sensors", json={"values": {"dz": 5.0}, "params": {}})
    assert r.status_code == 422
