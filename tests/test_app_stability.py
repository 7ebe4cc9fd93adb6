"""REST routes of the stability area: composite, aggregation, analyse (with progress), seed."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.stability import seed_example as se

M1 = {"a22": -3.0, "a23": 0.13, "a32": -1e5, "a33": -450.0, "b": 2000.0, "f": -7e-4}


def test_composite_reproduces_the_seed(client):
    body = {"c0": 0.882, "f_n": 0.01387, "d1": [-80, -10, 0], "d2": [300, 100], "actuator": M1}
    r = client.post("/api/stability/composite", json=body)
    assert r.status_code == 200
    out = r.json()
    np.testing.assert_array_equal(out["A"], se.A_Z8_PRINTED)
    assert np.array(out["F"]).shape == (5, 2) and out["F"][3][1] == -7e-4
    assert out["B"] == [0, 0, 0, 0, 2000]
    r2 = client.post("/api/stability/composite", json={**body, "actuator": "M1"})
    assert r2.json()["A"] == out["A"]


@pytest.mark.parametrize("law", [0, 1])
def test_aggregation_on_table_27_4(client, law):
    V = [2.055, 0.6507, 0.4256, 0.1545, 0.7517, 0.7395, 0.1814, 0.3552]
    r = client.post("/api/stability/aggregation", json={"G": se.G_TABLE_27_4[law].tolist(), "V0": V})
    assert r.status_code == 200
    out = r.json()
    assert out["stable"] is True and out["shrinkage_rate"] > 0
    np.testing.assert_allclose(out["GV0"], se.GV0_TABLE_27_4[law], rtol=3e-3, atol=0.02)
    np.testing.assert_allclose(out["beta"], se.ETA_TABLE_27_4[law], rtol=3e-3)


def test_aggregation_not_proven_is_not_unstable(client):
    r = client.post("/api/stability/aggregation", json={"G": [[-1, 2], [0.1, -1]], "V0": [1, 1]})
    out = r.json()
    assert out["stable"] is False and out["failing"] == [1]
    assert "NOT PROVEN" in out["verdict"] and "not mean" in out["verdict"]
    Vs = np.array(out["proven_levels"])  # smaller regions that pass
    assert np.all(np.array([[-1, 2], [0.1, -1]]) @ Vs < 0) and np.all(Vs <= 1 + 1e-12)


@pytest.mark.parametrize(
    "body,word",
    [
        ({"G": [[-1, 0], [0]], "V0": [1, 1]}, "same length"),
        ({"G": [[-1, 0, 0], [0, -1, 0]], "V0": [1, 1]}, "square"),
        ({"G": [[-1, 0], [0, -1]], "V0": [1, 0]}, "positive"),
        ({"G": [[-1, 0], [0, -1]], "V0": [1, 1, 1]}, "one level"),
        ({"G": [[-1, -1], [0, -1]], "V0": [1, 1]}, "≥ 0"),
    ],
)
def test_aggregation_bad_input(client, body, word):
    r = client.post("/api/stability/aggregation", json=body)
    assert r.status_code == 422 and word in r.json()["detail"]


def test_composite_bad_input(client):
    body = {"c0": 0.882, "f_n": 0.0, "d1": [-80, -10, 0], "d2": [300, 100], "actuator": M1}
    r = client.post("/api/stability/composite", json=body)
    assert r.status_code == 422 and "f̄_N" in r.json()["detail"]
    r = client.post("/api/stability/composite", json={**body, "f_n": 0.01, "d1": [1, 2]})
    assert r.status_code == 422


def test_analyse_with_progress(client):
    r = client.post("/api/stability/analyse?job=stab-1", json={"laws": [1, 3], "samples": 20})
    assert r.status_code == 200
    out = r.json()
    assert [law["law"] for law in out["laws"]] == [1, 3]
    for law in out["laws"]:
        assert isinstance(law["stable"], bool) and "verdict" in law
        m = len(law["groups"])
        assert len(law["subsystems"]) == m and len(law["V0"]) == m
        assert sorted(k for g in law["groups"] for k in g) == list(range(1, 9))
        # cond(H_i) beside every verdict; β only when the test passes
        assert all(np.isfinite(s["condition_number"]) and s["condition_number"] >= 1
                   for s in law["subsystems"])
        assert (law["shrinkage_rate"] is None) == (not law["stable"])
        assert np.all((np.array(law["beta"]) <= 0) == (np.array(law["GV0"]) >= 0))
    assert "not 'unstable'" in out["sufficient_only"]
    job = client.get("/api/jobs/stab-1").json()
    assert job["state"] == "done" and job["fraction"] == 1.0


def test_analyse_bad_input(client):
    r = client.post("/api/stability/analyse", json={"dt": -0.1})
    assert r.status_code == 422 and "dt" in r.json()["detail"]
    r = client.post("/api/stability/analyse", json={"laws": [5]})
    assert r.status_code == 422
    r = client.post("/api/stability/analyse", json={"gains": {"1": [1.0, 2.0]}})
    assert r.status_code == 422 and "gains" in r.json()["detail"]


def test_seed_example_route(client):
    out = client.get("/api/stability/seed-example").json()
    assert out["A_z8"] == se.A_Z8_PRINTED.tolist()
    rd = {r["c0"]: r for r in out["composite_readings"]}
    assert rd[0.882]["max_relative_error"] < 0.01 < rd[8.82]["max_relative_error"]
    np.testing.assert_allclose(out["laws"][0]["V0_implied"][:2], [2.055, 0.6507], rtol=2e-3)


@pytest.mark.parametrize(
    "body,word",
    [
        ({"composite_poles": [1, -1, -2, -3, -4]}, "negative real parts"),
        ({"composite_poles": [-1, -1, -1, -1, -1]}, "pole placement"),
        ({"d1": [1, 0, 0]}, "seed"),
        ({"powered_degree": -1}, "powered_degree"),
        ({"subsystem_degrees": {"2": 1e9}}, "subsystem_degrees"),
        ({"deviations": [[0.1, 0.2]] + [0.1] * 6 + [[0.01, 0.07]]}, "first seven"),
        ({"deviations": [0.1] * 8}, "eighth"),
        ({"groups": [[1, 2], [3]]}, "partition"),
        ({"groups": [[1, 1, 2, 3, 4, 5, 6, 7, 8]]}, "partition"),
    ],
)
def test_analyse_refuses_with_a_sentence(client, body, word):
    r = client.post("/api/stability/analyse", json={"samples": 0, **body})
    assert r.status_code == 422 and word in r.json()["detail"]


def test_aggregation_overflow_is_422(client):
    r = client.post("/api/stability/aggregation",
                    json={"G": [[-1e308, 1e308], [1e308, -1e308]], "V0": [1e308, 1e308]})
    assert r.status_code == 422 and "overflow" in r.json()["detail"]


def test_delete_stops_a_running_analysis(client, monkeypatch):
    from tests.job_helpers import cancel_while_running

    r, after, first = cancel_while_running(client, monkeypatch, "/api/stability/analyse",
                                           {"laws": [1, 2, 3], "samples": 20}, "stab-del-1")
    assert r.status_code == 422 and r.json()["error"] == "cancelled", r.text
    assert after == [] and first < 0.2


@pytest.mark.parametrize("field", ["dt", "omega", "zeta", "k_zmp"])
def test_analyse_huge_parameters_are_422_not_500(client, field):
    r = client.post("/api/stability/analyse", json={"laws": [1], "samples": 5, field: 1e308})
    assert r.status_code == 422 and "at most" in r.json()["detail"], r.text


def test_default_analysis_proves_law_1(client):
    """POST /api/stability/analyse with {} is the analysis that proves law 1 (issue 13)."""
    r = client.post("/api/stability/analyse", json={})
    assert r.status_code == 200
    out = r.json()
    law = next(x for x in out["laws"] if x["law"] == 1)
    assert law["stable"] is True and law["shrinkage_rate"] > 0
    assert all(v < 0 for v in law["GV0"])
    assert law["groups"] == [[1, 2, 3, 7, 8], [4], [5], [6]]
    assert out["parameters"]["decomposition"] == "block"
    for s in law["subsystems"]:
        assert s["condition_number"] >= 1 and max(s["poles_real"]) < 0
        assert s["reach"] is not None and s["V0"] <= s["V0_allowed"] * (1 + 1e-12)
    assert "asymptotically stable" in law["verdict"] and "cond(H_i)" in law["verdict"]
    chain = law["subsystems"][0]
    assert abs(chain["reach"]["Δq2"] - 0.01) < 1e-6  # the foot edge's allowed ±0.01 rad
