"""The whole stability analysis of the nine-DOF sagittal biped (seed 000, 27.4.2-27.4.3), from
first principles on the project's 20-link model.

:func:`analyse` validates its arguments into an :class:`AnalysisParameters` and runs named
steps, each with its equations:

1. :func:`build_model` — **mechanism and subsystems**: :class:`SagittalMechanism` (the 20-link
   model with its inactive DOFs frozen, the Table 27.3 motors, q2 unpowered) around one or more
   nominal states, its Jacobians; S1..S7 powered (eq. 27.47); S8* the composite of q2 and the
   stance ankle q4 (eqs. 27.49-27.55) with ``c_o*``, ``f̄_N`` of the pendulum of the whole
   mechanism and, by default, D1, D2 from the locked-rest linearisation.
2. :func:`global_feedback` — **global control** of the three laws (eqs. 27.38, 27.40-27.45,
   27.79): law 1 = local + force feedback ``Δu^G = k4 ΔP`` at every powered joint
   (``k4 = -f2/(a23 b3 Δt)``) + ZMP feedback; law 2 = local + ZMP feedback; law 3 = local only.
   The ZMP feedback feeds the generalised force on the unpowered joint,
   ``ΔP_N = (Δq̈_N - c_o* Δq_N)/f̄_N`` (eq. 27.51), to the ankle:
   ``Δu = k_ZMP (1/J* - f2)/(a23 b3 Δt (1 + γ)) ΔP_N`` (27.40-27.45), with the sign that makes
   the ankle's reaction torque oppose the disturbance.
3. :func:`open_loops` — the **linearised closed loop without the local gains**, A_o (26 × 26,
   one per nominal), and, for the ``"loaded"`` decomposition, each subsystem's own block with
   every other joint locked.
4. :func:`design_local_gains` — **local gains** (eq. 27.63). ``gain_design="full"`` (default):
   designed on the full closed loop (:mod:`screwzmp.stability.gain_design`: pole placement of
   the powered joints at a stability degree of the seed's order on their blocks of A_o, the
   composite's gains refined on the spectral abscissa of the 26-state loop); ``"local"``: the
   earlier per-subsystem design (the limited-acceleration law of eqs. 27.35-27.38 in its linear
   zone, ``u* = -ω² Δq - 2ζω Δq̇``; the composite's poles placed on its locked-rest model).
   Given ``gains`` override either.
5. :func:`analyse_law` — **one law**: the subsystems of the test (``groups``, below), their
   decoupled closed loops Ã_i and Π_i (27.64, 27.82), H_i (27.70) chosen to make the test
   strongest (:mod:`screwzmp.stability.lyapunov_choice`: the best of four shapes, then a Powell
   search within eq. 27.70's family on the Perron root of G), V_io (27.71, 27.83-27.85), ξ
   (27.73, 27.80: exact induced norms of the linearised coupling, raised where sampled exact
   states need it), G (27.75), the test G·V_o < 0 (27.74) — when it fails on the largest
   regions but G is Hurwitz, on the largest shrunk regions that pass (a linear programme) —,
   β (27.77) only when it passes, pairs that block any V_o, and the **independent check**: the
   eigenvalues of the full 26-state linearised closed loop. Its sub-steps: :func:`law_setup`
   (open loops, local gains, closed loops, the subsystems of the test), :func:`decoupled_models`
   (Ã_i and the state scales), :func:`lyapunov_matrices` (H_i), :func:`subsystem_report` (V_io,
   cond(H_i) and its floor), :func:`coupling_numbers` (ξ and the round-off check),
   :func:`aggregation_step` (G, the test, the shrunk regions).
6. :func:`analysis_notes` — sentences for the report.

Subsystems of the test (``groups``): the seed's eight (``"seed"``: S1..S7 powered, S8* the
composite) or groups of them, each group one subsystem with its members' states stacked. The
default, ``((1, 2, 3, 7, 8), (4,), (5,), (6,))``, enlarges the composite to the stance chain and
the sagittal M2 joints (stance knee, both hips, trunk pitch, foot edge, stance ankle) and keeps
the swing knee, the swing ankle and the frontal trunk apart: on the project's mechanism the
seed's S8* alone cannot pass (its block of the full loop is unstable: G_88 > 0 whatever H_8),
nor any group of S8* that lacks the stance hip or the trunk pitch (its block is unstable too); this is the
finest grouping found that passes — it proves laws 1, 2 and 3.

Decompositions (the decoupled model of each subsystem of the test): ``"block"`` (default) — Ã_i
is its diagonal block of the full linearised closed loop (every other state at its nominal; its
diagonal coupling is then zero at the nominal); ``"loaded"`` — the exact linearised closed loop
of its joints with every other joint locked; ``"seed"`` — Ã_i = A_i - b_i k_iᵀ of the bare
models (27.47, 27.55). The local gains are those of the eight subsystems whatever the grouping.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from typing import Any, Sequence

import numpy as np
from scipy.linalg import block_diag

from screwzmp.checks import check_deviations, positive_scalar
from screwzmp.control.local import local_gains
from screwzmp.errors import InvalidInputError, SolverError
from screwzmp.progress import report
from screwzmp.stability import seed_example as se
from screwzmp.stability.aggregation import (
    AggregationResult,
    aggregation_matrix,
    aggregation_test,
    best_proven_levels,
    largest_proven_levels,
)
from screwzmp.stability.coupling import (
    CouplingEstimate,
    block_bounds,
    sample_region,
    sampled_correction,
)
from screwzmp.stability.gain_design import (
    local_feedback_matrix,
    powered_block_gains,
    refine_gains,
    spectral_abscissa,
)
from screwzmp.stability.lyapunov import (
    Constraint,
    LyapunovFunction,
    closed_loop,
    condition_floor,
    level_constant,
    lyapunov_function,
    modal_lyapunov_function,
    place_gains,
    scaled_condition,
    stability_degree,
)
from screwzmp.stability.lyapunov_choice import (
    choose_lyapunov_matrices,
    pair_obstructions,
    perron_root,
    prefer_conditioned,
    refine_lyapunov_matrices,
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
    "DEFAULT_DEVIATIONS",
    "LAWS",
    "AnalysisParameters",
    "LawResult",
    "LawSetup",
    "StabilityAnalysis",
    "SubsystemReport",
    "aggregation_step",
    "analyse",
    "analyse_law",
    "analysis_notes",
    "build_model",
    "closed_loop_rhs",
    "coupling_numbers",
    "decoupled_models",
    "design_local_gains",
    "global_feedback",
    "law_setup",
    "lyapunov_matrices",
    "open_loops",
    "powered_local_gains",
    "subsystem_report",
]

LAWS = {1: "local + force feedback + ZMP feedback", 2: "local + ZMP feedback", 3: "local only"}

#: allowed joint deviations of the example (rad), subsystems S1..S7, then (q2, q4).
DEFAULT_DEVIATIONS = se.DEVIATIONS_PRINTED

#: upper bounds of the analysis parameters: sampling period Δt (s), bandwidth ω (rad/s),
#: damping ζ, the ZMP gain k_ZMP and the design degree p (1/s) (far beyond any sensible
#: design; they keep the numbers finite)
MAX_DT, MAX_OMEGA, MAX_ZETA, MAX_K_ZMP, MAX_DEGREE = 1.0, 1e4, 1e3, 1e3, 1e4
#: lower bounds: ω (rad/s), the design degree (1/s) and the allowed joint deviations (rad)
MIN_OMEGA, MIN_DEGREE, MIN_DEVIATION = 1e-3, 1e-2, 1e-6

DECOMPOSITIONS = ("loaded", "seed", "block")

#: the seed's decomposition: one subsystem per powered joint, the composite S8* (27.4.3)
SEED_GROUPS = tuple((i,) for i in range(1, 9))
#: the default decomposition: the composite S8* enlarged to the stance chain and the sagittal
#: M2 joints (stance knee S1, stance hip S2, swing hip S3, trunk pitch S7), then the swing knee
#: S4, the swing ankle S5 and the frontal trunk S6 on their own (the smallest grouping that the
#: test can pass on the project's mechanism: see lesson 9)
DEFAULT_GROUPS = ((1, 2, 3, 7, 8), (4,), (5,), (6,))
GAIN_DESIGNS = ("full", "local")
LYAPUNOV_CHOICES = ("optimised", "balanced", "modal")


# ---------------------------------------------------------------------------------------------
# parameters
# ---------------------------------------------------------------------------------------------

def _check_groups(groups):
    """A partition of the subsystems 1..8 into groups (each group one subsystem of the test)."""
    if groups is None or (isinstance(groups, str) and groups == "seed"):
        return SEED_GROUPS
    if isinstance(groups, str) and groups == "default":
        return DEFAULT_GROUPS
    msg = ("groups is a partition of the subsystems 1..8 (e.g. [[1, 2, 3, 7, 8], [4], [5], [6]]), "
           "'seed' (one per subsystem) or 'default'")
    try:
        out = tuple(tuple(int(k) for k in g) for g in groups)
    except (TypeError, ValueError):
        raise InvalidInputError(msg) from None
    flat = sorted(k for g in out for k in g)
    if flat != list(range(1, 9)) or any(not g for g in out):
        raise InvalidInputError(msg, groups=[list(g) for g in out])
    return tuple(tuple(sorted(g)) for g in out)


@dataclass(frozen=True)
class AnalysisParameters:
    """The validated inputs of :func:`analyse` (SI, radians; see its docstring for each).

    ``gain_design`` "full" | "local"; ``powered_degree`` p (1/s) of the full design, with
    per-subsystem overrides ``subsystem_degrees`` {1..7: p}; ``lyapunov`` "optimised" (choose
    each H_i to minimise the Perron root of G), "balanced" (the shifted Lyapunov solve in
    balanced units, γ = 0.95 Π) or "modal" (the H that certifies Π).
    """

    laws: tuple[int, ...] = (1, 2, 3)
    dt: float = 0.005
    omega: float = 10.0
    zeta: float = 1.0
    omega_max: float = 5.0
    composite_poles: tuple[float, ...] | None = None
    gains: dict[int, tuple[float, ...]] | None = None
    deviations: tuple = tuple(DEFAULT_DEVIATIONS)
    input_limit: float | None = None
    k_zmp: float = 0.5
    d1: tuple[float, ...] | None = None
    d2: tuple[float, ...] | None = None
    decomposition: str = "block"
    groups: tuple = DEFAULT_GROUPS
    gain_design: str = "full"
    powered_degree: float = 100.0
    subsystem_degrees: dict[int, float] | None = None
    lyapunov: str = "optimised"
    samples: int = 200
    seed: int = 0

    @classmethod
    def create(cls, laws: Sequence[int] = (1, 2, 3), **kw: Any) -> "AnalysisParameters":
        """Validate every argument (InvalidInputError with the allowed range otherwise)."""
        unknown = set(kw) - {f for f in cls.__dataclass_fields__ if f != "laws"}
        if unknown:
            raise InvalidInputError("unknown analysis parameter(s): " + ", ".join(sorted(unknown)))
        p = {**{f: getattr(cls, f) for f in cls.__dataclass_fields__ if f != "laws"}, **kw}
        p["deviations"] = tuple(DEFAULT_DEVIATIONS) if p["deviations"] is None else p["deviations"]
        if p["decomposition"] not in DECOMPOSITIONS:
            raise InvalidInputError(
                "decomposition is 'loaded' (each subsystem with its own exact linearised dynamics), "
                "'seed' (the bare models of eqs. 27.47 and 27.55) or 'block' (its block of the "
                "full linearised loop)", decomposition=str(p["decomposition"]))
        if p["gain_design"] not in GAIN_DESIGNS:
            raise InvalidInputError("gain_design is 'full' (on the 26-state closed loop) or 'local' "
                                    "(each subsystem on its own model)", gain_design=str(p["gain_design"]))
        if p["lyapunov"] not in LYAPUNOV_CHOICES:
            raise InvalidInputError("lyapunov is 'optimised', 'balanced' or 'modal'",
                                    lyapunov=str(p["lyapunov"]))
        laws = tuple(int(law) for law in laws)
        if not laws or any(law not in LAWS for law in laws):
            raise InvalidInputError("the control laws are 1, 2 and 3 (seed 000, 27.4.3)", laws=list(laws))
        for name in ("dt", "omega", "zeta", "omega_max", "powered_degree"):
            p[name] = positive_scalar(p[name], name)
        k_zmp = float(p["k_zmp"])
        if not np.isfinite(k_zmp) or k_zmp < 0:
            raise InvalidInputError("k_zmp must be a non-negative number", k_zmp=k_zmp)
        p["k_zmp"] = k_zmp
        # beyond these the gains (ω²/d, k_ZMP/d ...) overflow floating point: refuse with the range
        for name, hi, unit in (("dt", MAX_DT, "s"), ("omega", MAX_OMEGA, "rad/s"), ("zeta", MAX_ZETA, ""),
                               ("k_zmp", MAX_K_ZMP, ""), ("powered_degree", MAX_DEGREE, "1/s")):
            if p[name] > hi:
                raise InvalidInputError(f"{name} must be at most {hi:g} {unit}".rstrip(), **{name: p[name]})
        if p["omega"] < MIN_OMEGA:
            raise InvalidInputError(f"omega must be at least {MIN_OMEGA:g} rad/s", omega=p["omega"])
        if p["powered_degree"] < MIN_DEGREE:
            raise InvalidInputError(f"powered_degree must be at least {MIN_DEGREE:g} 1/s",
                                    powered_degree=p["powered_degree"])
        sd = {int(k): float(v) for k, v in (p["subsystem_degrees"] or {}).items()}
        if any(k not in range(1, 8) for k in sd) or any(
                not (np.isfinite(v) and MIN_DEGREE <= v <= MAX_DEGREE) for v in sd.values()):
            raise InvalidInputError(f"subsystem_degrees are given for the powered subsystems 1..7, "
                                    f"each between {MIN_DEGREE:g} and {MAX_DEGREE:g} 1/s",
                                    subsystem_degrees={str(k): v for k, v in sd.items()})
        p["subsystem_degrees"] = sd or None
        p["samples"] = int(p["samples"])
        if not 0 <= p["samples"] <= 20000:
            raise InvalidInputError("samples must be between 0 and 20000", samples=p["samples"])
        p["seed"] = int(p["seed"])
        if p["input_limit"] is not None:
            p["input_limit"] = positive_scalar(p["input_limit"], "input_limit")
        p["deviations"] = tuple(check_deviations(p["deviations"], DEFAULT_DEVIATIONS, MIN_DEVIATION))
        p["groups"] = _check_groups(p["groups"])
        if p["decomposition"] != "seed" and (p["d1"] is not None or p["d2"] is not None):
            raise InvalidInputError(
                "D1 and D2 shape the composite model of the 'seed' decomposition; the others "
                "use the exact locked-rest linearisation: pass decomposition='seed' with them")
        for name in ("d1", "d2"):
            if p[name] is not None:
                p[name] = tuple(float(x) for x in p[name])
        if p["composite_poles"] is not None:
            p["composite_poles"] = tuple(float(x) for x in p["composite_poles"])
        gains = {int(k): tuple(float(x) for x in v) for k, v in (p["gains"] or {}).items()}
        if any(k not in range(1, 9) for k in gains):
            raise InvalidInputError("gains are given per subsystem 1..8", subsystems=sorted(gains))
        p["gains"] = gains or None
        return cls(laws=laws, **p)

    def as_dict(self) -> dict:
        """The parameters as plain data (tuples as lists), as the REST answer echoes them."""
        d = asdict(self)
        d["deviations"] = [list(x) if isinstance(x, tuple) else x for x in self.deviations]
        d["groups"] = [list(g) for g in self.groups]
        return d


def powered_local_gains(actuator, dt: float, omega: float, zeta: float = 1.0) -> np.ndarray:
    """k (3,) with ``Δu = -kᵀ Δx`` for one powered joint: eqs. 27.37-27.38 (derived k2, see
    :mod:`screwzmp.control.local`) with the time-optimal command in its linear zone,
    ``u* = -ω² Δq - 2ζω Δq̇``, so that ``Δu = k1Δq + k2Δq̇ + k3Δi + u*/d``."""
    g = local_gains(actuator, dt)
    return -np.array([g.k1 - omega**2 / g.d, g.k2 - 2 * zeta * omega / g.d, g.k3])


# ---------------------------------------------------------------------------------------------
# reports
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SubsystemReport:
    """One decoupled closed-loop subsystem: model, gains, Ã, poles, Π of eq. 27.82, the
    certified rate of V (used in G), H (eq. 27.70) and how it was chosen, V_io (eq. 27.71) and
    what limits it, the condition number of H with every state scaled to its own range
    (``condition_number``) and in SI units, and the certified region: the largest deviation of
    each state inside X̃_i (``reach``: rad, rad/s, A). ``condition_floor`` is a lower bound of
    cond(H) for ANY Lyapunov matrix of this decoupled loop in the same scaled units
    (:func:`~screwzmp.stability.lyapunov.condition_floor`: its largest transient growth,
    squared): how much of ``condition_number`` the loop forces and how much the choice adds."""

    subsystem: Subsystem
    gains: np.ndarray
    A_cl: np.ndarray
    poles: np.ndarray
    pole_degree: float
    rate: float
    H: np.ndarray | None
    V0: float
    limited_by: str
    condition_number: float = float("nan")
    condition_number_si: float = float("nan")
    lyapunov: str = ""
    scales: np.ndarray | None = None
    V0_allowed: float = float("nan")
    condition_floor: float = float("nan")

    @property
    def balanced_condition(self) -> float:  # the earlier name
        """The earlier name of :attr:`condition_number`."""
        return self.condition_number

    @property
    def reach(self) -> np.ndarray | None:
        """Largest |Δx_k| inside X̃_i = {V_i ≤ V_io}: V_io·((H⁻¹)_kk)^½ for every state k."""
        if self.H is None or not np.isfinite(self.V0):
            return None
        return self.V0 * np.sqrt(np.diag(np.linalg.inv(self.H)))

    def as_dict(self) -> dict:
        """This subsystem's report as plain data: its name, Π_i, cond(H_i), V_io and the reach of each coordinate."""
        s = self.subsystem
        reach = self.reach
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
            "V0_allowed": self.V0_allowed,
            "limited_by": self.limited_by,
            "condition_number": self.condition_number,
            "condition_number_si": self.condition_number_si,
            "condition_floor": self.condition_floor,
            "balanced_condition": self.condition_number,
            "lyapunov": self.lyapunov,
            "scales": self.scales,
            "reach": None if reach is None else dict(zip(s.states, reach.tolist())),
        }


