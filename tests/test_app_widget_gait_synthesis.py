"""The lesson-6 widget: update() directly and through the widget route."""

from __future__ import annotations

import numpy as np

from app.widgets import get_widget
from screwzmp.synthesis import synthesize

W = get_widget("gait_synthesis")


def _numbers(out):
    return {n.id: n.value for n in out.numbers}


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
    assert nums["cmp_prev"][1] > nums["cmp_semi"][1]
    assert nums["cmp_prev"][1] < 20 < nums["cmp_plain"][1]  # mm: one correction, then none
    assert "correction" in out.message
    plain = _numbers(W.update(W.validate({"law": "II", "time": 0.4, "passes": "0"}, {}), {}))
    assert np.allclose(plain["cmp_prev"], plain["cmp_plain"]) and plain["cmp_prev"][1] > 50
    assert len(out.plots) == 3 and out.scene and out.legend


def test_route_and_refusal(client):
    r = client.post("/api/widgets/gait_synthesis", json={"values": {"law": "I", "time": 0.2}, "params": {}})
    assert r.status_code == 200 and not r.json().get("error")
    r = client.post("/api/widgets/gait_synthesis", json={"values": {"law": "VI"}, "params": {}})
    assert r.status_code == 422
