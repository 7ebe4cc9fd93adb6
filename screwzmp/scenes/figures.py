"""Seed 001's figures as ready-made scenes (used by the scene test page and as examples).

``seed_figure(name)`` returns the commands of a whole scene (viewer style, glyphs, reference
scale, camera): ``"fig1a"`` (a screw with pitch ticks), ``"fig1b"`` / ``"fig2"`` (the wrench of
Fig. 2: |F| = 35 N, |M| = 2.4 Nm along the axis, λ = -0.07 m, with its reference scale),
``"fig3a"`` (a pure force), ``"fig3b"`` (a pure moment), ``"fig6"`` (the ZMP construction on a
tilted ground). The numbers of Fig. 2 are the seed's; the axis placements and the ground
of Fig. 6 are our choice (the seed's drawings carry no coordinates).
"""

from __future__ import annotations

import numpy as np

from screwzmp.errors import InvalidInputError
from screwzmp.geometry.plane import Plane
from screwzmp.geometry.screw import Screw
from screwzmp.geometry.wrench import Wrench
from screwzmp.scenes.camera import camera_eye_from_commands, camera_frame, camera_look_at, viewer_style
from screwzmp.scenes.construction import zmp_construction
from screwzmp.scenes.labels import label
from screwzmp.scenes.reference import reference_scale, screen_axes
from screwzmp.scenes.style import COLORS, Scale
from screwzmp.scenes.wrench import (
    pure_force_glyph,
    pure_moment_glyph,
    screw_glyph,
    wrench_glyph,
    wrench_layout,
)

__all__ = ["FIG2_AXIS", "FIG2_SCALE", "FIG2_WRENCH", "FIG6_SCALE", "FIGURES", "seed_figure"]

#: the axis of our Fig. 2 (through the origin, leaning a little so the discs read as discs)
FIG2_AXIS = np.array([0.3, 0.15, 1.0]) / np.linalg.norm([0.3, 0.15, 1.0])
#: seed 001 Fig. 2: |F| = 35 N, |M| = 2.4 Nm along the axis against F (λ = -0.0686 m, "-0.07 m")
FIG2_WRENCH = Wrench(35.0 * FIG2_AXIS, -2.4 * FIG2_AXIS)
#: a scale on which Fig. 2 reads well: 10 N <-> 0.2 m, 1 Nm <-> 0.25 m
FIG2_SCALE = Scale(newton=0.02, newton_metre=0.25, width=0.02)
#: the scale of our Fig. 6 (a 34 N ground force with a 0.5 m pitch)
FIG6_SCALE = Scale(newton=0.008, newton_metre=0.01, width=0.007)

FIGURES = ("fig1a", "fig1b", "fig2", "fig3a", "fig3b", "fig6")


def _framed(glyphs: list, points, scale: Scale, direction=(0.6, -1.0, 0.75)) -> list:
    """A whole small figure: light viewer, the glyphs, the camera on ``points`` and the reference
    scale in the lower left of the view, facing the camera."""
    cam = camera_frame(np.asarray(points, float), direction=direction, margin=1.0)
    eye, target = camera_eye_from_commands(cam)
    along, up = screen_axes(eye, target)
    span = float(np.ptp(np.asarray(points, float), axis=0).max())
    ref = reference_scale("reference", scale, origin=target - 0.5 * span * along - 0.3 * span * up,
                          along=along, up=up, length=0.2)
    return viewer_style(grid=False) + glyphs + ref + cam


def seed_figure(name: str, step: int = 4, tilt: float = 0.15) -> list:
    """The commands of one of :data:`FIGURES` (``step``, ``tilt`` [rad]: for ``"fig6"``)."""
    s = FIG2_SCALE
    a = FIG2_AXIS
    side = np.cross(a, [0.0, 0.0, 1.0])
    side = 0.06 * side / np.linalg.norm(side)
    if name == "fig1a":
        g = screw_glyph("screw", Screw(a, [0, 0, 0], -0.07), s, length=0.9) \
            + label("labels/screw", "S: pitch λ = −0.07 m", 0.25 * a - side)
        return _framed(g, [-0.45 * a, 0.45 * a], s)
    if name in ("fig1b", "fig2"):
        lay = wrench_layout(FIG2_WRENCH, s)
        g = wrench_glyph("wrench", FIG2_WRENCH, s) \
            + label("labels/wrench", "W: |F| = 35 N, |M| = 2.4 Nm, λ = −0.07 m", lay.tip - 0.3 * a - side,
                    COLORS["wrench"])
        return _framed(g, [*lay.axis_ends, lay.disc_large, lay.disc_small], s)
    if name == "fig3a":
        lay = wrench_layout(Wrench(35.0 * a, np.zeros(3)), s)
        g = pure_force_glyph("force", 35.0 * a, [0, 0, 0], s) \
            + label("labels/force", "pure force (λ = 0)", 0.4 * a - side)
        return _framed(g, list(lay.axis_ends), s)
    if name == "fig3b":
        lay = wrench_layout(Wrench(np.zeros(3), 2.4 * a), s, near=[0, 0, 0])
        g = pure_moment_glyph("moment", 2.4 * a, [0, 0, 0], s) \
            + label("labels/moment", "pure moment (λ = ∞)", 0.1 * a - side)
        return _framed(g, list(lay.axis_ends), s)
    if name == "fig6":
        from screwzmp.zmp import construct_zmp

        ground = Plane([0.0, 0.0, 0.0], [np.sin(tilt), 0.0, np.cos(tilt)])
        f = np.array([12.0, 5.0, 30.0])
        w = Wrench.from_moment_about(f, 0.5 * f, [0.1, 0.05, 0.4])  # pitch 0.5 m, axis through that point
        res = construct_zmp(w, ground)
        sc = FIG6_SCALE
        mid = (res.P + res.zmp) / 2
        n = ground.normal
        side = np.cross(n, res.l)
        side = side / np.linalg.norm(side)
        if side[1] > 0:
            side = -side
        lhat = res.l / np.linalg.norm(res.l)
        eye6, target6 = mid + 0.6 * side - 0.5 * lhat + 0.5 * n, mid + 0.16 * n
        along6, up6 = screen_axes(eye6, target6)
        return viewer_style(grid=False) + zmp_construction("construction", res, sc, step=step,
                                                           ground_size=0.7) \
            + reference_scale("reference", sc, origin=target6 - 0.36 * along6 + 0.16 * up6,
                              along=along6, up=up6, length=0.1) \
            + camera_look_at(eye6, target6)
    raise InvalidInputError(f"there is no figure {name!r}", known=list(FIGURES))
