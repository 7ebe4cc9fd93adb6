"""Twisting the foot: the moment about the normal (seed 000's M_V, eqs. 27.13, 27.15; seed 001's
m̄_n) against what friction under the sole can give (lesson 7; :mod:`screwzmp.zmp.friction`).

The learner places the ZMP on the models' sole (0.24 × 0.10 m, the ankle at the origin, 0.06 m in
front of the heel), sets the ground force (normal ``f_z``, tangential ``f_x``, ``f_y``), the moment
``m̄_n`` about the normal through the ZMP and the friction coefficient μ. The library finds one
field of elementary contact forces (pressure and friction at the points of a grid over the sole,
each inside its cone) that supplies that wrench, or refuses with the range of moments μ allows.

3D view: the sole, the ZMP, the ground wrench as seed 001's step 4 shows it — the force f̄ at the
ZMP (blue) and the moment m̄_n along the normal (purple discs) — and the elementary forces of the
field (red: each point's contact force, pressure plus friction). Plots: the field from above
(pressure as dots, friction as arrows); the torsion range against μ with the demand; with
``params.gait`` (a ZMP law, e.g. "I"), the synthesised half-step's least μ over time, with and
without its moment about the normal.

params: ``gait`` (default none; "I".."V": the semi-inverse half-step of that law, computed once
per server and cached).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from screwzmp.errors import ScrewZmpError

from . import LegendItem, Number, Output, Plot, slider

TITLE = "Twisting the foot: friction about the normal"

_SOLE_CENTRE = (0.06, 0.0)


def controls(params: dict) -> list:
    """The controls of the moment about the normal against what friction under the sole can give (seed 000
    M_V, eqs. 27.13, 27.15; seed 001 m̄_n): the ZMP on the sole (m), the ground force f_z, f_x, f_y (N),
    the moment m̄_n about the normal (N·m) and the friction coefficient μ."""
    return [
        slider("zx", "ZMP $x$ (ankle at 0)", -0.06, 0.18, 0.0, step=0.005, unit="m", group="the ZMP on the sole"),
        slider("zy", "ZMP $y$", -0.05, 0.05, 0.0, step=0.005, unit="m", group="the ZMP on the sole"),
        slider("fz", "normal force $f_z$", 50.0, 1400.0, 700.0, step=10.0, unit="N",
               group="the ground wrench at the ZMP"),
        slider("fx", "friction force $f_x$", -500.0, 500.0, 0.0, step=10.0, unit="N",
               group="the ground wrench at the ZMP"),
        slider("fy", "friction force $f_y$", -500.0, 500.0, 0.0, step=10.0, unit="N",
               group="the ground wrench at the ZMP"),
        slider("mn", "moment about the normal $\\bar m_n$ ($M_V$)", -100.0, 100.0, 30.0, step=1.0, unit="N·m",
               group="the ground wrench at the ZMP"),
        slider("mu", "friction coefficient $\\mu$", 0.1, 1.5, 0.6, step=0.05, group="friction"),
    ]


def presets(params: dict) -> list:
    """Named starting points: standing still, the ZMP at the corners, on the heel, a gait instant."""
    return [
        ("still", "standing, no twist", {"zx": 0.06, "zy": 0.0, "fz": 700.0, "fx": 0.0, "fy": 0.0, "mn": 0.0,
                                         "mu": 0.6}),
        ("corners", "the largest twist: the load on the corners", {"zx": 0.06, "zy": 0.0, "fz": 700.0, "fx": 0.0,
                                                                   "fy": 0.0, "mn": 54.0, "mu": 0.6}),
        ("heel", "the ZMP at the heel: less lever", {"zx": -0.05, "zy": 0.0, "fz": 700.0, "fx": 0.0, "fy": 0.0,
                                                     "mn": 30.0, "mu": 0.6}),
        ("gait", "the half-step of law I at t = 0.66 s (rounded), μ = 0.4: it spins",
         {"zx": 0.0, "zy": 0.0, "fz": 930.0, "fx": 240.0, "fy": 90.0, "mn": -42.0, "mu": 0.4}),
    ]


def _sole():
    from screwzmp.synthesis.double_support import Foot

    return Foot(_SOLE_CENTRE)


@lru_cache(maxsize=5)
def gait_friction(law: str) -> dict:
    """The semi-inverse half-step of ``law`` (defaults of :func:`screwzmp.synthesis.synthesize`):
    ``t``, the force-cone demand ``|f_t|/f_n``, the moment about the normal ``m_n`` and the least
    μ with it (:func:`screwzmp.zmp.friction.least_friction`), per sample."""
    from screwzmp.synthesis import synthesize
    from screwzmp.zmp.friction import least_friction, normal_moment_about

    r = synthesize(None, law)
    mn = normal_moment_about(r.zmp, r.ground_force, r.ground_moment)
    sole = _sole()
    mu = np.array([least_friction(sole, r.zmp[k, :2], r.ground_force[k], mn[k]) for k in range(len(r.t))])
    return {"t": r.t, "force_only": r.friction_demand, "m_n": mn, "least_mu": mu,
            "f_n": r.vertical_reaction}


def _scene(sole, z, f, mn, field=None):
    from screwzmp import scenes

    cmds = scenes.ground_plane("ground", None, size=0.6, center=(0.06, 0.0, 0.0), grid=0.05, opacity=0.3)
    cmds += scenes.support_polygon("sole", sole.corners())
    zp = np.array([z[0], z[1], 0.0])
    cmds += scenes.zmp_marker("zmp", zp, radius=0.01)
    big = scenes.Scale(newton=0.0004, newton_metre=0.004, width=0.008)
    cmds += scenes.pure_force_glyph("f_bar", f, zp, big, color=scenes.COLORS["zmp"])
    if abs(mn) > 1e-9:
        cmds += scenes.pure_moment_glyph("m_n", [0.0, 0.0, mn], zp + [0, 0, 0.02 + 0.5 * big.newton_metre * abs(mn)],
                                         big)
    if field is not None:
        small = scenes.Scale(newton=0.0004, newton_metre=0.004, width=0.004)
        k = 0
        for r, p, t in zip(field.points, field.pressure, field.friction):
            if p > 1e-6 * f[2]:
                cmds += scenes.pure_force_glyph(f"field/{k}", [t[0], t[1], p], [r[0], r[1], 0.0], small)
                k += 1
    return cmds


def _top(sole, z, field, mn) -> Plot:
    c = np.vstack([sole.corners(), sole.corners()[:1]])
    data = [{"x": c[:, 1], "y": c[:, 0], "type": "scatter", "mode": "lines", "name": "sole",
             "line": {"color": "#2ca02c", "width": 2}}]
    if field is not None:
        on = field.pressure > 1e-6 * max(field.pressure.sum(), 1.0)
        P = field.points[on]
        sc = 0.05 / max(np.max(np.linalg.norm(field.friction[on], axis=1)) if on.any() else 1.0, 1.0)
        xs, ys = [], []
        for r, t in zip(P, field.friction[on]):
            xs += [r[1], r[1] + sc * t[1], None]
            ys += [r[0], r[0] + sc * t[0], None]
        data.append({"x": P[:, 1], "y": P[:, 0], "type": "scatter", "mode": "markers",
                     "name": "pressure (dot area ∝ load)",
                     "marker": {"color": "#d62728",
                                "size": 6 + 30 * np.sqrt(field.pressure[on] / field.pressure.sum())}})
        data.append({"x": xs, "y": ys, "type": "scatter", "mode": "lines", "name": "friction forces (scaled)",
                     "line": {"color": "#9467bd", "width": 3}})
    data.append({"x": [z[1]], "y": [z[0]], "type": "scatter", "mode": "markers", "name": "ZMP",
                 "marker": {"color": "#1f77b4", "size": 12, "symbol": "x"}})
    return Plot("field", data, {"title": {"text": "The contact field from above (x forward up the page)"},
                                "xaxis": {"title": {"text": "y [m]"}, "range": [0.12, -0.12]},
                                "yaxis": {"title": {"text": "x [m]"}, "range": [-0.1, 0.22], "scaleanchor": "x"},
                                "legend": {"orientation": "h", "y": -0.2}, "height": 420})


def _range_plot(sole, z, f, mn, mu_now) -> Plot:
    from screwzmp.zmp.friction import torsion_limits

    lo_mu = float(np.hypot(f[0], f[1]) / f[2])
    start = max(lo_mu / np.cos(np.pi / 24) * 1.001, 0.02)   # the inscribed cones need a little more
    mus = np.linspace(start, max(1.5, 1.5 * start), 7)
    lims = [torsion_limits(sole, z, f, m) for m in mus]
    hi = np.array([t.high for t in lims])
    lo = np.array([t.low for t in lims])
    return Plot("range", [
        {"x": mus, "y": hi, "type": "scatter", "mode": "lines", "name": "largest twist the sole can give",
         "line": {"color": "#2ca02c", "width": 3}},
        {"x": mus, "y": lo, "type": "scatter", "mode": "lines", "name": "largest twist the other way",
         "line": {"color": "#2ca02c", "width": 3, "dash": "dash"}, "fill": "tonexty",
         "fillcolor": "rgba(44,160,44,0.12)"},
        {"x": [mus[0], mus[-1]], "y": [mn, mn], "type": "scatter", "mode": "lines", "name": "the demand m̄_n",
         "line": {"color": "#9467bd", "width": 2}},
        {"x": [mu_now, mu_now], "y": [float(lo.min()), float(hi.max())], "type": "scatter", "mode": "lines",
         "name": "μ now", "line": {"color": "#888", "dash": "dot"}},
    ], {"title": {"text": "What friction allows about the normal, against μ (this force, this ZMP)"},
        "xaxis": {"title": {"text": "μ"}}, "yaxis": {"title": {"text": "moment about the normal [N·m]"}},
        "legend": {"orientation": "h", "y": -0.25}, "height": 340})


def _gait_plot(law: str, mu_now: float) -> Plot:
    g = gait_friction(law)
    return Plot("gait", [
        {"x": g["t"], "y": g["force_only"], "type": "scatter", "mode": "lines", "name": "force cone only, |f_t|/f_n",
         "line": {"color": "#1f77b4", "width": 2}},
        {"x": g["t"], "y": g["least_mu"], "type": "scatter", "mode": "lines", "name": "with the twist m̄_n (least μ)",
         "line": {"color": "#9467bd", "width": 3}},
        {"x": [g["t"][0], g["t"][-1]], "y": [mu_now, mu_now], "type": "scatter", "mode": "lines", "name": "μ now",
         "line": {"color": "#888", "dash": "dot"}},
    ], {"title": {"text": f"The synthesised half-step (law {law}): the friction it needs"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "friction coefficient needed"}},
        "legend": {"orientation": "h", "y": -0.25}, "height": 320})


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: from
    :mod:`screwzmp.zmp.friction`, the least μ the sole needs for this ground force and m̄_n at that ZMP,
    the range of m̄_n friction can hold there (against the force-only bound), the field of that range over
    the sole and a gait's demand."""
    from screwzmp import scenes
    from screwzmp.scenes import COLORS, css
    from screwzmp.zmp.friction import contact_field, least_friction, torsion_limits

    sole = _sole()
    z = np.array([values["zx"], values["zy"]])
    f = np.array([values["fx"], values["fy"], values["fz"]])
    mn, mu = values["mn"], values["mu"]
    camera = scenes.viewer_style(grid=False, background="light") + scenes.camera_frame(
        np.array([[-0.1, -0.15, 0.0], [0.25, 0.15, 0.35]]), direction=(-0.6, -1.0, 0.8), margin=1.0)
    legend = [LegendItem(css(COLORS["support"]), "the sole"),
              LegendItem(css(COLORS["zmp"]), "ZMP and the force $\\bar f$ there"),
              LegendItem(css(COLORS["moment"]), "the moment $\\bar m_n$ about the normal (discs)"),
              LegendItem(css(COLORS["force"]), "elementary contact forces of one field that does it")]
    plots_extra = [_gait_plot(str(params["gait"]), mu)] if params.get("gait") else []
    try:
        need = least_friction(sole, z, f, mn)
    except ScrewZmpError as exc:          # the ZMP off the sole, a ground that pulls
        return Output.no_answer(exc, _scene(sole, z, f, mn))
    try:
        field = contact_field(sole, z, f, mn, mu)
    except ScrewZmpError as exc:          # μ too small: say so, and keep the plots that show why
        numbers = [Number("least_mu", "least μ for this force **and** twist", need, "", 3)]
        try:
            lim = torsion_limits(sole, z, f, mu)
            numbers.insert(0, Number("range", "twist the sole can give, $[\\bar m_{n,\\min}, \\bar m_{n,\\max}]$",
                                     [lim.low, lim.high], "N·m", 1))
        except ScrewZmpError:             # the force alone leaves the cone
            pass
        return Output(scene=_scene(sole, z, f, mn), numbers=numbers,
                      plots=[_range_plot(sole, z, f, mn, mu)] + plots_extra, legend=legend,
                      error=exc.message, camera=camera)
    lim = torsion_limits(sole, z, f, mu)
    numbers = [
        Number("range", "twist the sole can give, $[\\bar m_{n,\\min}, \\bar m_{n,\\max}]$", [lim.low, lim.high],
               "N·m", 1),
        Number("force_only", "force cone alone needs $|f_t|/f_n$", float(np.hypot(f[0], f[1]) / f[2]), "", 3),
        Number("least_mu", "least μ for this force **and** twist", need, "", 3),
        Number("points", "points carrying the load", int(np.sum(field.pressure > 1e-6 * f[2])), "", 0),
    ]
    msg = (f"The sole holds: μ = {mu:.2f} allows {lim.low:.1f} to {lim.high:.1f} N·m about the normal here, "
           f"the demand is {mn:.1f} N·m (it needs μ ≥ {need:.3f}).")
    return Output(scene=_scene(sole, z, f, mn, field), numbers=numbers,
                  plots=[_top(sole, z, field, mn), _range_plot(sole, z, f, mn, mu)] + plots_extra,
                  legend=legend, message=msg, camera=camera)
