"""Decoupled subsystems under local feedback and their Lyapunov functions (seed 000, eqs.
27.62-27.71, 27.82-27.85).

* Local feedback ``Δu_i = -k_iᵀ Δx_i`` (eq. 27.63) closes each decoupled subsystem:
  ``Ã_i = A_i - b_i k_iᵀ`` (eq. 27.64).
* Its stability degree is ``Π_i = min_p |Re σ_p|`` over the poles σ_p (eq. 27.82); we return
  ``-max Re σ_p`` so that a negative number flags an unstable closed loop.
* The Lyapunov function ``V_i = (Δxᵀ H_i Δx)^½`` (eq. 27.69) uses H_i from the Lyapunov matrix
  equation ``Ãᵀ H + H Ã = -G`` (eq. 27.70), solved by
  :func:`scipy.linalg.solve_continuous_lyapunov`. The seed suggests ``G = Π H`` so that
  ``V̇ ≤ -Π V`` (eq. 27.68); we realise that exactly by choosing ``G = G_0 + 2 γ H`` with a
  positive definite ``G_0`` and a rate ``γ`` just below the pole bound, i.e. solving
  ``(Ã + γ I)ᵀ H + H (Ã + γ I) = -G_0``. Then along the decoupled loop
  ``V̇ = -Δxᵀ(G_0 + 2γH)Δx / (2V) ≤ -γ V``, and the certified rate of this V is
  ``Π_V = γ + λ_min(H⁻¹ G_0)/2`` (computed, not assumed).
* The region ``X̃_i = {V_i ≤ V_io}`` must lie in the region X_i where the linear analysis holds
  (eqs. 27.71, 27.83-27.85): ``|k_iᵀ Δx| < ū_m`` (input limit), ``|k̄_iᵀ Δx| ≤ k̄_m`` (motor
  velocity-torque characteristic) and ``|Δq_j| ≤ Δq_j,max`` (allowed deviations). On the
  ellipsoid ``{xᵀ H x ≤ V²}`` the largest ``|cᵀx|`` is ``V (cᵀ H⁻¹ c)^½``, so the largest
  admissible level is ``V_io = min_c bound_c / (cᵀ H⁻¹ c)^½`` — exact, no sampling.
* The **modal** choice (:func:`modal_lyapunov_function`) is the H that reaches the largest
  possible rate: with the eigenvectors W of Ã (columns normalised in the scaled coordinates
  z = x/s), ``H = D⁻¹ W⁻ᴴ W⁻¹ D⁻¹`` makes ``V = |W⁻¹ z|`` and ``V̇ ≤ -Π V`` with Π of eq. 27.82
  itself (no margin); its condition number in scaled units is cond(W)², the price of a
  non-normal closed loop.
* :func:`scaled_condition` — cond(D H D), the condition number of H with every state measured
  in its own scale (rad, rad/s, A of the allowed region): the number reported beside verdicts.
* :func:`condition_floor` — how small that number can be for *any* Lyapunov function of the
  loop: if ``V = xᵀHx`` does not increase along ``ẋ = Ãx``, then
  ``λ_min(H)|x(t)|² ≤ V(t) ≤ V(0) ≤ λ_max(H)|x(0)|²``, so ``‖e^{Ãt}‖² ≤ cond(H)`` for every t.
  The largest transient growth of the loop (in the same scaled units) is therefore a lower
  bound of cond(D H D) for every admissible H: a non-normal loop forces a needle, whatever
  the method that chooses H.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
from scipy.linalg import eigh, solve_continuous_lyapunov
from scipy.signal import place_poles

from screwzmp.errors import InvalidInputError, SolverError

__all__ = [
    "Constraint",
    "LyapunovFunction",
    "closed_loop",
    "condition_floor",
    "level_constant",
    "lqr_gains",
    "lyapunov_function",
    "modal_lyapunov_function",
    "place_gains",
    "scaled_condition",
    "stability_degree",
]


def closed_loop(A, b, k) -> np.ndarray:
    """``Ã = A - b kᵀ`` (eq. 27.64) for the local feedback ``Δu = -kᵀ Δx`` (eq. 27.63).

    ``A`` (n, n), ``b`` (n,), ``k`` (n,) → (n, n).
    """
    A = np.asarray(A, dtype=float)
    b = np.asarray(b, dtype=float).reshape(-1)
    k = np.asarray(k, dtype=float).reshape(-1)
    n = A.shape[0]
    if A.shape != (n, n) or b.shape != (n,) or k.shape != (n,):
        raise InvalidInputError(
            f"the gains k must have one entry per state ({n})", shape=list(k.shape)
        )
    if not np.all(np.isfinite(k)):
        raise InvalidInputError("the feedback gains must be finite", k=k.tolist())
    return A - np.outer(b, k)


def stability_degree(A_cl) -> float:
    """``Π = min_p |Re σ_p|`` (eq. 27.82) if every pole is in the left half-plane; in general
    ``-max_p Re σ_p`` (negative: the closed loop is unstable, so no Π exists)."""
    return float(-np.max(np.linalg.eigvals(np.asarray(A_cl, dtype=float)).real))


def place_gains(A, b, poles) -> np.ndarray:
    """Gains k with the closed-loop poles ``poles`` (scipy.signal.place_poles): (n,)."""
    A = np.asarray(A, dtype=float)
    poles = np.asarray(poles)
    if poles.shape != (A.shape[0],):
        raise InvalidInputError(
            f"give one pole per state ({A.shape[0]})", count=int(poles.size)
        )
    if np.any(np.real(poles) >= 0):
        raise InvalidInputError(
            "the poles must have negative real parts for an exponentially stable loop",
            poles_real=np.real(poles).tolist(),
            poles_imag=np.imag(poles).tolist(),
        )
    try:
        res = place_poles(A, np.asarray(b, dtype=float).reshape(-1, 1), poles)
    except ValueError as exc:
        raise SolverError(f"pole placement failed: {exc}") from None
    return res.gain_matrix.reshape(-1)


def lqr_gains(A, b, Q, r: float) -> np.ndarray:
    """The LQR gains ``k = r⁻¹ bᵀ X`` with X from the Riccati equation (scipy): (n,)."""
    from scipy.linalg import solve_continuous_are

    A = np.asarray(A, dtype=float)
    bb = np.asarray(b, dtype=float).reshape(-1, 1)
    try:
        X = solve_continuous_are(A, bb, np.asarray(Q, dtype=float), np.array([[float(r)]]))
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise SolverError(f"the Riccati equation has no stabilising solution: {exc}") from None
    return (bb.T @ X).reshape(-1) / float(r)


@dataclass(frozen=True)
class LyapunovFunction:
    """``V(Δx) = (Δxᵀ H Δx)^½`` (eq. 27.69) of one decoupled closed-loop subsystem.

    ``H`` (n, n) symmetric positive definite; ``A_cl`` the closed loop Ã; ``pole_degree`` Π of
    eq. 27.82; ``rate`` the certified Π_V with ``V̇ ≤ -Π_V V`` along Ã (used in G, eq. 27.75).
    """

    H: np.ndarray
    A_cl: np.ndarray
    pole_degree: float
    rate: float
    G0: np.ndarray = field(repr=False, default=None)

    def __call__(self, dx) -> np.ndarray:
        """V for (n,) or (N, n) deviations → scalar or (N,)."""
        dx = np.asarray(dx, dtype=float)
        return np.sqrt(np.einsum("...i,ij,...j->...", dx, self.H, dx))

    def gradient(self, dx) -> np.ndarray:
        """grad V = H Δx / V, for (n,) or (N, n)."""
        dx = np.asarray(dx, dtype=float)
        return (dx @ self.H) / self(dx)[..., None]

    def derivative_rate(self, dx) -> np.ndarray:
        """V̇/V along the decoupled loop, Δxᵀ Ãᵀ H Δx / V² (≤ -rate)."""
        dx = np.asarray(dx, dtype=float)
        num = np.einsum("...i,ij,...j->...", dx, self.H @ self.A_cl, dx)
        return num / self(dx) ** 2


def lyapunov_function(A_cl, G0=None, margin: float = 0.05, scales=None) -> LyapunovFunction:
    """V_i of eq. 27.69 with H_i from eq. 27.70 (see the module text for the choice of G).

    ``A_cl`` (n, n) Hurwitz closed-loop matrix; ``G0`` (n, n) positive definite (default
    ``I``); ``margin`` in (0, 1): the shift is ``γ = (1 - margin) Π`` so that ``Ã + γI`` stays
    Hurwitz; ``scales`` (n,) optional state scales s (rad, rad/s, A): the equation is solved in
    the balanced coordinates z = x/s (same H, better-conditioned arithmetic when the states
    have very different units).
    """
    A_cl = np.asarray(A_cl, dtype=float)
    n = A_cl.shape[0]
    Pi = stability_degree(A_cl)
    if Pi <= 0:
        raise InvalidInputError(
            "the closed-loop subsystem is not exponentially stable (a pole has Re σ ≥ 0), "
            "so it has no quadratic Lyapunov function: choose other gains",
            max_real_part=-Pi,
        )
    if not (0.0 < margin < 1.0):
        raise InvalidInputError("the margin must lie in (0, 1)", margin=margin)
    G0 = np.eye(n) if G0 is None else np.asarray(G0, dtype=float)
    if G0.shape != (n, n) or not np.all(np.isfinite(G0)) or np.any(np.linalg.eigvalsh(0.5 * (G0 + G0.T)) <= 0):
        raise InvalidInputError("G of eq. 27.70 must be symmetric positive definite")
    gamma = (1.0 - margin) * Pi
    d = np.ones(n) if scales is None else np.asarray(scales, dtype=float)
    if d.shape != (n,) or np.any(~np.isfinite(d)) or np.any(d <= 0):
        raise InvalidInputError("the state scales must be n positive numbers", scales=np.asarray(d).tolist())
    Az = A_cl * d[None, :] / d[:, None]            # D⁻¹ Ã D
    Gz = G0 * d[:, None] * d[None, :]              # D G0 D
    Hz = solve_continuous_lyapunov((Az + gamma * np.eye(n)).T, -Gz)
    Hz = 0.5 * (Hz + Hz.T)
    lam = np.linalg.eigvalsh(Hz)
    if lam.min() <= 0 or not np.all(np.isfinite(Hz)):
        raise SolverError("the Lyapunov equation gave no positive definite H", eig_min=float(lam.min()))
    Qz = -(Az.T @ Hz + Hz @ Az)
    try:
        rate = float(eigh(0.5 * (Qz + Qz.T), Hz, eigvals_only=True).min() / 2.0)
    except np.linalg.LinAlgError as exc:  # H positive definite only to round-off
        raise SolverError("the Lyapunov matrix H is too ill-conditioned to use (its smallest "
                          "eigenvalue is lost in round-off): choose less extreme gains",
                          eig_min=float(lam.min()), eig_max=float(lam.max())) from exc
    H = Hz / d[:, None] / d[None, :]               # D⁻¹ H_z D⁻¹
    return LyapunovFunction(H, A_cl, Pi, rate, G0)


@dataclass(frozen=True)
class Constraint:
    """A linear bound ``|cᵀ Δx| ≤ bound`` that X̃_i must respect (eqs. 27.83-27.85)."""

    c: np.ndarray
    bound: float
    label: str


def level_constant(H, constraints: Sequence[Constraint]) -> tuple[float, str]:
    """The largest ``V_io`` with ``{V ≤ V_io} ⊆ ∩ {|cᵀx| ≤ bound}`` (eq. 27.71), and the label
    of the constraint that sets it. ``V_io = min bound / (cᵀ H⁻¹ c)^½``."""
    H = np.asarray(H, dtype=float)
    if not constraints:
        raise InvalidInputError("at least one constraint (an allowed deviation) bounds X̃_i")
    Hinv = np.linalg.inv(H)
    best, label = np.inf, ""
    for con in constraints:
        c = np.asarray(con.c, dtype=float)
        if con.bound <= 0 or not np.isfinite(con.bound):
            raise InvalidInputError(
                f"the bound of '{con.label}' must be a positive number", bound=con.bound
            )
        span = float(np.sqrt(c @ Hinv @ c))
        if span == 0:
            continue
        v = con.bound / span
        if v < best:
            best, label = v, con.label
    if not np.isfinite(best):
        raise InvalidInputError("the constraints do not bound the region")
    return float(best), label


def _check_scales(scales, n) -> np.ndarray:
    d = np.ones(n) if scales is None else np.asarray(scales, dtype=float)
    if d.shape != (n,) or np.any(~np.isfinite(d)) or np.any(d <= 0):
        raise InvalidInputError("the state scales must be n positive numbers", scales=np.asarray(d).tolist())
    return d


def _certified_rate(A_cl: np.ndarray, H: np.ndarray) -> float:
    """The largest ρ with ``ÃᵀH + HÃ ≤ -2ρH``: ``λ_min(H⁻¹ Q)/2``, Q = -(ÃᵀH + HÃ)."""
    Q = -(A_cl.T @ H + H @ A_cl)
    try:
        return float(eigh(0.5 * (Q + Q.T), H, eigvals_only=True).min() / 2.0)
    except np.linalg.LinAlgError as exc:
        raise SolverError("the Lyapunov matrix H is too ill-conditioned to use (its smallest "
                          "eigenvalue is lost in round-off): choose less extreme gains") from exc


def modal_lyapunov_function(A_cl, scales=None) -> LyapunovFunction:
    """V_i of eq. 27.69 with the H that certifies the stability degree Π itself (eq. 27.68).

    ``A_cl`` (n, n) Hurwitz and diagonalisable; ``scales`` (n,) the state scales s. In
    z = x/s, with ``Ã_z = W Λ W⁻¹`` (columns of W of unit length, which is within √n of the
    best-conditioned eigenvector basis, van der Sluis), ``H_z = W⁻ᴴ W⁻¹`` (real: conjugate
    eigenvectors pair up) gives ``V = |W⁻¹ z|``, ``V̇ = Σ Re λ_k |w_k|² / V ≤ -Π V``. Then
    ``H = D⁻¹ H_z D⁻¹``. The certified rate is recomputed from H (not assumed). ``G0`` of the
    result is ``-(ÃᵀH + HÃ)`` (eq. 27.70 with this H).
    """
    A_cl = np.asarray(A_cl, dtype=float)
    n = A_cl.shape[0]
    Pi = stability_degree(A_cl)
    if Pi <= 0:
        raise InvalidInputError(
            "the closed-loop subsystem is not exponentially stable (a pole has Re σ ≥ 0), "
            "so it has no quadratic Lyapunov function: choose other gains",
            max_real_part=-Pi,
        )
    d = _check_scales(scales, n)
    Az = A_cl * d[None, :] / d[:, None]
    _, W = np.linalg.eig(Az)
    W = W / np.linalg.norm(W, axis=0)
    if np.linalg.cond(W) > 1e12:
        raise SolverError("the closed loop is (nearly) defective: its eigenvectors are almost "
                          "parallel, so it has no modal Lyapunov matrix", cond=float(np.linalg.cond(W)))
    Wi = np.linalg.inv(W)
    Hz = (Wi.conj().T @ Wi).real
    Hz = 0.5 * (Hz + Hz.T)
    H = Hz / d[:, None] / d[None, :]
    rate = _certified_rate(A_cl, H)
    return LyapunovFunction(H, A_cl, Pi, rate, -(A_cl.T @ H + H @ A_cl))


def scaled_condition(H, scales=None) -> float:
    """cond(D H D) with D = diag(scales): the condition number of H with each state measured
    in its own scale (for the report beside every verdict)."""
    H = np.asarray(H, dtype=float)
    d = _check_scales(scales, H.shape[0])
    return float(np.linalg.cond(H * d[:, None] * d[None, :]))


def condition_floor(A_cl, scales=None, per_octave: int = 4) -> float:
    """A lower bound of cond(D H D) (D = diag(scales)) valid for **every** H with
    ``ÃᵀH + HÃ ≤ 0`` — every Lyapunov matrix of the loop, optimised or not (module text):
    ``max_t ‖D⁻¹ e^{Ãt} D‖₂²`` over instants from 0.01/|σ|_max to 10/Π, ``per_octave`` per
    doubling of t (``per_octave`` matrix exponentials, then squarings: e^{2Ãt} = (e^{Ãt})²);
    the maximum over a grid is below the supremum, so the bound stays valid. ``A_cl`` (n, n)
    Hurwitz; returns ``inf`` if it is not (no such H exists)."""
    from scipy.linalg import expm

    A = np.asarray(A_cl, dtype=float)
    d = _check_scales(scales, A.shape[0])
    ev = np.linalg.eigvals(A)
    if not np.all(ev.real < 0):
        return float("inf")
    Az = A * d[None, :] / d[:, None]
    t0 = 0.01 / float(np.max(np.abs(ev)))
    t1 = 10.0 / float(-np.max(ev.real))
    octaves = int(np.ceil(np.log2(t1 / t0)))
    best = 1.0
    for j in range(int(per_octave)):
        E = expm(Az * (t0 * 2.0 ** (j / per_octave)))
        for _ in range(octaves + 1):
            best = max(best, float(np.linalg.norm(E, 2)))
            E = E @ E
    return best**2
