"""The aggregation test of the vector Lyapunov function method (seed 000, eqs. 27.73-27.78).

Each subsystem ``i`` of the decomposed system carries a Lyapunov function ``V_i`` that decays at
least at rate ``Π_i`` along the decoupled closed loop (eq. 27.68) inside the region
``X̃_i = {V_i ≤ V_io}`` (eq. 27.71), and the coupling between subsystems is bounded by numbers
``ξ_ij`` (eq. 27.73, or ``ξ*_ij`` of eq. 27.80 with global control). Then along the coupled
system ``dV_i/dt ≤ Σ_j G_ij V_j`` with the aggregation matrix

    G_ij = -Π_i δ_ij + ξ_ij                                           (eq. 27.75)

and the comparison principle gives the **sufficient** condition

    G · V_o < 0   (every component)                                   (eq. 27.74)

for asymptotic stability of the whole system in ``X̃(0) = X̃_1 × … × X̃_m`` (eq. 27.72), with the
shrinkage estimate

    max_i V_i(t)/V_io ≤ max_i V_i(0)/V_io · exp(-β t),
    β = min_i β_i,   β_i = -V_io⁻¹ Σ_j G_ij V_jo                       (eqs. 27.76-27.77).

The test is sufficient, not necessary: when it fails, nothing is said about the system
("not proven" is not "unstable"); the bounds ξ_ij may simply be too conservative.
The comparison principle needs the off-diagonal entries to be non-negative (``ξ_ij ≥ 0`` for
``i ≠ j``, eq. 27.73), which is checked.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from screwzmp.errors import InvalidInputError

__all__ = [
    "AggregationResult",
    "PracticalStability",
    "aggregation_matrix",
    "aggregation_test",
    "best_proven_levels",
    "implied_level_constants",
    "largest_proven_levels",
    "practical_stability",
]


def _as_matrix(G, name="G") -> np.ndarray:
    G = np.asarray(G, dtype=float)
    if G.ndim != 2 or G.shape[0] != G.shape[1] or G.shape[0] == 0:
        raise InvalidInputError(
            f"the aggregation matrix {name} must be square (m × m), got shape {G.shape}",
            shape=list(G.shape),
        )
    if not np.all(np.isfinite(G)):
        raise InvalidInputError(f"the aggregation matrix {name} must hold finite numbers")
    return G


def _as_levels(V0, m: int) -> np.ndarray:
    V0 = np.asarray(V0, dtype=float)
    if V0.shape != (m,):
        raise InvalidInputError(
            f"V_o must hold one level V_io per subsystem ({m}), got shape {V0.shape}",
            shape=list(V0.shape),
        )
    if not np.all(np.isfinite(V0)) or np.any(V0 <= 0):
        raise InvalidInputError(
            "every level V_io bounding a region X̃_i = {V_i ≤ V_io} must be a positive number "
            "(eq. 27.71)",
            V0=V0.tolist(),
        )
    return V0


def _check_off_diagonal(M: np.ndarray, message: str) -> None:
    """Refuse a negative off-diagonal entry (coupling numbers bound |coupling|, eq. 27.73);
    ``message`` is formatted with the 1-based ``i``, ``j`` and the ``value``."""
    off = M - np.diag(np.diag(M))
    if np.any(off < 0):
        i, j = np.argwhere(off < 0)[0]
        raise InvalidInputError(
            message.format(i=i + 1, j=j + 1, value=off[i, j]), i=int(i), j=int(j)
        )


def aggregation_matrix(stability_degrees, xi) -> np.ndarray:
    """``G = -diag(Π) + ξ`` (seed 000, eq. 27.75).

    ``stability_degrees``: (m,) the Π_i > 0 of the decoupled subsystems (eq. 27.68);
    ``xi``: (m, m) coupling numbers ξ_ij (eq. 27.73 or 27.80), off-diagonal ≥ 0, diagonal of any
    sign (a coupling that helps the subsystem itself gives ξ_ii < 0).
    """
    Pi = np.asarray(stability_degrees, dtype=float)
    xi = _as_matrix(xi, "ξ")
    if Pi.shape != (xi.shape[0],) or not np.all(np.isfinite(Pi)):
        raise InvalidInputError(
            "one finite stability degree Π_i per subsystem is needed",
            shape=list(Pi.shape),
            m=xi.shape[0],
        )
    _check_off_diagonal(
        xi, "the coupling numbers ξ_ij (i ≠ j) bound |coupling| and must be ≥ 0 (eq. 27.73); "
        "ξ_{i}{j} = {value:g}")
    return -np.diag(Pi) + xi


@dataclass(frozen=True)
class AggregationResult:
    """Outcome of the test ``G·V_o < 0`` (eqs. 27.74-27.77).

    ``GV0`` (m,) the product; ``beta`` (m,) the β_i of eq. 27.77 with their signs (a row that
    fails has β_i ≤ 0); ``shrinkage_rate`` β = min β_i (1/s), a result only when the test passes
    (then > 0) — **None** when it fails, since eq. 27.76 then bounds nothing; ``stable`` True iff
    every component of G·V_o is negative, i.e. asymptotic stability in X̃(0) is PROVEN.
    ``stable`` False means NOT PROVEN, not unstable.
    ``failing`` lists the subsystems (numbered from 1) whose row is ≥ 0; ``verdict`` says it.
    """

    G: np.ndarray
    V0: np.ndarray
    GV0: np.ndarray
    beta: np.ndarray
    shrinkage_rate: float | None
    stable: bool
    failing: tuple[int, ...] = field(default_factory=tuple)
    verdict: str = ""

    def as_dict(self) -> dict:
        """The test as plain data: G, V_o, G·V_o, the verdict and the rates (arrays as lists by the app)."""
        return {
            "G": self.G,
            "V0": self.V0,
            "GV0": self.GV0,
            "beta": self.beta,
            "shrinkage_rate": self.shrinkage_rate,
            "stable": self.stable,
            "failing": list(self.failing),
            "verdict": self.verdict,
        }


def aggregation_test(G, V0) -> AggregationResult:
    """The sufficient stability test ``G·V_o < 0`` and the shrinkage rate (eqs. 27.74-27.77).

    ``G``: (m, m) aggregation matrix (eq. 27.75), off-diagonal ≥ 0; ``V0``: (m,) the positive
    levels V_io of the regions X̃_i (eq. 27.71). Raises InvalidInputError for a non-square or
    non-finite G, a V_o of the wrong length or with a non-positive entry, or a negative
    off-diagonal G_ij.
    """
    G = _as_matrix(G)
    m = G.shape[0]
    V0 = _as_levels(V0, m)
    _check_off_diagonal(
        G, "the off-diagonal entries of G are coupling numbers ξ_ij ≥ 0 (eqs. 27.73, 27.75); "
        "G_{i}{j} = {value:g} is negative")
    with np.errstate(over="ignore", invalid="ignore"):
        GV0 = G @ V0
    if not np.all(np.isfinite(GV0)):
        raise InvalidInputError("G·V_o overflows: the numbers of G and V_o are too large")
    beta = -GV0 / V0
    failing = tuple(int(i) + 1 for i in np.flatnonzero(GV0 >= 0))
    stable = not failing
    rate = float(beta.min()) if stable else None
    if stable:
        verdict = (
            f"G·V_o < 0 in every row: the whole system is asymptotically stable in X̃(0) "
            f"(sufficient condition, eq. 27.74); the regions shrink at least as exp(-{rate:.4g} t)."
        )
    else:
        rows = ", ".join(str(i) for i in failing)
        verdict = (
            f"G·V_o is not negative in row(s) {rows}: stability is NOT PROVEN by this test. "
            "The test is sufficient, not necessary, so this does not mean the system is "
            "unstable: the coupling bounds may be too conservative, or the regions too large."
        )
    return AggregationResult(G, V0, GV0, beta, rate, stable, failing, verdict)


def implied_level_constants(G, GV0=None, beta=None) -> np.ndarray:
    """The levels V_o that a printed table implies: ``V_o = G⁻¹ (G·V_o)`` from G and the printed
    product, or ``V_io = -(G·V_o)_i / β_i`` from the printed product and shrinkage numbers
    (eq. 27.77). Used to read seed 000 Table 27.4 against its printed list of V_io.
    """
    if GV0 is None:
        raise InvalidInputError("the printed product G·V_o is needed")
    GV0 = np.asarray(GV0, dtype=float)
    if beta is not None:
        beta = np.asarray(beta, dtype=float)
        if beta.shape != GV0.shape or np.any(beta == 0):
            raise InvalidInputError("β must have the shape of G·V_o and no zero entry")
        return -GV0 / beta
    G = _as_matrix(G)
    return np.linalg.solve(G, GV0)


def largest_proven_levels(G, V0_max) -> np.ndarray | None:
    """Levels ``V ≤ V0_max`` (entrywise, each X̃_i shrunk if needed) with ``G·V < 0``, or None.

    Any smaller level still bounds a valid region (``{V_i ≤ c} ⊆ {V_i ≤ V_io}`` keeps eq. 27.71),
    so the test may pass on smaller regions when it fails on the largest ones. For a Metzler G
    a positive V with G·V < 0 exists iff G is Hurwitz (-G is an M-matrix); then the Perron
    eigenvector v of G (G v = λ v, λ < 0, v > 0) works, scaled to fit inside ``V0_max``:
    ``V = v · min_i V0_max,i / v_i``. Returns None when G is not Hurwitz: then no choice of
    regions passes the test (it is still only "not proven").
    """
    G = _as_matrix(G)
    V0_max = _as_levels(V0_max, G.shape[0])
    lam, vecs = np.linalg.eig(G)
    k = int(np.argmax(lam.real))
    if lam[k].real >= 0:
        return None
    v = np.abs(np.real(vecs[:, k]))
    if np.any(v <= 0):  # reducible G: fall back to a linear solve G V = -V0_max
        try:
            v = np.linalg.solve(G, -V0_max)
        except np.linalg.LinAlgError:
            return None
        if np.any(v <= 0):
            return None
    V = v * np.min(V0_max / v)
    if not np.all(G @ V < 0):
        return None
    return V


@dataclass(frozen=True)
class PracticalStability:
    """Practical stability check of eq. 27.78 on box-shaped regions.

    ``initial_inside`` X^I ⊆ X̃(0); ``allowed_inside`` X̃(t) ⊆ X^t for all t ∈ T (the regions only
    shrink, so t = 0 is the worst case); ``final_inside`` X̃(t) ⊆ X^F for t ≥ τ_s;
    ``time_to_final`` the earliest t after which X̃(t) ⊆ X^F (inf if never proven);
    ``r0`` = max_i V_i(Δx(0))/V_io over X^I; ``practically_stable`` all three.
    """

    initial_inside: bool
    allowed_inside: bool
    final_inside: bool
    time_to_final: float
    r0: float
    practically_stable: bool


def _box_vertices(half):
    half = np.asarray(half, dtype=float)
    n = half.size
    signs = ((np.arange(2**n)[:, None] >> np.arange(n)) & 1) * 2 - 1
    return signs * half


def practical_stability(
    result: AggregationResult,
    H,
    initial_box,
    allowed_box,
    final_box,
    tau_s: float,
) -> PracticalStability:
    """Check eq. 27.78 with the shrinking estimate X̃(t) of eq. 27.76.

    ``H``: list of the m Lyapunov matrices H_i (n_i × n_i); ``initial_box``, ``allowed_box``,
    ``final_box``: lists of m arrays (n_i,) of half-widths of the boxes X^I, X^t, X^F for each
    subsystem's state deviation (use ``np.inf`` for an unbounded coordinate); ``tau_s`` (s) the
    time after which the state must be in X^F.

    X̃(t) = {V_i ≤ r0 V_io e^{-βt}} with r0 = max over X^I of max_i V_i/V_io (the maximum of a
    convex quadratic over a box is at a vertex); an ellipsoid {xᵀHx ≤ c²} lies in a box of
    half-widths w iff c·sqrt((H⁻¹)_jj) ≤ w_j for every j.
    """
    if not result.stable:
        return PracticalStability(False, False, False, float("inf"), float("nan"), False)
    m = len(result.V0)
    if not (len(H) == len(initial_box) == len(allowed_box) == len(final_box) == m):
        raise InvalidInputError("one H, one initial, allowed and final box per subsystem")
    r0 = 0.0
    spans = []
    for i in range(m):
        Hi = np.asarray(H[i], dtype=float)
        verts = _box_vertices(initial_box[i])
        v = np.sqrt(np.einsum("ki,ij,kj->k", verts, Hi, verts)).max()
        r0 = max(r0, v / result.V0[i])
        spans.append(np.sqrt(np.diag(np.linalg.inv(Hi))))
    initial_inside = r0 <= 1.0
    beta = result.shrinkage_rate
    # largest admissible radius factor for each box: min_j w_j / (V_io sqrt(H^-1_jj))
    def admissible(boxes):
        return min(
            float(np.min(np.asarray(boxes[i], dtype=float) / (result.V0[i] * spans[i]))) for i in range(m)
        )

    allowed_inside = r0 <= admissible(allowed_box)
    rf = admissible(final_box)
    if r0 <= rf:
        t_final = 0.0
    elif rf <= 0:
        t_final = float("inf")
    else:
        t_final = float(np.log(r0 / rf) / beta)
    final_inside = t_final <= tau_s
    return PracticalStability(
        bool(initial_inside),
        bool(allowed_inside),
        bool(final_inside),
        t_final,
        float(r0),
        bool(initial_inside and allowed_inside and final_inside),
    )


def best_proven_levels(G, V0_max, margin: float = 0.05) -> np.ndarray | None:
    """The levels ``V ≤ V0_max`` with ``G·V < 0`` that shrink the regions the least in the
    worst subsystem: maximise t subject to ``t·V0_max ≤ V ≤ V0_max`` and
    ``(G + δI)·V ≤ 0`` with ``δ = margin·|λ_P|`` (λ_P < 0 the Perron root of G), so that every
    β_i ≥ δ > 0 (a linear programme, scipy ``linprog``). None when G is not Hurwitz (then no
    levels pass) or the programme fails."""
    from scipy.optimize import linprog

    G = _as_matrix(G)
    m = G.shape[0]
    V0_max = _as_levels(V0_max, m)
    lam = float(np.max(np.linalg.eigvals(G).real))
    if lam >= 0:
        return None
    d = margin * abs(lam)
    # work in u = V / V0_max (well scaled): variables (u_1..u_m, t); maximise t
    Gs = (G + d * np.eye(m)) * V0_max[None, :]
    A_ub = np.vstack([np.hstack([Gs, np.zeros((m, 1))]),
                      np.hstack([-np.eye(m), np.ones((m, 1))])])
    b_ub = np.zeros(2 * m)
    c = np.zeros(m + 1)
    c[-1] = -1.0
    res = linprog(c, A_ub=A_ub, b_ub=b_ub, bounds=[(0.0, 1.0)] * m + [(0.0, 1.0)], method="highs")
    if not res.success or res.x[-1] <= 0:
        return None
    V = res.x[:m] * V0_max
    if np.any(V <= 0) or not np.all(G @ V < 0):
        return None
    return V