@dataclass(frozen=True)
class LawResult:
    """One control law: its decoupled subsystems, coupling numbers, the test, the smaller
    regions that would pass (if any), the pairs that block every V_o, and the eigenvalue check
    of the full linearised loop (``closed_loop_max_real``, 1/s)."""

    law: int
    description: str
    subsystems: list[SubsystemReport]
    coupling: CouplingEstimate | None
    test: AggregationResult | None
    proven_levels: np.ndarray | None
    closed_loop_max_real: float
    applicable: bool
    reason: str
    design: list[str] = field(default_factory=list)
    lyapunov_method: str = ""
    linear_perron: float = float("nan")
    obstructions: list[dict] = field(default_factory=list)
    block_abscissa: list[float] = field(default_factory=list)
    groups: list = field(default_factory=list)
    permutation: np.ndarray | None = None
    roundoff: float = float("nan")

    @property
    def V0(self) -> np.ndarray:
        """The levels V_io of the subsystems' regions, (N,)."""
        return np.array([s.V0 for s in self.subsystems])

    @property
    def proven(self) -> bool:
        """True iff the aggregation test ran and G·V_o < 0 in every row (eq. 27.75)."""
        return self.test is not None and self.test.stable

    @property
    def verdict(self) -> str:
        """One sentence for a learner: proven (with the rate and the worst cond(H_i)) or why not."""
        if not self.applicable:
            return f"NOT PROVEN: {self.reason} (this does not mean the system is unstable)"
        conds = [s.condition_number for s in self.subsystems]
        worst = int(np.nanargmax(conds))
        return (self.test.verdict + " cond(H_i), states in their own scales: "
                + ", ".join(f"{s.subsystem.name.split()[0]} {c:.2g}" for s, c in zip(self.subsystems, conds))
                + f" (largest: {self.subsystems[worst].subsystem.name.split()[0]}, whose loop admits no "
                f"Lyapunov matrix below {self.subsystems[worst].condition_floor:.2g}).")

    @property
    def linearisation_verdict(self) -> str:
        """One sentence on the linearised 26-state closed loop: stable or not, with its largest Re λ."""
        m = self.closed_loop_max_real
        if m < 0:
            return f"the linearised 26-state closed loop is stable (largest Re λ = {m:.3g} 1/s)"
        return (f"the linearised 26-state closed loop is UNSTABLE (largest Re λ = {m:.3g} 1/s): "
                "this law does not hold the biped, whatever the aggregation test says")

    def as_dict(self) -> dict:
        """This law's analysis as plain data (subsystems, G, V_o, verdicts)."""
        d = {
            "law": self.law,
            "description": self.description,
            "subsystems": [s.as_dict() for s in self.subsystems],
            "V0": self.V0,
            "applicable": self.applicable,
            "reason": self.reason,
            "closed_loop_max_real": self.closed_loop_max_real,
            "closed_loop_stable": self.closed_loop_max_real < 0,
            "linearisation_verdict": self.linearisation_verdict,
            "proven_levels": self.proven_levels,
            "design": self.design,
            "lyapunov_method": self.lyapunov_method,
            "linear_perron_root": self.linear_perron,
            "obstructions": self.obstructions,
            "condition_numbers": [s.condition_number for s in self.subsystems],
            "condition_floors": [s.condition_floor for s in self.subsystems],
            "xi_roundoff": self.roundoff,
            "block_abscissa": self.block_abscissa,
            "groups": self.groups,
        }
        if self.test is not None:
            d.update(self.test.as_dict())
        else:
            d.update(stable=False, G=None, GV0=None, beta=None, shrinkage_rate=None, failing=[])
        d["verdict"] = self.verdict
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
        """The result of control law ``k`` (1, 2 or 3); InvalidInputError if it was not analysed."""
        for r in self.laws:
            if r.law == k:
                return r
        raise InvalidInputError(f"law {k} was not analysed", laws=[r.law for r in self.laws])

    def as_dict(self) -> dict:
        """The whole analysis as plain data (the answer of POST /api/stability/analyse)."""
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


