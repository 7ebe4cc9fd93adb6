"""The capture-point widget (lessons 4, 6): update() directly and through the widget route."""

from __future__ import annotations

import numpy as np
import pytest

from app.widgets import get_widget
from screwzmp.models.lipm import omega

W = get_widget("capture_point")


def _run(pid):
    vals = {p: v for p, _, v in W.presets({})}[pid]
    return W.update(W.validate(vals, {}), {})


def test_presets_tell_the_seed_001_warning():
    assert "falls forward" in _run("inside_falls").message
    assert "strictly inside the sole all the time" in _run("inside_falls").message
    assert "comes to rest" in _run("point").message and "not strictly inside" in _run("point").message
    assert "falls forward" in _run("short").message
    out = _run("step")
    nums = {n.id: n.value for n in out.numbers}
    assert nums["xi0"] == pytest.approx(1.0 / omega(1.0))
    # the scene holds the CoM at the shown instant at the height z_c, the capture point on the ground
    paths = {c.path.lower() if hasattr(c, "path") else "" for c in out.scene}
    assert any("lipm/com" in str(p) for p in paths) and any("lipm/xi" in str(p) for p in paths)


def test_route(client):
    r = client.post("/api/widgets/capture_point", json={"values": {"v0": 0.5}, "params": {"z_c": 0.8}})
    assert r.status_code == 200
    nums = {n["id"]: n["value"] for n in r.json()["numbers"]}
    assert np.isclose(nums["xi0"], 0.5 / np.sqrt(9.81 / 0.8), atol=1e-3)
    r = client.post("/api/widgets/capture_point", json={"values": {"v0": 9.0}, "params": {}})
    assert r.status_code == 422
