"""Decomposition of a wrench onto two screws the learner picks (lesson 2; seed 001 §IV).

The wrench ``W``: intensity ``|f|`` (or, for a pure moment, ``|m|``), direction in the xz-plane
at angle ``θ`` from +z, axis through ``(x_W, 0, 0)``, pitch ``λ``. Each target screw ``S'_i``:
an axis through ``(x_i, 0, z_i)`` with direction ``(sin θ_i cos ψ_i, sin ψ_i, cos θ_i cos ψ_i)``
(``ψ_i`` tips it out of the xz-plane) and a pitch ``λ'_i`` (or ``∞``).

The learner picks a rule — DEC1, DEC2, DEC3, Theorem 1, 2 or 3 — or the general linear
solve. The widget asks :mod:`screwzmp.geometry.decomposition` (never its own algebra): if the
rule applies it draws the two components ``W'_1, W'_2`` and their intensities; if not it says
which condition fails, and also whether *some* decomposition on those screws exists anyway
(Theorems 1 and 2 are sufficient conditions only, seed 001).

params: ``rules`` (list of rule ids to offer; default all), ``rule`` (initial rule).
"""

from __future__ import annotations

import math

import numpy as np

from screwzmp.errors import DecompositionError, ScrewZmpError
from screwzmp.geometry import Screw, Wrench
from screwzmp.geometry import decomposition as dec

from . import LegendItem, Number, Output, checkbox, select, slider

TITLE = "Decomposing a wrench"

RULES = {
    "dec1": ("DEC1: a pure force into two pure forces", dec.dec1),
    "dec2": ("DEC2: a pure moment into two pure moments", dec.dec2),
    "dec3": ("DEC3: a pure force into a force and a moment", dec.dec3),
    "thm1": ("Theorem 1: force on the axis + parallel moment", dec.theorem1),
    "thm2": ("Theorem 2: two screws of the same pitch", dec.theorem2),
    "thm3": ("Theorem 3: a pure force + a pure moment", dec.theorem3),
    "general": ("general: solve W = v'_1 S'_1 + v'_2 S'_2", dec.decompose),
}

CONDITIONS = {
    "pure_force": "the wrench must be a pure force ($\\lambda = 0$)",
    "pure_moment": "the wrench must be a pure moment ($f = 0$)",
    "pitch": "the target screws must have the pitch the rule asks for",
    "concurrent": "the three axes must meet in one point",
    "coplanar_directions": "the wrench's direction must lie in the plane of $\\omega'_1$ and $\\omega'_2$",
    "parallel": "the axes must be parallel",
    "coplanar": "the parallel axes must lie in one plane",
    "axes": "coinciding target axes must be the wrench's own axis",
    "perpendicular": "the moment axis must be perpendicular to the plane of the two force axes",
    "force": "the wrench must have a force",
    "force_axis_coincides": "the force axis must coincide with the wrench's axis $(\\Delta)$",
    "moment_axis_parallel": "the moment axis must be parallel to $(\\Delta)$",
    "finite_pitch": "the wrench's pitch must be finite",
    "pitches": "both pitches must equal the wrench's: $\\lambda'_1 = \\lambda'_2 = \\lambda$",
    "condition_7": "condition (7): $\\omega \\wedge (r'_f - r) + \\lambda\\omega \\parallel \\omega'_m$",
    "numerical": "the input is numerically degenerate",
}

_C1, _C2 = 0x17BECF, 0xBCBD22  # the two target screws / components (cyan, olive)
#: angle sliders run over [-π/2, π/2] in steps of π/200, so that the special directions
#: (0, ±π/4, ±π/2) are exactly reachable: parallel and perpendicular mean exactly that.
A = math.pi / 200
HALF = math.pi / 2


