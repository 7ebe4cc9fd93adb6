"""Choosing the Lyapunov matrices H_i that make the aggregation test as strong as it can be
(seed 000, eqs. 27.69-27.70, 27.73-27.75).

Eq. 27.70 leaves G_i free, so H_i is a choice, and the verdict depends on it: the aggregation
matrix ``G = -diag(Π_V) + ξ`` (eq. 27.75) has, for the linearised coupling ``C_ij``,

    G_ii = -Π_V,i + λ_max(sym(L_iᵀ C_ii L_i⁻ᵀ)),   G_ij = σ_max(L_iᵀ C_ij L_j⁻ᵀ)   (H_i = L_i L_iᵀ)

(:func:`screwzmp.stability.coupling.block_bounds`). Some positive V_o with G·V_o < 0 exists iff
the Metzler matrix G is Hurwitz (its Perron root — the largest real eigenvalue — is negative:
:func:`screwzmp.stability.aggregation.largest_proven_levels`). Scaling one H_i by a number
rescales row and column i of G by inverse factors and leaves the Perron root unchanged; only the
*shape* of each H_i matters. So we choose the shapes to **minimise the Perron root of the
linearised G**:

* candidates per subsystem: the shifted-Lyapunov H of eq. 27.70 in balanced units
  (:func:`~screwzmp.stability.lyapunov.lyapunov_function`, ``G_0 = diag(1/s²)``, shift
  ``γ = (1 - margin) Π`` for margins 0.5, 0.2, 0.05) and the modal H that certifies Π itself
  (:func:`~screwzmp.stability.lyapunov.modal_lyapunov_function`);
* method: coordinate descent — for each subsystem in turn, keep the candidate with the
  smallest Perron root of G, the others fixed; repeat until no choice changes (at most
  ``sweeps`` passes). Each evaluation is exact linear algebra (no sampling).

A principal submatrix of a Metzler matrix has a Perron root no larger than the whole matrix's:
if the 2×2 block of a pair (i, j) is not Hurwitz, i.e. ``ξ_ij ξ_ji ≥ G_ii G_jj`` with
``G_ii, G_jj < 0``, **no** choice of the levels V_o can pass the test with these H_i.
:func:`pair_obstructions` lists such pairs; the product ``ξ_ij ξ_ji / (G_ii G_jj)`` is unchanged
by rescaling H_i or H_j.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from screwzmp.errors import ScrewZmpError, SolverError
from screwzmp.stability.coupling import block_bounds
from screwzmp.stability.lyapunov import LyapunovFunction, lyapunov_function, modal_lyapunov_function

__all__ = [
    "LyapunovChoice",
    "choose_lyapunov_matrices",
    "linear_aggregation_matrix",
    "pair_obstructions",
    "perron_root",
    "prefer_conditioned",
    "refine_lyapunov_matrices",
]

#: the candidate family of each H_i: (label, margin) for the balanced shifted solve; "modal"
CANDIDATES = (("balanced, γ = 0.5 Π", 0.5), ("balanced, γ = 0.8 Π", 0.2),
              ("balanced, γ = 0.95 Π", 0.05), ("modal", None))


def perron_root(G) -> float:
    """The largest real part of the eigenvalues of G (for a Metzler G: its Perron root)."""
    return float(np.max(np.linalg.eigvals(np.asarray(G, dtype=float)).real))


def linear_aggregation_matrix(A_dec: Sequence[np.ndarray], couplings: Sequence[np.ndarray],
                              blocks, lyap: Sequence[LyapunovFunction]) -> np.ndarray:
    """``G = -diag(Π_V) + ξ_lin`` (eq. 27.75) with ξ_lin the entrywise maximum over the
    linearised couplings ``couplings`` (N, N) (one per nominal state) of the exact induced
    norms. ``A_dec`` the decoupled closed loops (unused beyond their count, kept for clarity)."""
    H = [v.H for v in lyap]
    xi = None
    for C in couplings:
        b = block_bounds(C, blocks, H)
        xi = b if xi is None else np.maximum(xi, b)
    return -np.diag([v.rate for v in lyap]) + xi


@dataclass(frozen=True)
class LyapunovChoice:
    """The chosen V_i (``functions``), the label of each choice, the Perron root of the
    linearised G before (all balanced γ = 0.95 Π, the previous default) and after the choice,
    and a sentence naming the method."""

    functions: list[LyapunovFunction]
    labels: list[str]
    perron_start: float
    perron: float
    method: str


def _candidates(A_cl, scales):
    out = []
    for label, margin in CANDIDATES:
        try:
            if margin is None:
                v = modal_lyapunov_function(A_cl, scales=scales)
            else:
                v = lyapunov_function(A_cl, G0=np.diag(1.0 / np.asarray(scales) ** 2),
                                      margin=margin, scales=scales)
            np.linalg.cholesky(v.H)
        except (ScrewZmpError, np.linalg.LinAlgError):
            continue
        if v.rate > 0:
            out.append((label, v))
    return out


def choose_lyapunov_matrices(A_dec: Sequence[np.ndarray], couplings: Sequence[np.ndarray],
                             blocks, scales: Sequence[np.ndarray], sweeps: int = 3) -> LyapunovChoice:
    """Choose each H_i among :data:`CANDIDATES` to minimise the Perron root of the linearised
    G (module text). ``A_dec`` the m decoupled closed loops (n_i, n_i), all Hurwitz;
    ``couplings`` the linearised couplings (N, N) at each nominal; ``blocks`` (start, stop) of
    each subsystem; ``scales`` (n_i,) the state scales of each subsystem.

    A change of H_i changes only row and column i of G, so each trial recomputes those 2m - 1
    entries (same numbers as :func:`linear_aggregation_matrix`)."""
    cands = [_candidates(A, s) for A, s in zip(A_dec, scales)]
    for i, c in enumerate(cands):
        if not c:
            raise SolverError(f"subsystem {i + 1} has no usable Lyapunov matrix (its closed loop "
                              "is too ill-conditioned)")
    m = len(blocks)
    # L_i and L_i^-T of every candidate
    fac = [[(np.linalg.cholesky(v.H), None) for _, v in c] for c in cands]
    fac = [[(L, np.linalg.inv(L).T) for L, _ in row] for row in fac]
    Cs = [[[C[a:b, c:d] for C in couplings] for (c, d) in blocks] for (a, b) in blocks]

    def entry(i, ki, j, kj):
        Li = fac[i][ki][0]
        LjT = fac[j][kj][1]
        best = -np.inf
        for Cij in Cs[i][j]:
            M = Li.T @ Cij @ LjT
            val = (np.linalg.eigvalsh(0.5 * (M + M.T)).max() if i == j
                   else np.linalg.svd(M, compute_uv=False)[0])
            best = max(best, float(val))
        if i == j:
            best -= cands[i][ki][1].rate
        return best

    # start: the balanced γ = 0.95 Π solve where it exists (the previous default)
    pick = [next((k for k, (lab, _) in enumerate(c) if "0.95" in lab), 0) for c in cands]
    G = np.array([[entry(i, pick[i], j, pick[j]) for j in range(m)] for i in range(m)])
    best = perron_root(G)
    start = best
    for _ in range(max(1, int(sweeps))):
        changed = False
        for i, c in enumerate(cands):
            for k in range(len(c)):
                if k == pick[i]:
                    continue
                T = G.copy()
                for j in range(m):
                    T[i, j] = entry(i, k, j, pick[j] if j != i else k)
                    if j != i:
                        T[j, i] = entry(j, pick[j], i, k)
                v = perron_root(T)
                if v < best - 1e-12 * max(1.0, abs(best)):
                    best, G, changed = v, T, True
                    pick = list(pick)
                    pick[i] = k
        if not changed:
            break
    method = ("each H_i chosen among the balanced shifted-Lyapunov solutions of eq. 27.70 "
              "(γ = 0.5, 0.8, 0.95 Π, G_0 = diag(1/s²)) and the modal H (rate = Π), by coordinate "
              "descent on the Perron root of the linearised G "
              f"({start:.4g} → {best:.4g} 1/s; < 0 would mean some V_o passes)")
    return LyapunovChoice([cands[i][k][1] for i, k in enumerate(pick)],
                          [cands[i][k][0] for i, k in enumerate(pick)], start, best, method)


def pair_obstructions(G, names: Sequence[str] | None = None) -> list[dict]:
    """Pairs (i, j) whose 2×2 principal block of the Metzler G is not Hurwitz: then no levels
    V_o pass the test (module text). Each entry: ``i``, ``j`` (1-based), ``ratio`` =
    ξ_ij ξ_ji / (G_ii G_jj) (≥ 1 blocks the test; only the shapes of H_i, H_j change it),
    ``names``. Sorted by ratio, largest first. Rows with G_ii ≥ 0 are reported with ``j = i``."""
    G = np.asarray(G, dtype=float)
    m = G.shape[0]
    nm = list(names) if names is not None else [f"S{i + 1}" for i in range(m)]
    out = []
    for i in range(m):
        if G[i, i] >= 0:
            out.append({"i": i + 1, "j": i + 1, "ratio": float("inf"), "names": [nm[i]]})
    for i in range(m):
        for j in range(i + 1, m):
            if G[i, i] < 0 and G[j, j] < 0:
                r = G[i, j] * G[j, i] / (G[i, i] * G[j, j])
                if r >= 1.0:
                    out.append({"i": i + 1, "j": j + 1, "ratio": float(r), "names": [nm[i], nm[j]]})
    out.sort(key=lambda d: -d["ratio"])
    return out


def _shifted_lyapunov(A_cl, scales, theta, gamma):
    """H of eq. 27.70 with ``G_i = D⁻¹ diag(e^θ) D⁻¹ + 2γ H_i`` (D = diag(scales)), i.e. the
    solution of ``(Ã + γI)ᵀ H + H (Ã + γI) = -D⁻¹ diag(e^θ) D⁻¹``, solved in z = x/s."""
    from scipy.linalg import solve_continuous_lyapunov

    d = np.asarray(scales, dtype=float)
    n = d.size
    Az = A_cl * d[None, :] / d[:, None]
    Hz = solve_continuous_lyapunov((Az + gamma * np.eye(n)).T, -np.diag(np.exp(theta)))
    Hz = 0.5 * (Hz + Hz.T)
    return Hz / d[:, None] / d[None, :]


def refine_lyapunov_matrices(A_dec: Sequence[np.ndarray], couplings: Sequence[np.ndarray], blocks,
                             scales: Sequence[np.ndarray], start: LyapunovChoice, sweeps: int = 1,
                             maxfev: int = 800) -> LyapunovChoice:
    """Refine the H_i of ``start`` to lower the Perron root of the linearised G further.

    Each H_i is searched in the family of eq. 27.70 with ``G_i = D_i⁻¹ diag(e^{θ_i}) D_i⁻¹ +
    2γ_i H_i`` (D_i the state scales; θ_i one log-weight per state, γ_i = Π_i/(1 + e^{-τ_i}) in
    (0, Π_i)): Powell's method (scipy) on (θ_i, τ_i) minimises the Perron root of G, one
    subsystem at a time, the others fixed (block coordinate descent, ``sweeps`` passes from
    θ = 0, τ = 0; a subsystem keeps its ``start`` matrix unless the search does better). Every
    evaluation is exact linear algebra; the certified rate of each H is recomputed from H
    (not assumed), and ξ by the exact induced norms, as in :func:`linear_aggregation_matrix`."""
    from scipy.optimize import minimize

    from screwzmp.stability.lyapunov import LyapunovFunction, _certified_rate, stability_degree

    m = len(blocks)
    funcs = list(start.functions)
    labels = list(start.labels)
    Pis = [stability_degree(A) for A in A_dec]
    Cs = [[[C[a:b, c:d] for C in couplings] for (c, d) in blocks] for (a, b) in blocks]

    def factors(H):
        L = np.linalg.cholesky(H)
        return L, np.linalg.inv(L).T

    fac = [factors(v.H) for v in funcs]
    rates = [v.rate for v in funcs]

    def entry(i, j, fi, fj, rate_i):
        best = -np.inf
        for Cij in Cs[i][j]:
            M = fi[0].T @ Cij @ fj[1]
            val = (np.linalg.eigvalsh(0.5 * (M + M.T)).max() if i == j
                   else np.linalg.svd(M, compute_uv=False)[0])
            best = max(best, float(val))
        return best - rate_i if i == j else best

    G = np.array([[entry(i, j, fac[i], fac[j], rates[i]) for j in range(m)] for i in range(m)])
    best = perron_root(G)
    first = best

    def trial(i, H):
        rate = _certified_rate(A_dec[i], H)
        if not np.isfinite(rate) or rate <= 0:
            return None
        fi = factors(H)
        T = G.copy()
        for j in range(m):
            T[i, j] = entry(i, j, fi, fi if j == i else fac[j], rate)
            if j != i:
                T[j, i] = entry(j, i, fac[j], fi, rates[j])
        return T, rate, fi

    for _ in range(max(1, int(sweeps))):
        improved = False
        for i in range(m):
            n = A_dec[i].shape[0]

            def H_of(x, i=i, n=n):
                return _shifted_lyapunov(A_dec[i], scales[i], np.clip(x[:n], -30, 30),
                                         Pis[i] / (1.0 + np.exp(-np.clip(x[n], -30, 30))))

            def value(x):
                try:
                    out = trial(i, H_of(x))
                except (np.linalg.LinAlgError, ValueError, ScrewZmpError):
                    return 1e300
                return 1e300 if out is None else perron_root(out[0])

            res = minimize(value, np.zeros(n + 1), method="Powell",
                           options={"maxfev": int(maxfev), "xtol": 1e-3, "ftol": 1e-7})
            if res.fun < best - 1e-9 * max(1.0, abs(best)):
                H = H_of(res.x)
                T, rate, fi = trial(i, H)
                G, best, improved = T, perron_root(T), True
                fac[i], rates[i] = fi, rate
                funcs[i] = LyapunovFunction(H, A_dec[i], Pis[i], rate, -(A_dec[i].T @ H + H @ A_dec[i]))
                labels[i] = "tuned G_i (Powell on the Perron root)"
        if not improved:
            break
    method = (start.method + "; then each H_i refined within eq. 27.70's family G_i = "
              "D⁻¹diag(e^θ)D⁻¹ + 2γH_i (one weight per state and the shift γ < Π_i) by Powell's "
              f"method on the Perron root of the linearised G ({first:.4g} → {best:.4g} 1/s)")
    return LyapunovChoice(funcs, labels, start.perron_start, best, method)


def prefer_conditioned(A_dec: Sequence[np.ndarray], couplings: Sequence[np.ndarray], blocks,
                       scales: Sequence[np.ndarray], start: LyapunovChoice,
                       tolerance: float = 1e-3) -> LyapunovChoice:
    """Among choices that make the test (practically) as strong, take the best conditioned.

    For each subsystem in turn, the candidates of :data:`CANDIDATES` (and the balanced solve
    with γ = 0.2 Π) replace its H_i when the Perron root of the linearised G stays within
    ``tolerance``·|root| of ``start``'s and cond(D H_i D) is smaller. A subsystem that the
    coupling hardly touches (the frontal trunk, say) then gets a round ellipsoid instead of a
    needle that only a subsystem on the Perron root's path would need."""
    from screwzmp.stability.lyapunov import scaled_condition

    funcs, labels = list(start.functions), list(start.labels)
    base = perron_root(linear_aggregation_matrix(A_dec, couplings, blocks, funcs))
    limit = base + tolerance * abs(base)
    changed = []
    for i, (A, sc) in enumerate(zip(A_dec, scales)):
        cands = _candidates(A, sc)
        try:
            extra = lyapunov_function(A, G0=np.diag(1.0 / np.asarray(sc) ** 2), margin=0.8, scales=sc)
            np.linalg.cholesky(extra.H)
            cands.append(("balanced, γ = 0.2 Π", extra))
        except (ScrewZmpError, np.linalg.LinAlgError):
            pass
        best_c = scaled_condition(funcs[i].H, sc)
        for label, v in cands:
            c = scaled_condition(v.H, sc)
            if not c < 0.5 * best_c:
                continue
            trial = list(funcs)
            trial[i] = v
            try:
                root = perron_root(linear_aggregation_matrix(A_dec, couplings, blocks, trial))
            except np.linalg.LinAlgError:
                continue
            if root <= limit:
                funcs, best_c = trial, c
                labels[i] = label + " (better conditioned, as strong)"
                if i not in changed:
                    changed.append(i)
    if not changed:
        return start
    root = perron_root(linear_aggregation_matrix(A_dec, couplings, blocks, funcs))
    method = (start.method + "; then, where the Perron root stays within "
              f"{tolerance:g}·|root| ({base:.4g} → {root:.4g} 1/s), the best-conditioned candidate "
              "(subsystem(s) " + ", ".join(str(i + 1) for i in changed) + ")")
    return LyapunovChoice(funcs, labels, start.perron_start, root, method)
