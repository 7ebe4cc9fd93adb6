"""The ZMP by construction (lesson 3): seed 001 section V, one step at a time, on a ground plane
the learner tilts, with the explicit formula (eq. 15) beside it.

The ground reaction wrench ``W^grf`` is set by ``f`` and ``m`` (about the world origin); the
ground is the plane through the origin with unit normal
``n = (sin β cos α, −sin α, cos β cos α)`` (tilt ``α`` about x, then ``β`` about y).

Steps (``step`` control, cumulative):

1. ``P``: the screw axis (Δ) meets the ground.
2. Theorem 2 at ``P``: ``W^grf = W'_n + W'_⊥`` (normal to the ground / perpendicular to
   ``W^grf``, both of pitch λ through P).
3. the lever ``l`` from ``P``, ``|l| = |λ| |f'_⊥| / |f|``, perpendicular to the plane of
   ``W^grf`` and ``W'_n``.
4. ``ZMP = P + l``; the wrench there is the pure force ``f`` plus the normal moment ``m̄_n``.

Every number comes from :func:`screwzmp.zmp.construct_zmp` and :func:`screwzmp.zmp.explicit_zmp`;
the sweep plot uses their batch forms over a range of tangential force ``f_x``.

params: ``steps`` (bool, default true: show the step control; false shows everything),
``sweep`` (bool, default true: the sweep plots).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from screwzmp.errors import ScrewZmpError
from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import construct_zmp, explicit_zmp

from . import LegendItem, Number, Output, Plot, slider, steps

TITLE = "Constructing the ZMP"

STEPS = [
    ("1", "1. $P$: the axis $(\\Delta)$ meets the ground"),
    ("2", "2. Theorem 2: $W = W'_n + W'_\\perp$ through $P$"),
    ("3", "3. the lever $l$, $|l| = |\\lambda|\\,|f'_\\perp|/|f|$"),
    ("4", "4. the ZMP $= P + l$"),
]

SCALE = dict(newton=0.0006, newton_metre=0.004, width=0.008)
_EXPLICIT = 0xFF7F0E  # the explicit formula's answer (orange ring)


def controls(params: dict) -> list:
    """The controls of the ZMP by construction (seed 001 section V) beside eq. 15: the construction step, the
    ground's tilts α, β (rad), the force f (N) and the moment m about the origin (N·m)."""
    out = []
    if params.get("steps", True):
        out.append(steps("step", "construction step", STEPS, "1"))
    out += [
        slider("alpha", "tilt $\\alpha$ about $x$", -0.5, 0.5, 0.0, step=0.01, unit="rad", group="the ground"),
        slider("beta", "tilt $\\beta$ about $y$", -0.5, 0.5, 0.0, step=0.01, unit="rad", group="the ground"),
        slider("fx", "$f_x$", -250, 250, 150, step=5, unit="N", group="ground force $f$"),
        slider("fy", "$f_y$", -250, 250, 80, step=5, unit="N", group="ground force $f$"),
        slider("fz", "$f_z$", 50, 800, 500, step=10, unit="N", group="ground force $f$"),
        slider("mx", "$m_x$", -100, 100, 30, step=1, unit="N·m", group="moment $m$ about the origin"),
        slider("my", "$m_y$", -100, 100, -40, step=1, unit="N·m", group="moment $m$ about the origin"),
        slider("mz", "$m_z$", -100, 100, 80, step=1, unit="N·m", group="moment $m$ about the origin"),
    ]
    return out


def ground_normal(alpha: float, beta: float) -> np.ndarray:
    """Unit normal of the ground tilted by ``alpha`` about x, then ``beta`` about y."""
    return np.array([math.sin(beta) * math.cos(alpha), -math.sin(alpha), math.cos(beta) * math.cos(alpha)])


