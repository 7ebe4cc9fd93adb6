"""Stability of mechanisms with unpowered joints (seed 000, section 27.4).

* :mod:`~screwzmp.stability.subsystems` — powered, pendulum and composite subsystems, the whole
  system (eqs. 27.47-27.59).
* :mod:`~screwzmp.stability.lyapunov` — local feedback, stability degree, Lyapunov functions,
  regions (eqs. 27.62-27.71, 27.82-27.85).
* :mod:`~screwzmp.stability.aggregation` — the aggregation matrix, the sufficient test
  G·V_o < 0, shrinkage, practical stability (eqs. 27.74-27.78).
* :mod:`~screwzmp.stability.coupling` — coupling numbers ξ_ij (eqs. 27.73, 27.80).
* :mod:`~screwzmp.stability.mechanism` — the nine-DOF sagittal mechanism with motors (Fig. 27.25).
* :mod:`~screwzmp.stability.lyapunov_choice` — choosing the H_i that make the test strongest.
* :mod:`~screwzmp.stability.gain_design` — local gains designed on the full linearised loop.
* :mod:`~screwzmp.stability.analysis` — the full analysis for the three control laws (27.4.3).
* :mod:`~screwzmp.stability.seed_rereading` — which c_o* produced the seed's printed H⁸.
* :mod:`~screwzmp.stability.seed_example` — the numbers printed in the seed's example.
"""

from screwzmp.stability.aggregation import (
    AggregationResult,
    PracticalStability,
    aggregation_matrix,
    aggregation_test,
    best_proven_levels,
    implied_level_constants,
    largest_proven_levels,
    practical_stability,
)
from screwzmp.stability.analysis import (
    LAWS,
    AnalysisParameters,
    LawResult,
    StabilityAnalysis,
    SubsystemReport,
    analyse,
    powered_local_gains,
)
from screwzmp.stability.coupling import CouplingEstimate
from screwzmp.stability.lyapunov import (
    Constraint,
    LyapunovFunction,
    closed_loop,
    condition_floor,
    level_constant,
    lqr_gains,
    lyapunov_function,
    modal_lyapunov_function,
    place_gains,
    scaled_condition,
    stability_degree,
)
from screwzmp.stability.lyapunov_choice import (
    LyapunovChoice,
    choose_lyapunov_matrices,
    pair_obstructions,
    perron_root,
    refine_lyapunov_matrices,
)
from screwzmp.stability.mechanism import SagittalMechanism
from screwzmp.stability.subsystems import (
    Subsystem,
    actuator_terms,
    composite_subsystem,
    pendulum_constants,
    pendulum_subsystem,
    powered_subsystem,
    whole_system,
)

__all__ = [
    "LAWS",
    "AggregationResult",
    "AnalysisParameters",
    "Constraint",
    "CouplingEstimate",
    "LawResult",
    "LyapunovChoice",
    "LyapunovFunction",
    "PracticalStability",
    "SagittalMechanism",
    "StabilityAnalysis",
    "Subsystem",
    "SubsystemReport",
    "actuator_terms",
    "aggregation_matrix",
    "aggregation_test",
    "analyse",
    "best_proven_levels",
    "choose_lyapunov_matrices",
    "closed_loop",
    "composite_subsystem",
    "condition_floor",
    "implied_level_constants",
    "largest_proven_levels",
    "level_constant",
    "lqr_gains",
    "lyapunov_function",
    "modal_lyapunov_function",
    "pair_obstructions",
    "pendulum_constants",
    "pendulum_subsystem",
    "perron_root",
    "place_gains",
    "powered_local_gains",
    "powered_subsystem",
    "practical_stability",
    "refine_lyapunov_matrices",
    "scaled_condition",
    "stability_degree",
    "whole_system",
]