# ---------------------------------------------------------------------------------------------
# step 1: mechanism and subsystems
# ---------------------------------------------------------------------------------------------

@dataclass
class Model:
    """The mechanism(s), their linearisations and the eight subsystems (step 1)."""

    biped: Any
    mechs: list[SagittalMechanism]
    jac: list[tuple[np.ndarray, np.ndarray]]
    J_locked: np.ndarray
    subs: list[Subsystem]
    pendulum: dict
    c0: float
    f_n: float
    D1: np.ndarray
    D2: np.ndarray
    locked_jac: list | None
    groups: list = field(default_factory=list)

    @property
    def group_index(self) -> list[np.ndarray]:
        """The positions in the 26-state vector of each group's states (members in order)."""
        return [np.concatenate([np.arange(*self.blocks[r]) for r in g]) for g in self.groups]

    @property
    def mech(self) -> SagittalMechanism:
        return self.mechs[0]

    @property
    def blocks(self):
        return self.mech.layout.blocks

    @property
    def iN(self) -> int:
        return self.mech.active.index(UNPOWERED)

    @property
    def ik(self) -> int:
        return self.mech.active.index(COMPOSITE_POWERED)

    def composite_columns(self) -> tuple[list[int], list[int]]:
        L = self.mech.layout
        xn = [L.q_idx[UNPOWERED], L.v_idx[UNPOWERED]]
        xc = [L.q_idx[COMPOSITE_POWERED], L.v_idx[COMPOSITE_POWERED], L.i_idx[COMPOSITE_POWERED]]
        return xn, xc


