"""The lesson-7 torsion widget: update() directly and through the widget route."""

from __future__ import annotations

import numpy as np
import pytest

from app.widgets import get_widget
from screwzmp.errors import InfeasibleError

W = get_widget("sole_torsion")


def _vals(pid):
    return W.validate({p: v for p, _, v in W.presets({})}[pid], {})


def test_corners_reach_the_analytic_limit_and_more_twist_spins():
    out = W.update(_vals("corners"), {})
    nums = {n.id: n.value for n in out.numbers}
    lo, hi = nums["range"]
    assert hi == pytest.approx(0.6 * 700 * np.hypot(0.12, 0.05), rel=0.01) and lo == pytest.approx(-hi)
    assert nums["least_mu"] <= 0.6
    out = W.update(_vals("gait"), {})          # μ too small: said in red, the plots stay
    assert "spin" in out.error and out.scene and any(p.id == "range" for p in out.plots)
    nums = {n.id: n.value for n in out.numbers}
    assert nums["least_mu"] > 0.4 and nums["range"][0] > -42.0   # the twist it needs is out of range
    out = W.update(W.validate({"zx": 0.18, "zy": 0.05, "fx": 0.0, "mn": 0.0}, {}) | {"zx": 0.25}, {})
    assert "off the sole" in out.error and out.error_kind == InfeasibleError.kind and out.scene


def test_route(client):
    r = client.post("/api/widgets/sole_torsion", json={"values": {"mn": 0.0}, "params": {}})
    assert r.status_code == 200
    nums = {n["id"]: n["value"] for n in r.json()["numbers"]}
    assert nums["least_mu"] == pytest.approx(0.0, abs=1e-9)
    r = client.post("/api/widgets/sole_torsion", json={"values": {"mn": 90.0}, "params": {}})
    assert r.status_code == 200 and "spin" in r.json()["error"]
