"""The single-support simulation of the 20-link biped and the seed's example 27.3.3.

The seed's statements (section 27.3.3) are held as assertions where they are properties of this
simulation; where they are not, the test states what the simulation does instead (and the
report says why).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from screwzmp.control.nominal import nominal_half_step
from screwzmp.control.simulation import ACTUATED_JOINTS, plant_for, sensor_forces, simulate_half_step
from screwzmp.errors import Cancelled, InvalidInputError, ModelError
from screwzmp.geometry import Plane, Wrench
from screwzmp.models import load_biped
from screwzmp.zmp import explicit_zmp
from screwzmp.zmp.sensors import HUMAN_LAYOUT, three_sensor_deviation, three_sensor_zmp

Q4, Q6, Q15 = 3, 5, 14  # seed-order indices of the ankle, hip and trunk (sagittal)


@pytest.fixture(scope="module")
def runs():
    """The six runs of the seed's example (Ω_max ∈ {3, 5, 7}, without and with ZMP feedback
    through the ankle, k_ZMP = 0.5) plus the undisturbed reference."""
    out = {}
    for fb in (False, True):
        for om in (3.0, 5.0, 7.0):
            out[fb, om] = simulate_half_step(omega_max=om, zmp_feedback=fb, k_zmp=0.5)
    out["none"] = simulate_half_step(disturbance={}, zmp_feedback=False)
    return out


def test_without_disturbance_the_biped_follows_its_nominal(runs):
    r = runs["none"]
    assert not r.tipped and r.t[-1] == pytest.approx(0.75)
    assert np.max(np.abs(r.dq)) < 1e-4
    assert np.max(np.abs(r.zmp_deviation)) < 1e-3
    assert np.max(np.abs(r.d_currents)) < 0.05 * np.max(np.abs(r.currents))


def test_the_zmp_of_the_simulation_is_the_zmp_of_its_motion(runs):
    """Two routes: the simulation's ZMP (from the joint wrench of its own RNEA) against the
    model's ground wrench and G's explicit ZMP (seed 001 eq. 15), sample by sample."""
    b = load_biped("vukobratovic20")
    r = runs[True, 5.0]
    f, m = b.ground_wrench_many(r.q[::50], r.v[::50], r.a[::50])
    for k, (fk, mk) in enumerate(zip(f, m)):
        z = explicit_zmp(Wrench(fk, mk), Plane.horizontal())
        np.testing.assert_allclose(z[:2], r.zmp[::50][k, :2], atol=1e-9)


def test_sensors_a_b_c_read_the_ground_wrench_and_eq_27_39_gives_the_zmp(runs):
    b = load_biped("vukobratovic20")
    r = runs[True, 3.0]
    # the three forces carry the vertical force and its moments
    np.testing.assert_allclose(r.sensors.sum(axis=1), r.normal_force, rtol=1e-12)
    np.testing.assert_allclose(three_sensor_zmp(*r.sensors.T, layout=HUMAN_LAYOUT)[:, :2], r.zmp[:, :2], atol=1e-12)
    # eq. 27.39 with the nominal readings: R_z Δx_meas = R_z x - R°_z x° (G's formula, vectorised)
    nom = nominal_half_step()
    qn, vn, an = nom(r.t)
    fn, mn = b.ground_wrench_many(qn, vn, an)
    Rn = sensor_forces(fn, mn)
    d = three_sensor_deviation(*(r.sensors - Rn).T, r.normal_force)[:, :2]
    np.testing.assert_allclose(d, r.zmp_measured_deviation, atol=1e-12)
    zn = np.stack([-mn[:, 1] / fn[:, 2], mn[:, 0] / fn[:, 2]], axis=1)
    lhs = r.normal_force[:, None] * d
    rhs = r.normal_force[:, None] * r.zmp[:, :2] - fn[:, 2:3] * zn
    np.testing.assert_allclose(lhs, rhs, atol=1e-9)


def test_fixed_step_rk4_agrees_with_an_adaptive_solver():
    """Re-integrate the first 120 ms with scipy's DOP853 under the same sampled inputs (the
    plant's own derivative, one solve per held sample)."""
    r = simulate_half_step(omega_max=5.0, zmp_feedback=True)
    pl = plant_for(nominal_half_step())
    rd = pl.new_data()
    n = pl.n
    back = pl.from_output  # output order -> plant order
    si = pl.seed_index
    x = np.r_[r.q[0, si], r.v[0, si], r.currents[0, back]]
    K = 120
    for k in range(K):
        sol = solve_ivp(lambda _, y, u: pl.derivative(rd, y, u), (r.t[k], r.t[k + 1]), x,
                        method="DOP853", rtol=1e-10, atol=1e-12, args=(r.inputs[k, back],))
        x = sol.y[:, -1]
    assert np.max(np.abs(x[:n] - r.q[K, si])) < 1e-6
    assert np.max(np.abs(x[2 * n:] - r.currents[K, back])) < 1e-3 * np.max(np.abs(r.currents[K]))


