"""REST: /api/control/time-optimal and /api/control/simulate."""

from __future__ import annotations

import numpy as np
import pytest


def test_time_optimal_from_rest(client):
    r = client.post("/api/control/time-optimal", json={"dq": 0.2, "dq_dot": 0.0, "omega": 5.0})
    assert r.status_code == 200
    d = r.json()
    assert d["final_time"] == pytest.approx(2 * np.sqrt(0.2 / 5.0))
    assert d["switch_time"] == pytest.approx(np.sqrt(0.2 / 5.0))
    assert len(d["t"]) == len(d["dq"]) == len(d["dq_dot"]) == len(d["u"]) == 201
    assert d["dq"][-1] == 0.0 and set(np.round(d["u"][:-1], 9)) <= {5.0, -5.0}
    assert len(d["curve"]["dq"]) == len(d["curve"]["dq_dot"])


@pytest.mark.parametrize("body, word", [
    ({"dq": 0.2, "omega": 0.0}, "Ω"),
    ({"dq": 0.2, "omega": -1.0}, "Ω"),
    ({"dq": "x"}, "dq"),
    ({"dq": 0.1, "extra": 1}, "extra"),
    ({"dq": 1e308, "dq_dot": 0.0, "omega": 1.0}, "overflows"),
    ({"dq": 1.0, "dq_dot": 1e200, "omega": 1e-200}, "overflows"),
])
def test_time_optimal_bad_input(client, body, word):
    r = client.post("/api/control/time-optimal", json=body)
    assert r.status_code == 422
    assert word in r.json()["detail"]


def test_simulate_defaults_are_the_seed_example_with_progress(client):
    r = client.post("/api/control/simulate?job=ctl-test-1", json={})
    assert r.status_code == 200
    d = r.json()
    p = d["parameters"]
    assert p["omega_max"] == 5.0 and p["zmp_feedback"] and p["k_zmp"] == 0.5
    assert p["compensating_joint"] == "ankle" and p["disturbance"] == {"q15": 0.2} and p["half_step"] == 0.75
    N = len(d["t"])
    assert N == 751 and not d["tipped"]
    assert np.shape(d["dq"]) == (N, 20) and np.shape(d["zmp"]) == (N, 3)
    assert np.shape(d["zmp_deviation"]) == (N, 2)
    assert np.shape(d["currents"]) == (N, 8) and np.shape(d["inputs"]) == (N, 8)
    assert d["dq"][0][14] == pytest.approx(0.2)
    job = client.get("/api/jobs/ctl-test-1").json()
    assert job["state"] == "done" and job["fraction"] == 1.0


def test_simulate_tipping_and_decimation(client):
    r = client.post("/api/control/simulate", json={"omega_max": 7.0, "zmp_feedback": False, "every": 5})
    d = r.json()
    assert r.status_code == 200 and d["tipped"] and d["tip_edge"] == "heel"
    assert d["t"][-1] == pytest.approx(d["tip_time"])


def test_simulate_after_the_tip_and_the_readings(client):
    r = client.post("/api/control/simulate", json={"omega_max": 7.0, "zmp_feedback": False,
                                                   "stop_on_tip": False, "every": 10})
    d = r.json()
    assert r.status_code == 200 and d["tipped"] and d["t"][-1] > d["tip_time"] + 0.1
    assert max(d["foot_angle"]) > 1e-3 and "landed" in d["after_tip"]
    r = client.post("/api/control/simulate", json={"omega_max": 3.0, "acceleration": "commanded",
                                                   "local_on_compensating": False, "every": 50})
    p = r.json()["parameters"]
    assert r.status_code == 200 and p["acceleration"] == "commanded" and not p["local_on_compensating"]
    assert client.post("/api/control/simulate", json={"acceleration": "guess"}).status_code == 422


@pytest.mark.parametrize("body", [
    {"omega_max": 1e6}, {"k_zmp": -0.5}, {"compensating_joint": "knee"},
    {"disturbance": {"q3": 0.1}}, {"model": "vukobratovic14"}, {"omega_max": "fast"},
    {"T": 0.01}, {"every": 0},
])
def test_simulate_bad_parameters_answer_422_with_a_message(client, body):
    r = client.post("/api/control/simulate", json=body)
    assert r.status_code == 422
    assert isinstance(r.json()["detail"], str) and len(r.json()["detail"]) > 5


def test_delete_stops_a_running_simulation(client, monkeypatch):
    from tests.job_helpers import cancel_while_running

    r, after, first = cancel_while_running(client, monkeypatch, "/api/control/simulate", {}, "ctl-del-1")
    assert r.status_code == 422 and r.json()["error"] == "cancelled", r.text
    assert after == [] and first < 0.1  # stopped at its first progress report
