"""Coupling numbers ξ_ij of the decomposed mechanism (seed 000, eqs. 27.73 and 27.80).

For subsystem i with Lyapunov function ``V_i = (x_iᵀ H_i x_i)^½`` the coupling enters as
``(grad V_i)ᵀ c_i(Δx)``, where ``c_i`` is the exact state derivative of subsystem i minus its
decoupled model ``A_i x_i + b_i u_i`` (the term ``f_i ΔP̂_i`` of eq. 27.61; with global control,
``f_i ΔP̂_i + b_i Δu_i^G``, eq. 27.80). The ξ_ij must satisfy

    (grad V_i)ᵀ c_i(Δx) ≤ Σ_j ξ_ij V_j     for all Δx in X̃ and all t.             (27.73)

**How they are estimated here** (two steps, both stated in the result):

1. *Linear part, exact induced norms.* Along each nominal state the coupling is linearised,
   ``c_i ≈ Σ_j C_ij x_j`` (central differences of the exact multibody + motor model,
   :meth:`screwzmp.stability.mechanism.SagittalMechanism.jacobian`). With ``H_i = L_i L_iᵀ``
   (Cholesky) and ``z_i = L_iᵀ x_i`` (so ``|z_i| = V_i``)::

       (grad V_i)ᵀ C_ij x_j = z_iᵀ (L_iᵀ C_ij L_j⁻ᵀ) z_j / |z_i|

   hence the sharp bounds ``ξ_ij = σ_max(L_iᵀ C_ij L_j⁻ᵀ)`` (i ≠ j) and
   ``ξ_ii = λ_max(sym(L_iᵀ C_ii L_i⁻ᵀ))`` (may be negative: coupling that helps). Over several
   nominal states the entrywise maximum is taken.
2. *Nonlinear remainder, sampled.* States are drawn in X̃ (each x_j on or inside its ellipsoid
   ``V_j ≤ V_jo``), the exact coupling is evaluated, and if some sample violates (27.73) with
   the linear ξ, row i is raised by ``e_i = max (lhs_i - rhs_i)/Σ_j V_j`` (added to every ξ_ij of
   the row, which covers each sample exactly). This is an estimate from samples, not a proof
   over the whole region: the report says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["CouplingEstimate", "block_bounds", "sample_region", "sampled_correction"]


@dataclass(frozen=True)
class CouplingEstimate:
    """ξ (m, m) with the parts it came from: ``linear`` (m, m) from step 1, ``correction`` (m,)
    from step 2, ``samples`` the number of sampled states, ``violations`` how many samples
    needed the correction, ``method`` a sentence for reports."""

    xi: np.ndarray
    linear: np.ndarray
    correction: np.ndarray
    samples: int
    violations: int
    method: str


def block_bounds(C: np.ndarray, blocks, H_list) -> np.ndarray:
    """ξ_ij of step 1 from the linearised coupling ``C`` (N, N) (rows: the coupling of each
    subsystem's state equations; columns: the state deviations), the subsystem ``blocks``
    ((start, stop) each) and their Lyapunov matrices ``H_list``."""
    m = len(blocks)
    Ls = [np.linalg.cholesky(np.asarray(H, dtype=float)) for H in H_list]
    xi = np.zeros((m, m))
    for i, (a, b) in enumerate(blocks):
        for j, (c, d) in enumerate(blocks):
            Cij = C[a:b, c:d]
            # L_iᵀ C_ij L_j⁻ᵀ
            Mij = Ls[i].T @ np.linalg.solve(Ls[j], Cij.T).T
            if i == j:
                xi[i, i] = float(np.linalg.eigvalsh(0.5 * (Mij + Mij.T)).max())
            else:
                xi[i, j] = float(np.linalg.norm(Mij, 2))
    return xi


def sample_region(blocks, H_list, V0, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` states (n, N) in X̃ = Π {V_j ≤ V_jo}: half on the boundary of every ellipsoid,
    half with a uniform radius fraction per subsystem."""
    N = blocks[-1][1]
    X = np.zeros((n, N))
    for j, (a, b) in enumerate(blocks):
        L = np.linalg.cholesky(np.asarray(H_list[j], dtype=float))
        z = rng.normal(size=(n, b - a))
        z /= np.linalg.norm(z, axis=1, keepdims=True)
        r = np.ones(n)
        r[n // 2:] = rng.uniform(0.0, 1.0, n - n // 2)
        # x = L⁻ᵀ z · V0 · r  gives V(x) = |z| V0 r
        X[:, a:b] = np.linalg.solve(L.T, (z * (V0[j] * r)[:, None]).T).T
    return X


def sampled_correction(X, coupling, blocks, H_list, xi_linear):
    """Step 2: ``X`` (n, N) sampled states, ``coupling`` (n, N) their exact coupling vectors.
    Returns (correction (m,), violations)."""
    m = len(blocks)
    V = np.zeros((X.shape[0], m))
    lhs = np.zeros((X.shape[0], m))
    for i, (a, b) in enumerate(blocks):
        H = np.asarray(H_list[i], dtype=float)
        xi_ = X[:, a:b]
        V[:, i] = np.sqrt(np.einsum("ki,ij,kj->k", xi_, H, xi_))
        lhs[:, i] = np.einsum("ki,ij,kj->k", xi_, H, coupling[:, a:b]) / V[:, i]
    rhs = V @ xi_linear.T
    excess = (lhs - rhs) / V.sum(axis=1, keepdims=True)
    corr = np.maximum(0.0, excess.max(axis=0))
    # tolerance for the finite-difference linearisation itself (relative to the bound)
    violations = int(np.sum(np.any(lhs - rhs > 1e-6 * np.abs(rhs) + 1e-12, axis=1)))
    return corr, violations
