"""Geometry core (seed 001, sections III-IV): frames, planes, Plücker lines, screws, wrenches,
twists and the decomposition rules DEC1-3 and Theorems 1-3.

Orders: a wrench's Plücker coordinates are ``(m; f)`` (moment first, seed 001 eq. 2); a
``pin.Force`` is ``[f; τ]`` (force first). A twist's Plücker coordinates are ``(ω; v)``; a
``pin.Motion`` is ``[v; ω]``.
"""

from screwzmp.geometry.decomposition import (
    RULES,
    Decomposition,
    dec1,
    dec2,
    dec3,
    decompose,
    theorem1,
    theorem2,
    theorem3,
    theorem3_moment_direction,
)
from screwzmp.geometry.frames import Frame, as_frame, frame_from, same_frame
from screwzmp.geometry.line import Line
from screwzmp.geometry.plane import Plane, tangent_basis
from screwzmp.geometry.point import Point
from screwzmp.geometry.screw import Screw
from screwzmp.geometry.twist import Twist
from screwzmp.geometry.wrench import Wrench

__all__ = [
    "RULES",
    "Decomposition",
    "Frame",
    "Line",
    "Plane",
    "Point",
    "Screw",
    "Twist",
    "Wrench",
    "as_frame",
    "dec1",
    "dec2",
    "dec3",
    "decompose",
    "frame_from",
    "same_frame",
    "tangent_basis",
    "theorem1",
    "theorem2",
    "theorem3",
    "theorem3_moment_direction",
]
