"""screwzmp: the Zero-Moment Point of biped robots, done geometrically with screws and wrenches.

Subpackages (one concept per module; this file only re-exports):

* ``screwzmp.geometry`` — points, planes, Plücker lines, frames, screws, twists, wrenches,
  decomposition theorems (seed 001, sections III-IV).
* ``screwzmp.zmp`` — every ZMP formula of the seeds (construction, explicit eq. 15, contacts,
  sensors, force plates).
* ``screwzmp.models`` — the bipeds of seed 000 (Tables 27.1, 27.2) as URDF, pinocchio dynamics,
  multibody ZMP, support polygons.
* ``screwzmp.synthesis``, ``screwzmp.control``, ``screwzmp.stability`` — seed 000 sections
  27.2-27.4.
* ``screwzmp.scenes`` — meshcat scene commands (no I/O).
"""

from screwzmp.errors import (
    Cancelled,
    DecompositionError,
    DegenerateGeometryError,
    FrameMismatchError,
    GroundPullsError,
    InfeasibleError,
    InvalidInputError,
    ModelError,
    RecordingFormatError,
    ScrewZmpError,
    SolverError,
    ZmpUndefinedError,
)

__version__ = "0.1.0"

__all__ = [
    "Cancelled",
    "DecompositionError",
    "DegenerateGeometryError",
    "FrameMismatchError",
    "GroundPullsError",
    "InfeasibleError",
    "InvalidInputError",
    "ModelError",
    "RecordingFormatError",
    "ScrewZmpError",
    "SolverError",
    "ZmpUndefinedError",
    "__version__",
]
