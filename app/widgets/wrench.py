"""Wrench explorer (lesson 1): a force ``f`` and a moment ``m`` about the world origin, set by
sliders, drawn as seed 001 draws a wrench (Fig. 1b): the screw axis (Δ), the force arrow on it
and two discs whose distance is the moment along the axis.

Numbers: the pitch ``λ = m·f / |f|²``, the intensity ``v = |f|``, the axis direction
``ω = f/|f|`` and its point nearest the origin ``r = f × m / |f|²`` (seed 001 eq. 2), the
Plücker coordinates ``(m; f)`` in the world frame and in a second frame B whose origin the
learner moves (``m_B = m − o_B × f``): the coordinates change, the screw does not.

params: ``fmax`` (N, default 50), ``mmax`` (N·m, default 5), ``frame_b`` (bool, default true:
show the frame-B controls), ``scale_newton`` (m/N), ``scale_newton_metre`` (m/(N·m)).
"""

from __future__ import annotations

import math

import numpy as np

from screwzmp.geometry import Wrench

from . import LegendItem, Number, Output, checkbox, slider

TITLE = "Wrench explorer"

_AXES = ("x", "y", "z")


def controls(params: dict) -> list:
    """The controls of the wrench explorer: the force f (N) and the moment m about the world origin (N·m)
    (ranges from params ``fmax``, ``mmax``), the origin of frame B (m; unless ``frame_b`` is false), the
    shrink factor s of f (s → 0: a pure moment) and whether the lever r from the origin to the axis is
    drawn."""
    fmax = float(params.get("fmax", 50.0))
    mmax = float(params.get("mmax", 5.0))
    out = [
        slider(f"f{a}", f"$f_{a}$", -fmax, fmax, v, step=fmax / 50, unit="N", group="force $f$")
        for a, v in zip(_AXES, (0.0, 0.0, 30.0))
    ]
    out += [
        slider(f"m{a}", f"$m_{a}$", -mmax, mmax, v, step=mmax / 50, unit="N·m",
               group="moment $m$ about the world origin")
        for a, v in zip(_AXES, (4.0, 0.0, 1.2))
    ]
    if params.get("frame_b", True):
        out += [
            slider(f"o{a}", f"$o_{{B,{a}}}$", -0.5, 0.5, v, step=0.01, unit="m",
                   group="origin of frame B")
            for a, v in zip(_AXES, (0.3, 0.2, 0.0))
        ]
    out.append(slider("s", "shrink $f$ to $s f$", 0.0, 1.0, 1.0, step=0.01,
                      help="the limit $s \\to 0$ with $m$ kept: a pure moment"))
    out.append(checkbox("show_origin_lever", "show $r$ (origin → axis)", True))
    return out


def presets(params: dict) -> list:
    """Examples: seed 001 Fig. 2, a pure force, a pure moment, the two limits."""
    zero_b = {"ox": 0.3, "oy": 0.2, "oz": 0.0} if params.get("frame_b", True) else {}
    base = dict(fx=0.0, fy=0.0, fz=30.0, mx=4.0, my=0.0, mz=1.2, s=1.0, show_origin_lever=True, **zero_b)
    return [
        ("general", "a general wrench", base),
        ("fig2", "seed 001 Fig. 2: |F| = 35 N, |M| = 2.4 N·m, λ = −0.07 m",
         dict(base, fz=35.0, mx=0.0, mz=-2.4)),
        ("pure_force", "a pure force (m ⟂ f, λ = 0)", dict(base, mz=0.0)),
        ("pure_moment", "a pure moment (f = 0, λ = ∞)", dict(base, fz=0.0, mx=0.0, mz=2.0)),
        ("limit_parallel", "limit s → 0 with m ∥ f: the axis stays", dict(base, mx=0.0, mz=1.2, s=0.2)),
        ("limit_skew", "limit s → 0 with m not ∥ f: the axis runs away", dict(base, mx=1.0, mz=1.2, s=0.5)),
    ]


def _scene(w: Wrench, vals: dict, params: dict, o_b: np.ndarray) -> list:
    from screwzmp import scenes

    scale = scenes.Scale(
        newton=float(params.get("scale_newton", 0.01)),
        newton_metre=float(params.get("scale_newton_metre", 0.1)),
        width=0.012,
    )
    from screwzmp.scenes.ground import ground_plane
    from screwzmp.scenes.labels import label

    cmds = ground_plane("floor", None, size=1.0, grid=0.1, opacity=0.18)
    cmds += _frame("frames/world", np.zeros(3), 0.25)
    cmds += label("labels/origin", "origin", [0.0, 0.0, -0.03])
    cmds += label("labels/B", "B", o_b + np.array([0.0, 0.0, -0.03]))
    show_b = bool(params.get("frame_b", True))
    cmds += _frame("frames/B", o_b, 0.15, visible=show_b)
    cmds += scenes.wrench_glyph("wrench", w, scale)
    cmds += scenes.reference_scale("reference", scale, origin=[-0.45, -0.35, 0.0], along=_facing((1.0, -1.4, 0.6)),
                                   up=[0, 0, 1], length=0.15)  # seed 001 Fig. 2
    lever = np.zeros(3)
    if w.kind in ("general", "pure force") and vals["show_origin_lever"]:
        lever = np.asarray(w.screw().r, float)
    # r lies along the ground from the origin, often along the y axis: its own colour (not the z
    # axis's blue), thicker than the frame axes so it wraps them instead of hiding under them
    cmds += scenes.arrow_glyph("lever_r", np.zeros(3), lever, width=0.014, color=_R_COLOR)
    if np.any(lever):
        cmds += label("labels/r", "r", 0.5 * lever + [0.0, 0.0, 0.025], color=_R_COLOR)
    if w.kind in ("general", "pure force"):
        lay = scenes.wrench_layout(w, scale)
        cmds += label("labels/f", "f", lay.tip + 0.03 * lay.direction, color=scenes.COLORS["wrench"])
    return cmds


