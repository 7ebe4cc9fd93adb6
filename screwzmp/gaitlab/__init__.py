"""Gait-lab trials: C3D files (through ezc3d), force platforms → ground reaction wrenches,
centres of pressure, free moments and the whole-body ZMP, in the lab frame.

Modules: ``c3d`` (:func:`read_c3d`: plates, corners, origin offsets, calibration, markers, SI
units), ``plates`` (each plate's wrench moved to its surface and into the lab, CoP by seed 001
eq. 15, free moment, whole-body ZMP by seed 002 (A), (B)), ``trial`` (:func:`analyse_c3d`, the
JSON-ready answer of ``POST /api/recordings/c3d``).
"""

from screwzmp.gaitlab.c3d import (
    BUNDLED_C3D,
    MAX_ANALOG_SAMPLES,
    MAX_C3D_BYTES,
    SUPPORTED_TYPES,
    C3dTrial,
    ForcePlatform,
    read_c3d,
)
from screwzmp.gaitlab.plates import (
    DEFAULT_MIN_FZ,
    PlateReaction,
    WholeBodyZmp,
    plate_reaction,
    plate_surface_wrench,
    trial_reactions,
    whole_body_zmp,
)
from screwzmp.gaitlab.trial import MAX_OUTPUT_SAMPLES, analyse_c3d, trial_summary

__all__ = [
    "BUNDLED_C3D",
    "DEFAULT_MIN_FZ",
    "MAX_ANALOG_SAMPLES",
    "MAX_C3D_BYTES",
    "MAX_OUTPUT_SAMPLES",
    "SUPPORTED_TYPES",
    "C3dTrial",
    "ForcePlatform",
    "PlateReaction",
    "WholeBodyZmp",
    "analyse_c3d",
    "plate_reaction",
    "plate_surface_wrench",
    "read_c3d",
    "trial_reactions",
    "trial_summary",
    "whole_body_zmp",
]
