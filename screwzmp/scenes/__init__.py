"""screwzmp.scenes: meshcat scene commands for the 3D views (pure functions, no I/O).

(The full guide is being written; see each module.)
"""

from screwzmp.scenes.camera import CAMERA_PATH, camera_frame, camera_look_at, viewer_style
from screwzmp.scenes.primitives import delete, node, show
from screwzmp.scenes.style import COLORS, Scale, css
from screwzmp.scenes.wrench import (
    WrenchLayout,
    arrow_glyph,
    pure_force_glyph,
    pure_moment_glyph,
    screw_glyph,
    wrench_glyph,
    wrench_layout,
)

__all__ = [
    "CAMERA_PATH",
    "camera_frame",
    "camera_look_at",
    "viewer_style",
    "COLORS",
    "Scale",
    "WrenchLayout",
    "arrow_glyph",
    "css",
    "delete",
    "node",
    "pure_force_glyph",
    "pure_moment_glyph",
    "screw_glyph",
    "show",
    "wrench_glyph",
    "wrench_layout",
]