def build_model(params: AnalysisParameters, biped=None, nominal=None, progress=None) -> Model:
    """Step 1 (eqs. 27.46-27.55): the mechanisms around each nominal (q, v, a) of the twenty
    joints (default: upright at rest), their Jacobians, and the subsystems S1..S7, S8*."""
    report(progress, 0.0, "building the mechanism")
    if biped is None:
        from screwzmp.models import load_biped

        biped = load_biped("vukobratovic20")
    nominal = [(None, None, None)] if nominal is None else list(nominal)
    if not nominal:
        raise InvalidInputError("give at least one nominal state (q, v, a)")
    mechs = [SagittalMechanism(biped, *nom) for nom in nominal]
    mech = mechs[0]
    others = [j for j in mech.active if j not in (UNPOWERED, COMPOSITE_POWERED)]
    jac = []
    for k, mk in enumerate(mechs):
        jac.append(mk.jacobian())
        report(progress, 0.02 + 0.13 * (k + 1) / len(mechs), f"linearised nominal {k + 1}/{len(mechs)}")
    J_locked, _ = mech.jacobian(locked=others)
    pend = mech.pendulum()
    c0, f_n = pendulum_constants(pend["M"], pend["I_o"], pend["rho"], GRAVITY)
    iN, ik = mech.active.index(UNPOWERED), mech.active.index(COMPOSITE_POWERED)
    L = mech.layout
    xc = [L.q_idx[COMPOSITE_POWERED], L.v_idx[COMPOSITE_POWERED], L.i_idx[COMPOSITE_POWERED]]
    xn = [L.q_idx[UNPOWERED], L.v_idx[UNPOWERED]]
    D1 = J_locked[iN, xc] if params.d1 is None else np.asarray(params.d1, dtype=float)
    D2 = J_locked[ik, xn] if params.d2 is None else np.asarray(params.d2, dtype=float)
    subs = [
        powered_subsystem(mech.actuators[j], j,
                          name=f"S{r + 1} {j} ({biped.joints[biped.index(j)]['role']})")
        for r, j in enumerate(POWERED_ORDER)
    ]
    subs.append(composite_subsystem(
        c0, f_n, D1, D2, mech.actuators[COMPOSITE_POWERED], joints=(UNPOWERED, COMPOSITE_POWERED),
        name=f"S8* {UNPOWERED} (unpowered) + {COMPOSITE_POWERED} (stance ankle)"))
    groups = [[k - 1 for k in g] for g in params.groups]
    locked_jac = None
    if params.decomposition == "loaded":
        locked_jac = []
        for g in groups:
            mine = {j for r in g for j in subs[r].joints}
            locked_jac.append(mech.jacobian(locked=[j for j in mech.active if j not in mine]))
    return Model(biped, mechs, jac, J_locked, subs, pend, c0, f_n, D1, D2, locked_jac, groups)


# ---------------------------------------------------------------------------------------------
# step 2: global control and the closed-loop state derivative
# ---------------------------------------------------------------------------------------------

@dataclass
class Feedback:
    """The global gains of the laws (step 2) and the exact closed-loop state derivative."""

    model: Model
    k4: np.ndarray
    kappa: float
    compensation: dict

    def derivative(self, dA, dP, X, law: int, K_local: np.ndarray) -> np.ndarray:
        """Exact closed-loop state-derivative deviations (n, 26) at deviations X (n, 26) from
        the exact acceleration (n, 9) and torque (n, 8) deviations (eq. 27.61 with 27.63,
        27.79); ``K_local`` (26, 26) the block-diagonal local feedback Σ B_i k_iᵀ E_i."""
        mech = self.model.mech
        L = mech.layout
        powered = mech.powered
        acts = [mech.actuators[j] for j in powered]
        b3 = np.array([a.b3 for a in acts])
        i_rows = np.array([L.i_idx[j] for j in powered])
        v_rows = np.array([L.v_idx[j] for j in mech.active])
        q_rows = np.array([L.q_idx[j] for j in mech.active])
        vp = np.array([L.v_idx[j] for j in powered])
        d = np.zeros_like(X)
        d[:, q_rows] = X[:, v_rows]
        d[:, v_rows] = dA
        du = -(X @ K_local.T)[:, i_rows] / b3
        if law == 1:
            du = du + self.k4 * dP
        if law in (1, 2):
            dPN = (dA[:, self.model.iN] - self.model.c0 * X[:, L.q_idx[UNPOWERED]]) / self.model.f_n
            du[:, list(powered).index(COMPOSITE_POWERED)] += self.kappa * dPN
        a32 = np.array([a.a32 for a in acts])
        a33 = np.array([a.a33 for a in acts])
        d[:, i_rows] = a32 * X[:, vp] + a33 * X[:, i_rows] + b3 * du
        return d


def global_feedback(model: Model, params: AnalysisParameters) -> Feedback:
    """Step 2: force-feedback gains k4 (eq. 27.38) and the ZMP gain κ (eqs. 27.40-27.45)."""
    mech = model.mech
    acts = [mech.actuators[j] for j in mech.powered]
    b3 = np.array([a.b3 for a in acts])
    a23 = np.array([a.a23 for a in acts])
    f2 = np.array([a.f2 for a in acts])
    k4 = -f2 / (a23 * b3 * params.dt)
    comp = mech.ankle_compensation()
    ank = mech.actuators[COMPOSITE_POWERED]
    # the ankle current's immediate effect on the unpowered joint (its reaction torque)
    reaction = model.J_locked[model.iN, mech.layout.i_idx[COMPOSITE_POWERED]]
    sign = -np.sign(reaction) if reaction != 0 else 1.0
    kappa = float(sign * params.k_zmp * (1.0 / comp["J_star"] - ank.f2) / (
        ank.a23 * ank.b3 * params.dt * (1.0 + comp["gamma"])))
    return Feedback(model, k4, kappa, comp)


# ---------------------------------------------------------------------------------------------
# step 3: the linearised loops without local gains
# ---------------------------------------------------------------------------------------------

