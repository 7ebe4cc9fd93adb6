"""The full analysis of the nine-DOF sagittal biped (seed 000, 27.4.3 from first principles).

Cross-checks, not restatements: the aggregation verdict against the eigenvalues of the full
linearised closed loop (a proven law must be stable; a decoupled block that is unstable in the
full loop makes its row of G fail whatever H is chosen); the eigenvalue verdict against a
simulation of the exact nonlinear mechanism (pinocchio) from a small disturbance; the
Lyapunov matrices against their own equation; the reported regions against the limits.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from screwzmp.errors import Cancelled, InvalidInputError, ScrewZmpError, SolverError
from screwzmp.stability import analyse
from screwzmp.stability import seed_example as se
from screwzmp.stability.analysis import (
    AnalysisParameters,
    build_model,
    closed_loop_rhs,
    design_local_gains,
    global_feedback,
    open_loops,
)
from screwzmp.stability.gain_design import local_feedback_matrix


@pytest.fixture(scope="module")
def result():
    return analyse(samples=60)


@pytest.fixture(scope="module")
def local_design():
    return analyse(samples=0, gain_design="local")


def test_composite_subsystem_from_the_model(result):
    c = result.composite
    # f̄_N = 1/H_NN of the 20-link model: 1/93.0 (the seed's own model: 0.01387 = 1/72.1)
    assert c["f_n"] == pytest.approx(1 / 93.02, rel=1e-3)
    assert c["c0"] == pytest.approx(c["dc0_locked"], rel=2e-3)
    s8 = analyse(laws=[3], samples=0, groups="seed").law(3).subsystems[7].subsystem
    assert s8.composite and s8.A.shape == (5, 5) and s8.joints == ("q2", "q4")
    # D1 on the ankle state: rotating the ankle tips the body like the pendulum itself
    assert c["D1"][0] == pytest.approx(c["c0"], rel=0.2)


def test_verdicts_agree_with_the_linearised_loop(result):
    for law in result.laws:
        t = law.test
        if t is not None and t.stable:
            assert law.closed_loop_max_real < 0  # the sufficient test never proves an unstable loop
            assert t.shrinkage_rate > 0
        else:
            assert "NOT PROVEN" in law.verdict and "not mean" in law.verdict
            assert t is None or t.shrinkage_rate is None  # no β printed for a failed test
            d = law.as_dict()
            assert d["shrinkage_rate"] is None
        # G_ii ≥ max Re λ of subsystem i's own block of the full loop, whatever H_i (module text)
        if t is not None:
            assert np.all(np.diag(t.G) >= np.array(law.block_abscissa) - 1e-6 * np.abs(np.diag(t.G)))


def test_full_loop_design_stabilises_every_law_where_the_local_one_did_not(result, local_design):
    """The earlier per-subsystem design leaves laws 2 and 3 unstable (the foot rocks on its
    edge); the gains designed on the 26-state loop make all three stable by the eigenvalues."""
    old = {law.law: law.closed_loop_max_real for law in local_design.laws}
    new = {law.law: law.closed_loop_max_real for law in result.laws}
    assert old[1] < 0 < old[2] < old[3]
    assert max(new.values()) < -1.0
    # the composite's refinement did improve (or keep) the spectral abscissa it reports
    for law in result.laws:
        assert any("refined by Nelder-Mead" in d for d in law.design)


def _simulate(law, gain_design, x_dev, t_end=1.0):
    params = AnalysisParameters.create((law,), gain_design=gain_design, samples=0)
    model = build_model(params)
    fb = global_feedback(model, params)
    A_open, _ = open_loops(fb, law)
    K, _ = design_local_gains(model, params, A_open)
    f = closed_loop_rhs(fb, law, K)
    A = A_open[0] - local_feedback_matrix([s.B for s in model.subs], K)
    x0 = np.zeros(26)
    for idx, v in x_dev.items():
        x0[idx] = v
    sol = solve_ivp(f, (0.0, t_end), x0, method="Radau", rtol=1e-6, atol=1e-11, max_step=0.05)
    return sol, A


@pytest.mark.parametrize("law, design, decays", [(1, "full", True), (3, "local", False)])
def test_nonlinear_simulation_agrees_with_the_eigenvalues(law, design, decays):
    """Exact multibody + motor model (pinocchio) from Δq15 (trunk) = 1e-4 rad, Δq2 = 2e-5 rad:
    a linearly stable law returns (after a transient growth the linearisation predicts too),
    the unstable one (local design, law 3: max Re λ ≈ +26 1/s) runs away."""
    from scipy.linalg import expm

    from screwzmp.stability.mechanism import _layout

    L = _layout()
    t_end = 3.0 if decays else 0.3
    sol, A = _simulate(law, design, {L.q_idx["q15"]: 1e-4, L.q_idx["q2"]: 2e-5}, t_end=t_end)
    qi = [L.q_idx[j] for j in L.q_idx]
    start, end = np.abs(sol.y[qi, 0]).max(), np.abs(sol.y[qi, -1]).max()
    assert sol.success
    if decays:  # in the linear range all along: the linearisation is the same trajectory
        peak = np.abs(sol.y[qi]).max()
        for k in np.linspace(0, len(sol.t) - 1, 6).astype(int):
            lin = expm(A * sol.t[k]) @ sol.y[:, 0]
            np.testing.assert_allclose(sol.y[qi, k], lin[qi], atol=0.01 * peak)
        assert end < 0.1 * start
    else:
        assert end > 10 * start


def test_lyapunov_matrices_solve_their_equations_and_regions_respect_the_limits(result):
    law = result.law(1)
    for r, s in enumerate(law.subsystems):
        assert s.pole_degree > 0 and 0 < s.rate <= s.pole_degree * (1 + 1e-6)
        # ÃᵀH + HÃ ≤ -2·rate·H: the decay V̇ ≤ -rate V the test uses (eqs. 27.68, 27.70)
        R = s.A_cl.T @ s.H + s.H @ s.A_cl + 2 * s.rate * s.H
        D = np.diag(s.scales)
        assert np.linalg.eigvalsh(D @ R @ D).max() <= 1e-7 * np.abs(D @ s.H @ D).max()
        assert np.isfinite(s.condition_number) and s.condition_number >= 1
        dev = np.concatenate([np.atleast_1d(se.DEVIATIONS_PRINTED[k - 1]) for k in law.groups[r]])
        assert len(dev) == len(s.subsystem.angle_index)
        for a_idx, d in zip(s.subsystem.angle_index, dev):
            assert s.reach[a_idx] <= d * (1 + 1e-9)
        assert s.as_dict()["condition_number"] == s.condition_number


def test_optimised_lyapunov_choice_is_no_worse_than_the_balanced_one():
    opt = analyse(laws=[1], samples=0)
    bal = analyse(laws=[1], samples=0, lyapunov="balanced")
    assert opt.law(1).linear_perron <= bal.law(1).linear_perron * (1 + 1e-9)


def test_smaller_allowed_deviation_shrinks_the_region():
    devs = list(se.DEVIATIONS_PRINTED)
    devs[0] = 0.0001  # S1 (stance knee) only a tenth of a milliradian: its region shrinks
    small = analyse(laws=[3], samples=0, deviations=devs, lyapunov="balanced",
                    groups="seed", decomposition="loaded").law(3).subsystems[0]
    big = analyse(laws=[3], samples=0, lyapunov="balanced", groups="seed",
                  decomposition="loaded").law(3).subsystems[0]
    assert small.reach[0] <= 0.0001 * (1 + 1e-9) < big.reach[0]
    assert small.limited_by.startswith("|Δq5|")


def test_seed_decomposition_with_the_seed_vectors():
    r = analyse(laws=[3], samples=0, decomposition="seed", d1=se.COMPOSITE_D1, d2=se.COMPOSITE_D2,
                groups="seed")
    s8 = r.law(3).subsystems[7].subsystem
    np.testing.assert_array_equal(s8.A[1, 2:], se.COMPOSITE_D1)
    np.testing.assert_array_equal(s8.A[3, :2], se.COMPOSITE_D2)


def test_progress_and_cancel():
    seen = []
    analyse(laws=[1], samples=10, progress=lambda f, m: seen.append(f))
    assert seen[0] == 0.0 and seen[-1] == 1.0 and seen == sorted(seen)

    def cancel(f, m):
        if f > 0.1:
            raise Cancelled("stop")

    with pytest.raises(Cancelled):
        analyse(laws=[1], samples=10, progress=cancel)


@pytest.mark.parametrize(
    "kw",
    [{"laws": [4]}, {"dt": 0.0}, {"omega": -1}, {"deviations": [0.1] * 7},
     {"deviations": [0.1] * 7 + [(0.1, -0.1)]}, {"gains": {9: [1, 2, 3]}},
     {"gains": {1: [1, 2]}}, {"decomposition": "other"}, {"samples": -1},
     {"gain_design": "magic"}, {"lyapunov": "best"}, {"powered_degree": -3},
     {"subsystem_degrees": {8: 10.0}}, {"no_such_parameter": 1},
     {"groups": [[1, 2, 3], [4, 5, 6, 7]]}, {"groups": [[1, 2, 3, 4, 5, 6, 7, 8], []]},
     {"groups": "finest"}, {"groups": [["a"]]}],
)
def test_bad_input(kw):
    with pytest.raises(InvalidInputError):
        analyse(**{"samples": 0, **kw})


@pytest.mark.parametrize("kw, word", [(dict(dt=1e308), "dt"), (dict(omega=1e308), "omega"),
                                      (dict(zeta=1e308), "zeta"), (dict(k_zmp=1e308), "k_zmp"),
                                      (dict(powered_degree=1e308), "powered_degree")])
def test_parameters_that_overflow_are_refused_with_their_range(kw, word):
    with pytest.raises(InvalidInputError, match=f"{word} must be at most"):
        analyse(laws=[1], samples=5, **kw)


def test_extreme_but_allowed_gains_fail_as_solver_errors_not_crashes():
    """ω = 10⁴ rad/s: H of law 1 is positive definite only to round-off (Cholesky fails)."""
    for law in (1, 2, 3):
        try:
            analyse(laws=[law], samples=5, dt=1.0, omega=1e4, zeta=1e3, k_zmp=1e3, gain_design="local")
        except ScrewZmpError as exc:
            assert isinstance(exc, (SolverError, InvalidInputError)) and exc.message


@pytest.mark.parametrize("kw, word", [
    (dict(deviations=[1e-300] + [0.1] * 6 + [[0.1, 0.1]]), "between"),
    (dict(deviations=[0.1] * 7 + [[1e9, 0.1]]), "between"),
    (dict(omega=1e-300), "at least"),
])
def test_deviations_and_bandwidth_out_of_range_are_refused(kw, word):
    with pytest.raises(InvalidInputError, match=word):
        analyse(laws=[2], samples=0, **kw)


def test_progress_is_reported_per_nominal_while_sampling_so_cancel_is_prompt():
    from screwzmp.control.nominal import nominal_half_step

    nom = nominal_half_step()
    q, v, a = nom(np.linspace(0.0, nom.T, 3))
    seen = []
    analyse(laws=[2], samples=20, nominal=list(zip(q, v, a)), progress=lambda f, m: seen.append((f, m)))
    fr = [f for f, _ in seen]
    assert fr == sorted(fr) and fr[-1] == 1.0
    assert sum("sampled states, nominal" in m for _, m in seen) == 3
