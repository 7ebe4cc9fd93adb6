"""The lesson-4 widget: update() directly and through the widget route."""

from __future__ import annotations

import numpy as np
import pytest

from app.widgets import get_widget
from screwzmp.errors import InvalidInputError
from screwzmp.models import load_biped

W = get_widget("biped_zmp")


def _numbers(out):
    return {n.id: n.value for n in out.numbers}


def test_presets_tell_inside_from_outside():
    got = {}
    for pid, _, vals in W.presets({}):
        out = W.update(W.validate(vals, {}), {})
        got[pid] = _numbers(out)
        assert out.scene and len(out.plots) == 2 and out.legend
    assert got["stand"]["margin"] > 0 and got["stand"]["unbalanced"] == 0
    assert np.allclose(got["stand"]["zmp"], got["stand"]["cop"])
    assert got["one_foot"]["margin"] == pytest.approx(-0.085, abs=1e-9)
    assert got["one_foot"]["unbalanced"] == pytest.approx(70.53 * 9.81 * 0.085, rel=1e-9)
    assert got["one_foot"]["cop"][1] == pytest.approx(0.05)
    assert got["lean"]["margin"] > 0
    assert got["push"]["margin"] < 0 and got["push"]["cop"][0] == pytest.approx(0.18)
    assert got["throw"]["margin"] < got["lean"]["margin"]


def test_the_widget_agrees_with_the_library():
    vals = W.validate({"support": "single", "lift": 0.04, "trunk_roll": 0.9, "acc_pitch": 4.0,
                       "acc_ankle": -1.0, "push_y": 30.0}, {})
    nums = _numbers(W.update(vals, {}))
    b = load_biped("vukobratovic14")
    from app.widgets.biped_zmp import _state

    q, a, f, p, ext = _state(b, vals)
    r = b.zmp(q, None, a, external=ext, support="single")
    assert np.allclose(nums["zmp"], r.zmp) and nums["margin"] == pytest.approx(r.margin)
    assert f[1] == 30.0 and np.allclose(p, b.link_placements(q)["link10"].act(-b.table.link(10).r_own))


def test_double_support_with_a_lifted_foot_is_refused_with_a_scene():
    vals = W.validate({"support": "double", "lift": 0.05}, {})
    out = W.update(vals, {})
    assert "off the ground" in out.error and out.error_kind == InvalidInputError.kind
    assert out.scene and not out.numbers  # the figure is still drawn


def test_route(client):
    r = client.post("/api/widgets/biped_zmp", json={"values": {"support": "single"}, "params": {}})
    assert r.status_code == 200, r.text
    d = r.json()
    assert "imaginary ZMP" in d["message"]
    r = client.post("/api/widgets/biped_zmp", json={"values": {"support": "double", "lift": 0.1}, "params": {}})
    assert r.status_code == 200 and "off the ground" in r.json()["error"]
    r = client.post("/api/widgets/biped_zmp", json={"values": {"push_x": 9999}, "params": {}})
    assert r.status_code == 422