def controls(params: dict) -> list:
    """The controls of the decomposition of a wrench onto two screws (seed 001 §IV): the rule (DEC1-3,
    Theorems 1-3), the wrench's intensity (N or N·m), direction θ (rad), axis point x_W (m), pitch λ (m)
    or pure moment, and the two target screws."""
    offered = params.get("rules") or list(RULES)
    rule0 = params.get("rule", offered[0])
    out = [select("rule", "rule", [(r, RULES[r][0]) for r in offered], rule0)]
    out += [
        slider("F", "$|f|$ (or $|m|$)", 0.0, 40.0, 30.0, step=1, unit="N", group="the wrench $W$"),
        slider("theta", "direction $\\theta$", -HALF, HALF, 0.0, step=A, unit="rad", group="the wrench $W$"),
        slider("xw", "axis at $x_W$", -0.4, 0.4, 0.0, step=0.01, unit="m", group="the wrench $W$"),
        slider("lam", "pitch $\\lambda$", -0.2, 0.2, 0.0, step=0.005, unit="m", group="the wrench $W$"),
        checkbox("pure_moment", "pure moment ($\\lambda = \\infty$)", False, group="the wrench $W$"),
    ]
    for i, (x, z, th, lam) in ((1, (-0.2, 0.0, 32 * A, 0.0)), (2, (0.2, 0.0, -32 * A, 0.0))):
        g = f"target screw $S'_{i}$"
        out += [
            slider(f"x{i}", f"point $x_{i}$", -0.4, 0.4, x, step=0.01, unit="m", group=g),
            slider(f"z{i}", f"point $z_{i}$", -0.4, 0.4, z, step=0.01, unit="m", group=g),
            slider(f"th{i}", f"tilt $\\theta_{i}$", -HALF, HALF, th, step=A, unit="rad", group=g),
            slider(f"psi{i}", f"out of plane $\\psi_{i}$", -HALF, HALF, 0.0, step=A, unit="rad", group=g),
            slider(f"lam{i}", f"pitch $\\lambda'_{i}$", -0.2, 0.2, lam, step=0.005, unit="m", group=g),
            checkbox(f"inf{i}", f"$\\lambda'_{i} = \\infty$ (pure moment)", False, group=g),
        ]
    return out


def presets(params: dict) -> list:
    """Named starting points: one per rule and case of seed 001 §IV, with the cases where a rule fails."""
    base = {"F": 30.0, "theta": 0.0, "xw": 0.0, "lam": 0.0, "pure_moment": False,
            "x1": -0.2, "z1": 0.0, "th1": 32 * A, "psi1": 0.0, "lam1": 0.0, "inf1": False,
            "x2": 0.2, "z2": 0.0, "th2": -32 * A, "psi2": 0.0, "lam2": 0.0, "inf2": False}
    # DEC1 concurrent: both target axes pass through (0, 0, 0.4), a point of the force's axis
    conc = dict(base, rule="dec1", x1=0.0, z1=0.4, th1=30 * A, x2=0.0, z2=0.4, th2=-30 * A)
    # a moment axis along +y: perpendicular to the xz-plane
    y_axis = {"th2": 0.0, "psi2": HALF, "inf2": True, "x2": 0.25, "z2": 0.2}
    items = [
        ("dec1_concurrent", "DEC1 works: axes meet on (Δ)", conc),
        ("dec1_parallel", "DEC1 works: three parallel axes in one plane",
         dict(base, rule="dec1", th1=0.0, th2=0.0, x1=-0.2, x2=0.1)),
        ("dec1_skew", "DEC1 fails: the axes do not meet", dict(conc, z2=0.1)),
        ("dec1_pitch", "DEC1 fails: the wrench is not a pure force", dict(conc, lam=0.05)),
        ("dec2", "DEC2 works: a moment into two moments",
         dict(base, rule="dec2", pure_moment=True, F=20.0, inf1=True, inf2=True)),
        ("dec2_fail", "DEC2 fails: directions out of plane",
         dict(base, rule="dec2", pure_moment=True, F=20.0, inf1=True, inf2=True, psi1=40 * A, psi2=40 * A)),
        ("dec3", "DEC3 works: shift a force, add a moment",
         dict(base, rule="dec3", x1=0.25, th1=0.0, **y_axis)),
        ("dec3_fail", "DEC3 fails: moment axis not perpendicular",
         dict(base, rule="dec3", x1=0.25, th1=0.0, **dict(y_axis, psi2=50 * A))),
        ("thm1", "Theorem 1: the wrench's own force and moment",
         dict(base, rule="thm1", lam=0.1, x1=0.0, th1=0.0, x2=0.25, th2=0.0, inf2=True)),
        ("thm1_fail", "Theorem 1 does not apply, yet a decomposition exists",
         dict(base, rule="thm1", x1=0.25, th1=0.0, **y_axis)),
        ("thm2", "Theorem 2 works: same pitch, axes meet",
         dict(conc, rule="thm2", lam=0.05, lam1=0.05, lam2=0.05)),
        ("thm2_fail", "Theorem 2 does not apply, yet a decomposition exists",
         dict(base, rule="thm2", lam=0.05, x1=0.0, th1=0.0, lam1=0.0, x2=0.25, th2=0.0, inf2=True)),
        ("thm3", "Theorem 3 works: force moved, moment by condition (7)",
         dict(base, rule="thm3", lam=0.0, x1=0.25, th1=0.0, **y_axis)),
        ("thm3_fail", "Theorem 3 fails: condition (7) violated",
         dict(base, rule="thm3", lam=0.05, x1=0.25, th1=0.0, **y_axis)),
    ]
    offered = set(params.get("rules") or RULES)
    return [(pid, label, v) for pid, label, v in items if v["rule"] in offered]


