"""Double support: the ground reaction shared between two feet, and the friction cones (lesson 7;
seed 000, section 27.2.2, eqs. 27.20-27.26).

The learner places the feet (a step ``S`` ahead and ``w`` apart), moves the ZMP between them
(along the line of the sole centres, and across it), sets the total reaction (vertical ``R_z``,
friction ``T``) and the friction coefficient μ. :func:`screwzmp.synthesis.double_support.distribute`
answers the vertical forces ``R_a``, ``R_b`` and friction forces ``T_a``, ``T_b`` with zero
moment under each foot — or refuses, with the reason, a ZMP outside the enveloping polygon or a
friction demand outside the cone.

3D view: the two soles (green), the enveloping polygon (light green), the ZMP (blue; pink when
outside), the foot forces drawn at each foot's pressure centre (red), and each foot's friction
cone of half-angle atan μ (translucent; its force must stay inside). Plots: a top view; the
shares R_a, R_b as the ZMP moves along the feet, with the limits where it leaves the polygon.

params: none. Cheap: every move recomputes.
"""

from __future__ import annotations

import numpy as np

from screwzmp.errors import ScrewZmpError

from . import LegendItem, Number, Output, Plot, checkbox, slider

TITLE = "Double support: sharing the reaction between the feet"

_CONE_H = 0.35  # m, height of the drawn friction cones


def controls(params: dict) -> list:
    """The controls of the ground reaction shared between two feet (seed 000, eqs. 27.20-27.26): the ZMP
    along and across the line of the sole centres (m), the total reaction R_z and the friction T (N), μ,
    the step S and the width w (m), and whether the friction cones are drawn."""
    return [
        slider("s", "ZMP along the feet: from foot a (0) to foot b (1)", -0.3, 1.3, 0.4, step=0.02,
               group="the ZMP"),
        slider("d", "ZMP across (to the left)", -0.2, 0.2, 0.0, step=0.01, unit="m", group="the ZMP"),
        slider("Rz", "vertical reaction $R_z$", -100.0, 1400.0, 692.0, step=4.0, unit="N", group="the reaction"),
        slider("Tx", "friction $T_x$", -600.0, 600.0, 120.0, step=10.0, unit="N", group="the reaction"),
        slider("Ty", "friction $T_y$", -600.0, 600.0, 0.0, step=10.0, unit="N", group="the reaction"),
        slider("mu", "friction coefficient $\\mu$", 0.1, 1.2, 0.6, step=0.05, group="the reaction"),
        slider("step", "foot b ahead of foot a by", 0.0, 0.8, 0.6, step=0.05, unit="m", group="the feet"),
        slider("width", "foot b to the left of foot a by", 0.1, 0.4, 0.27, step=0.01, unit="m", group="the feet"),
        checkbox("cones", "draw the friction cones", True, group="view"),
    ]


def presets(params: dict) -> list:
    """Named starting points: the ZMP in the middle, near foot a, off the line, outside the feet, sliding, on
    ice."""
    return [
        ("middle", "the ZMP midway: half each", {"s": 0.5, "d": 0.0, "Tx": 100.0}),
        ("near_a", "the ZMP near foot a", {"s": 0.1, "d": 0.0}),
        ("off", "the ZMP off the line AB: the pressure centres move", {"s": 0.5, "d": 0.08}),
        ("outside", "the ZMP outside the polygon: refused", {"s": 1.25, "d": 0.0}),
        ("slide", "too much friction demand: the feet slide", {"s": 0.5, "Tx": 500.0, "mu": 0.6}),
        ("ice", "on ice, μ = 0.1: even 100 N of friction slides", {"s": 0.5, "Tx": 100.0, "mu": 0.1}),
    ]


def _feet(values):
    from screwzmp.synthesis.double_support import Foot

    return Foot((0.06, 0.0)), Foot((0.06 + values["step"], values["width"]))


def _zmp(values, fa, fb):
    A, B = fa.center, fb.center
    u = B - A
    n = np.array([-u[1], u[0]]) / np.linalg.norm(u)
    return A + values["s"] * u + values["d"] * n


def _cone(path: str, apex, mu: float, visible: bool) -> list:
    from screwzmp import scenes

    return scenes.friction_cone(path, apex, mu, height=_CONE_H) if visible else []


