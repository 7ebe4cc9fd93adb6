"""Every ZMP formula of the seeds: the graphical construction and explicit eq. 15 of seed 001,
several measured contacts and double support (seed 002), force sensors (seed 000 eq. 27.39,
6-axis sensors, force plates) and recordings."""

from screwzmp.zmp.construction import (
    ZmpConstruction,
    ZmpConstructionBatch,
    construct_zmp,
    construct_zmp_many,
)
from screwzmp.zmp.explicit import explicit_zmp, zmp_many

__all__ = [
    "ZmpConstruction",
    "ZmpConstructionBatch",
    "construct_zmp",
    "construct_zmp_many",
    "explicit_zmp",
    "zmp_many",
]