def open_loops(fb: Feedback, law: int) -> tuple[list[np.ndarray], list[np.ndarray] | None]:
    """Step 3: A_o (26, 26) at each nominal — the linearised mechanism + motors + the law's
    global feedback, without the local gains — and, for the "loaded" decomposition, each
    subsystem's block (n_i, n_i) of the same with every other joint locked."""
    eye = np.eye(26)
    zero = np.zeros((26, 26))
    A_open = [fb.derivative(Ja.T, JP.T, eye, law, zero).T for Ja, JP in fb.model.jac]
    if not all(np.all(np.isfinite(A)) for A in A_open):
        raise SolverError("the linearised closed loop is not finite: the gains overflow "
                          "(lower ω, ζ, k_ZMP or raise Δt)", law=law)
    locked = None
    if fb.model.locked_jac is not None:
        locked = [fb.derivative(Jl.T, JPl.T, eye, law, zero).T[np.ix_(I, I)]
                  for (Jl, JPl), I in zip(fb.model.locked_jac, fb.model.group_index)]
    return A_open, locked


# ---------------------------------------------------------------------------------------------
# step 4: local gains
# ---------------------------------------------------------------------------------------------

def _composite_start(model: Model, params: AnalysisParameters) -> np.ndarray:
    """The composite's gains by pole placement on its locked-rest model (A_z* of eq. 27.55 for
    the "seed" decomposition)."""
    sub = model.subs[7]
    w, dt = params.omega, params.dt
    poles = (np.array([-0.3 * w, -0.4 * w, -0.5 * w, -0.6 * w, -1.0 / dt])
             if params.composite_poles is None else np.asarray(params.composite_poles, dtype=float))
    design = sub.A
    if params.decomposition != "seed":
        # place the poles on the exact locked-rest model of S8* (the closed loop is so non-normal
        # that placing them on a slightly different matrix moves them a lot)
        xn, xc = model.composite_columns()
        cols = xn + xc
        design = sub.A.copy()
        design[1] = model.J_locked[model.iN, cols]
        design[3] = model.J_locked[model.ik, cols]
    return place_gains(design, sub.B, poles)


def design_local_gains(model: Model, params: AnalysisParameters, A_open: list[np.ndarray]
                       ) -> tuple[list[np.ndarray], list[str]]:
    """Step 4 (eq. 27.63): the eight local gain vectors k_i (Δu_i = -k_iᵀ Δx_i) and sentences
    saying how each was designed (module text)."""
    given = params.gains or {}
    K: list[np.ndarray] = []
    notes: list[str] = []
    for r, sub in enumerate(model.subs):
        if (r + 1) in given:
            k = np.asarray(given[r + 1], dtype=float)
            if k.shape != (sub.order,) or not np.all(np.isfinite(k)):
                raise InvalidInputError(f"subsystem {r + 1} needs {sub.order} finite gains",
                                        got=list(k.shape))
        elif sub.composite:
            k = _composite_start(model, params)
        elif params.gain_design == "full":
            p = (params.subsystem_degrees or {}).get(r + 1, params.powered_degree)
            k = powered_block_gains(A_open[0], model.blocks[r], sub.B, p)
        else:
            k = powered_local_gains(model.mech.actuators[sub.joints[-1]], params.dt, params.omega,
                                    params.zeta)
        K.append(k)
    if params.gain_design == "full":
        degs = {r + 1: (params.subsystem_degrees or {}).get(r + 1, params.powered_degree)
                for r in range(7) if (r + 1) not in given}
        if degs:
            notes.append("powered joints: poles placed at -p·(1, 1.3, 1.6) on their blocks of the "
                         "26-state loop, p = " + ", ".join(f"S{i}: {v:g}" for i, v in degs.items()) + " 1/s")
        if 8 not in given:
            ref = refine_gains(A_open, [s.B for s in model.subs], K, 7)
            K[7] = ref.gains
            notes.append("composite S8*: poles placed on its locked-rest model, then " + ref.method)
    else:
        notes.append(f"powered joints: limited-acceleration law in its linear zone, ω = {params.omega:g} "
                     f"rad/s, ζ = {params.zeta:g}; composite S8*: poles placed on its own model")
    if given:
        notes.append("given gains for subsystem(s) " + ", ".join(str(k) for k in sorted(given)))
    return K, notes


# ---------------------------------------------------------------------------------------------
# step 5: one law
# ---------------------------------------------------------------------------------------------

def _scales(sub: Subsystem, dev, rate: float, a23: float) -> np.ndarray:
    """State scales s (the units of ``condition_number``, and ``G_0 = diag(1/s²)`` of eq. 27.70):
    angle = allowed deviation, velocity = w·deviation, current = the current that gives the
    acceleration w²·deviation, with w the subsystem's design rate (1/s)."""
    devs = np.atleast_1d(dev).astype(float)
    if sub.composite:
        dn, dc = devs
        return np.array([dn, rate * dn, dc, rate * dc, rate**2 * dc / abs(a23)])
    (d,) = devs
    return np.array([d, rate * d, rate**2 * d / abs(a23)])


def _constraints(members, A_cl, K, devs, params: AnalysisParameters, powered_joints):
    """The limits of X_i (eqs. 27.83-27.85) of one subsystem of the test (a group of the
    model's subsystems ``members``, their states stacked in order) as |cᵀΔx| ≤ bound."""
    n = A_cl.shape[0]
    cons = []
    off = 0
    for sub, k, dev in zip(members, K, devs):
        for a_idx, dv, j in zip(sub.angle_index, np.atleast_1d(dev), sub.joints):
            cons.append(Constraint(np.eye(n)[off + a_idx], float(dv), f"|Δ{j}| ≤ {dv:g} rad"))
        for a_idx, j in zip(sub.angle_index, sub.joints):
            if j in powered_joints:  # powered joint: its closed-loop acceleration within Ω_max
                cons.append(Constraint(A_cl[off + a_idx + 1], params.omega_max,
                                       f"|Δq̈({j})| ≤ Ω_max = {params.omega_max:g} rad/s²"))
        if params.input_limit is not None:
            c = np.zeros(n)
            c[off:off + sub.order] = k
            cons.append(Constraint(c, params.input_limit,
                                   f"|Δu({sub.joints[-1]})| ≤ {params.input_limit:g} V"))
        off += sub.order
    return cons


def _lyapunov(A_cl, sc, how: str) -> LyapunovFunction:
    if how == "modal":
        return modal_lyapunov_function(A_cl, scales=sc)
    return lyapunov_function(A_cl, G0=np.diag(1.0 / sc**2), scales=sc)


def group_subsystem(model: Model, g: int) -> Subsystem:
    """The subsystem of the test made of the model's subsystems in group ``g`` (their bare
    models side by side: block-diagonal A, F, B; states, joints and angle positions stacked).
    A group of one is that subsystem itself."""
    members = [model.subs[r] for r in model.groups[g]]
    if len(members) == 1:
        return members[0]
    offs = np.cumsum([0] + [s.order for s in members])[:-1]
    short = "+".join(s.name.split()[0] for s in members)
    joints = tuple(j for s in members for j in s.joints)
    return Subsystem(
        f"{short} (" + ", ".join(joints) + ")",
        block_diag(*[s.A for s in members]),
        block_diag(*[s.F for s in members]),
        block_diag(*[s.B[:, None] for s in members]),
        tuple(x for s in members for x in s.states),
        joints,
        tuple(int(o + a) for o, s in zip(offs, members) for a in s.angle_index),
        composite=any(s.composite for s in members),
    )