def _direction(theta: float, psi: float = 0.0) -> np.ndarray:
    return np.array([math.sin(theta) * math.cos(psi), math.sin(psi), math.cos(theta) * math.cos(psi)])


def build(values: dict) -> tuple[Wrench, Screw, Screw]:
    """The wrench and the two target screws of the control values (world frame)."""
    w_dir = _direction(values["theta"])
    r = np.array([values["xw"], 0.0, 0.0])
    if values["pure_moment"]:
        w = Wrench(np.zeros(3), values["F"] * w_dir)
    else:
        f = values["F"] * w_dir
        w = Wrench.from_moment_about(f, values["lam"] * f, r)  # pitch λ, axis through r
    screws = []
    for i in (1, 2):
        om = _direction(values[f"th{i}"], values[f"psi{i}"])
        p = np.array([values[f"x{i}"], 0.0, values[f"z{i}"]])
        pitch = math.inf if values[f"inf{i}"] else values[f"lam{i}"]
        screws.append(Screw(om, p, pitch))
    return w, screws[0], screws[1]


def _fmt_pitch(lam: float) -> str:
    return "∞" if math.isinf(lam) else f"{lam:.3g} m"


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the two components'
    intensities v'_1, v'_2 (pseudo-intensities when the rule says so), why the decomposition is or is not
    unique, and the 3D scene of the three screws."""
    from screwzmp import scenes
    from screwzmp.scenes import COLORS, css

    rule = values["rule"]
    w, s1, s2 = build(values)
    scale = scenes.Scale(newton=0.01, newton_metre=0.05, width=0.01)
    cmds = []
    cmds += scenes.wrench_glyph("W", w, scale, color=COLORS["wrench"]) if not w.is_zero else []
    cmds += scenes.screw_glyph("S1", s1, scale, near=s1.r, length=1.2, color=_C1)
    cmds += scenes.screw_glyph("S2", s2, scale, near=s2.r, length=1.2, color=_C2)
    from screwzmp.scenes.labels import label

    cmds += label("labels/W", "W", np.asarray(w.screw().r if not w.is_zero else np.zeros(3)) + [0.03, 0, -0.05])
    cmds += label("labels/S1", "S′1", s1.r + np.array([-0.05, 0, -0.05]))
    cmds += label("labels/S2", "S′2", s2.r + np.array([0.05, 0, -0.05]))
    cmds += scenes.reference_scale("reference", scale, origin=[-0.45, 0.0, -0.35], along=_facing((0.3, -1.0, 0.3)),
                                   up=[0, 0, 1], length=0.12)
    numbers = [
        Number("W_kind", "$W$ is a", w.kind, digits=0),
        Number("W_pitch", "pitch $\\lambda$ of $W$", _fmt_pitch(w.pitch) if not w.is_zero else "—", digits=0),
        Number("S1_pitch", "pitch $\\lambda'_1$", _fmt_pitch(s1.pitch), digits=0),
        Number("S2_pitch", "pitch $\\lambda'_2$", _fmt_pitch(s2.pitch), digits=0),
    ]
    legend = [
        LegendItem(css(COLORS["wrench"]), "the wrench $W$ (arrow: force, discs: moment)"),
        LegendItem(css(_C1), "target screw $S'_1$ and component $W'_1$ (ticks: pitch)"),
        LegendItem(css(_C2), "target screw $S'_2$ and component $W'_2$"),
        LegendItem(css(COLORS["scale"]), "reference scale (seed 001, Fig. 2)"),
    ]
    label, fn = RULES[rule]
    error = ""
    message = ""
    result = None
    try:
        result = fn(w, s1, s2)
    except DecompositionError as exc:
        cond = CONDITIONS.get(exc.condition, exc.condition)
        error = f"{label.split(':')[0]} does not apply: {exc.message}. Condition: {cond}."
        if rule != "general":
            try:
                other = dec.decompose(w, s1, s2)
                v1, v2 = other.intensities
                if rule in ("thm1", "thm2"):
                    error += (f" Still, a decomposition on these two screws exists (general solve: "
                              f"$v'_1 = {v1:.3g}$, $v'_2 = {v2:.3g}$): the theorem's conditions are "
                              "sufficient, not necessary.")
                else:
                    error += (f" On these screws as they are, the general solve finds $v'_1 = {v1:.3g}$, "
                              f"$v'_2 = {v2:.3g}$: a decomposition exists, but not the one this rule "
                              "describes.")
            except ScrewZmpError:
                error += " No decomposition on these two screws exists at all."
    comp_scale = scale
    if result is not None:
        c1, c2 = result.components
        cmds += scenes.wrench_glyph("W1", c1, comp_scale, near=s1.r, color=_C1, show_axis=False) \
            if not c1.is_zero else []
        cmds += scenes.wrench_glyph("W2", c2, comp_scale, near=s2.r, color=_C2, show_axis=False) \
            if not c2.is_zero else []
        residual = float(np.linalg.norm((result.total() - w).plucker()))
        u1 = "N·m" if result.pseudo[0] else "N"
        u2 = "N·m" if result.pseudo[1] else "N"
        numbers += [
            Number("v1", "intensity $v'_1$" + (" (pseudo)" if result.pseudo[0] else ""), result.intensities[0], u1, 3),
            Number("v2", "intensity $v'_2$" + (" (pseudo)" if result.pseudo[1] else ""), result.intensities[1], u2, 3),
            Number("W1", "$W'_1$ Plücker $(m; f)$", c1.plucker(), "", 2),
            Number("W2", "$W'_2$ Plücker $(m; f)$", c2.plucker(), "", 2),
            Number("residual", "$|W'_1 + W'_2 - W|$", residual, "", 2),
            Number("unique", "unique?", "yes" if result.unique else "no", digits=0),
        ]
        message = f"{result.rule} applies ({result.case}): {result.why}."
    pts = [np.array([0, 0, 0.45]), np.array([0, 0, -0.3]), np.array([0.35, 0, 0]), np.array([-0.35, 0, 0])]
    camera = scenes.viewer_style(grid=False, axes=True, background="light") + scenes.camera_frame(
        pts, direction=(0.3, -1.0, 0.3), margin=0.95)
    return Output(scene=cmds, numbers=numbers, legend=legend, message=message, error=error,
                  camera=camera)


def _facing(direction) -> np.ndarray:
    """Screen-right for a camera looking from ``direction`` (world): the reference scale's axis."""
    d = -np.asarray(direction, dtype=float)
    right = np.cross(d, [0.0, 0.0, 1.0])
    return right / np.linalg.norm(right)
