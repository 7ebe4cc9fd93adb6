"""The whole stability analysis of the nine-DOF sagittal biped (seed 000, 27.4.2-27.4.3), from
first principles on the project's 20-link model.

Pipeline (each step names its equation):

1. **Mechanism**: :class:`~screwzmp.stability.mechanism.SagittalMechanism` (the 20-link model
   with its inactive DOFs frozen, the Table 27.3 motors, q2 unpowered) around one or more nominal
   states; the exact accelerations and joint torques, and their Jacobians.
2. **Subsystems** (eqs. 27.47, 27.49-27.55): S1..S7 powered; S8* the composite of q2 and the
   stance ankle q4 with ``c_o*``, ``f̄_N`` of the pendulum of the whole mechanism (27.49) and, by
   default, D1, D2 from the linearised two-joint model with every other joint locked (the
   rigid "whole system" pendulum of the seed; any D1, D2 keep the model exact).
3. **Local control** (27.63-27.64): powered joints use the limited-acceleration law of
   eqs. 27.35-27.38 (:func:`screwzmp.control.local.local_gains`) with the time-optimal command
   replaced, inside its linear zone, by ``u* = -ω² Δq - 2ζω Δq̇`` (so ``k5 = u*/d``); the
   composite subsystem (whose pendulum is unstable alone) gets gains by pole placement on the
   model the analysis uses for it (A_z* of 27.55, or its exact locked-rest linearisation for
   the "loaded" decomposition: the closed loop is so non-normal that placing the poles on a
   slightly different matrix moves them a lot). Any subsystem's gains can be given.
4. **Global control** of the three laws of 27.4.3 (eqs. 27.79-27.80): law 1 = local + force
   feedback ``Δu^G = k4 ΔP`` at every powered joint (``k4 = -f2/(a23 b3 Δt)``, eq. 27.38) + ZMP
   feedback; law 2 = local + ZMP feedback; law 3 = local only. The ZMP feedback (27.40-27.45,
   linearised) feeds the generalised force on the unpowered joint, ``ΔP_N = (Δq̈_N -
   c_o* Δq_N)/f̄_N`` (eq. 27.51, what the sole sensors measure, text of 27.79), to the ankle:
   ``ΔP_ZMP = ΔP_N/(1 + γ)`` (γ = mℓL/J*, eq. 27.40 upright), realised within one sample,
   ``Δu = k_ZMP (1/J* - f2)/(a23 b3 Δt) ΔP_ZMP`` (27.42-27.45), with the sign that makes the
   ankle's reaction torque oppose the disturbance.
5. **Decoupled closed loops** Ã_i, Π_i (27.82), H_i (27.70) and V_io (27.71, 27.83-27.85) from
   the allowed joint deviations and the acceleration limit |Δq̈| ≤ Ω_max of the limited-
   acceleration law. Two decompositions: ``"seed"`` — Ã_i = A_i - b_i k_iᵀ of the bare models
   (27.47, 27.55), everything else is coupling; ``"loaded"`` (default) — Ã_i is the exact
   linearised closed loop of subsystem i with every other joint locked (its motor loaded by
   the rigid rest of the mechanism, its gravity, its own share of the global feedback: the
   seed's "pendulum corresponds to the whole system" applied to every subsystem), so that only
   the motion of the other joints counts as coupling.
6. **Coupling** ξ_ij / ξ*_ij (27.73, 27.80) — :mod:`screwzmp.stability.coupling`: exact induced
   norms of the linearised coupling, raised where states sampled in X̃ need it.
7. **Aggregation** G (27.75), the test G·V_o < 0 (27.74), β (27.77); when it fails, whether
   smaller regions would pass (:func:`~screwzmp.stability.aggregation.largest_proven_levels`).
8. **Independent check**: the eigenvalues of the full linearised closed loop (26 states) at each
   nominal — necessary and sufficient for local exponential stability, which the sufficient
   test can only under-state: a proven law must have all Re λ < 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np
from scipy.linalg import block_diag

from screwzmp.control.local import local_gains
from screwzmp.errors import InvalidInputError, SolverError
from screwzmp.progress import report
from screwzmp.stability import seed_example as se
from screwzmp.stability.aggregation import (
    AggregationResult,
    aggregation_matrix,
    aggregation_test,
    largest_proven_levels,
)
from screwzmp.stability.coupling import (
    CouplingEstimate,
    block_bounds,
    sample_region,
    sampled_correction,
)
from screwzmp.stability.lyapunov import (
    Constraint,
    closed_loop,
    level_constant,
    lyapunov_function,
    place_gains,
    stability_degree,
)
from screwzmp.stability.mechanism import (
    COMPOSITE_POWERED,
    POWERED_ORDER,
    UNPOWERED,
    SagittalMechanism,
)
from screwzmp.stability.subsystems import (
    GRAVITY,
    Subsystem,
    composite_subsystem,
    pendulum_constants,
    powered_subsystem,
)

__all__ = [
    "LAWS",
    "DEFAULT_DEVIATIONS",
    "SubsystemReport",
    "LawResult",
    "StabilityAnalysis",
    "analyse",
    "powered_local_gains",
]

LAWS = {1: "local + force feedback + ZMP feedback", 2: "local + ZMP feedback", 3: "local only"}

#: allowed joint deviations of the example (rad), subsystems S1..S7, then (q2, q4).
DEFAULT_DEVIATIONS = se.DEVIATIONS_PRINTED


@dataclass(frozen=True)
class SubsystemReport:
    """One decoupled closed-loop subsystem: model, gains, Ã, poles, Π of eq. 27.82, the
    certified rate of V (used in G), H (eq. 27.70), V_io (eq. 27.71) and what limits it, and the
    condition number of H with every state scaled to its allowed range (a large one makes the
    coupling bounds of the test very conservative)."""

    subsystem: Subsystem
    gains: np.ndarray
    A_cl: np.ndarray
    poles: np.ndarray
    pole_degree: float
    rate: float
    H: np.ndarray | None
    V0: float
    limited_by: str
    balanced_condition: float = float("nan")

    def as_dict(self) -> dict:
        s = self.subsystem
        return {
            "name": s.name,
            "joints": list(s.joints),
            "states": list(s.states),
            "composite": s.composite,
            "A": s.A,
            "B": s.B,
            "F": s.F,
            "gains": self.gains,
            "A_closed": self.A_cl,
            "poles_real": self.poles.real,
            "poles_imag": self.poles.imag,
            "stability_degree": self.pole_degree,
            "rate": self.rate,
            "H": self.H,
            "V0": self.V0,
            "limited_by": self.limited_by,
            "balanced_condition": self.balanced_condition,
        }


@dataclass(frozen=True)
class LawResult:
    """One control law: its decoupled subsystems, coupling numbers, the test, the smaller
    regions that would pass (if any), and the eigenvalue check of the full linearised loop."""

    law: int
    description: str
    subsystems: list[SubsystemReport]
    coupling: CouplingEstimate | None
    test: AggregationResult | None
    proven_levels: np.ndarray | None
    closed_loop_max_real: float
    applicable: bool
    reason: str

    @property
    def V0(self) -> np.ndarray:
        return np.array([s.V0 for s in self.subsystems])

    @property
    def verdict(self) -> str:
        if not self.applicable:
            return f"NOT PROVEN: {self.reason} (this does not mean the system is unstable)"
        return self.test.verdict

    def as_dict(self) -> dict:
        d = {
            "law": self.law,
            "description": self.description,
            "subsystems": [s.as_dict() for s in self.subsystems],
            "V0": self.V0,
            "applicable": self.applicable,
            "reason": self.reason,
            "closed_loop_max_real": self.closed_loop_max_real,
            "closed_loop_stable": self.closed_loop_max_real < 0,
            "proven_levels": self.proven_levels,
            "verdict": self.verdict,
        }
        if self.test is not None:
            d.update(self.test.as_dict())
            d["verdict"] = self.verdict
        else:
            d.update(stable=False, G=None, GV0=None, beta=None, shrinkage_rate=None, failing=[])
        if self.coupling is not None:
            d.update(
                xi=self.coupling.xi,
                xi_linear=self.coupling.linear,
                xi_correction=self.coupling.correction,
                samples=self.coupling.samples,
                violations=self.coupling.violations,
                method=self.coupling.method,
            )
        return d


@dataclass(frozen=True)
class StabilityAnalysis:
    """Everything the analysis found (see :func:`analyse`)."""

    laws: list[LawResult]
    pendulum: dict
    composite: dict
    parameters: dict
    notes: list[str] = field(default_factory=list)

    def law(self, k: int) -> LawResult:
        for r in self.laws:
            if r.law == k:
                return r
        raise InvalidInputError(f"law {k} was not analysed", laws=[r.law for r in self.laws])

    def as_dict(self) -> dict:
        return {
            "laws": [law.as_dict() for law in self.laws],
            "pendulum": self.pendulum,
            "composite": self.composite,
            "parameters": self.parameters,
            "notes": self.notes,
            "sufficient_only": (
                "G·V_o < 0 is a sufficient condition (eq. 27.74): a failed test means "
                "'not proven', not 'unstable'."
            ),
        }


#: upper bounds of the analysis parameters: sampling period Δt (s), bandwidth ω (rad/s),
#: damping ζ and the ZMP gain k_ZMP (far beyond any sensible design; they keep the numbers finite)
MAX_DT, MAX_OMEGA, MAX_ZETA, MAX_K_ZMP = 1.0, 1e4, 1e3, 1e3
#: lower bounds: ω (rad/s) and the allowed joint deviations (rad) (below, the regions' scales
#: 1/s² overflow)
MIN_OMEGA, MIN_DEVIATION = 1e-3, 1e-6


def _positive(name, v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number", **{name: str(v)}) from None
    if not np.isfinite(v) or v <= 0:
        raise InvalidInputError(f"{name} must be a positive number", **{name: v})
    return v


def powered_local_gains(actuator, dt: float, omega: float, zeta: float = 1.0) -> np.ndarray:
    """k (3,) with ``Δu = -kᵀ Δx`` for one powered joint: eqs. 27.37-27.38 (derived k2, see
    :mod:`screwzmp.control.local`) with the time-optimal command in its linear zone,
    ``u* = -ω² Δq - 2ζω Δq̇``, so that ``Δu = k1Δq + k2Δq̇ + k3Δi + u*/d``."""
    g = local_gains(actuator, dt)
    return -np.array([g.k1 - omega**2 / g.d, g.k2 - 2 * zeta * omega / g.d, g.k3])


def _scales(sub: Subsystem, dev, omega, a23) -> np.ndarray:
    """State scales for ``G_0 = diag(1/s²)`` of eq. 27.70: angle = allowed deviation,
    velocity = ω·deviation, current = the current that gives the acceleration ω²·deviation."""
    devs = np.atleast_1d(dev).astype(float)
    if sub.composite:
        dn, dc = devs
        return np.array([dn, omega * dn, dc, omega * dc, omega**2 * dc / abs(a23)])
    (d,) = devs
    return np.array([d, omega * d, omega**2 * d / abs(a23)])


def _check_deviations(deviations):
    devs = list(DEFAULT_DEVIATIONS if deviations is None else deviations)
    if len(devs) != 8:
        raise InvalidInputError(
            "give eight allowed deviations: seven angles for S1..S7 and a pair (q2, q4) for S8*",
            got=len(devs),
        )
    try:
        out = [float(d) for d in devs[:7]]
    except (TypeError, ValueError):
        raise InvalidInputError(
            "the first seven allowed deviations (S1..S7) are single angles in radians"
        ) from None
    try:
        out.append(tuple(float(x) for x in devs[7]))
    except (TypeError, ValueError):
        raise InvalidInputError(
            "the eighth allowed deviation is a pair (unpowered q2, ankle q4) in radians"
        ) from None
    flat = out[:7] + list(out[7])
    if len(out[7]) != 2 or any(not np.isfinite(d) or d <= 0 for d in flat):
        raise InvalidInputError("every allowed deviation must be a positive angle (rad)", deviations=flat)
    if any(not MIN_DEVIATION <= d <= np.pi for d in flat):
        raise InvalidInputError(f"every allowed deviation must lie between {MIN_DEVIATION:g} rad and π",
                                deviations=flat)
    return out


def analyse(
    laws: Sequence[int] = (1, 2, 3),
    *,
    biped=None,
    nominal: Sequence[tuple[Any, Any, Any]] | None = None,
    dt: float = 0.005,
    omega: float = 10.0,
    zeta: float = 1.0,
    omega_max: float = 5.0,
    composite_poles: Sequence[float] | None = None,
    gains: dict[int, Sequence[float]] | None = None,
    deviations: Sequence[Any] | None = None,
    input_limit: float | None = None,
    k_zmp: float = 0.5,
    d1: Sequence[float] | None = None,
    d2: Sequence[float] | None = None,
    decomposition: str = "loaded",
    samples: int = 200,
    seed: int = 0,
    progress=None,
) -> StabilityAnalysis:
    """Stability analysis of the nine-DOF sagittal biped for the control ``laws`` (1, 2, 3).

    Parameters (SI, radians): ``nominal`` a list of (q, v, a) of the twenty joints (default: the
    upright posture at rest); ``dt`` the control sampling period Δt (s); ``omega``, ``zeta`` the
    natural frequency (rad/s) and damping of the linearised acceleration command of the powered
    joints; ``omega_max`` Ω_max (rad/s²) bounding the closed-loop joint accelerations in X̃;
    ``composite_poles`` five negative poles for the composite subsystem (default
    ``(-0.3ω, -0.4ω, -0.5ω, -0.6ω, -1/Δt)``); ``gains`` {subsystem 1..8: k} overrides
    (``Δu = -kᵀΔx``); ``deviations`` the allowed angle deviations (seven numbers, then a pair for
    the composite; default the seed's list); ``input_limit`` an optional |Δu| bound (V) for every
    actuator (eq. 27.83); ``k_zmp`` the ZMP feedback gain (eq. 27.45); ``d1``, ``d2`` the
    composite's coupling vectors for the ``"seed"`` decomposition (default: the locked-rest
    linearisation); ``decomposition``
    ``"loaded"`` or ``"seed"`` (module text, step 5); ``samples`` states sampled in X̃ for the
    nonlinear part of ξ; ``progress(fraction, message)``. Ranges (InvalidInputError outside):
    0 < Δt ≤ 1 s, 1e-3 ≤ ω ≤ 1e4 rad/s, 0 < ζ ≤ 1e3, 0 ≤ k_ZMP ≤ 1e3, deviations 1e-6 rad..π.

    Each law's ``test.stable`` is True when G·V_o < 0 proves asymptotic stability in X̃(0); False
    means NOT PROVEN, which is not "unstable" — ``closed_loop_max_real`` (the largest real part
    of the linearised closed loop's eigenvalues) says what the linearisation alone says.
    """
    if decomposition not in ("loaded", "seed"):
        raise InvalidInputError(
            "decomposition is 'loaded' (each subsystem with its own exact linearised dynamics) "
            "or 'seed' (the bare models of eqs. 27.47 and 27.55)",
            decomposition=str(decomposition),
        )
    laws = tuple(int(law) for law in laws)
    if not laws or any(law not in LAWS for law in laws):
        raise InvalidInputError("the control laws are 1, 2 and 3 (seed 000, 27.4.3)", laws=list(laws))
    dt = _positive("dt", dt)
    omega = _positive("omega", omega)
    zeta = _positive("zeta", zeta)
    omega_max = _positive("omega_max", omega_max)
    k_zmp = float(k_zmp)
    if not np.isfinite(k_zmp) or k_zmp < 0:
        raise InvalidInputError("k_zmp must be a non-negative number", k_zmp=k_zmp)
    # beyond these the gains (ω²/d, k_ZMP/d ...) overflow floating point: refuse with the range
    for name, v, hi, unit in (("dt", dt, MAX_DT, "s"), ("omega", omega, MAX_OMEGA, "rad/s"),
                              ("zeta", zeta, MAX_ZETA, ""), ("k_zmp", k_zmp, MAX_K_ZMP, "")):
        if v > hi:
            raise InvalidInputError(f"{name} must be at most {hi:g} {unit}".rstrip(), **{name: v})
    if omega < MIN_OMEGA:
        raise InvalidInputError(f"omega must be at least {MIN_OMEGA:g} rad/s", omega=omega)
    samples = int(samples)
    if not 0 <= samples <= 20000:
        raise InvalidInputError("samples must be between 0 and 20000", samples=samples)
    if input_limit is not None:
        input_limit = _positive("input_limit", input_limit)
    devs = _check_deviations(deviations)
    if decomposition == "loaded" and (d1 is not None or d2 is not None):
        raise InvalidInputError(
            "D1 and D2 shape the composite model of the 'seed' decomposition; the 'loaded' one "
            "uses the exact locked-rest linearisation: pass decomposition='seed' with them")

    report(progress, 0.0, "building the mechanism")
    if biped is None:
        from screwzmp.models import load_biped

        biped = load_biped("vukobratovic20")
    nominal = [(None, None, None)] if nominal is None else list(nominal)
    if not nominal:
        raise InvalidInputError("give at least one nominal state (q, v, a)")
    mechs = [SagittalMechanism(biped, *nom) for nom in nominal]
    mech = mechs[0]
    L = mech.layout
    blocks = L.blocks
    others = [j for j in mech.active if j not in (UNPOWERED, COMPOSITE_POWERED)]

    jac = []
    for k, mk in enumerate(mechs):
        jac.append(mk.jacobian())
        report(progress, 0.02 + 0.13 * (k + 1) / len(mechs), f"linearised nominal {k + 1}/{len(mechs)}")
    J_locked, _ = mech.jacobian(locked=others)

    # --- subsystems (27.47, 27.49-27.55) ---------------------------------------------------
    pend = mech.pendulum()
    c0, f_n = pendulum_constants(pend["M"], pend["I_o"], pend["rho"], GRAVITY)
    iN = mech.active.index(UNPOWERED)
    ik = mech.active.index(COMPOSITE_POWERED)
    xc = [L.q_idx[COMPOSITE_POWERED], L.v_idx[COMPOSITE_POWERED], L.i_idx[COMPOSITE_POWERED]]
    xn = [L.q_idx[UNPOWERED], L.v_idx[UNPOWERED]]
    ank = mech.actuators[COMPOSITE_POWERED]
    D1 = J_locked[iN, xc] if d1 is None else np.asarray(d1, dtype=float)
    D2 = J_locked[ik, xn] if d2 is None else np.asarray(d2, dtype=float)
    subs: list[Subsystem] = [
        powered_subsystem(
            mech.actuators[j], j, name=f"S{r + 1} {j} ({biped.joints[biped.index(j)]['role']})"
        )
        for r, j in enumerate(POWERED_ORDER)
    ]
    subs.append(
        composite_subsystem(c0, f_n, D1, D2, ank, joints=(UNPOWERED, COMPOSITE_POWERED),
                            name=f"S8* {UNPOWERED} (unpowered) + {COMPOSITE_POWERED} (stance ankle)")
    )

    # --- local gains (27.63) ---------------------------------------------------------------
    gains = {int(k): v for k, v in (gains or {}).items()}
    if any(k not in range(1, 9) for k in gains):
        raise InvalidInputError("gains are given per subsystem 1..8", subsystems=sorted(gains))
    K = []
    for r, sub in enumerate(subs):
        act = mech.actuators[sub.joints[-1]]
        if (r + 1) in gains:
            k = np.asarray(gains[r + 1], dtype=float)
            if k.shape != (sub.order,) or not np.all(np.isfinite(k)):
                raise InvalidInputError(
                    f"subsystem {r + 1} needs {sub.order} finite gains", got=list(k.shape)
                )
        elif sub.composite:
            poles = (
                np.array([-0.3 * omega, -0.4 * omega, -0.5 * omega, -0.6 * omega, -1.0 / dt])
                if composite_poles is None
                else np.asarray(composite_poles, dtype=float)
            )
            design = sub.A
            if decomposition == "loaded":
                # place the poles on the exact locked-rest model the analysis uses for S8*
                cols = xn + xc
                design = sub.A.copy()
                design[1] = J_locked[iN, cols]
                design[3] = J_locked[ik, cols]
            k = place_gains(design, sub.B, poles)
        else:
            k = powered_local_gains(act, dt, omega, zeta)
        K.append(k)
    K_local = block_diag(*[np.outer(sub.B, k) for sub, k in zip(subs, K)])  # (26, 26)

    # --- global control gains (27.38, 27.40-27.45, 27.79) ------------------------------------
    powered = mech.powered
    b3 = np.array([mech.actuators[j].b3 for j in powered])
    a23 = np.array([mech.actuators[j].a23 for j in powered])
    f2 = np.array([mech.actuators[j].f2 for j in powered])
    k4 = -f2 / (a23 * b3 * dt)
    comp = mech.ankle_compensation()
    # the ankle current's immediate effect on the unpowered joint (its reaction torque)
    reaction = J_locked[iN, L.i_idx[COMPOSITE_POWERED]]
    sign = -np.sign(reaction) if reaction != 0 else 1.0
    kappa = sign * k_zmp * (1.0 / comp["J_star"] - ank.f2) / (
        ank.a23 * ank.b3 * dt * (1.0 + comp["gamma"]))
    i_rows = np.array([L.i_idx[j] for j in powered])
    i_ankle = L.i_idx[COMPOSITE_POWERED]
    v_rows = np.array([L.v_idx[j] for j in mech.active])
    q_rows = np.array([L.q_idx[j] for j in mech.active])
    iqN = L.q_idx[UNPOWERED]
    act_all = [mech.actuators[j] for j in powered]
    a32 = np.array([a.a32 for a in act_all])
    a33 = np.array([a.a33 for a in act_all])
    vp = np.array([L.v_idx[j] for j in powered])

    def derivative(dA, dP, X, law):
        """Exact closed-loop state-derivative deviations (n, 26) at deviations X (n, 26) from
        exact acceleration (n, 9) and torque (n, 8) deviations (27.61 with 27.63, 27.79)."""
        d = np.zeros_like(X)
        d[:, q_rows] = X[:, v_rows]
        d[:, v_rows] = dA
        du = -(X @ K_local.T)[:, i_rows] / b3  # local Δu of each powered joint
        if law == 1:
            du = du + k4 * dP
        if law in (1, 2):
            dPN = (dA[:, iN] - c0 * X[:, iqN]) / f_n
            du[:, list(powered).index(COMPOSITE_POWERED)] += kappa * dPN
        d[:, i_rows] = a32 * X[:, vp] + a33 * X[:, i_rows] + b3 * du
        return d

    eye = np.eye(26)
    # each subsystem's own dynamics with every other joint locked (servos infinitely stiff)
    locked_jac = []
    if decomposition == "loaded":
        for sub in subs:
            rest = [j for j in mech.active if j not in sub.joints]
            locked_jac.append(mech.jacobian(locked=rest))
    report(progress, 0.2, "sampling the region")
    rng = np.random.default_rng(seed)

    results = []
    n_laws = len(laws)
    for li, law in enumerate(laws):
        frac0 = 0.2 + 0.8 * li / n_laws
        A_full = [derivative(Ja.T, JP.T, eye, law).T for Ja, JP in jac]  # (26, 26) each
        if not all(np.all(np.isfinite(A)) for A in A_full):
            raise SolverError("the linearised closed loop is not finite: the gains overflow "
                              "(lower ω, ζ, k_ZMP or raise Δt)", law=law)
        max_re = float(max(np.linalg.eigvals(A).real.max() for A in A_full))
        # decoupled closed loops
        reports: list[SubsystemReport] = []
        bad = None
        for r, sub in enumerate(subs):
            a, b = blocks[r]
            act = mech.actuators[sub.joints[-1]]
            if decomposition == "seed":
                A_cl = closed_loop(sub.A, sub.B, K[r])
            else:
                Jl, JPl = locked_jac[r]
                A_cl = derivative(Jl.T, JPl.T, eye, law).T[a:b, a:b].copy()
            poles = np.linalg.eigvals(A_cl)
            Pi = stability_degree(A_cl)
            if Pi <= 0:
                bad = bad or f"the decoupled subsystem {sub.name} is not exponentially stable (max Re σ = {-Pi:.3g})"
                reports.append(SubsystemReport(sub, K[r], A_cl, poles, Pi, Pi, None, float("nan"), "unstable"))
                continue
            sc = _scales(sub, devs[r], omega, act.a23)
            V = lyapunov_function(A_cl, G0=np.diag(1.0 / sc**2), scales=sc)
            cons = []
            for a_idx, dv in zip(sub.angle_index, np.atleast_1d(devs[r])):
                j = sub.joints[list(sub.angle_index).index(a_idx)]
                cons.append(Constraint(np.eye(sub.order)[a_idx], float(dv), f"|Δ{j}| ≤ {dv:g} rad"))
            for a_idx, j in zip(sub.angle_index, sub.joints):
                if j in L.i_idx:  # powered joint: its closed-loop acceleration within Ω_max
                    cons.append(Constraint(A_cl[a_idx + 1], omega_max,
                                           f"|Δq̈({j})| ≤ Ω_max = {omega_max:g} rad/s²"))
            if input_limit is not None:
                cons.append(Constraint(K[r], input_limit, f"|Δu| ≤ {input_limit:g} V"))
            V0, lim = level_constant(V.H, cons)
            cond = float(np.linalg.cond(V.H * sc[:, None] * sc[None, :]))
            reports.append(SubsystemReport(sub, K[r], A_cl, poles, Pi, V.rate, V.H, V0, lim, cond))
        if bad:
            results.append(LawResult(law, LAWS[law], reports, None, None, None, max_re, False, bad))
            report(progress, frac0 + 0.8 / n_laws, f"law {law}: not applicable")
            continue
        H_list = [s.H for s in reports]
        V0 = np.array([s.V0 for s in reports])
        A_dec = block_diag(*[s.A_cl for s in reports])
        # step 1: linear coupling at every nominal
        xi_lin = None
        for A in A_full:
            xb = block_bounds(A - A_dec, blocks, H_list)
            xi_lin = xb if xi_lin is None else np.maximum(xi_lin, xb)
        # step 2: exact coupling at sampled states
        corr = np.zeros(len(blocks))
        viol = 0
        if samples:
            Xs = sample_region(blocks, H_list, V0, samples, rng)
            for km, mk in enumerate(mechs):
                report(progress, frac0 + 0.7 / n_laws * km / len(mechs),
                       f"law {law}: exact coupling at {samples} sampled states, nominal {km + 1}/{len(mechs)}")
                acc0, P0 = mk.nominal()
                acc, P = mk.accelerations_many(mk.x0 + Xs)
                cs = derivative(acc - acc0, P - P0, Xs, law) - Xs @ A_dec.T
                ck, vk = sampled_correction(Xs, cs, blocks, H_list, xi_lin)
                corr = np.maximum(corr, ck)
                viol += vk
        xi = xi_lin + corr[:, None]
        off = xi - np.diag(np.diag(xi))
        xi = np.where(off < 0, 0.0, off) + np.diag(np.diag(xi))
        method = (
            f"ξ from the exact induced norms of the linearised coupling at {len(mechs)} nominal "
            f"state(s), raised where {samples} exact states sampled in X̃ needed it ({viol} did); "
            "an estimate from samples, not a bound proven over all of X̃"
        )
        est = CouplingEstimate(xi, xi_lin, corr, samples, viol, method)
        G = aggregation_matrix([s.rate for s in reports], xi)
        test = aggregation_test(G, V0)
        proven = None if test.stable else largest_proven_levels(G, V0)
        results.append(LawResult(law, LAWS[law], reports, est, test, proven, max_re, True, ""))
        report(progress, frac0 + 0.8 / n_laws, f"law {law}: {'proven' if test.stable else 'not proven'}")

    report(progress, 1.0, "done")
    notes = [
        f"pendulum of the whole mechanism (27.49): M = {pend['M']:.2f} kg, ρ = {pend['rho']:.3f} m, "
        f"I_o + Mρ² = {pend['I_about_joint']:.2f} kg·m² → c_o* = {c0:.3f} 1/s², f̄_N = {f_n:.5f} "
        "(the seed prints 0.882 and 0.01387 for its own model)",
        f"D1 = {np.round(D1, 4).tolist()}, D2 = {np.round(D2, 4).tolist()} "
        + ("(locked-rest linearisation)" if d1 is None and d2 is None else "(given)"),
        f"locked-rest linearisation gives ∂q̈_N/∂q_N = {J_locked[iN, iqN]:.3f} 1/s² "
        f"(pendulum formula: {c0:.3f})",
        "the test is sufficient, not necessary: 'not proven' is not 'unstable'",
    ]
    for res in results:
        conds = [s.balanced_condition for s in res.subsystems]
        worst = int(np.nanargmax(conds)) if np.any(np.isfinite(conds)) else None
        if worst is not None and conds[worst] > 1e8:
            notes.append(
                f"law {res.law}: H of {res.subsystems[worst].subsystem.name} has condition number "
                f"{conds[worst]:.1e} even in balanced units: its region is a needle and every "
                "coupling into it is strongly amplified in the bounds ξ")
    return StabilityAnalysis(
        results,
        dict(pend, c0=c0, f_n=f_n),
        {"c0": c0, "f_n": f_n, "D1": D1, "D2": D2, "kappa_zmp": kappa, "k4": k4,
         "dc0_locked": float(J_locked[iN, iqN]), **comp},
        {"dt": dt, "omega": omega, "zeta": zeta, "omega_max": omega_max, "k_zmp": k_zmp,
         "deviations": devs, "input_limit": input_limit, "samples": samples,
         "nominal_states": len(mechs), "decomposition": decomposition,
         "composite_poles": None if composite_poles is None else list(map(float, composite_poles))},
        notes,
    )
