"""Lesson 9 widgets: lyapunov_region and aggregation_test (update() and the route)."""

from __future__ import annotations

import numpy as np
import pytest

from app.widgets import get_widget
from screwzmp.stability import seed_example as se


def _numbers(out):
    return {n.id: n.value for n in out.numbers}


def test_lyapunov_region_states():
    w = get_widget("lyapunov_region")
    out = w.update(w.validate({"sub": "1", "dev": 0.044}, {}), {})
    n = _numbers(out)
    assert n["Pi"] > 0 and 0 < n["rate"] <= n["Pi"] + 1e-9
    assert n["reach"] <= 0.044 + 1e-9
    # the decoupled trajectory stays inside the edge V = V_o and under e^{-Π t}
    decay = next(p for p in out.plots if p.id == "decay")
    v, bound = np.asarray(decay.data[0]["y"]), np.asarray(decay.data[1]["y"])
    assert np.all(v <= bound + 1e-9) and v[0] == pytest.approx(1.0)
    assert out.scene and "limited by" in out.message
    assert n["cond"] >= 1 and n["reach_v"] > 0
    comp_out = w.update(w.validate({"sub": "8", "dev": 0.01}, {}), {})
    comp = _numbers(comp_out)
    assert comp["reach"] <= 0.01 + 1e-9 and comp["cond"] > 1e6  # the needle-shaped composite
    assert 1e6 < comp["cond_floor"] <= comp["cond"]  # ... and no H of its loop could be round
    assert "needle" in comp_out.message


def test_a_stable_subsystem_keeps_its_region_when_another_loop_is_unstable():
    """At p = 10 1/s the stance hip's loop (S2) is unstable, so the aggregation test cannot
    start; the stance knee (S1) is stable and still has its own H_1 (eq. 27.70) and region."""
    from screwzmp.stability import analyse

    r = analyse(laws=[1], powered_degree=10.0, samples=0, groups="seed", decomposition="loaded")
    law = r.law(1)
    by_name = {s.subsystem.name.split()[0]: s for s in law.subsystems}
    assert not law.applicable and law.test is None and "S2" in law.reason
    s1, s2 = by_name["S1"], by_name["S2"]
    assert s2.H is None and s2.limited_by == "unstable" and s2.pole_degree < 0
    assert s1.H is not None and s1.pole_degree > 0 and np.isfinite(s1.V0) and s1.V0 > 0
    # H_1 is a Lyapunov function of the decoupled loop: Ãᵀ H + H Ã is negative definite
    Q = s1.A_cl.T @ s1.H + s1.H @ s1.A_cl
    assert np.max(np.linalg.eigvalsh(0.5 * (Q + Q.T))) < 0


def test_an_unstable_subsystem_is_shown_not_refused():
    w = get_widget("lyapunov_region")
    out = w.update(w.validate({"sub": "2", "omega": 10.0}, {}), {})
    n = _numbers(out)
    assert n["Pi"] > 0 and max(n["poles"]) > 0  # max Re σ, positive
    assert out.scene and "no Lyapunov function exists" in out.message
    grow = next(p for p in out.plots if p.id == "grow")
    y = np.abs(np.asarray(grow.data[0]["y"]))
    env = np.asarray(grow.data[1]["y"])
    assert y.max() > 5 * y[0]  # the deviation grows
    # along the unstable mode σ ± iω: |Δq(t)| = e^{σt}|cos(ωt + φ)|·|v_q| stays under the
    # envelope e^{σt}|v_q| and reaches it
    assert np.all(y <= env + 1e-12) and y.max() > 0.9 * env[-1] * np.exp(-max(n["poles"]) * 0.35)
    stable = w.update(w.validate({"sub": "1", "omega": 10.0}, {}), {})
    assert "limited by" in stable.message and _numbers(stable)["V0"] > 0