def test_seed_fig_27_23_local_feedback_only(runs):
    """Seed: with local feedback only, the trunk deviation converges; the ankle and hip
    deviations stay very small. Here: true for Ω_max = 3 rad/s². For Ω_max = 5 and 7 the trunk's
    recovery torque pushes the ZMP beyond the heel within milliseconds: the foot tips (the seed
    reports no tipping; it does not say whether its simulation checked the sole's edges)."""
    r = runs[False, 3.0]
    assert not r.tipped
    assert np.max(np.abs(r.dq[:, Q15])) == pytest.approx(0.2, abs=1e-3)
    assert abs(r.dq[-1, Q15]) < 5e-3
    assert np.max(np.abs(r.dq[:, Q4])) < 2e-3 and np.max(np.abs(r.dq[:, Q6])) < 2e-3
    for om in (5.0, 7.0):
        t = runs[False, om]
        assert t.tipped and t.tip_edge == "heel" and t.tip_time < 0.05


def test_seed_fig_27_23_read_as_the_gains_k1_to_k3_and_k5_without_force_feedback():
    """Another reading of "only local feedback gains": eq. 27.37 without the k4 ΔP term (the
    measured joint torque). At Ω_max = 5 this matches the seed's words best: the trunk converges,
    the hip drifts a little (~0.01 rad) and comes back, the ankle does not move, no tipping. At
    Ω_max = 3 the trunk's gravity load (|f2 ΔP| ≈ 3.6 rad/s² of "lost" acceleration) exceeds the
    bound and the trunk falls further back instead of converging."""
    r = simulate_half_step(omega_max=5.0, zmp_feedback=False, force_feedback=False)
    assert not r.tipped
    assert abs(r.dq[-1, Q15]) < 5e-3
    assert 1e-3 < np.max(np.abs(r.dq[:, Q6])) < 0.03
    assert np.max(np.abs(r.dq[:, Q4])) < 1e-3
    slow = simulate_half_step(omega_max=3.0, zmp_feedback=False, force_feedback=False)
    assert slow.dq[-1, Q15] > 0.3


def test_seed_fig_27_24_zmp_feedback_through_the_ankle(runs):
    """Seed: with ZMP feedback through the ankle (k_ZMP = 0.5) the ZMP deviation is about 1 cm and
    the other joints are little affected. Here: the feedback reduces the ZMP deviation and keeps
    the biped on its foot for Ω_max = 3 and 5 rad/s² (5 tipped without it); the mean deviation
    is 2-4 cm, not 1 cm; the trunk still converges and the hip is unaffected; the ankle moves by
    about 0.02 rad (it gives up some of its tracking, as the seed says it may)."""
    for om in (3.0, 5.0):
        local, fb = runs[False, om], runs[True, om]
        assert not fb.tipped
        assert fb.summary()["mean_zmp_deviation"] < 0.045
        assert fb.summary()["mean_zmp_deviation"] < local.summary()["mean_zmp_deviation"]
        assert abs(fb.dq[-1, Q15]) < 5e-3
        assert np.max(np.abs(fb.dq[:, Q6])) < 2e-3
        assert 0.005 < np.max(np.abs(fb.dq[:, Q4])) < 0.05
    assert runs[True, 7.0].tipped  # at 7 rad/s² the k_ZMP = 0.5 feedback is not enough


