"""Coupling numbers ξ_ij: the linear bounds are valid and sharp, the sampled correction covers
what the linearisation misses (seed 000, eq. 27.73)."""

from __future__ import annotations

import numpy as np

from screwzmp.stability.coupling import block_bounds, sample_region, sampled_correction


def _system(rng):
    blocks = ((0, 3), (3, 5), (5, 8))
    H = []
    for a, b in blocks:
        L = rng.normal(size=(b - a, b - a))
        H.append(L @ L.T + 0.3 * np.eye(b - a))
    C = rng.normal(size=(8, 8))
    return blocks, H, C


def _lhs_rhs(X, c, blocks, H, xi):
    V = np.stack([np.sqrt(np.einsum("ki,ij,kj->k", X[:, a:b], H[i], X[:, a:b]))
                  for i, (a, b) in enumerate(blocks)], axis=1)
    lhs = np.stack([np.einsum("ki,ij,kj->k", X[:, a:b], H[i], c[:, a:b]) / V[:, i]
                    for i, (a, b) in enumerate(blocks)], axis=1)
    return lhs, V @ xi.T, V


def test_linear_bounds_hold_and_are_sharp():
    rng = np.random.default_rng(11)
    blocks, H, C = _system(rng)
    xi = block_bounds(C, blocks, H)
    assert np.all(xi - np.diag(np.diag(xi)) >= 0)
    X = sample_region(blocks, H, np.ones(3), 4000, rng)
    lhs, rhs, V = _lhs_rhs(X, X @ C.T, blocks, H, xi)
    assert np.all(lhs <= rhs + 1e-9)
    # sharp: with only subsystem j excited, the ratio lhs_i / V_j approaches ξ_ij
    for i, (a, b) in enumerate(blocks):
        for j, (c, d) in enumerate(blocks):
            if i == j:
                continue
            Li, Lj = np.linalg.cholesky(H[i]), np.linalg.cholesky(H[j])
            M = Li.T @ np.linalg.solve(Lj, C[a:b, c:d].T).T
            U, s, Wt = np.linalg.svd(M)
            x = np.zeros(8)
            x[a:b] = np.linalg.solve(Li.T, U[:, 0])
            x[c:d] = np.linalg.solve(Lj.T, Wt[0])
            ci = (C @ x)[a:b] - C[a:b, a:b] @ x[a:b]
            ratio = x[a:b] @ H[i] @ ci / np.sqrt(x[a:b] @ H[i] @ x[a:b]) / np.sqrt(x[c:d] @ H[j] @ x[c:d])
            assert ratio == np.float64(ratio) and abs(ratio - xi[i, j]) < 1e-9 * max(1, xi[i, j])


def test_sampled_correction_covers_a_nonlinear_remainder():
    rng = np.random.default_rng(5)
    blocks, H, C = _system(rng)
    xi = block_bounds(C, blocks, H)
    X = sample_region(blocks, H, np.array([0.5, 1.0, 2.0]), 2000, rng)
    corr, viol = sampled_correction(X, X @ C.T, blocks, H, xi)
    assert viol == 0 and np.all(corr == 0)
    # a quadratic remainder the linear ξ ignores (it pushes every V_i outwards)
    c = X @ C.T + 5.0 * np.linalg.norm(X, axis=1, keepdims=True) * X
    corr, viol = sampled_correction(X, c, blocks, H, xi)
    assert viol > 0 and np.any(corr > 0)
    lhs, rhs, _ = _lhs_rhs(X, c, blocks, H, xi + corr[:, None])
    assert np.all(lhs <= rhs + 1e-9)
