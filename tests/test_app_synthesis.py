"""REST: POST /api/synthesis (progress, cancel) and /api/double-support."""

import numpy as np

from app.jobs import registry


def test_synthesis_default_is_the_seed_example(client):
    r = client.post("/api/synthesis", json={"model": "vukobratovic14", "zmp_law": "III"})
    assert r.status_code == 200, r.text
    d = r.json()
    N = len(d["t"])
    assert N == 76 and np.isclose(d["t"][-1], 0.75)
    for k in ("q", "v", "a", "torques"):
        assert np.asarray(d[k]).shape == (N, 14)
    assert np.asarray(d["zmp_reference"]).shape == (N, 3)
    assert d["zmp_error_max"] < 1e-3 and d["repeatability_max"] < 1e-6
    assert d["joint_names"][8:10] == ["q9", "q10"]
    assert d["synergy"]["step_length"] == 0.6


def test_custom_law_and_progress_job(client):
    job = "synth-test-1"
    r = client.post(f"/api/synthesis?job={job}",
                    json={"model": "vukobratovic14", "zmp_law": {"times": [0, 0.4], "dx": [0.0, 0.02]}, "rate": 50})
    assert r.status_code == 200, r.text
    assert len(r.json()["t"]) == 39  # 0, 0.02, …, 0.74 and the end T/2 = 0.75
    snap = client.get(f"/api/jobs/{job}").json()
    assert snap["state"] == "done" and snap["fraction"] == 1.0


def test_cancel(client):
    job = "synth-cancel-1"
    registry.cancel(job)
    r = client.post(f"/api/synthesis?job={job}", json={"model": "vukobratovic14", "zmp_law": "I"})
    assert r.status_code == 422 and r.json()["error"] == "cancelled"


def test_bad_parameters_422(client):
    base = {"model": "vukobratovic14", "zmp_law": "I"}
    for body, word in (({"zmp_law": "VI"}, "zmp_law"), ({"step_length": 3}, "step_length"),
                       ({"zmp_law": {"times": [0, 0.2], "dx": [0]}}, "same length"),
                       ({"zmp_law": {"times": [0], "dx": [0.4]}}, "stance sole"),
                       ({"rate": 1}, "rate"), ({"model": "vukobratovic30"}, "model"),
                       ({"double_support_fraction": 0.2}, "cycle"),
                       ({"phases": "cycle", "double_support_fraction": 0.7}, "double_support_fraction"),
                       ({"phases": "cycle", "steps": 40}, "steps"),
                       ({"phases": "cycle", "synergy": "human-angles"}, "pendulum"),
                       ({"model": "vukobratovic20", "method": "both"}, "preview control"),
                       ({"step_length": 5.0}, "step_length"),
                       ({"half_step_duration": 0.01}, "half_step"),
                       ({"half_step_duration": 1e9}, "half_step must be")):
        r = client.post("/api/synthesis", json={**base, **body})
        assert r.status_code == 422, body
        assert word in r.json()["detail"], r.json()


