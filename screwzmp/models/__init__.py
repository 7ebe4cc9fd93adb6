"""The bipeds of seed 000 (Tables 27.1, 27.2) as URDF and pinocchio models, their dynamics
(eq. 27.27), the ZMP of a mechanism in motion (eqs. 27.2-27.7), support polygons and the
imaginary ZMP (section 27.1.3).

Modules: ``tables`` (the seed tables as data), ``urdf`` (the generator), ``biped``
(:func:`load_biped`, seed joint numbering, dynamics, ground wrench), ``link_sum`` (the seed's
sum over links, the independent route), ``multibody_zmp`` (ZMP + support analysis, batch),
``support`` (polygons, margin, CoP, IZMP, static balance), ``external`` (pushes, wires),
``inertia`` (point masses, seed 002), ``postures`` (a sagittal step with both feet flat).
"""

from screwzmp.models.biped import GRAVITY, Biped, load_biped
from screwzmp.models.external import ExternalWrench, push, total_external, wire
from screwzmp.models.inertia import point_mass_inertia, skew
from screwzmp.models.link_sum import gravito_inertial_wrench, link_terms, zmp_by_link_sum
from screwzmp.models.multibody_zmp import ZmpBatch, ZmpResult, multibody_zmp, multibody_zmp_many
from screwzmp.models.postures import planted_accelerations, step_posture
from screwzmp.models.support import (
    Assessment,
    StaticBalance,
    SupportPolygon,
    assess,
    convex_polygon,
    static_equilibrium,
    support_polygon,
)
from screwzmp.models.tables import R0, BipedTable, LinkSpec, Sole, read_table
from screwzmp.models.urdf import BIPED_NAMES, urdf_text, write_urdf

__all__ = [
    "BIPED_NAMES",
    "GRAVITY",
    "R0",
    "Assessment",
    "Biped",
    "BipedTable",
    "ExternalWrench",
    "LinkSpec",
    "Sole",
    "StaticBalance",
    "SupportPolygon",
    "ZmpBatch",
    "ZmpResult",
    "assess",
    "convex_polygon",
    "gravito_inertial_wrench",
    "link_terms",
    "load_biped",
    "multibody_zmp",
    "multibody_zmp_many",
    "planted_accelerations",
    "point_mass_inertia",
    "push",
    "read_table",
    "skew",
    "static_equilibrium",
    "step_posture",
    "support_polygon",
    "total_external",
    "urdf_text",
    "wire",
    "write_urdf",
    "zmp_by_link_sum",
]
