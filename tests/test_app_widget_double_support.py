"""The lesson-7 widget: update() directly and through the widget route."""

from __future__ import annotations

import numpy as np
import pytest

from app.widgets import get_widget
from screwzmp.errors import InfeasibleError

W = get_widget("double_support")


def _numbers(out):
    return {n.id: n.value for n in out.numbers}


def test_presets():
    got, refused = {}, {}
    for pid, _, vals in W.presets({}):
        out = W.update(W.validate(vals, {}), {})
        if out.error:  # no answer: the library's sentence, the drawing kept, no numbers
            assert out.error_kind == InfeasibleError.kind and out.scene and not out.numbers
            refused[pid] = out.error
        else:
            got[pid] = _numbers(out)
    assert set(refused) == {"outside", "slide", "ice"}
    assert "enveloping polygon" in refused["outside"] and "friction cone" in refused["slide"]
    m = got["middle"]
    assert m["Ra"] == pytest.approx(346.0) and m["Rb"] == pytest.approx(346.0)
    assert got["near_a"]["Ra"] > 0.85 * 692
    ra, lb = got["off"]["ratio"]
    assert ra == pytest.approx(lb, rel=1e-6)


def test_route(client):
    r = client.post("/api/widgets/double_support", json={"values": {"s": 0.25}, "params": {}})
    assert r.status_code == 200
    nums = {n["id"]: n["value"] for n in r.json()["numbers"]}
    assert np.isclose(nums["Ra"], 0.75 * 692)
    r = client.post("/api/widgets/double_support", json={"values": {"s": 1.3}, "params": {}})
    assert r.status_code == 200 and "enveloping polygon" in r.json()["error"]
