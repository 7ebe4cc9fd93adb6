"""Seed 000's Figs. 27.15-27.18 redrawn (lesson 6): update() directly and through the widget route."""

from __future__ import annotations

import numpy as np
import pytest

from app.widgets import get_widget
from screwzmp.synthesis import synthesize

W = get_widget("zmp_laws")


def _path(c) -> str:
    p = getattr(c, "path", "")
    return p.lower() if hasattr(p, "lower") else str(p)


def test_five_laws_their_compensation_and_the_figure():
    out = W.update(W.validate({"law": "II", "time": 0.6}, {}), {})
    plots = {p.id: p for p in out.plots}
    assert list(plots) == ["laws", "compensation", "synergy"]
    # Fig. 27.16: the five laws as the seed's table gives them (cm ahead of the ankle)
    laws = {tr["name"]: np.asarray(tr["y"]) for tr in plots["laws"].data if "name" in tr}
    t = np.asarray(plots["laws"].data[0]["x"])
    assert set(laws) == {f"law {k}" for k in ("I", "II", "III", "IV", "V")}
    assert np.allclose(laws["law I"], 0.0)
    assert np.allclose(laws["law II"][t < 0.29], 0.0) and np.allclose(laws["law II"][t > 0.31], 3.5)
    assert np.allclose(laws["law V"][t < 0.19], -2.0) and np.allclose(laws["law V"][t > 0.61], 3.5)
    # Fig. 27.18: the drawn curves are the library's synthesis of each law
    r = synthesize(None, "II", step_length=0.6, half_step=0.75)
    q9 = next(tr for tr in plots["compensation"].data if tr.get("name", "").startswith("law II: q9"))
    assert np.allclose(q9["y"], np.rad2deg(r.q[:, 8]))
    nums = {n.id: n.value for n in out.numbers}
    assert nums["zmp_error"] < 1e-9                      # every law met by the full dynamics
    assert nums["dx_now"] == pytest.approx(0.035)
    # law II leans furthest forward, law IV furthest back (the lesson's exercise 'fig18')
    assert "law II leans the trunk furthest forward" in out.message and "law IV furthest back" in out.message
    # Fig. 27.17: the compensating joints' axes are drawn on the figure, the ZMP on the sole
    paths = {_path(c) for c in out.scene}
    assert any("axes/q9" in p for p in paths) and any("axes/q10" in p for p in paths)
    assert any(p.endswith("/zmp") or "/zmp/" in p for p in paths)


def test_time_moves_reuse_the_syntheses():
    vals = W.validate({"time": 0.1}, {})
    W.update(vals, {})
    assert all(k in W.module.CACHE for k in W.module.cache_keys(vals, {}))


def test_route(client):
    r = client.post("/api/widgets/zmp_laws", json={"values": {"law": "IV", "time": 0.1}, "params": {}})
    assert r.status_code == 200, r.text
    body = r.json()
    assert not body.get("error") and len(body["plots"]) == 3
    r = client.post("/api/widgets/zmp_laws", json={"values": {"law": "VI"}, "params": {}})
    assert r.status_code == 422


def test_the_lesson_exercise_names_the_law_the_library_leans_furthest_forward():
    from app.lessons import all_lessons
    from app.widgets.zmp_laws import LAWS, syntheses

    ex = next(l for l in all_lessons() if l.number == 6).exercises["fig18"]
    rs = syntheses("pendulum")
    forward = min(LAWS, key=lambda law: rs[law].q[:, 8].min())
    assert ex.choices[int(ex.answer)].startswith(f"Law {forward}:")