@dataclass
class LawSetup:
    """What one law's analysis shares between its sub-steps (step 5a): the local gains K and
    how they were designed, the closed loops A_full (26 × 26, one per nominal) and their largest
    Re λ, the subsystems of the test (``subs``, their stacked ``gains``), the permutation
    ``perm`` that stacks their states group after group, their ``blocks`` in the permuted
    vector, each block's spectral abscissa ``blk_abs``, and (``"loaded"``) the locked blocks."""

    law: int
    K: list[np.ndarray]
    design: list[str]
    K_local: np.ndarray
    A_full: list[np.ndarray]
    max_re: float
    perm: np.ndarray
    blocks: list[tuple[int, int]]
    blk_abs: list[float]
    subs: list[Subsystem]
    gains: list[np.ndarray]
    A_locked: list[np.ndarray] | None


def law_setup(model: Model, fb: Feedback, params: AnalysisParameters, law: int) -> LawSetup:
    """Step 5a: the law's open loops (step 3), local gains (step 4), closed loops and the
    subsystems of the test. ``blk_abs``: G_ii ≥ μ_H(Ã_i) + μ_H(C_ii) ≥ μ_H(A_ii) ≥ α(A_ii) for
    every H_i and every split, so a diagonal block with α(A_ii) ≥ 0 makes row i fail whatever
    is chosen."""
    A_open, A_locked = open_loops(fb, law)
    K, design = design_local_gains(model, params, A_open)
    K_local = local_feedback_matrix([s.B for s in model.subs], K)
    A_full = [A - K_local for A in A_open]
    max_re = float(max(spectral_abscissa(A) for A in A_full))
    gidx = model.group_index
    perm = np.concatenate(gidx)
    starts = np.cumsum([0] + [len(I) for I in gidx])
    blocks = [(int(starts[g]), int(starts[g + 1])) for g in range(len(gidx))]
    blk_abs = [float(max(spectral_abscissa(A[np.ix_(I, I)]) for A in A_full)) for I in gidx]
    subs = [group_subsystem(model, g) for g in range(len(gidx))]
    gains = [np.concatenate([K[r] for r in grp]) for grp in model.groups]
    return LawSetup(law, K, design, K_local, A_full, max_re, perm, blocks, blk_abs, subs, gains,
                    A_locked)


