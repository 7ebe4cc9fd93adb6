"""Choosing the H_i that make the aggregation test strongest (seed 000, eqs. 27.70, 27.75).

Cross-checks: the incrementally built G of the coordinate descent equals a fresh computation
of eq. 27.75 with the chosen H_i; the modal H certifies the stability degree Π itself along
exact trajectories; a pair obstruction (a non-Hurwitz 2×2 principal block of a Metzler G)
agrees with the Perron test (no positive V_o passes).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import block_diag, expm

from screwzmp.control.actuators import M1, M2
from screwzmp.stability.aggregation import aggregation_matrix, largest_proven_levels
from screwzmp.stability.lyapunov import (
    closed_loop,
    lyapunov_function,
    modal_lyapunov_function,
    place_gains,
    scaled_condition,
)
from screwzmp.stability.lyapunov_choice import (
    choose_lyapunov_matrices,
    linear_aggregation_matrix,
    pair_obstructions,
    perron_root,
)
from screwzmp.stability.subsystems import powered_subsystem


@pytest.mark.parametrize("act, poles", [(M1, [-30.0, -45.0, -400.0]), (M2, [-8.0, -11.0, -90.0])])
def test_modal_lyapunov_certifies_the_stability_degree(act, poles):
    s = powered_subsystem(act)
    A = closed_loop(s.A, s.B, place_gains(s.A, s.B, poles))
    sc = np.array([0.03, 0.3, 5.0])
    V = modal_lyapunov_function(A, scales=sc)
    # the rate is Π itself (to round-off), above the balanced solve's
    assert V.rate == pytest.approx(-max(poles), rel=1e-6)
    assert V.rate >= lyapunov_function(A, G0=np.diag(1 / sc**2), scales=sc).rate
    # Lyapunov inequality ÃᵀH + HÃ + 2ΠH ≤ 0 (residual of eq. 27.70 with G = G0 + 2ΠH, G0 ⪰ 0)
    R = A.T @ V.H + V.H @ A + 2 * V.rate * V.H
    Hs = V.H * np.outer(sc, sc)
    assert np.linalg.eigvalsh(R * np.outer(sc, sc)).max() <= 1e-8 * np.abs(Hs).max()
    # and along exact trajectories V(t) ≤ V(0) e^{-Π t}
    x0 = np.array([0.02, -0.1, 1.0])
    for t in (0.005, 0.05, 0.2):
        assert V(expm(A * t) @ x0) <= V(x0) * np.exp(-V.rate * t) * (1 + 1e-7)
    assert scaled_condition(V.H, sc) == pytest.approx(np.linalg.cond(Hs))


def _two_joint_system(c):
    """Two powered joints (M1, M2) coupled through their acceleration rows by c."""
    s1, s2 = powered_subsystem(M1), powered_subsystem(M2)
    A1 = closed_loop(s1.A, s1.B, place_gains(s1.A, s1.B, [-20.0, -26.0, -300.0]))
    A2 = closed_loop(s2.A, s2.B, place_gains(s2.A, s2.B, [-15.0, -19.5, -120.0]))
    C = np.zeros((6, 6))
    C[1, 3], C[4, 0] = c, 2 * c
    return [A1, A2], C, ((0, 3), (3, 6)), [np.array([0.03, 0.6, 60.0]), np.array([0.03, 0.45, 3.0])]


@pytest.mark.parametrize("c", [0.0, 5.0, 200.0])
def test_chosen_matrices_give_the_g_they_claim_and_no_worse(c):
    A_dec, C, blocks, scales = _two_joint_system(c)
    ch = choose_lyapunov_matrices(A_dec, [C], blocks, scales)
    G = linear_aggregation_matrix(A_dec, [C], blocks, ch.functions)  # fresh, eq. 27.75
    assert perron_root(G) == pytest.approx(ch.perron, rel=1e-9, abs=1e-9)
    assert ch.perron <= ch.perron_start + 1e-12
    # the verdict of G agrees with the eigenvalues of the coupled linear system when it proves
    if ch.perron < 0:
        assert np.linalg.eigvals(block_diag(*A_dec) + C).real.max() < 0
        assert largest_proven_levels(G, np.ones(2)) is not None


@st.composite
def metzler(draw):
    m = draw(st.integers(2, 5))
    rng = np.random.default_rng(draw(st.integers(0, 2**31)))
    return aggregation_matrix(rng.uniform(0.5, 5.0, m), rng.uniform(0, 1, (m, m)) * draw(st.floats(0, 8)))


@settings(deadline=None, max_examples=60)
@given(metzler())
def test_pair_obstruction_means_no_levels_pass(G):
    obs = pair_obstructions(G)
    if obs:  # a non-Hurwitz principal block: the Perron root of G is ≥ 0, no V_o works
        assert perron_root(G) >= -1e-9
        assert largest_proven_levels(G, np.ones(G.shape[0])) is None
    if perron_root(G) < 0:
        assert not obs


def test_a_certified_region_holds_along_simulated_trajectories():
    """Where the test passes (weak coupling), trajectories of the coupled system started inside
    X̃(0) = {V_i ≤ V_io} stay inside and max_i V_i/V_io shrinks at least as e^{-βt} (eq. 27.76)."""
    from screwzmp.stability.aggregation import aggregation_test

    A_dec, C, blocks, scales = _two_joint_system(5.0)
    ch = choose_lyapunov_matrices(A_dec, [C], blocks, scales)
    G = linear_aggregation_matrix(A_dec, [C], blocks, ch.functions)
    V0 = largest_proven_levels(G, np.array([1.0, 1.0]))
    assert V0 is not None
    res = aggregation_test(G, V0)
    assert res.stable and res.shrinkage_rate > 0
    A = block_diag(*A_dec) + C
    rng = np.random.default_rng(7)
    for _ in range(20):
        x0 = np.zeros(6)
        for i, (a, b) in enumerate(blocks):  # a random point on the boundary V_i = V_io
            L = np.linalg.cholesky(ch.functions[i].H)
            z = rng.normal(size=b - a)
            x0[a:b] = np.linalg.solve(L.T, z / np.linalg.norm(z)) * V0[i]
        for t in (0.002, 0.01, 0.05, 0.2):
            x = expm(A * t) @ x0
            r = max(ch.functions[i](x[a:b]) / V0[i] for i, (a, b) in enumerate(blocks))
            assert r <= np.exp(-res.shrinkage_rate * t) * (1 + 1e-7)


@pytest.mark.parametrize("c", [5.0, 200.0, 2000.0])
def test_refined_matrices_give_the_g_they_claim_and_are_no_worse(c):
    """The Powell refinement within eq. 27.70's family: its H_i certify the rates it puts in G
    (recomputed fresh), its Perron root is the one it claims and never above the start's."""
    from screwzmp.stability.lyapunov_choice import refine_lyapunov_matrices

    A_dec, C, blocks, scales = _two_joint_system(c)
    start = choose_lyapunov_matrices(A_dec, [C], blocks, scales)
    ref = refine_lyapunov_matrices(A_dec, [C], blocks, scales, start, maxfev=600)
    G = linear_aggregation_matrix(A_dec, [C], blocks, ref.functions)
    assert perron_root(G) == pytest.approx(ref.perron, rel=1e-7, abs=1e-9)
    assert ref.perron <= start.perron + 1e-12
    for A, V in zip(A_dec, ref.functions):
        R = A.T @ V.H + V.H @ A + 2 * V.rate * V.H
        assert np.linalg.eigvalsh(0.5 * (R + R.T)).max() <= 1e-8 * np.abs(V.H).max()
        assert 0 < V.rate <= V.pole_degree * (1 + 1e-9)
    if ref.perron < 0:
        assert np.linalg.eigvals(block_diag(*A_dec) + C).real.max() < 0
