"""The widgets of app/widgets (auto-discovered): controls, presets, update, route, scene push."""

from __future__ import annotations

import numpy as np
import pytest

from app.scene_hub import hub
from app.widgets import Output, get_widget, registry
from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import explicit_zmp

NAMES = sorted(registry())


@pytest.mark.parametrize("name", NAMES)
def test_every_widget_updates_with_its_defaults(name):
    w = get_widget(name)
    values = w.validate({}, {})
    out = w.update(values, {})
    assert isinstance(out, Output)
    assert out.scene, "a widget draws something"
    for p in w.preset_list({}):  # presets validate against the controls
        assert set(p["values"]) == set(values)


@pytest.mark.parametrize("name", NAMES)
def test_route_defaults_and_bad_values(client, name):
    r = client.post(f"/api/widgets/{name}", json={"values": {}})
    assert r.status_code == 200, r.text
    body = r.json()
    assert {"numbers", "plots", "legend", "message", "error"} <= set(body)
    ctrls = get_widget(name).controls({})
    slider = next((c for c in ctrls if c.kind == "slider"), None)
    if slider is not None:
        r = client.post(f"/api/widgets/{name}", json={"values": {slider.id: slider.max + 1e6}})
        assert r.status_code == 422 and "between" in r.json()["detail"]
        r = client.post(f"/api/widgets/{name}", json={"values": {slider.id: "abc"}})
        assert r.status_code == 422
    r = client.post(f"/api/widgets/{name}", json={"values": {"no_such_control": 1}})
    assert r.status_code == 422 and "no control" in r.json()["detail"]


def test_unknown_widget_and_bad_page(client):
    r = client.post("/api/widgets/nope", json={})
    assert r.status_code == 422 and "no widget" in r.json()["detail"]
    r = client.post("/api/widgets/wrench", json={"page": "../../x"})
    assert r.status_code == 422
    r = client.post("/api/widgets/wrench", content=b'{"values": {"fx": NaN}}',
                    headers={"content-type": "application/json"})
    assert r.status_code == 422


def test_scene_goes_to_the_page_and_camera_only_first(client):
    page = "testwidgetpage01"
    r1 = client.post("/api/widgets/wrench", json={"page": page, "seq": 1}).json()
    n1 = len(hub.commands(page))
    assert n1 > 0 and r1["scene_commands"] > 0
    cams = [c for c in hub.commands(page) if c.get("path", "").startswith("/Cameras")]
    assert cams, "the first update frames the camera"
    r2 = client.post("/api/widgets/wrench", json={"page": page, "seq": 2, "values": {"fx": 10.0}}).json()
    assert r2["scene_commands"] == r1["scene_commands"] - len(get_widget("wrench").update(
        get_widget("wrench").validate({}, {}), {}).camera)
    hub.reset(page)


def test_wrench_widget_numbers_are_the_library_s():
    w = get_widget("wrench")
    out = w.update(w.validate({"fx": 0, "fy": 0, "fz": 20, "mx": 0, "my": 0, "mz": 3, "ox": 0.3}, {}), {})
    nums = {n.id: n.value for n in out.numbers}
    assert nums["pitch"] == pytest.approx(0.15)
    np.testing.assert_allclose(nums["plucker_b"], np.r_[Wrench([0, 0, 20], [0, 0, 3]).moment_about([0.3, 0.2, 0]), 0,
                                                        0, 20])


def test_decomposition_widget_reports_the_failed_condition():
    w = get_widget("decomposition")
    presets = {p["id"]: p["values"] for p in w.preset_list({})}
    ok = w.update(presets["dec1_parallel"], {})
    nums = {n.id: n.value for n in ok.numbers}
    assert nums["v1"] == pytest.approx(10.0) and nums["v2"] == pytest.approx(20.0) and not ok.error
    bad = w.update(presets["dec1_skew"], {})
    assert "meet in one point" in bad.error and "v1" not in {n.id for n in bad.numbers}
    thm2 = w.update(presets["thm2_fail"], {})
    assert "sufficient" in thm2.error  # Theorem 2 refuses, the general solve finds one


