"""The default analysis PROVES law 1 on the project's mechanism by the aggregation test
(seed 000, eqs. 27.74-27.77), and the proof is checked against what it claims.

* The claim: G·V_o < 0 in every row for the default decomposition (the stance chain
  S1+S2+S3+S7+S8* as one subsystem, then S4, S5, S6), G a Hurwitz Metzler matrix, every
  subsystem's isolated closed loop Hurwitz, each H_i solving its Lyapunov inequality, cond(H_i)
  reported, and the certified region stated in radians and rad/s.
* The cross-check: simulations of the exact nonlinear mechanism (pinocchio + motors) and of its
  linearisation from points on the boundary of the certified region X̃(0) keep
  max_i V_i(t)/V_io below e^(-β t) (eq. 27.76), which is what the test asserts.
* Why the seed's own decomposition cannot pass: the composite S8*'s block of the full loop is
  unstable, and the ankle-to-edge ratios that stabilise the pair with the other joints free and
  with them held do not overlap.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from screwzmp.stability import analyse
from screwzmp.stability.analysis import (
    DEFAULT_GROUPS,
    AnalysisParameters,
    build_model,
    closed_loop_rhs,
    design_local_gains,
    global_feedback,
    open_loops,
)
from screwzmp.stability.gain_design import local_feedback_matrix


@pytest.fixture(scope="module")
def default():
    return analyse(laws=[1])


def test_default_analysis_proves_law_1(default):
    law = default.law(1)
    assert law.groups == [list(g) for g in DEFAULT_GROUPS]
    t = law.test
    assert t.stable and law.proven
    assert np.all(t.GV0 < 0)  # strictly, every row
    assert t.shrinkage_rate > 0
    assert t.shrinkage_rate == pytest.approx(np.min(-(t.G @ t.V0) / t.V0), rel=1e-12)
    off = t.G - np.diag(np.diag(t.G))
    assert np.all(off >= 0)  # Metzler: the comparison principle applies
    assert np.max(np.linalg.eigvals(t.G).real) < 0  # and Hurwitz: some V_o > 0 passes
    assert law.closed_loop_max_real < 0  # consistent with the eigenvalues of the 26-state loop
    assert "asymptotically stable" in law.verdict and "cond(H_i)" in law.verdict
    for s in law.subsystems:
        assert np.max(np.linalg.eigvals(s.A_cl).real) < 0  # isolated closed loop Hurwitz
        assert 0 < s.rate <= s.pole_degree * (1 + 1e-9)
        D = np.diag(s.scales)
        R = D @ (s.A_cl.T @ s.H + s.H @ s.A_cl + 2 * s.rate * s.H) @ D
        assert np.linalg.eigvalsh(0.5 * (R + R.T)).max() <= 1e-7 * np.abs(D @ s.H @ D).max()
        assert np.isfinite(s.condition_number) and s.condition_number >= 1
        assert s.as_dict()["condition_number"] == s.condition_number
        assert 0 < s.V0 <= s.V0_allowed * (1 + 1e-12)  # the regions only shrink
        # the loop forces part of the needle: no Lyapunov matrix has cond below the floor
        assert 1 <= s.condition_floor <= s.condition_number * (1 + 1e-9)
        assert s.as_dict()["condition_floor"] == s.condition_floor
    # ξ does not depend on the units in exact arithmetic: recomputed in other units it agrees
    assert law.roundoff < 1e-6
    assert law.as_dict()["xi_roundoff"] == law.roundoff
    # the certified region, stated in radians: the stance chain reaches the foot edge's
    # allowed ±0.01 rad and the ankle's ±0.0107 rad
    chain = law.subsystems[0]
    reach = dict(zip(chain.subsystem.states, chain.reach))
    assert reach["Δq2"] == pytest.approx(0.01, rel=1e-6)
    assert 0.005 < reach["Δq4"] < 0.077 and 0.01 < reach["Δq2'"] < 1.0


def test_default_analysis_proves_laws_2_and_3_too():
    r = analyse(laws=[2, 3], samples=50)
    for law in r.laws:
        assert law.proven and np.all(law.test.GV0 < 0) and law.test.shrinkage_rate > 0
        assert law.closed_loop_max_real < 0


def _loop(law):
    params = AnalysisParameters.create((law,), samples=0)
    model = build_model(params)
    fb = global_feedback(model, params)
    A_open, _ = open_loops(fb, law)
    K, _ = design_local_gains(model, params, A_open)
    return closed_loop_rhs(fb, law, K), A_open[0] - local_feedback_matrix([s.B for s in model.subs], K)


@pytest.mark.parametrize("state", ["Δq2", "Δq4'"])
def test_trajectories_from_the_boundary_of_the_certified_region_obey_the_shrinkage(default, state):
    """Start every subsystem on the boundary of its X̃_i (the stance chain at its point of largest
    Δq2, or Δq̇4; the others at their point of largest angle): the exact nonlinear loop and its
    linearisation keep max_i V_i(t)/V_io ≤ e^(-β t) (eq. 27.76) over 2 s."""
    law = default.law(1)
    perm = law.permutation
    ends = np.cumsum([0] + [s.subsystem.order for s in law.subsystems])
    xp = np.zeros(26)
    for k, s in enumerate(law.subsystems):
        e = np.zeros(s.subsystem.order)
        e[s.subsystem.states.index(state) if state in s.subsystem.states else 0] = 1.0
        Hi = np.linalg.inv(s.H)
        xp[ends[k]:ends[k + 1]] = s.V0 * Hi @ e / np.sqrt(e @ Hi @ e)
    x0 = np.zeros(26)
    x0[perm] = xp

    def ratio(x):
        z = x[perm]
        return max(np.sqrt(z[ends[k]:ends[k + 1]] @ s.H @ z[ends[k]:ends[k + 1]]) / s.V0
                   for k, s in enumerate(law.subsystems))

    r0 = ratio(x0)
    assert r0 == pytest.approx(1.0, rel=1e-6)  # (H_1 is ill-conditioned: cond ~1e11)
    f, A = _loop(1)
    beta = law.test.shrinkage_rate
    ts = np.linspace(0.0, 2.0, 201)
    for rhs in (f, lambda t, x: A @ x):
        sol = solve_ivp(rhs, (0.0, 2.0), x0, method="Radau", rtol=1e-8, atol=1e-13, max_step=0.02,
                        dense_output=True)
        assert sol.success
        r = np.array([ratio(sol.sol(tk)) for tk in ts])
        assert np.all(r <= r0 * np.exp(-beta * ts) * (1 + 1e-6))
        assert r[-1] < 0.5  # and it does come back


def test_the_seed_decomposition_cannot_pass_on_this_mechanism():
    """With one subsystem per joint, S8*'s own block of the full loop is unstable, so G_88 > 0
    whatever H_8 (the logarithmic norm is subadditive): not proven, never 'unstable'."""
    r = analyse(laws=[1], samples=0, groups="seed", decomposition="loaded").law(1)
    assert r.block_abscissa[7] > 10.0 and not r.proven
    assert r.test.G[7, 7] >= r.block_abscissa[7] - 1e-6 * abs(r.test.G[7, 7])
    assert r.closed_loop_max_real < 0 and r.test.shrinkage_rate is None


def test_the_ankle_ratio_windows_of_the_composite_do_not_overlap():
    """The pair (q2, q4) with the ankle held at Δq4 = -g Δq2: the ankle current pushes the foot
    edge by r/a23 ≈ -0.9 times what it pushes the ankle, which leaves a narrow window of ratios g
    that make the pair stable — one window with the other joints free (the block the
    test needs stable), another with them held (as the stiff servos of the loop hold them); the
    two do not overlap (lesson 9)."""
    params = AnalysisParameters.create((1,), samples=0)
    model = build_model(params)
    fb = global_feedback(model, params)
    A_open, _ = open_loops(fb, 1)
    a, b = model.blocks[7]
    xn, xc = model.composite_columns()
    cols = xn + xc
    locked = np.zeros((5, 5))
    locked[1] = model.J_locked[model.iN, cols]
    locked[3] = model.J_locked[model.ik, cols]
    windows = []
    for M in (A_open[0][a:b, a:b], locked):
        rho = M[1, 4] / M[3, 4]
        assert abs(M[1, 3] - rho * M[3, 3]) < 1e-6  # the velocity terms cancel exactly
        g1 = -1.0 / rho
        g2 = (M[1, 0] - rho * M[3, 0]) / (M[1, 2] - rho * M[3, 2])
        windows.append(sorted((g1, g2)))
    (free_lo, free_hi), (held_lo, held_hi) = windows
    assert held_hi < free_lo  # (1.0875, 1.1027) and (1.1050, 1.1840)
    np.testing.assert_allclose([held_lo, held_hi, free_lo, free_hi], [1.0875, 1.1027, 1.1050, 1.1840],
                               atol=2e-3)


def test_a_group_with_the_composite_has_a_stable_block_iff_it_holds_the_stance_hip_and_trunk():
    """Lesson 9: of the 128 groups of S8* with other subsystems, exactly those holding S2 (stance
    hip) and S7 (trunk pitch) have a stable block of the full loop of law 1."""
    import itertools

    from screwzmp.stability.mechanism import _layout

    _, A = _loop(1)
    blocks = _layout().blocks
    for r in range(8):
        for S in itertools.combinations(range(7), r):
            idx = np.concatenate([np.arange(*blocks[k]) for k in list(S) + [7]])
            stable = np.max(np.linalg.eigvals(A[np.ix_(idx, idx)]).real) < 0
            assert stable == (1 in S and 6 in S), S