def _top(fa, fb, poly, p, r) -> Plot:
    data = []
    for name, f in (("foot a", fa), ("foot b", fb)):
        c = np.vstack([f.corners(), f.corners()[:1]])
        data.append({"x": c[:, 1], "y": c[:, 0], "type": "scatter", "mode": "lines", "name": name,
                     "line": {"color": "#2ca02c", "width": 2}})
    v = np.vstack([poly, poly[:1]])
    data.append({"x": v[:, 1], "y": v[:, 0], "type": "scatter", "mode": "lines", "name": "enveloping polygon",
                 "fill": "toself", "fillcolor": "rgba(44,160,44,0.12)", "line": {"color": "#98df8a"}})
    data.append({"x": [fa.center[1], fb.center[1]], "y": [fa.center[0], fb.center[0]], "type": "scatter",
                 "mode": "lines+markers", "name": "centres A, B", "line": {"color": "#888", "dash": "dot"}})
    if r is not None:
        data.append({"x": [r.p_a[1], r.p_b[1]], "y": [r.p_a[0], r.p_b[0]], "type": "scatter",
                     "mode": "markers+lines", "name": "pressure centres p_a, p_b",
                     "marker": {"color": "#d62728", "size": 9}, "line": {"color": "#d62728", "width": 1}})
    data.append({"x": [p[1]], "y": [p[0]], "type": "scatter", "mode": "markers", "name": "ZMP",
                 "marker": {"color": "#1f77b4" if r is not None else "#e377c2", "size": 12}})
    lo = np.minimum(poly.min(axis=0), p) - 0.08
    hi = np.maximum(poly.max(axis=0), p) + 0.08
    return Plot("top", data, {
        "title": {"text": "Top view (x forward points up the page, y points left)"},
        "xaxis": {"title": {"text": "y [m]"}, "range": [float(hi[1]), float(lo[1])]},
        "yaxis": {"title": {"text": "x [m]"}, "range": [float(lo[0]), float(hi[0])], "scaleanchor": "x"},
        "legend": {"orientation": "h", "y": -0.2}, "height": 420})