def test_zmp_widget_agrees_with_eq15_on_tilted_ground():
    w = get_widget("zmp_construction")
    vals = w.validate({"step": "4", "alpha": 0.3, "beta": -0.2}, {})
    out = w.update(vals, {})
    nums = {n.id: n.value for n in out.numbers}
    n = np.array([np.sin(-0.2) * np.cos(0.3), -np.sin(0.3), np.cos(-0.2) * np.cos(0.3)])
    z = explicit_zmp(Wrench([150, 80, 500], [30, -40, 80]), Plane([0, 0, 0], n))
    np.testing.assert_allclose(nums["zmp"], z, atol=1e-12)
    assert nums["difference"] < 1e-12 and nums["tangential"] < 1e-9
    # the sweep's agreement is a number (a plot of 1e-17 rounding showed only noise)
    assert not any(p.id == "difference" for p in out.plots)
    assert 0.0 <= nums["sweep_difference"] < 1e-12


def test_zmp_widget_says_when_the_zmp_does_not_exist(client):
    # f·n = -250 sin(0.5) + 50 cos(0.5) < 0: the ground would have to pull
    r = client.post("/api/widgets/zmp_construction",
                    json={"values": {"fx": -250, "fy": 0, "fz": 50, "beta": 0.5, "alpha": 0.0}})
    body = r.json()
    assert r.status_code == 200 and body["error"] and "ground" in body["error"]


def test_long_widget_reports_progress_through_jobs(client, monkeypatch):
    """A widget whose update() takes ``progress`` runs in a worker process with app.jobs: the job
    ends 'done' with fraction 1, and the numbers were computed in another process."""
    import os

    from app import widgets as W
    from tests import slow_widget as mod

    widget = W.Widget("slow_demo", "slow", mod, mod.controls, mod.update, long=True, has_client=False)
    monkeypatch.setitem(W.registry(), "slow_demo", widget)
    r = client.post("/api/widgets/slow_demo?job=slow-1", json={"values": {"n": 4}})
    assert r.status_code == 200, r.text
    nums = {n["id"]: n["value"] for n in r.json()["numbers"]}
    assert nums["n"] == 4 and nums["pid"] != os.getpid()
    job = client.get("/api/jobs/slow-1").json()
    assert job["state"] == "done" and job["fraction"] == 1.0
    # cancelled before it starts: 422 "cancelled", never a 500
    client.delete("/api/jobs/slow-2")
    r = client.post("/api/widgets/slow_demo?job=slow-2", json={"values": {"n": 2}})
    assert r.status_code == 422 and "cancel" in r.json()["detail"]


def test_params_from_the_lesson_or_refused_cleanly(client):
    """The page names its lesson and widget instance: the server uses the lesson file's params.
    Params sent by a client that do not suit the widget are a 422, never a 500."""
    r = client.post("/api/widgets/wrench", json={"lesson": "01-wrenches-and-screws", "instance": "explorer"})
    assert r.status_code == 200
    r = client.post("/api/widgets/wrench", json={"lesson": "01-wrenches-and-screws", "instance": "nope"})
    assert r.status_code == 422 and "no 'wrench' widget" in r.json()["detail"]
    r = client.post("/api/widgets/decomposition", json={"lesson": "01-wrenches-and-screws", "instance": "explorer"})
    assert r.status_code == 422
    r = client.post("/api/widgets/wrench", json={"lesson": "99-nope", "instance": "x"})
    assert r.status_code == 422
    for name in NAMES:
        for params in ({"fmax": "abc", "rules": 5, "steps": "x", "n": None}, {"values": 3}):
            r = client.post(f"/api/widgets/{name}", json={"params": params})
            assert r.status_code in (200, 422), (name, params, r.text[:300])
