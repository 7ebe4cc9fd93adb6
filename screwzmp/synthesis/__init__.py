"""Gait synthesis of seed 000, section 27.2: the semi-inverse method with prescribed synergy
(single support, eqs. 27.12-27.19), the ZMP laws of Fig. 27.16, the double-support force
distribution (eqs. 27.20-27.26), and — beyond the seed, for comparison — Kajita's ZMP preview
control on the same model."""

from screwzmp.synthesis.gait_data import GaitCycle, normal_gait
from screwzmp.synthesis.semi_inverse import SynthesisResult, TrunkModel, synthesize
from screwzmp.synthesis.synergy import Synergy, human_likeness, prescribed_synergy, swing_clearance
from screwzmp.synthesis.zmp_laws import SEED_LAWS, ZmpLaw, seed_law, zmp_law

__all__ = [
    "GaitCycle",
    "SEED_LAWS",
    "Synergy",
    "SynthesisResult",
    "TrunkModel",
    "ZmpLaw",
    "human_likeness",
    "normal_gait",
    "prescribed_synergy",
    "seed_law",
    "swing_clearance",
    "synthesize",
    "zmp_law",
]
