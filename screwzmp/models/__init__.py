"""The bipeds of seed 000 (Tables 27.1, 27.2) as URDF and pinocchio models, their dynamics
(eq. 27.27), the ZMP of a mechanism in motion (eqs. 27.2-27.7), support polygons and the
imaginary ZMP (section 27.1.3)."""

from screwzmp.models.biped import GRAVITY, Biped, load_biped
from screwzmp.models.external import ExternalWrench, push, total_external
from screwzmp.models.tables import R0, BipedTable, LinkSpec, Sole, read_table
from screwzmp.models.urdf import BIPED_NAMES, urdf_text, write_urdf

__all__ = [
    "BIPED_NAMES",
    "GRAVITY",
    "R0",
    "Biped",
    "BipedTable",
    "ExternalWrench",
    "LinkSpec",
    "Sole",
    "load_biped",
    "push",
    "read_table",
    "total_external",
    "urdf_text",
    "write_urdf",
]