def decoupled_models(model: Model, params: AnalysisParameters, setup: LawSetup
                     ) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Step 5b: the decoupled closed loop Ã_i of each subsystem of the test (module text:
    ``"seed"``, ``"loaded"`` or ``"block"``) and its state scales (:func:`_scales`)."""
    K = setup.K
    A_dec = []
    for g, (grp, I) in enumerate(zip(model.groups, model.group_index)):
        if params.decomposition == "seed":
            A_dec.append(block_diag(*[closed_loop(model.subs[r].A, model.subs[r].B, K[r]) for r in grp]))
        elif params.decomposition == "loaded":
            A_dec.append(setup.A_locked[g] - block_diag(*[np.outer(model.subs[r].B, K[r]) for r in grp]))
        else:
            A_dec.append(setup.A_full[0][np.ix_(I, I)].copy())
    scales = []
    for grp in model.groups:
        sc = []
        for r in grp:
            sub = model.subs[r]
            w = params.omega
            if params.gain_design == "full" and not sub.composite and (r + 1) not in (params.gains or {}):
                w = (params.subsystem_degrees or {}).get(r + 1, params.powered_degree)
            sc.append(_scales(sub, params.deviations[r], w, model.mech.actuators[sub.joints[-1]].a23))
        scales.append(np.concatenate(sc))
    return A_dec, scales


def subsystem_report(model: Model, params: AnalysisParameters, setup: LawSetup, g: int,
                     A_cl: np.ndarray, scales: np.ndarray, V: LyapunovFunction | None,
                     label: str) -> SubsystemReport:
    """Step 5c: one subsystem's report — its region V_io (eq. 27.71, the limits of
    :func:`_constraints`), cond(H_i) in its own scales and in SI, the condition floor; an
    unstable subsystem (``V`` None) gets its poles only."""
    sub, gains = setup.subs[g], setup.gains[g]
    poles = np.linalg.eigvals(A_cl)
    if V is None:
        Pi = stability_degree(A_cl)
        return SubsystemReport(sub, gains, A_cl, poles, Pi, Pi, None, float("nan"), "unstable",
                               scales=scales)
    grp = model.groups[g]
    cons = _constraints([model.subs[r] for r in grp], A_cl, [setup.K[r] for r in grp],
                        [params.deviations[r] for r in grp], params, set(model.mech.powered))
    V0, lim = level_constant(V.H, cons)
    return SubsystemReport(sub, gains, A_cl, poles, V.pole_degree, V.rate, V.H, V0, lim,
                           scaled_condition(V.H, scales), float(np.linalg.cond(V.H)), label,
                           scales, V0, condition_floor(A_cl, scales))


def _unstable_law(model, params, setup: LawSetup, A_dec, scales) -> LawResult:
    """Step 5c': a decoupled subsystem is not exponentially stable, so the aggregation test
    cannot start; every stable subsystem still has its own Lyapunov function and region
    (eqs. 27.70-27.71), reported so that a learner looking at one stable subsystem sees its
    region and not the failure of another."""
    how = "modal" if params.lyapunov == "modal" else "balanced"
    label = "modal" if how == "modal" else "balanced, γ = 0.95 Π"
    reports = []
    for g, (A, sc) in enumerate(zip(A_dec, scales)):
        V = _lyapunov(A, sc, how) if stability_degree(A) > 0 else None
        reports.append(subsystem_report(model, params, setup, g, A, sc, V, label))
    g = next(g for g, A in enumerate(A_dec) if stability_degree(A) <= 0)
    bad = (f"the decoupled subsystem {setup.subs[g].name} is not exponentially stable "
           f"(max Re σ = {-stability_degree(A_dec[g]):.3g} 1/s)")
    return LawResult(setup.law, LAWS[setup.law], reports, None, None, None, setup.max_re, False, bad,
                     setup.design, block_abscissa=setup.blk_abs,
                     groups=[list(g) for g in params.groups], permutation=setup.perm)


def lyapunov_matrices(params: AnalysisParameters, setup: LawSetup, A_dec, couplings, scales,
                      progress=None, at: float = 0.0) -> tuple[list[LyapunovFunction], list[str], str]:
    """Step 5d: H_i (eq. 27.70) for every subsystem of the test — ``"optimised"``: the best of
    four shapes on the Perron root of G, refined by Powell when no block forbids it, then the
    best-conditioned of equally strong choices (:mod:`~screwzmp.stability.lyapunov_choice`);
    otherwise every H_i balanced or modal. Returns (functions, labels, the method's sentence)."""
    blocks = setup.blocks
    if params.lyapunov == "optimised":
        choice = choose_lyapunov_matrices(A_dec, couplings, blocks, scales)
        if max(setup.blk_abs) < 0:  # otherwise some G_ii ≥ 0 whatever H_i: nothing to tune for
            report(progress, at, f"law {setup.law}: tuning the Lyapunov matrices")
            choice = refine_lyapunov_matrices(A_dec, couplings, blocks, scales, choice)
        choice = prefer_conditioned(A_dec, couplings, blocks, scales, choice)
        return choice.functions, choice.labels, choice.method
    lyap = [_lyapunov(A, s, params.lyapunov) for A, s in zip(A_dec, scales)]
    labels = ["modal" if params.lyapunov == "modal" else "balanced, γ = 0.95 Π"] * len(lyap)
    return lyap, labels, f"every H_i {labels[0]}"


def coupling_numbers(model: Model, fb: Feedback, params: AnalysisParameters, setup: LawSetup,
                     reports: list[SubsystemReport], couplings, A_dec_full, rng, progress=None,
                     frac=(0.0, 1.0)) -> tuple[CouplingEstimate, float]:
    """Step 5e: ξ (eqs. 27.73, 27.80) — the exact induced norms of the linearised coupling at
    every nominal, raised where exact states sampled in the largest allowed regions need it —
    and the round-off check of the linear part (:func:`_roundoff_check`)."""
    f0, f1 = frac
    blocks, perm, law = setup.blocks, setup.perm, setup.law
    H_list = [s.H for s in reports]
    V0 = np.array([s.V0 for s in reports])
    xi_lin = None
    for C in couplings:
        xb = block_bounds(C, blocks, H_list)
        xi_lin = xb if xi_lin is None else np.maximum(xi_lin, xb)
    roundoff = _roundoff_check(couplings, blocks, H_list, xi_lin)
    corr = np.zeros(len(blocks))
    viol = 0
    if params.samples:
        Xp = sample_region(blocks, H_list, V0, params.samples, rng)
        Xs = np.zeros_like(Xp)
        Xs[:, perm] = Xp
        for km, mk in enumerate(model.mechs):
            report(progress, f0 + (0.2 + 0.7 * km / len(model.mechs)) * (f1 - f0),
                   f"law {law}: exact coupling at {params.samples} sampled states, nominal "
                   f"{km + 1}/{len(model.mechs)}")
            acc0, P0 = mk.nominal()
            acc, P = mk.accelerations_many(mk.x0 + Xs)
            cs = fb.derivative(acc - acc0, P - P0, Xs, law, setup.K_local)[:, perm] - Xp @ A_dec_full.T
            ck, vk = sampled_correction(Xp, cs, blocks, H_list, xi_lin)
            corr = np.maximum(corr, ck)
            viol += vk
    xi = xi_lin + corr[:, None]
    off = xi - np.diag(np.diag(xi))
    xi = np.where(off < 0, 0.0, off) + np.diag(np.diag(xi))
    method = (
        f"ξ from the exact induced norms of the linearised coupling at {len(model.mechs)} nominal "
        f"state(s), raised where {params.samples} exact states sampled in X̃ needed it ({viol} did); "
        "an estimate from samples, not a bound proven over all of X̃"
    )
    return CouplingEstimate(xi, xi_lin, corr, params.samples, viol, method), roundoff


def aggregation_step(reports: list[SubsystemReport], est: CouplingEstimate):
    """Step 5f: G (eq. 27.75), the test G·V_o < 0 (eq. 27.74) and, when it fails on the largest
    allowed regions but G is Hurwitz, the test on the largest shrunk regions that pass (any
    {V_i ≤ c ≤ V_io} is still a valid region, eq. 27.71; the sampled ξ covered the larger
    ones). Returns (test, the levels that would pass or None, the reports with their levels)."""
    G = aggregation_matrix([s.rate for s in reports], est.xi)
    V0 = np.array([s.V0 for s in reports])
    test = aggregation_test(G, V0)
    proven = None if test.stable else largest_proven_levels(G, V0)
    if not test.stable and proven is not None:
        best = best_proven_levels(G, V0)
        best = proven if best is None else best
        test = aggregation_test(G, best)
        reports = [replace(s, V0=float(v), limited_by=s.limited_by + "; shrunk so that G·V_o < 0")
                   for s, v in zip(reports, best)]
    return test, proven, reports


def analyse_law(model: Model, fb: Feedback, params: AnalysisParameters, law: int,
                rng: np.random.Generator, progress=None, frac=(0.2, 1.0)) -> LawResult:
    """Step 5: the aggregation test of one law and the eigenvalue check (module text), in
    named sub-steps: :func:`law_setup`, :func:`decoupled_models`, :func:`lyapunov_matrices`,
    :func:`subsystem_report`, :func:`coupling_numbers`, :func:`aggregation_step`.

    The subsystems of the test are the groups of ``params.groups`` (the seed's eight, or
    groups of them); their states are stacked group after group (the permutation ``perm`` of
    the 26-state vector), the local gains stay those of the model's eight subsystems."""
    f0, f1 = frac
    setup = law_setup(model, fb, params, law)
    A_dec, scales = decoupled_models(model, params, setup)
    if any(stability_degree(A) <= 0 for A in A_dec):
        return _unstable_law(model, params, setup, A_dec, scales)
    A_dec_full = block_diag(*A_dec)
    perm = setup.perm
    couplings = [A[np.ix_(perm, perm)] - A_dec_full for A in setup.A_full]
    lyap, labels, lmethod = lyapunov_matrices(params, setup, A_dec, couplings, scales, progress,
                                              f0 + 0.1 * (f1 - f0))
    reports = [subsystem_report(model, params, setup, g, A, sc, V, lab)
               for g, (A, sc, V, lab) in enumerate(zip(A_dec, scales, lyap, labels))]
    est, roundoff = coupling_numbers(model, fb, params, setup, reports, couplings, A_dec_full, rng,
                                     progress, frac)
    test, proven, reports = aggregation_step(reports, est)
    G_lin = -np.diag([s.rate for s in reports]) + est.linear
    obstr = pair_obstructions(test.G, [s.subsystem.name.split()[0] for s in reports])
    return LawResult(law, LAWS[law], reports, est, test, proven, setup.max_re, True, "", setup.design,
                     lmethod, perron_root(G_lin), obstr[:5], setup.blk_abs,
                     [list(g) for g in params.groups], perm, roundoff)


def _roundoff_check(couplings, blocks, H_list, xi_lin) -> float:
    """Largest relative change of the linear ξ (eq. 27.73) when it is recomputed in other
    units: each subsystem's states rescaled so that its H has a unit diagonal (x = T z,
    H_z = T H T, C_z = T⁻¹ C T). In exact arithmetic ξ does not depend on the units, so the
    change measures the round-off that an ill-conditioned H brings into G."""
    t = np.concatenate([1.0 / np.sqrt(np.diag(H)) for H in H_list])
    Hz = [H * t[a:b, None] * t[None, a:b] for H, (a, b) in zip(H_list, blocks)]
    xi_z = None
    for C in couplings:
        xb = block_bounds(C * t[None, :] / t[:, None], blocks, Hz)
        xi_z = xb if xi_z is None else np.maximum(xi_z, xb)
    scale = np.maximum(np.abs(xi_lin), 1e-12 * max(1.0, float(np.max(np.abs(xi_lin)))))
    return float(np.max(np.abs(xi_z - xi_lin) / scale))


def closed_loop_rhs(fb: Feedback, law: int, K: Sequence[np.ndarray], nominal: int = 0):
    """``f(t, Δx) -> Δẋ`` (26,) of the exact nonlinear closed loop (pinocchio dynamics + motors,
    eq. 27.61 with the local gains K and the law's global feedback) around nominal ``nominal``,
    for an independent check by simulation (e.g. scipy ``solve_ivp``)."""
    mk = fb.model.mechs[nominal]
    K_local = local_feedback_matrix([s.B for s in fb.model.subs], K)
    acc0, P0 = mk.nominal()

    def f(t, dx):
        X = np.asarray(dx, dtype=float)[None]
        acc, P = mk.accelerations_many(mk.x0 + X)
        return fb.derivative(acc - acc0, P - P0, X, law, K_local)[0]

    return f


# ---------------------------------------------------------------------------------------------
# step 6: notes, and the whole analysis
# ---------------------------------------------------------------------------------------------

def analysis_notes(model: Model, results: list[LawResult], params: AnalysisParameters) -> list[str]:
    """Step 6: sentences for the report (pendulum, D1/D2, conditioning, obstructions)."""
    pend, c0, f_n = model.pendulum, model.c0, model.f_n
    notes = [
        f"pendulum of the whole mechanism (27.49): M = {pend['M']:.2f} kg, ρ = {pend['rho']:.3f} m, "
        f"I_o + Mρ² = {pend['I_about_joint']:.2f} kg·m² → c_o* = {c0:.3f} 1/s², f̄_N = {f_n:.5f} "
        "(the seed prints 0.882 and 0.01387 for its own model)",
        f"D1 = {np.round(model.D1, 4).tolist()}, D2 = {np.round(model.D2, 4).tolist()} "
        + ("(locked-rest linearisation)" if params.d1 is None and params.d2 is None else "(given)"),
        "locked-rest linearisation gives ∂q̈_N/∂q_N = "
        f"{model.J_locked[model.iN, model.mech.layout.q_idx[UNPOWERED]]:.3f} 1/s² "
        f"(pendulum formula: {c0:.3f})",
        "the test is sufficient, not necessary: 'not proven' is not 'unstable'",
        "subsystems of the test: " + "; ".join("+".join(model.subs[r].name.split()[0] for r in g)
                                               for g in model.groups)
        + f" ({params.decomposition} decomposition)",
    ]
    for res in results:
        notes.append(f"law {res.law}: " + res.linearisation_verdict)
        if res.proven and any(s.V0 < s.V0_allowed * (1 - 1e-12) for s in res.subsystems):
            notes.append(f"law {res.law}: the largest allowed regions fail the test but G is Hurwitz "
                         f"(Perron root {float(np.max(np.linalg.eigvals(res.test.G).real)):.3g} 1/s): "
                         "the regions of " + ", ".join(s.subsystem.name.split()[0] for s in res.subsystems
                                                      if s.V0 < s.V0_allowed * (1 - 1e-12))
                         + " were shrunk (a linear programme) until G·V_o < 0")
        conds = [s.condition_number for s in res.subsystems]
        if np.any(np.isfinite(conds)):
            worst = int(np.nanargmax(conds))
            ws = res.subsystems[worst]
            notes.append(f"law {res.law}: largest cond(H_i) in scaled units {conds[worst]:.2g} "
                         f"({ws.subsystem.name}); no Lyapunov matrix of that decoupled loop can "
                         f"have less than {ws.condition_floor:.2g} in these units (its largest "
                         "transient growth max_t ‖e^{Ãt}‖, squared), so that much of the "
                         "needle is the loop's; the remaining factor "
                         f"{conds[worst] / ws.condition_floor:.2g} is the price of the shape that "
                         "makes the Perron root of G smallest")
        if np.isfinite(res.roundoff):
            notes.append(f"law {res.law}: the linear ξ recomputed in other units (each H_i with a "
                         f"unit diagonal) changes by at most {res.roundoff:.1g} (relative): the "
                         "verdict does not rest on round-off" if res.roundoff < 1e-3 else
                         f"law {res.law}: the linear ξ recomputed in other units changes by up to "
                         f"{res.roundoff:.1g} (relative): round-off from ill-conditioned H_i matters")
        for r, a in enumerate(res.block_abscissa):
            if a >= 0:
                notes.append(
                    f"law {res.law}: {res.subsystems[r].subsystem.name.split()[0]}'s own block of the full "
                    f"linearised loop has max Re λ = {a:.3g} 1/s ≥ 0, and G_ii ≥ that for every H_i and "
                    "every choice of decoupled model: with these gains no test of this form can pass")
        for ob in res.obstructions[:2]:
            if ob["i"] == ob["j"]:
                notes.append(f"law {res.law}: row {ob['names'][0]} of G has G_ii ≥ 0: its coupling "
                             "onto itself outweighs its own decay, so no levels V_o can pass")
            else:
                notes.append(f"law {res.law}: the pair {ob['names'][0]}-{ob['names'][1]} blocks the "
                             f"test: ξ_ij ξ_ji / (G_ii G_jj) = {ob['ratio']:.3g} ≥ 1, so no levels "
                             "V_o pass with these H_i (a property of the pair's shapes, not their scales)")
    return notes


def analyse(
    laws: Sequence[int] = (1, 2, 3),
    *,
    biped=None,
    nominal: Sequence[tuple[Any, Any, Any]] | None = None,
    progress=None,
    **kw: Any,
) -> StabilityAnalysis:
    """Stability analysis of the nine-DOF sagittal biped for the control ``laws`` (1, 2, 3).

    Parameters (SI, radians; :class:`AnalysisParameters`): ``nominal`` a list of (q, v, a) of
    the twenty joints (default: upright at rest); ``dt`` the control sampling period Δt (s);
    ``omega``, ``zeta`` the bandwidth (rad/s) and damping of the limited-acceleration law
    (``gain_design="local"``) and the velocity scale of the composite's states; ``omega_max``
    Ω_max (rad/s²) bounding the closed-loop joint accelerations in X̃; ``gain_design`` "full"
    (default: on the 26-state loop) or "local"; ``powered_degree`` p (1/s, default 100) and
    ``subsystem_degrees`` {1..7: p} of the full design; ``composite_poles`` five negative poles
    for the start of the composite's design (default ``(-0.3ω, -0.4ω, -0.5ω, -0.6ω, -1/Δt)``);
    ``gains`` {subsystem 1..8: k} overrides (``Δu = -kᵀΔx``); ``deviations`` the allowed angle
    deviations (seven numbers, then a pair for the composite; default the seed's list);
    ``input_limit`` an optional |Δu| bound (V) (eq. 27.83); ``k_zmp`` the ZMP gain (eq. 27.45);
    ``d1``, ``d2`` the composite's coupling vectors (``"seed"`` decomposition only);
    ``decomposition`` "loaded", "seed" or "block" (module text); ``lyapunov`` "optimised",
    "balanced" or "modal"; ``samples`` states sampled in X̃ for the nonlinear part of ξ;
    ``seed`` of the sampling; ``progress(fraction, message)``. Ranges (InvalidInputError
    outside): 0 < Δt ≤ 1 s, 1e-3 ≤ ω ≤ 1e4 rad/s, 0 < ζ ≤ 1e3, 0 ≤ k_ZMP ≤ 1e3, 1e-2 ≤ p ≤ 1e4,
    deviations 1e-6 rad..π.

    Each law's ``test.stable`` is True when G·V_o < 0 proves asymptotic stability in X̃(0); False
    means NOT PROVEN, which is not "unstable" — ``closed_loop_max_real`` (the largest real part
    of the linearised closed loop's eigenvalues) says what the linearisation alone says.
    """
    params = AnalysisParameters.create(laws, **kw)
    model = build_model(params, biped, nominal, progress)
    fb = global_feedback(model, params)
    report(progress, 0.2, "sampling the region")
    rng = np.random.default_rng(params.seed)
    results = []
    n = len(params.laws)
    for li, law in enumerate(params.laws):
        frac = (0.2 + 0.8 * li / n, 0.2 + 0.8 * (li + 1) / n)
        try:
            res = analyse_law(model, fb, params, law, rng, progress, frac)
        except np.linalg.LinAlgError as exc:
            raise SolverError(f"law {law}: the linear algebra failed ({exc}); choose less extreme "
                              "gains") from None
        results.append(res)
        state = "proven" if res.proven else ("not applicable" if not res.applicable else "not proven")
        report(progress, frac[1] if li < n - 1 else 0.999, f"law {law}: {state}")
    report(progress, 1.0, "done")
    notes = analysis_notes(model, results, params)
    return StabilityAnalysis(
        results,
        dict(model.pendulum, c0=model.c0, f_n=model.f_n),
        {"c0": model.c0, "f_n": model.f_n, "D1": model.D1, "D2": model.D2, "kappa_zmp": fb.kappa,
         "k4": fb.k4, "dc0_locked": float(model.J_locked[model.iN, model.mech.layout.q_idx[UNPOWERED]]),
         **fb.compensation},
        {**params.as_dict(), "nominal_states": len(model.mechs)},
        notes,
    )
