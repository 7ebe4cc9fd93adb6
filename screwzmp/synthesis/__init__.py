"""Gait synthesis of seed 000, section 27.2: the semi-inverse method with prescribed synergy
(single support, eqs. 27.12-27.19, and double support, eq. 27.24) for the 14- and 20-link
bipeds — the legs on a moving-hip synergy (``pelvis_synergy``) or on the human joint angles
(``prescribed_synergy``) —, the ZMP laws of Fig. 27.16 and their double-support transfer
(``GaitZmp``), the double-support force distribution (eqs. 27.20-27.26), whole walks
(``walk``), and — beyond the seed, for comparison — Kajita's ZMP preview
control on the same model."""

from screwzmp.synthesis.gait_data import GaitCycle, normal_gait
from screwzmp.synthesis.gait_zmp import GaitZmp
from screwzmp.synthesis.pelvis_synergy import PelvisSynergy, pelvis_synergy
from screwzmp.synthesis.semi_inverse import SynthesisResult, TrunkModel, make_synergy, synthesize
from screwzmp.synthesis.synergy import Synergy, human_likeness, prescribed_synergy, swing_clearance
from screwzmp.synthesis.walk import Walk, walk
from screwzmp.synthesis.zmp_laws import SEED_LAWS, ZmpLaw, seed_law, zmp_law

__all__ = [
    "SEED_LAWS",
    "GaitCycle",
    "GaitZmp",
    "PelvisSynergy",
    "Synergy",
    "SynthesisResult",
    "TrunkModel",
    "Walk",
    "ZmpLaw",
    "human_likeness",
    "make_synergy",
    "normal_gait",
    "pelvis_synergy",
    "prescribed_synergy",
    "seed_law",
    "swing_clearance",
    "synthesize",
    "walk",
    "zmp_law",
]