@lru_cache(maxsize=256)
def _sweep_points(force: tuple, moment: tuple, beta: float) -> tuple[np.ndarray, np.ndarray]:
    """The ZMP by the construction and by eq. 15 on the 51 planes of the tilt sweep, (51, 3)
    each (NaN where the plane has no ZMP); cached, since moving α alone does not change it."""
    w = Wrench(force, moment)
    alphas = _ALPHAS
    built = np.full((alphas.size, 3), np.nan)
    formula = np.full((alphas.size, 3), np.nan)
    for i, a in enumerate(alphas):  # 51 planes: one library call each (a few ms in all)
        g = Plane([0.0, 0.0, 0.0], ground_normal(float(a), beta))
        try:
            built[i] = construct_zmp(w, g).zmp
            formula[i] = explicit_zmp(w, g)
        except ScrewZmpError:
            pass  # no ZMP on this plane (Remark 1): a gap in the curves
    built.flags.writeable = False
    formula.flags.writeable = False
    return built, formula


_ALPHAS = np.linspace(-0.5, 0.5, 51)


def _sweep(w: Wrench, alpha: float, beta: float) -> tuple[float, list[Plot]]:
    """The ZMP by both routes over a sweep of the ground's tilt α (β fixed): the largest distance
    between them over the sweep (m; rounding only, so stated as a number rather than plotted)
    and the plot of the coordinates."""
    alphas = _ALPHAS
    built, formula = _sweep_points(tuple(map(float, w.force)), tuple(map(float, w.moment)), float(beta))
    diff = np.linalg.norm(built - formula, axis=1)
    xs = alphas.tolist()
    coords = []
    for i, (axis, color) in enumerate((("x", "#1f77b4"), ("y", "#2ca02c"), ("z", "#9467bd"))):
        coords.append({"x": xs, "y": built[:, i], "type": "scatter", "mode": "lines",
                       "name": f"z_{axis} construction", "line": {"color": color, "width": 3}})
        coords.append({"x": xs, "y": formula[:, i], "type": "scatter", "mode": "markers",
                       "name": f"z_{axis} eq. 15", "marker": {"color": color, "size": 6, "symbol": "circle-open"}})
    lo, hi = (float(np.nanmin(built)) if np.isfinite(built).any() else 0.0,
              float(np.nanmax(built)) if np.isfinite(built).any() else 1.0)
    coords.append({"x": [alpha, alpha], "y": [lo, hi], "type": "scatter", "mode": "lines",
                   "name": "current tilt", "line": {"color": "#888", "dash": "dot", "width": 1}})
    dmax = float(np.nanmax(diff)) if np.isfinite(diff).any() else math.nan
    return dmax, [
        Plot("zmp_vs_tilt", coords, {
            "title": {"text": "ZMP over a sweep of the tilt α: construction (lines) and eq. 15 (circles)",
                      "font": {"size": 14}},
            "xaxis": {"title": {"text": "ground tilt α about x [rad]"}},
            "yaxis": {"title": {"text": "ZMP coordinate [m]"}},
            "legend": {"orientation": "h", "y": -0.3},
            "height": 400,
        }),
    ]


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the construction up to the
    chosen step (the point P, W'_n and W'_⊥, the lever l, the ZMP P + l), the ZMP of eq. 15 and their
    distance (m), and a sweep over the tilt."""
    from screwzmp import scenes
    from screwzmp.scenes import COLORS, css
    from screwzmp.scenes.ground import ground_plane, point_marker, zmp_marker
    from screwzmp.scenes.labels import label

    step = int(values.get("step", "4"))
    f = np.array([values["fx"], values["fy"], values["fz"]])
    m = np.array([values["mx"], values["my"], values["mz"]])
    n = ground_normal(values["alpha"], values["beta"])
    ground = Plane([0.0, 0.0, 0.0], n)
    w = Wrench(f, m)
    scale = scenes.Scale(**SCALE)

    cmds = ground_plane("ground", ground, size=0.8, grid=0.1, normal_arrow=0.12)
    cmds += scenes.reference_scale("reference", scale, origin=[-0.4, -0.55, 0.0], along=_facing((1.0, -1.3, 0.8)),
                                   up=[0, 0, 1], length=0.15)  # seed 001 Fig. 2
    legend = [
        LegendItem(css(COLORS["ground"]), "ground plane (arrow: normal $n$)"),
        LegendItem(css(COLORS["wrench"]), "$W^{grf}$: force arrow, moment discs, axis $(\\Delta)$"),
        LegendItem(css(COLORS["point"]), "$P$: $(\\Delta)$ meets the ground"),
        LegendItem(css(COLORS["scale"]), "reference scale (seed 001, Fig. 2)"),
    ]
    camera = scenes.viewer_style(grid=False, background="light") + scenes.camera_frame(
        [[-0.35, -0.35, 0.0], [0.35, 0.35, 0.0], [0.0, 0.0, 0.35]], direction=(1.0, -1.3, 0.8))
    frame = "whole"
    sweep_diff, plots = _sweep(w, values["alpha"], values["beta"]) if params.get("sweep", True) else (None, [])
    try:
        c = construct_zmp(w, ground)
        z_eq = explicit_zmp(w, ground)
    except ScrewZmpError as exc:
        cmds += scenes.wrench_glyph("W", w, scale)  # the whole scene of this state: no P, no ZMP
        return Output.no_answer(exc, cmds)

    cmds += scenes.wrench_glyph("W", w, scale, near=c.P)
    camera, frame = _framing(step, c, w, scale, n)
    cmds += point_marker("P", c.P, radius=0.012, color=COLORS["point"])
    cmds += label("labels/P", "P", c.P - 0.04 * n)
    cmds += label("labels/n", "n", 0.14 * n)
    numbers = [
        Number("pitch", "pitch $\\lambda$ of $W^{grf}$", c.pitch, "m", 4),
        Number("P", "1. $P$ (world)", c.P, "m", 4),
    ]
    show2, show3, show4 = step >= 2, step >= 3, step >= 4
    if show2:
        cmds += scenes.wrench_glyph("Wn", c.W_n, scale, near=c.P, color=COLORS["normal"])
        cmds += scenes.wrench_glyph("Wperp", c.W_perp, scale, near=c.P, color=COLORS["perp"])
        for name, part, text in (("Wn", c.W_n, "W′n"), ("Wperp", c.W_perp, "W′⊥")):
            if not part.is_zero:
                tip = scenes.wrench_layout(part, scale, near=c.P).tip
                cmds += label(f"labels/{name}", text, tip, color=COLORS["normal" if name == "Wn" else "perp"])
        legend += [LegendItem(css(COLORS["normal"]), "$W'_n$: normal to the ground, through $P$"),
                   LegendItem(css(COLORS["perp"]), "$W'_\\perp$: perpendicular to $W^{grf}$, through $P$")]
        numbers += [
            Number("f_n", "2. $f'_n$", c.f_n, "N", 2),
            Number("f_perp", "2. $f'_\\perp$", c.f_perp, "N", 2),
            Number("m_n", "2. $m'_n = \\lambda f'_n$", c.m_n, "N·m", 2),
            Number("m_perp", "2. $m'_\\perp = \\lambda f'_\\perp$", c.m_perp, "N·m", 2),
            Number("perp_check", "2. $f'_\\perp \\cdot f$ (zero)", float(c.f_perp @ f), "N²", 3),
        ]
    if show3:
        cmds += scenes.arrow_glyph("l", c.P, c.l, width=0.006, color=COLORS["lever"])
        if np.any(c.l):
            cmds += label("labels/l", "l", c.P + 0.5 * c.l + 0.015 * n, color=COLORS["lever"])
        legend.append(LegendItem(css(COLORS["lever"]), "$l$: from $P$ to the ZMP"))
        f_perp_n = float(np.linalg.norm(c.f_perp))
        numbers += [
            Number("l", "3. $l$", c.l, "m", 4),
            Number("l_norm", "3. $|l|$", float(np.linalg.norm(c.l)), "m", 4),
            Number("l_formula", "3. $|\\lambda|\\,|f'_\\perp|/|f|$",
                   abs(c.pitch) * f_perp_n / float(np.linalg.norm(f)), "m", 4),
            Number("theta", "angle $\\theta$ between $f'_n$ and $f$", c.theta, "rad", 3),
            Number("l_small", "Remark 2: $|\\lambda|\\theta$", c.l_small_angle, "m", 4),
        ]
    if show4:
        cmds += zmp_marker("zmp", c.zmp, n, radius=0.014)
        # the explicit answer: an orange ring around the same point
        cmds += scenes.pure_force_glyph("at_zmp_f", f, c.zmp, scale, color=0xF2A0A1)
        cmds += scenes.pure_moment_glyph("at_zmp_m", c.m_bar_n, c.zmp + 0.02 * n, scale, color=COLORS["moment"]) \
            if np.linalg.norm(c.m_bar_n) > 1e-12 else []
        legend += [LegendItem(css(COLORS["zmp"]), "ZMP (construction)"),
                   LegendItem(css(_EXPLICIT), "ZMP by eq. 15 (ring)"),
                   LegendItem("#f2a0a1", "$f$ moved to the ZMP (pure force)"),
                   LegendItem(css(COLORS["moment"]), "$\\bar m_n$: the moment left at the ZMP, normal to the ground")]
        moment_zmp = w.moment_about(c.zmp)
        tangential = moment_zmp - (moment_zmp @ n) * n
        numbers += [
            Number("zmp", "4. ZMP $= P + l$", c.zmp, "m", 4),
            Number("zmp_eq15", "eq. 15 (explicit)", z_eq, "m", 4),
            Number("difference", "$|$construction $-$ eq. 15$|$", float(np.linalg.norm(c.zmp - z_eq)), "m", 2),
        ] + ([Number("sweep_difference", "largest $|$construction $-$ eq. 15$|$ over the sweep of $\\alpha$ (rounding)",
                     sweep_diff, "m", 2)] if sweep_diff is not None else []) + [
            Number("m_bar_n", "$\\bar m_n$ = moment about the ZMP", moment_zmp, "N·m", 3),
            Number("tangential", "its part along the ground (zero)", float(np.linalg.norm(tangential)), "N·m", 2),
        ]
        cmds += scenes.ring_marker("zmp_eq15", z_eq, n, 0.022, color=_EXPLICIT)
        cmds += label("labels/zmp", "ZMP", c.zmp + 0.05 * n)
    msgs = {
        1: "Step 1: follow the screw axis $(\\Delta)$ of $W^{grf}$ down to the ground; it meets it at $P$.",
        2: ("Step 2: at $P$, split $W^{grf}$ into $W'_n$ (normal to the ground) and $W'_\\perp$"
            " (perpendicular to $W^{grf}$), both of pitch $\\lambda$ (Theorem 2)."),
        3: ("Step 3: the lever $l$ from $P$ is perpendicular to the plane of $W^{grf}$ and $W'_n$,"
            " of length $|\\lambda| |f'_\\perp|/|f|$."),
        4: ("Step 4: $P + l$ is the ZMP: there $W^{grf}$ is the pure force $f$ plus a moment normal to the ground."
            " Eq. 15 (orange ring) gives the same point."),
    }
    return Output(scene=cmds, numbers=numbers, plots=plots, legend=legend, message=msgs[step],
                  camera=camera, frame=frame)


_VIEW = (1.0, -1.3, 0.8)


def _framing(step: int, c, w: Wrench, scale, n: np.ndarray) -> tuple[list, str]:
    """The camera for a step: step 1 the whole ground and the axis; step 2 the two wrenches at
    ``P``; steps 3 and 4 ``P``, the lever ``l`` and the ZMP fill the view."""
    from screwzmp import scenes

    style = scenes.viewer_style(grid=False, background="light")
    if step <= 1:
        pts = [[-0.35, -0.35, 0.0], [0.35, 0.35, 0.0], [0.0, 0.0, 0.35]]
        return style + scenes.camera_frame(pts, direction=_VIEW), "step 1"
    if step == 2:
        pts = [c.P]
        for part in (c.W_n, c.W_perp):
            if not part.is_zero:
                lay = scenes.wrench_layout(part, scale, near=c.P)
                pts += [lay.tip, lay.disc_small, lay.disc_large]
        return style + scenes.camera_frame(np.array(pts), direction=_VIEW, margin=1.2, min_radius=0.08), "step 2"
    r = max(float(np.linalg.norm(c.l)), 0.03)
    pts = np.array([c.P, c.zmp, c.P + 0.6 * r * n, c.zmp + 0.6 * r * n])
    return style + scenes.camera_frame(pts, direction=_VIEW, margin=2.0, min_radius=0.05), f"step {step}"


def _facing(direction) -> np.ndarray:
    """Screen-right for a camera looking from ``direction`` (world): the reference scale's axis."""
    d = -np.asarray(direction, dtype=float)
    right = np.cross(d, [0.0, 0.0, 1.0])
    return right / np.linalg.norm(right)