_R_COLOR = 0x00A3A3  # teal: no frame axis has it


def _frame(path: str, origin: np.ndarray, size: float, visible: bool = True) -> list:
    from screwzmp import scenes

    cmds = []
    for i, color in enumerate((0xE8453C, 0x34A853, 0x4285F4)):
        e = np.zeros(3)
        e[i] = size if visible else 0.0
        cmds += scenes.arrow_glyph(f"{path}/{_AXES[i]}", origin, e, width=0.008, color=color)
    return cmds


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the pitch λ = m·f/|f|²
    (m), the intensity |f|, the axis direction ω and its point r = f × m/|f|², and the wrench drawn as
    seed 001 Fig. 1b."""
    f = values.get("s", 1.0) * np.array([values["fx"], values["fy"], values["fz"]])
    m = np.array([values["mx"], values["my"], values["mz"]])
    o_b = np.array([values.get(f"o{a}", 0.0) for a in _AXES])
    w = Wrench(f, m)
    kind = w.kind
    numbers = [Number("kind", "kind of wrench", kind, digits=0)]
    pl_world = w.plucker()
    m_b = w.moment_about(o_b)
    pl_b = np.concatenate([m_b, f])
    if kind in ("general", "pure force"):
        s = w.screw()
        numbers += [
            Number("pitch", "pitch $\\lambda$", float(w.pitch), "m", 4),
            Number("intensity", "intensity $v = |f|$", float(w.intensity), "N", 3),
            Number("omega", "axis direction $\\omega$", np.asarray(s.omega), "", 3),
            Number("r", "axis point $r$ (world)", np.asarray(s.r), "m", 3),
            Number("r_b", "axis point $r - o_B$ (frame B)", np.asarray(s.r) - o_b, "m", 3),
            Number("m_axis", "moment along the axis $\\lambda f$", float(w.pitch) * f, "N·m", 3),
        ]
        message = (
            f"A wrench of intensity {np.linalg.norm(f):.3g} N on a screw of pitch "
            f"{w.pitch:.3g} m." if kind == "general" else
            "A pure force: pitch $\\lambda = 0$, no discs (seed 001, Fig. 3a)."
        )
    elif kind == "pure moment":
        numbers += [
            Number("pitch", "pitch $\\lambda$", "∞", "", 0),
            Number("pseudo", "pseudo-intensity $v^* = |m|$", float(np.linalg.norm(m)), "N·m", 3),
            Number("omega", "axis direction $\\omega = m/|m|$", m / np.linalg.norm(m), "", 3),
        ]
        message = (
            "A pure moment ($f = 0$): infinite pitch, only the discs (seed 001, Fig. 3b); "
            "its axis may be drawn anywhere."
        )
    else:
        message = "The zero wrench: nothing to draw."
    numbers += [
        Number("plucker_world", "Plücker $(m; f)$, world", pl_world, "", 2),
        Number("plucker_b", "Plücker $(m_B; f)$, frame B", pl_b, "", 2),
    ]
    from screwzmp.scenes import COLORS, css

    legend = [
        LegendItem(css(COLORS["wrench"]), "wrench: force arrow and moment discs"),
        LegendItem(css(COLORS["axis"]), "screw axis $(\\Delta)$"),
        LegendItem(css(_R_COLOR), "$r$: origin → nearest axis point"),
        LegendItem("#e8453c", "frame axes x (red), y (green), z (blue); small: frame B"),
        LegendItem(css(COLORS["scale"]),
                   "reference scale (seed 001, Fig. 2): metre bar, newton arrow, newton-metre discs"),
    ]
    if math.isfinite(params.get("scale_newton", 0.01)):
        n = float(params.get("scale_newton", 0.01))
        nm = float(params.get("scale_newton_metre", 0.1))
        message += f" Scale: 10 N ↔ {10 * n:.2g} m of arrow, 1 N·m ↔ {nm:.2g} m between the discs."
    from screwzmp import scenes

    camera = scenes.viewer_style(grid=False, background="light") + scenes.camera_frame(
        [[-0.3, -0.3, 0.0], [0.3, 0.3, 0.0], [0.0, 0.0, 0.35]], direction=(1.0, -1.4, 0.6), margin=1.0)
    return Output(scene=_scene(w, values, params, o_b), numbers=numbers, legend=legend,
                  message=message, camera=camera)


def _facing(direction) -> np.ndarray:
    """Screen-right for a camera looking from ``direction`` (world): the reference scale's axis."""
    d = -np.asarray(direction, dtype=float)
    right = np.cross(d, [0.0, 0.0, 1.0])
    return right / np.linalg.norm(right)
