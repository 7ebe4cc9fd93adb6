"""Control with limited accelerations and global ZMP feedback (seed 000, section 27.3).

* :mod:`~screwzmp.control.time_optimal` — time-optimal double integrator (eqs. 27.32-27.33).
* :mod:`~screwzmp.control.actuators` — DC-motor actuators M1, M2 (eq. 27.34, Table 27.3).
* :mod:`~screwzmp.control.local` — local controller with limited acceleration (27.35-27.38).
* :mod:`~screwzmp.control.zmp_feedback` — two-body model, global ZMP feedback (27.40-27.45).
* :mod:`~screwzmp.control.nominal` — a simple smooth nominal half-step of the 20-link biped.
* :mod:`~screwzmp.control.settings` — the simulation's parameters and the readings of 27.43-27.45.
* :mod:`~screwzmp.control.plant` — the reduced 20-link model with its motors (state derivative).
* :mod:`~screwzmp.control.integrator` — one RK4 step under a held input.
* :mod:`~screwzmp.control.measurement` — ground wrench, ZMP, sole margin, sensors A, B, C.
* :mod:`~screwzmp.control.controller` — the sampled control law (27.33, 27.37, 27.40-27.45).
* :mod:`~screwzmp.control.simulation` — the single-support simulation of example 27.3.3.
"""

from screwzmp.control.actuators import (
    ACTUATOR_OF_JOINT_20LINK,
    ACTUATORS,
    M1,
    M2,
    SEED_9DOF_TO_20LINK,
    TABLE_27_3_JOINTS,
    DcActuator,
    actuator_for_joint,
)
from screwzmp.control.local import LocalGains, local_control, local_gains
from screwzmp.control.nominal import NominalHalfStep, nominal_half_step
from screwzmp.control.settings import READINGS, HalfStepSettings, reading_options
from screwzmp.control.simulation import (
    ACTUATED_JOINTS,
    COMPENSATING_JOINTS,
    SimulationResult,
    sensor_forces,
    simulate,
    simulate_half_step,
    subsample_series,
)
from screwzmp.control.time_optimal import (
    TimeOptimalTrajectory,
    minimal_time,
    proximate_time_optimal_control,
    switch_time,
    switching_curve,
    switching_curve_through,
    time_optimal_control,
    time_optimal_trajectory,
)
from screwzmp.control.zmp_feedback import (
    TwoBodyModel,
    two_body_model,
    zmp_correction_torque,
    zmp_input,
    zmp_moment,
)

__all__ = [
    "ACTUATED_JOINTS",
    "ACTUATORS",
    "ACTUATOR_OF_JOINT_20LINK",
    "COMPENSATING_JOINTS",
    "M1",
    "M2",
    "READINGS",
    "SEED_9DOF_TO_20LINK",
    "TABLE_27_3_JOINTS",
    "DcActuator",
    "HalfStepSettings",
    "LocalGains",
    "NominalHalfStep",
    "SimulationResult",
    "TimeOptimalTrajectory",
    "TwoBodyModel",
    "actuator_for_joint",
    "local_control",
    "local_gains",
    "minimal_time",
    "nominal_half_step",
    "proximate_time_optimal_control",
    "reading_options",
    "sensor_forces",
    "simulate",
    "simulate_half_step",
    "subsample_series",
    "switch_time",
    "switching_curve",
    "switching_curve_through",
    "time_optimal_control",
    "time_optimal_trajectory",
    "two_body_model",
    "zmp_correction_torque",
    "zmp_input",
    "zmp_moment",
]