def test_20_link_cycle_with_phases(client):
    body = {"model": "vukobratovic20", "zmp_law": "I", "step_length": 0.4, "phases": "cycle",
            "double_support_fraction": 0.2, "steps": 4, "transfer": "linear", "rate": 50}
    r = client.post("/api/synthesis", json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    assert np.asarray(d["q"]).shape == (len(d["t"]), 20) and d["trunk_joints"] == ["q15", "q16"]
    ph = np.array(d["phase"])
    t = np.array(d["t"])
    assert set(ph) == {"single", "double"} and np.all(ph[t > 0.6 + 1e-9] == "double")
    law = d["zmp_law_per_phase"]
    assert law["double"]["transfer"] == "linear" and law["single"]["name"] == "I"
    assert d["zmp_error_max"] < 1e-3 and d["repeatability_max"] < 1e-6
    assert len(d["vertical_moment"]) == len(t)
    # the twist's friction demand in both phases (double support: couple or torsion, the cheaper)
    assert all(x is not None for x in d["torsion_demand"])
    assert set(d["feet"]["twist_by"]) == {"", "couple", "torsion"}
    w = d["walk"]
    n = len(t)
    assert len(w["t"]) == 4 * (n - 1) + 1 and np.isclose(w["t"][-1], 4 * 0.75)
    assert w["stance_side"][0] == "right" and w["stance_side"][-1] == "left"
    zw = np.asarray(w["zmp_reference"])
    # continuous walk: no step bigger than the double-support transfer per sample (0.48 m / 7.5)
    assert np.max(np.linalg.norm(np.diff(zw[:, :2], axis=0), axis=1)) < 0.07
    assert np.isclose(zw[-1, 0], 4 * 0.4, atol=1e-9)  # ends on the fifth foot, 4 steps on


def test_double_support(client):
    r = client.post("/api/double-support", json={"zmp": [0.36, 0.135], "force": [20, 0, 700]})
    assert r.status_code == 200
    d = r.json()
    assert np.isclose(d["R_a"] + d["R_b"], 700) and np.isclose(d["R_a"], d["R_b"])
    r = client.post("/api/double-support", json={"zmp": [2, 0], "force": [0, 0, 700]})
    assert r.status_code == 422 and "enveloping polygon" in r.json()["detail"]
    r = client.post("/api/double-support", json={"zmp": [0.36, 0.135], "force": [600, 0, 700], "mu": 0.5})
    assert r.status_code == 422 and "friction" in r.json()["detail"]


def test_both_methods_compared_the_same_way(client):
    r = client.post("/api/synthesis", json={"model": "vukobratovic14", "zmp_law": "IV", "method": "both",
                                            "swing_foot": "flat"})
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["synergy"]["swing_foot"] == "flat"
    assert np.asarray(d["preview"]["q"]).shape == (76, 14)
    c = d["comparison"]
    assert c["semi_inverse"]["samples"] == c["preview_control"]["samples"]
    assert c["semi_inverse"]["max"] < 1e-3 < c["preview_control"]["max"] < 0.04
    assert c["preview_control"]["rms"] < 0.02 and len(d["preview"]["passes"]) == 2


def test_preview_corrections(client):
    r = client.post("/api/synthesis", json={"model": "vukobratovic14", "zmp_law": "I", "method": "preview",
                                            "preview_corrections": 0})
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["corrections"] == 0 and d["realise"] == "legs" and d["passes"][0]["rms"] > 0.05
    r = client.post("/api/synthesis", json={"model": "vukobratovic14", "zmp_law": "I", "method": "preview",
                                            "preview_corrections": 9})
    assert r.status_code == 422 and "corrections" in r.json()["detail"]


def test_delete_stops_a_running_synthesis(client, monkeypatch):
    from tests.job_helpers import cancel_while_running

    r, after, first = cancel_while_running(client, monkeypatch, "/api/synthesis",
                                           {"model": "vukobratovic14", "zmp_law": "II"}, "synth-del-1")
    assert r.status_code == 422 and r.json()["error"] == "cancelled", r.text
    assert after == [] and first < 1.0  # no further step ran after the DELETE


def test_model_and_zmp_law_are_required(client):
    for body, word in (({}, "model"), ({"model": "vukobratovic14"}, "zmp_law"), ({"zmp_law": "I"}, "model")):
        r = client.post("/api/synthesis", json=body)
        assert r.status_code == 422 and word in r.json()["detail"], r.json()


def test_double_support_zmp_must_be_on_the_ground(client):
    r = client.post("/api/double-support", json={"zmp": [0.36, 0.135, 5.0], "force": [0, 0, 700]})
    assert r.status_code == 422 and "on the ground" in r.json()["detail"]
    r = client.post("/api/double-support", json={"zmp": [1e300, 0.0], "force": [0, 0, 700]})
    assert r.status_code == 422 and len(r.json()["detail"]) < 300  # no 300-digit number


def test_double_support_absurd_feet_are_422_not_500(client):
    for foot in ({"center": [1e308, 0.0]}, {"center": [0.6, 0.2], "length": 1e308},
                 {"center": [0.6, -1e308]}, {"center": [0.6, 0.2], "width": 1e308}):
        r = client.post("/api/double-support", json={"zmp": [0.36, 0.135], "force": [0, 0, 700], "foot_b": foot})
        assert r.status_code == 422, r.text
        assert "foot" in r.json()["detail"] or "sole" in r.json()["detail"], r.text


def test_a_custom_law_of_thousands_of_pieces_is_422_at_once(client):
    t = [i * 1e-4 for i in range(5000)]
    r = client.post("/api/synthesis", json={"model": "vukobratovic14", "zmp_law": {"times": t, "dx": [0.0] * 5000}})
    assert r.status_code == 422 and "at most" in r.json()["detail"]


def test_preview_com_height_lets_a_slow_step_be_planned(client):
    body = {"model": "vukobratovic14", "zmp_law": "I", "method": "preview", "half_step": 1.5}
    r = client.post("/api/synthesis", json=body)
    assert r.status_code == 422 and "com_height" in r.json()["detail"]  # the hint names the knob
    r = client.post("/api/synthesis", json={**body, "preview_com_height": 0.7})
    assert r.status_code == 200, r.text
    d = r.json()
    assert len(d["t"]) == 151 and d["passes"][-1]["max"] < 0.04
    r = client.post("/api/synthesis", json={**body, "preview_com_height": 0.1})
    assert r.status_code == 422 and "com_height" in r.json()["detail"]


def test_passive_arms_offered_for_a_law_with_a_jump(client):
    """``"arms": "passive"``: the same half-step with unpowered arms; law IV jumps at 0.2 s (the
    problem is cut there); the trunk's frontal compensation changes by more than 1°, the reason
    it is offered."""
    body = {"model": "vukobratovic14", "zmp_law": "IV", "step_length": 0.4, "rate": 50, "arms": "passive"}
    r = client.post("/api/synthesis", json=body)
    assert r.status_code == 200, r.text
    pa = r.json()["passive_arms"]
    assert pa["offer"] is True and pa["trunk_frontal_change"] > np.deg2rad(1.0)
    assert np.asarray(pa["arms_passive"]).shape == (len(r.json()["t"]), 4)