def _sweep(values, fa, fb, f) -> Plot:
    from screwzmp.synthesis.double_support import distribute_many

    s = np.linspace(-0.3, 1.3, 81)
    P = np.array([_zmp({**values, "s": si}, fa, fb) for si in s])
    out = distribute_many(P, np.repeat(f[None], len(s), axis=0), fa, fb, values["mu"])
    return Plot("shares", [
        {"x": s, "y": out["R_a"], "type": "scatter", "mode": "lines", "name": "R_a (foot a)",
         "line": {"color": "#1f77b4", "width": 3}},
        {"x": s, "y": out["R_b"], "type": "scatter", "mode": "lines", "name": "R_b (foot b)",
         "line": {"color": "#ff7f0e", "width": 3}},
        {"x": [values["s"], values["s"]], "y": [0, max(float(f[2]), 1.0)], "type": "scatter", "mode": "lines",
         "name": "now", "line": {"color": "#888", "dash": "dot"}},
    ], {"title": {"text": "Vertical forces as the ZMP moves from foot a to foot b (gaps: refused)"},
        "xaxis": {"title": {"text": "ZMP position along the feet, s (0: centre A, 1: centre B)"}},
        "yaxis": {"title": {"text": "vertical force [N]"}}, "legend": {"orientation": "h", "y": -0.25}, "height": 340})


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: each foot's reaction and
    CoP from :func:`screwzmp.synthesis.double_support`, the friction demand against μ, and the scene with
    the feet and their cones."""
    from screwzmp import scenes
    from screwzmp.scenes import COLORS, css
    from screwzmp.synthesis.double_support import distribute, enveloping_polygon

    fa, fb = _feet(values)
    p = _zmp(values, fa, fb)
    f = np.array([values["Tx"], values["Ty"], values["Rz"]])
    poly = enveloping_polygon(fa, fb)
    cmds = scenes.ground_plane("ground", None, size=1.6, center=(0.4, 0.15, 0.0), grid=0.1, opacity=0.3)
    cmds += scenes.support_polygon("hull", poly, color=0x98DF8A, opacity=0.35)
    cmds += scenes.support_polygon("sole_a", fa.corners())
    cmds += scenes.support_polygon("sole_b", fb.corners())
    pz = np.array([p[0], p[1], 0.0])
    camera = scenes.viewer_style(grid=False, background="light") + scenes.camera_frame(
        np.vstack([np.c_[poly, np.zeros(len(poly))], np.c_[poly, np.full(len(poly), _CONE_H)]]),
        direction=(-0.45, -1.0, 0.42), margin=1.05)
    legend = [
        LegendItem(css(COLORS["support"]), "the two soles"),
        LegendItem("#98df8a", "the enveloping polygon (convex hull of both soles)"),
        LegendItem(css(COLORS["zmp"]), "ZMP"),
        LegendItem(css(COLORS["izmp"]), "ZMP outside the polygon (refused)"),
        LegendItem(css(COLORS["force"]), "the force on each foot, at its pressure centre"),
        LegendItem("#2ca02c", "friction cones, half-angle atan μ"),
    ]
    scale = scenes.Scale(newton=0.0006, newton_metre=0.004, width=0.014)
    cone_on = values["cones"]
    try:
        r = distribute(p, f, fa, fb, values["mu"])
    except ScrewZmpError as exc:
        cmds += scenes.izmp_marker("izmp", pz, radius=0.02, visible=True)
        cmds += _cone("cone_a", [*fa.center, 0.0], values["mu"], cone_on)
        cmds += _cone("cone_b", [*fb.center, 0.0], values["mu"], cone_on)
        return Output.no_answer(exc, cmds)
    cmds += scenes.zmp_marker("zmp", pz, radius=0.02, visible=True)
    Fa, Fb = r.forces()
    for name, F, pc in (("fa", Fa, r.p_a), ("fb", Fb, r.p_b)):
        cmds += scenes.pure_force_glyph(name, F, [pc[0], pc[1], 0.0], scale)
    cmds += _cone("cone_a", [*r.p_a, 0.0], values["mu"], cone_on)
    cmds += _cone("cone_b", [*r.p_b, 0.0], values["mu"], cone_on)
    la, lb = np.linalg.norm(r.l_a), np.linalg.norm(r.l_b)
    numbers = [
        Number("zmp", "ZMP (world)", pz, "m", 3),
        Number("Ra", "$R_a$ (foot a, vertical)", r.R_a, "N", 1),
        Number("Rb", "$R_b$ (foot b, vertical)", r.R_b, "N", 1),
        Number("Ta", "$T_a$ (foot a, friction)", r.T_a, "N", 1),
        Number("Tb", "$T_b$ (foot b, friction)", r.T_b, "N", 1),
        Number("la", "$\\ell_a$, $\\ell_b$ (ZMP to the pressure centres)", [la, lb], "m", 3),
        Number("ratio", "$R_a/R_b$ and $\\ell_b/\\ell_a$ (27.22)",
               [r.R_a / r.R_b if r.R_b > 0 else np.inf, lb / la if la > 0 else np.inf], "", 3),
        Number("mu_need", "friction demand $|T|/R_z$ (each foot) vs $\\mu$", [r.friction_ratio, r.mu], "", 3),
    ]
    # each foot's contact wrench, written about the ZMP in Plücker coordinates (m; f): a pure
    # force at its pressure centre (27.20), so m_i = ℓ_i × F_i; their sum is the total reaction
    # about the ZMP, whose moment has no horizontal part (the ZMP) and here no vertical one (27.26)
    wa = np.r_[np.cross([*r.l_a, 0.0], Fa), Fa]
    wb = np.r_[np.cross([*r.l_b, 0.0], Fb), Fb]
    numbers += [
        Number("wrench_a", "foot a's wrench about the ZMP $(m; f)$", wa, "N·m; N", 1),
        Number("wrench_b", "foot b's wrench about the ZMP $(m; f)$", wb, "N·m; N", 1),
        Number("wrench_sum", "their sum: the total reaction about the ZMP", wa + wb, "N·m; N", 1),
    ]
    where = ("on the line of the sole centres: each foot's force acts at its centre, as the seed "
             "assumes" if r.at_centres else
             "off the line of the sole centres: each foot's pressure centre moves so that the ZMP "
             "lies between them")
    msg = (f"Foot a carries {100 * r.share_a:.0f} % of the load and of the friction, foot b "
           f"{100 * (1 - r.share_a):.0f} %. The ZMP is {where}.")
    return Output(scene=cmds, numbers=numbers, plots=[_top(fa, fb, poly, p, r), _sweep(values, fa, fb, f)],
                  legend=legend, message=msg, camera=camera)
