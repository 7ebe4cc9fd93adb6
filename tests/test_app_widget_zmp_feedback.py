"""The zmp_feedback widget (lesson 8): two simulations side by side, the tipping report."""

from __future__ import annotations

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
    assert {p.id for p in out.plots} == {"dq", "zmp", "curve"}


def _trace(plot, prefix):
    return [t for t in plot.data if t["name"].startswith(prefix)]


def test_the_reading_is_a_choice_and_the_curve_marks_the_seed_claim():
    w = get_widget("zmp_feedback")
    base = w.update(w.validate({"omega": 3.0}, {}), {})
    com = w.update(w.validate({"omega": 3.0, "reading": "commanded"}, {}), {})
    bb = w.update(w.validate({"omega": 3.0, "reading": "bang-bang"}, {}), {})
    nb, nc, nbb = _numbers(base), _numbers(com), _numbers(bb)
    # the commanded Δq̈ holds the ZMP less well and moves the ankle less (the simulation says)
    assert nc["mean_dev_fb"] > nb["mean_dev_fb"] + 0.3 and nc["ankle_fb"] < nb["ankle_fb"]
    assert nbb["tipped_fb"] is not None and nbb["tipped_local"] is not None
    curve = {p.id: p for p in base.plots}["curve"]
    star = _trace(curve, "seed 000")[0]
    assert star["x"] == [0.5] and star["y"] == [1.0]
    # the present point (Ω = 3, k = 0.5) is ringed at the run's own mean deviation
    ring = _trace(curve, "the runs above")[0]
    assert ring["x"] == [0.5] and abs(ring["y"][0] - nb["mean_dev_fb"]) < 1e-6
    # the literal bang-bang tips at every gain: only tip markers, no deviation line
    bcurve = {p.id: p for p in bb.plots}["curve"]
    assert all(len(t["x"]) == 0 for t in _trace(bcurve, "mean |ΔZMP|"))
    assert sum(len(t["x"]) for t in _trace(bcurve, "tips over")) == 3 * 12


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


def test_the_synthesised_nominal_is_a_choice():
    """Around the synthesised gait (ZMP under the ankle, 6 cm from the heel) local control alone
    tips at once; the gain curve is the synthesised one."""
    w = get_widget("zmp_feedback")
    out = w.update(w.validate({"omega": 3.0, "k_zmp": 1.0, "nominal": "synthesised"}, {}), {})
    n = _numbers(out)
    assert n["tipped_local"] is not None and n["tipped_local"] < 0.02
    assert n["tipped_fb"] is None and n["mean_dev_fb"] < 0.5  # cm
    curve = {p.id: p for p in out.plots}["curve"]
    assert "synthesised nominal" in curve.layout["title"]["text"]


def test_a_time_move_needs_no_worker_once_the_runs_are_back_in_the_server(client):
    """The two simulations come back from the worker with the first answer; moving the time
    (or the trace) is then answered in the server and equals the worker's answer."""
    from app.widgets import get_widget
    from app.widgets.zmp_feedback import CACHE
    from app.workers import get_pool

    w = get_widget("zmp_feedback")
    pool = get_pool()
    body = {"values": {"omega": 6.0, "disturbance": 0.15, "time": 0.05}, "params": {}}
    CACHE.clear()
    done = pool.stats["done"]
    assert client.post("/api/widgets/zmp_feedback", json=body).status_code == 200
    assert pool.stats["done"] == done + 1
    assert w.is_cached(w.validate(body["values"], {}), {})
    moved = {**body, "values": {**body["values"], "time": 0.3, "trace": False}}
    quick = client.post("/api/widgets/zmp_feedback", json=moved).json()
    assert pool.stats["done"] == done + 1
    CACHE.clear()
    slow = client.post("/api/widgets/zmp_feedback", json=moved).json()
    assert pool.stats["done"] == done + 2
    for k in ("numbers", "plots", "message", "error"):
        assert quick[k] == slow[k], k
