"""The full analysis of the nine-DOF sagittal biped (seed 000, 27.4.3 from first principles).

What is asserted is what is robust: the verdict logic (a proven law must be stable by the
eigenvalues of its linearised closed loop; a failed test is reported as NOT PROVEN), the
composite subsystem built from the model, the ordering of the three laws by the eigenvalue
check, progress and cancellation. The numbers themselves are tabulated in the report.
"""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.errors import Cancelled, InvalidInputError, ScrewZmpError, SolverError
from screwzmp.stability import analyse
from screwzmp.stability import seed_example as se


@pytest.fixture(scope="module")
def result():
    return analyse(samples=60)


def test_composite_subsystem_from_the_model(result):
    c = result.composite
    # f̄_N = 1/H_NN of the 20-link model: 1/93.0 (the seed's own model: 0.01387 = 1/72.1)
    assert c["f_n"] == pytest.approx(1 / 93.02, rel=1e-3)
    assert c["c0"] == pytest.approx(c["dc0_locked"], rel=2e-3)
    s8 = result.law(3).subsystems[7].subsystem
    assert s8.composite and s8.A.shape == (5, 5) and s8.joints == ("q2", "q4")
    # D1 on the ankle state: rotating the ankle tips the body like the pendulum itself
    assert c["D1"][0] == pytest.approx(c["c0"], rel=0.2)


def test_verdicts_are_consistent_with_the_linearised_loop(result):
    for law in result.laws:
        if law.test is not None and law.test.stable:
            assert law.closed_loop_max_real < 0  # the sufficient test never proves an unstable loop
        else:
            assert "NOT PROVEN" in law.verdict and "not mean" in law.verdict
    # global control helps: force + ZMP feedback gives the best-damped linearised loop
    re = {law.law: law.closed_loop_max_real for law in result.laws}
    assert re[1] < re[2] <= re[3] + 1e-9
    assert re[1] < 0 < re[3]


def test_decoupled_subsystems_are_stable_and_regions_respect_the_limits(result):
    law = result.law(3)
    for r, s in enumerate(law.subsystems):
        assert s.pole_degree > 0 and 0 < s.rate <= s.pole_degree + 1e-9
        Hinv = np.linalg.inv(s.H)
        dev = np.atleast_1d(se.DEVIATIONS_PRINTED[r])
        for a_idx, d in zip(s.subsystem.angle_index, dev):
            assert s.V0 * np.sqrt(Hinv[a_idx, a_idx]) <= d * (1 + 1e-9)


def test_smaller_allowed_deviation_shrinks_the_region():
    devs = list(se.DEVIATIONS_PRINTED)
    devs[0] = 0.001  # S1 (stance knee) only a milliradian: its region shrinks
    r = analyse(laws=[3], samples=0, deviations=devs)
    base = analyse(laws=[3], samples=0)
    def reach(s):  # the largest |Δq5| inside X̃_1
        return s.V0 * np.sqrt(np.linalg.inv(s.H)[0, 0])

    small, big = r.law(3).subsystems[0], base.law(3).subsystems[0]
    assert reach(small) <= 0.001 * (1 + 1e-9) < reach(big)
    assert small.limited_by.startswith("|Δq5|")


def test_seed_decomposition_with_the_seed_vectors():
    r = analyse(laws=[3], samples=0, decomposition="seed", d1=se.COMPOSITE_D1, d2=se.COMPOSITE_D2)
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
     {"gains": {1: [1, 2]}}, {"decomposition": "other"}, {"samples": -1}],
)
def test_bad_input(kw):
    with pytest.raises(InvalidInputError):
        analyse(**{"samples": 0, **kw})


@pytest.mark.parametrize("kw, word", [(dict(dt=1e308), "dt"), (dict(omega=1e308), "omega"),
                                      (dict(zeta=1e308), "zeta"), (dict(k_zmp=1e308), "k_zmp")])
def test_parameters_that_overflow_are_refused_with_their_range(kw, word):
    with pytest.raises(InvalidInputError, match=f"{word} must be at most"):
        analyse(laws=[1], samples=5, **kw)


def test_extreme_but_allowed_gains_fail_as_solver_errors_not_crashes():
    """ω = 10⁴ rad/s: H of law 1 is positive definite only to round-off (Cholesky fails)."""
    for law in (1, 2, 3):
        try:
            analyse(laws=[law], samples=5, dt=1.0, omega=1e4, zeta=1e3, k_zmp=1e3)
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