def test_a_stronger_zmp_gain_holds_the_zmp_near_its_nominal():
    r = simulate_half_step(omega_max=7.0, zmp_feedback=True, k_zmp=1.0)
    assert not r.tipped
    assert r.summary()["mean_zmp_deviation"] < 0.01


def test_the_hip_can_compensate_too():
    r = simulate_half_step(omega_max=5.0, zmp_feedback=True, compensating_joint="hip")
    assert not r.tipped
    assert r.parameters["compensating_joint_name"] == "q6"


def test_tipping_is_reported_and_the_simulation_stops_there(runs):
    r = runs[False, 7.0]
    assert r.margin[-1] <= 0 and np.all(r.margin[:-1] > 0)
    assert r.t[-1] == pytest.approx(r.tip_time)
    x = r.zmp[-1, 0]
    assert x <= -load_biped("vukobratovic20").sole["heel"] + 1e-12
    s = r.summary()
    assert s["tipped"] and s["tip_edge"] == "heel"


def test_the_literal_bang_bang_law_chatters_the_zmp_off_the_sole():
    r = simulate_half_step(omega_max=3.0, zmp_feedback=False, law="bang-bang")
    assert r.tipped and r.tip_time < 0.02


def test_progress_and_cancel():
    calls = []
    simulate_half_step(omega_max=3.0, progress=lambda f, m: calls.append(f))
    assert calls[-1] == 1.0 and len(calls) >= 10 and calls == sorted(calls)

    def cancel(f, m):
        if f > 0.2:
            raise Cancelled("stop")

    with pytest.raises(Cancelled):
        simulate_half_step(omega_max=3.0, progress=cancel)


@pytest.mark.parametrize("kw", [
    {"omega_max": 0.0}, {"omega_max": float("nan")}, {"k_zmp": -1.0}, {"half_step": 10.0},
    {"compensating_joint": "knee"}, {"disturbance": {"q3": 0.1}}, {"disturbance": {"q15": 2.0}},
    {"law": "fuzzy"}, {"dt": 0.1},
])
def test_bad_parameters_are_refused_with_a_message(kw):
    with pytest.raises(InvalidInputError) as e:
        simulate_half_step(**kw)
    assert len(e.value.message) > 10


def test_other_models_are_refused():
    with pytest.raises(ModelError):
        simulate_half_step(model="vukobratovic14")


def test_the_other_joints_never_reach_their_bound_and_the_foot_need_not_slip(runs):
    """Ω_max is the seed's knob for the ankle and the trunk; the bound of the other joints does
    not matter here (they never saturate), and the contact needs little friction."""
    a = simulate_half_step(omega_max=5.0, omega_other=2.0)
    b = simulate_half_step(omega_max=5.0, omega_other=20.0)
    np.testing.assert_allclose(a.dq, b.dq, atol=1e-6)
    for r in runs.values():
        assert np.max(r.friction_ratio) < 0.3


def test_result_shapes(runs):
    r = runs[True, 3.0]
    N = len(r.t)
    assert r.q.shape == (N, 20) and r.zmp.shape == (N, 3) and r.zmp_deviation.shape == (N, 2)
    assert r.currents.shape == (N, len(ACTUATED_JOINTS)) and r.inputs.shape == (N, 8)
    d = r.as_dict()
    assert d["joints"] == list(ACTUATED_JOINTS) and "summary" in d
