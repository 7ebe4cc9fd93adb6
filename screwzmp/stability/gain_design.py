"""Local gains designed on the full linearised closed loop (seed 000, eqs. 27.63-27.64, 27.82).

The seed closes each decoupled subsystem on its own model (eq. 27.64). On the project's
mechanism that is not enough: gains placed on a subsystem's model alone leave the 26-state
closed loop unstable for laws 2 and 3 (the foot rocks on its edge). Here the decentralised
gains ``Δu_i = -k_iᵀ Δx_i`` (still local: each motor sees only its own joint's states) are
designed on the **full** linearisation ``Δẋ = (A_o - Σ_i B_i k_iᵀ E_i) Δx`` (A_o: the 26-state
linearised mechanism + motors + the law's global feedback, without the local gains; E_i picks
subsystem i's states):

1. **Powered joints** — pole placement (scipy ``place_poles``) on the subsystem's diagonal
   block of A_o (its joint and motor inside the mechanism, every other state at its nominal)
   at ``(-p, -1.3p, -1.6p)`` with a stability degree p of the seed's order (its Π_i are
   29-5114 1/s; default p = 100 1/s).
2. **Composite subsystem** — a start by pole placement on its locked-rest model, then a local
   minimisation (Nelder-Mead, scipy) of the **spectral abscissa of the whole 26-state closed
   loop** over its five gains, with every other gain fixed (the max over the nominal states).

The result is checked by the eigenvalues of the full closed loop, never assumed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.linalg import block_diag
from scipy.optimize import minimize

from screwzmp.stability.lyapunov import place_gains

__all__ = [
    "POLE_SPREAD",
    "GainRefinement",
    "local_feedback_matrix",
    "powered_block_gains",
    "refine_gains",
    "spectral_abscissa",
]

#: the placed powered poles are -p × these factors
POLE_SPREAD = (1.0, 1.3, 1.6)


def local_feedback_matrix(B_list: Sequence[np.ndarray], K: Sequence[np.ndarray]) -> np.ndarray:
    """``Σ_i B_i k_iᵀ E_i`` as the block-diagonal (N, N) matrix of the local feedback."""
    return block_diag(*[np.outer(b, k) for b, k in zip(B_list, K)])


def spectral_abscissa(A) -> float:
    """max Re λ(A) (1/s): < 0 iff the linear system is exponentially stable."""
    return float(np.max(np.linalg.eigvals(np.asarray(A, dtype=float)).real))


def powered_block_gains(A_open: np.ndarray, block: tuple[int, int], b: np.ndarray,
                        degree: float) -> np.ndarray:
    """k (n_i,) placing the poles of the diagonal block ``A_open[a:b, a:b] - b kᵀ`` at
    ``-degree × POLE_SPREAD`` (step 1 of the module text)."""
    a, e = block
    return place_gains(A_open[a:e, a:e], b, -float(degree) * np.asarray(POLE_SPREAD))


@dataclass(frozen=True)
class GainRefinement:
    """Outcome of :func:`refine_gains`: the gains, the spectral abscissa of the full closed
    loop before and after (1/s), and the method sentence."""

    gains: np.ndarray
    abscissa_start: float
    abscissa: float
    method: str


def refine_gains(A_opens: Sequence[np.ndarray], B_list, K: Sequence[np.ndarray], which: int,
                 maxiter: int = 400) -> GainRefinement:
    """Refine the gains of subsystem ``which`` (0-based) by minimising the spectral abscissa of
    the full closed loops ``A_o - Σ B_i k_iᵀ E_i`` (max over the nominal states ``A_opens``),
    every other gain fixed. Nelder-Mead on relative changes ``k = k_0 + x·(|k_0| + ε)``."""
    K = [np.asarray(k, dtype=float) for k in K]
    k0 = K[which]
    scale = np.abs(k0) + 1e-3 * (np.abs(k0).max() + 1.0)
    fixed = [local_feedback_matrix(B_list, [k if i != which else np.zeros_like(k)
                                            for i, k in enumerate(K)])]
    start_mat = [A - fixed[0] for A in A_opens]
    nb = sum(len(k) for k in K[:which])
    b = B_list[which]
    n = len(k0)

    def closed(x):
        k = k0 + x * scale
        return [A.copy() for A in start_mat], k

    def value(x):
        mats, k = closed(x)
        worst = -np.inf
        for M in mats:
            M[nb:nb + n, nb:nb + n] -= np.outer(b, k)
            with np.errstate(all="ignore"):
                ev = np.linalg.eigvals(M) if np.all(np.isfinite(M)) else np.array([np.inf])
            worst = max(worst, float(np.max(ev.real)))
        return worst

    a0 = value(np.zeros(n))
    res = minimize(value, np.zeros(n), method="Nelder-Mead",
                   options={"maxiter": int(maxiter), "xatol": 1e-7, "fatol": 1e-9})
    if res.fun < a0:
        k, a1 = k0 + res.x * scale, float(res.fun)
    else:
        k, a1 = k0, a0
    method = (f"gains of subsystem {which + 1} refined by Nelder-Mead on the spectral abscissa of the "
              f"26-state closed loop: {a0:.4g} → {a1:.4g} 1/s")
    return GainRefinement(k, a0, a1, method)