def test_aggregation_widget_seed_pass_and_fail():
    w = get_widget("aggregation_test")
    ok = w.update(w.validate({"source": "seed", "law": "3"}, {}), {})
    n = _numbers(ok)
    assert n["proven"] == "yes" and n["rate"] > 0
    np.testing.assert_allclose(n["GV0"][7], se.GV0_TABLE_27_4[2][7], rtol=0.05)
    # shrink the composite's region: its own restoring term shrinks, the coupling stays
    bad = w.update(w.validate({"source": "seed", "law": "3", "sub": "8", "region": 0.6}, {}), {})
    nb = _numbers(bad)
    assert nb["proven"] == "not proven" and "NOT PROVEN" in bad.message
    assert nb["GV0"][7] > 0 and np.all(np.asarray(nb["GV0"][:7]) < 0)
    assert nb["smaller"] is not None  # G is Hurwitz: smaller regions would pass
    # a softer local loop of S8* fails too
    soft = _numbers(w.update(w.validate({"source": "seed", "law": "3", "gain": 0.5}, {}), {}))
    assert soft["proven"] == "not proven"


def test_aggregation_widget_model_and_route(client):
    w = get_widget("aggregation_test")
    out = w.update(w.validate({"source": "model", "law": "1"}, {}), {})
    n = _numbers(out)
    assert n["eig"] < 0 and n["proven"] == "not proven" and "stable" in out.message
    # no β printed for a failed test, the β_i keep their signs, cond(H_i) beside the verdict
    assert isinstance(n["rate"], str) and "no result" in n["rate"]
    assert np.all((np.asarray(n["beta_i"]) <= 0) == (np.asarray(n["GV0"]) >= 0))
    assert len(n["cond"]) == 8 and "cond(H_i)" in out.message
    # the row of S8* cannot pass: its own block of the full loop is unstable (G_88 ≥ that)
    assert n["block"][7] > 0 and "whatever H is chosen" in out.message
    heat = next(p for p in out.plots if p.id == "G")
    z = np.asarray(heat.data[0]["z"], dtype=float)
    assert np.nanmin(z) < 0 < np.nanmax(z)  # the signs of G are kept
    r = client.post("/api/widgets/aggregation_test", json={"values": {"law": "2"}, "params": {}})
    assert r.status_code == 200 and r.json()["plots"]
    r = client.post("/api/widgets/aggregation_test", json={"values": {"gain": 9.0}, "params": {}})
    assert r.status_code == 422
    r = client.post("/api/widgets/lyapunov_region", json={"values": {"sub": "9"}, "params": {}})
    assert r.status_code == 422


def test_aggregation_widget_grouped_model_proves_law_1():
    """The analysis's default decomposition (the stance chain grouped): the test passes, β is
    printed, every row's arrow points up, cond(H_i) of the four subsystems beside the verdict."""
    w = get_widget("aggregation_test")
    out = w.update(w.validate({"source": "grouped", "law": "1"}, {}), {})
    n = _numbers(out)
    assert n["proven"] == "yes" and n["rate"] > 0 and n["eig"] < 0
    assert len(n["cond"]) == 4 and "cond(H_i)" in out.message and "NOT PROVEN" not in out.message
    assert np.all(np.asarray(n["cond_floor"]) <= np.asarray(n["cond"]) * (1 + 1e-9))
    assert np.all(np.asarray(n["GV0"]) < 0) and np.all(np.asarray(n["block"]) < 0)
    bars = next(p for p in out.plots if p.id == "beta")
    assert bars.data[0]["x"][0].startswith("S1+S2+S3+S7+S8*")


def test_the_plotted_free_response_is_the_matrix_exponential():
    """The widget's trajectory (one e^{AΔt}, then steps) against e^{A t_k} x0 at every t_k."""
    from scipy.linalg import expm

    from app.widgets.lyapunov_region import _analysis, _free_response

    A = _analysis(1, 1, 100.0, 0.03, 5.0).A_cl
    x0 = np.array([0.01, -0.2, 0.5])
    t = np.linspace(0.0, 0.3, 301)
    want = np.array([expm(A * tk) @ x0 for tk in t])
    np.testing.assert_allclose(_free_response(A, x0, t), want, rtol=0, atol=1e-12)
