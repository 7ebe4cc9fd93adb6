"""The time-optimal return of one joint deviation (lesson 8; seed 000, eqs. 27.32-27.33).

The learner sets the initial deviation (Δq, Δq̇) = (α, β) of the trunk joint q15 and the
acceleration bound Ω. The library (:func:`screwzmp.control.time_optimal_trajectory`) gives the
bang-bang trajectory back to (0, 0): first u = -σΩ until the state meets the switching curve
Δq = -Δq̇|Δq̇|/(2Ω), then u = +σΩ along it. Plots: the phase plane (the switching curve, the
regions where u = +Ω and u = -Ω, the trajectory, the present state) and Δq, Δq̇, u over time.
The 3D view: the 20-link biped standing, its trunk leaning by the present Δq15 (positive: back),
a ghost of the upright trunk for comparison. A time slider scrubs along the trajectory.

The law (a control): the exact continuous-time bang-bang trajectory alone, or, overlaid, the
same law *sampled* every Δt = 1 ms as a controller runs it
(:func:`screwzmp.control.time_optimal.sampled_trajectory`): the literal bang-bang of eq. 27.33,
which chatters between ±Ω at every sample once it is near the origin, or the proximate law
(the same switching parabola tracked without chattering) that the biped simulation uses.

params: none.
"""

from __future__ import annotations

import numpy as np

from screwzmp.control import switching_curve, time_optimal_trajectory
from screwzmp.control.time_optimal import sampled_trajectory

from . import LegendItem, Number, Output, Plot, select, slider

TITLE = "The time-optimal law: bang-bang back to the nominal"

_PLUS = "#2ca02c"
_MINUS = "#d62728"
_SAMPLED = "#9467bd"
_DT = 1e-3  # s, the biped simulation's sampling period


def controls(params: dict) -> list:
    """The controls of the time-optimal return of one joint deviation (seed 000, eqs. 27.32-27.33): the
    initial deviation α = Δq (rad), β = Δq̇ (rad/s), the bound Ω (rad/s²), the realisation (exact
    bang-bang, bang-bang sampled every 1 ms, or the proximate law) and the shown time as a fraction of the
    minimal time T*."""
    return [
        slider("alpha", "initial deviation $\\alpha = \\Delta q(0)$", -0.4, 0.4, 0.2, step=0.01,
               unit="rad", group="initial state"),
        slider("beta", "initial rate $\\beta = \\Delta\\dot q(0)$", -1.5, 1.5, 0.0, step=0.05,
               unit="rad/s", group="initial state"),
        slider("omega", "acceleration bound $\\Omega$", 0.5, 10.0, 5.0, step=0.5, unit="rad/s²",
               group="limit"),
        select("law", "realisation", [
            ("exact", "exact bang-bang (continuous time)"),
            ("bang-bang", "+ bang-bang sampled every 1 ms (eq. 27.33 literally)"),
            ("proximate", "+ proximate law sampled every 1 ms (the simulation's)"),
        ], "exact", group="limit"),
        slider("time", "time $t$", 0.0, 1.0, 0.0, step=0.01, unit="× T*", group="scrub",
               help="as a fraction of the minimal time T*", play=3.0),
    ]


def presets(params: dict) -> list:
    """Named starting points: the seed's example, a moving start, an overshoot, a start on the switching
    curve."""
    return [
        ("seed", "the seed's trunk disturbance: 0.2 rad, Ω = 5", {"alpha": 0.2, "beta": 0.0, "omega": 5.0}),
        ("moving", "already moving back towards 0", {"alpha": 0.2, "beta": -0.6, "omega": 5.0}),
        ("overshoot", "moving away: brake first", {"alpha": 0.1, "beta": 1.0, "omega": 3.0}),
        ("on_curve", "on the switching curve: no switch", {"alpha": 0.1, "beta": -1.0, "omega": 5.0}),
    ]


def _phase_plot(tr, omega: float, now: tuple[float, float], sampled=None) -> Plot:
    vmax = max(1.6, float(np.max(np.abs(tr.dq_dot))) * 1.2)
    v = np.linspace(-vmax, vmax, 161)
    s = switching_curve(v, omega)
    qmax = max(0.45, float(np.max(np.abs(tr.dq))) * 1.2)
    data = [
        # the two regions, as filled bands left and right of the curve (x = Δq, y = Δq̇)
        {"x": np.r_[s, -qmax, -qmax], "y": np.r_[v, vmax, -vmax], "type": "scatter", "mode": "none",
         "fill": "toself", "fillcolor": "rgba(44,160,44,0.10)", "name": "u = +Ω (below the curve)",
         "hoverinfo": "skip"},
        {"x": np.r_[s, qmax, qmax], "y": np.r_[v, vmax, -vmax], "type": "scatter", "mode": "none",
         "fill": "toself", "fillcolor": "rgba(214,39,40,0.10)", "name": "u = −Ω (above the curve)",
         "hoverinfo": "skip"},
        {"x": s, "y": v, "type": "scatter", "mode": "lines", "name": "switching curve",
         "line": {"color": "#444", "width": 2, "dash": "dash"}},
        {"x": tr.dq, "y": tr.dq_dot, "type": "scatter", "mode": "lines", "name": "trajectory",
         "line": {"color": "#1f77b4", "width": 3}},
        {"x": [now[0]], "y": [now[1]], "type": "scatter", "mode": "markers", "name": "state at t",
         "marker": {"color": "#1f77b4", "size": 12}},
    ]
    if sampled is not None:
        data.append({"x": sampled[1], "y": sampled[2], "type": "scatter", "mode": "lines",
                     "name": f"sampled {sampled[4]} law (Δt = 1 ms)",
                     "line": {"color": _SAMPLED, "width": 2, "dash": "dot"}})
    data += [
        {"x": [0.0], "y": [0.0], "type": "scatter", "mode": "markers", "name": "nominal (0, 0)",
         "marker": {"color": "#000", "size": 9, "symbol": "x"}},
    ]
    return Plot("phase", data, {
        "title": {"text": "Phase plane of the deviation"},
        "xaxis": {"title": {"text": "Δq [rad]"}, "range": [-qmax, qmax], "zeroline": True},
        "yaxis": {"title": {"text": "Δq̇ [rad/s]"}, "range": [-vmax, vmax], "zeroline": True},
        "legend": {"orientation": "h", "y": -0.2}, "height": 420,
    })


def _time_plot(tr, t_now: float, sampled=None) -> Plot:
    T = max(tr.final_time, 1e-6)
    om = float(np.max(np.abs(tr.u))) if len(tr.u) and np.max(np.abs(tr.u)) > 0 else 1.0
    # both axes symmetric about 0, so that u = 0 lies on the line Δq = Δq̇ = 0
    big = 1.1 * max(float(np.max(np.abs(tr.dq))), float(np.max(np.abs(tr.dq_dot))), 1e-6)
    return Plot("time", [
        {"x": tr.t, "y": tr.dq, "type": "scatter", "mode": "lines", "name": "Δq [rad]",
         "line": {"color": "#1f77b4", "width": 3}},
        {"x": tr.t, "y": tr.dq_dot, "type": "scatter", "mode": "lines", "name": "Δq̇ [rad/s]",
         "line": {"color": "#ff7f0e", "width": 2}},
        {"x": tr.t, "y": tr.u, "type": "scatter", "mode": "lines", "name": "u = Δq̈ [rad/s²]",
         "line": {"color": "#7f7f7f", "width": 2, "shape": "hv"}, "yaxis": "y2"},
        {"x": [t_now, t_now], "y": [-1, 1], "type": "scatter", "mode": "lines", "name": "t",
         "line": {"color": "#aaa", "dash": "dot"}, "yaxis": "y3", "showlegend": False},
    ] + ([] if sampled is None else [
        {"x": sampled[0], "y": sampled[3], "type": "scatter", "mode": "lines",
         "name": f"u, sampled {sampled[4]} [rad/s²]", "yaxis": "y2",
         "line": {"color": _SAMPLED, "width": 1, "shape": "hv"}},
    ]), {
        "title": {"text": "Over time: the acceleration is always ±Ω, one switch"},
        "xaxis": {"title": {"text": "t [s]"}, "range": [0, T * (1.05 if sampled is None else 1.25)]},
        "yaxis": {"title": {"text": "Δq [rad], Δq̇ [rad/s]"}, "range": [-big, big]},
        "yaxis2": {"title": {"text": "u [rad/s²]"}, "overlaying": "y", "side": "right",
                   "range": [-1.2 * om, 1.2 * om], "tickvals": [-om, 0.0, om], "showgrid": False,
                   "zeroline": False, "automargin": True},
        "yaxis3": {"overlaying": "y", "range": [-1, 1], "visible": False},
        "legend": {"orientation": "h", "y": -0.25}, "height": 360,
    })


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the bang-bang trajectory
    of :func:`screwzmp.control.time_optimal_trajectory` in the phase plane with the switching curve Δq =
    −Δq̇|Δq̇|/(2Ω), Δq and u over time, the minimal and switching times and the state at the shown
    instant."""
    from screwzmp import scenes
    from screwzmp.models import load_biped
    from screwzmp.scenes import COLORS, css

    a, b_, om = values["alpha"], values["beta"], values["omega"]
    tr = time_optimal_trajectory(a, b_, om, n=301)
    T = tr.final_time
    t_now = values["time"] * T
    k = int(np.clip(np.searchsorted(tr.t, t_now), 0, len(tr.t) - 1))
    dq_now, dqd_now = float(tr.dq[k]), float(tr.dq_dot[k])
    u_now = float(tr.u[min(k, len(tr.u) - 1)]) if T > 0 else 0.0

    sampled = None
    law = values.get("law", "exact")
    if law != "exact" and T > 0:
        ts, qs, vs, us = sampled_trajectory(a, b_, om, law, _DT, 1.25 * T)
        sampled = (ts, qs, vs, us, law)

    biped = load_biped("vukobratovic20")
    q = biped.neutral()
    q[biped.index("q15")] = dq_now
    cmds = list(scenes.biped("biped", biped, q, opacity=0.95))
    cmds += scenes.biped("ghost", biped, biped.neutral(), opacity=0.18, color=0x999999)
    camera = scenes.viewer_style(grid=True, background="light") + scenes.camera_frame(
        # biped_points are the joints: add the top of the head and the floor under the feet
        np.vstack([scenes.biped_points(biped, biped.neutral()), [[0.0, 0.135, 1.8], [0.25, 0.135, 0.0]]]),
        direction=(0.35, -1.0, 0.3))

    numbers = [
        Number("final_time", "minimal time $T^*$", T, "s", 3),
        Number("switch_time", "switch at $t_s$", tr.switch_time, "s", 3),
        Number("state", "$(\\Delta q, \\Delta\\dot q)$ at $t$", [dq_now, dqd_now], "rad, rad/s", 3),
        Number("u", "acceleration $u$ at $t$", u_now, "rad/s²", 2),
    ]
    flips = 0
    if sampled is not None:
        tail = sampled[0] >= T
        flips = int(np.sum(np.abs(np.diff(sampled[3][tail])) > 0.5 * om)) if np.any(tail) else 0
        numbers.append(Number("switches_after", "sampled law: switches of u after $T^*$", flips, "", 0))
        numbers.append(Number("residual", "sampled law: $|\\Delta q|$ at $1.25\\,T^*$",
                              abs(float(sampled[1][-1])), "rad", 6))
    if b_ == 0.0:
        numbers.append(Number("closed_form", "closed form $2\\sqrt{|\\alpha|/\\Omega}$",
                              float(2 * np.sqrt(abs(a) / om)), "s", 3))
    first = "−Ω" if (tr.u[0] < 0) else "+Ω"
    msg = (f"From ({a:.2f} rad, {b_:.2f} rad/s) the fastest way back with |u| ≤ {om:g} rad/s² is "
           f"{first} for {tr.switch_time:.3f} s, then the opposite until $T^* = {T:.3f}$ s.")
    if T == 0:
        msg = "Already at the nominal: nothing to do."
    elif tr.switch_time == 0:
        msg = (f"The state starts on the switching curve: a single braking arc of {T:.3f} s "
               "reaches the nominal.")
    if sampled is not None:
        msg += (" Sampled every 1 ms, the literal law then switches between ±Ω at every sample "
                f"({flips} switches in the {0.25 * T:.2f} s after $T^*$)." if law == "bang-bang" else
                " Sampled every 1 ms, the proximate law follows the same parabola and settles "
                "without switching.")
    legend = [
        LegendItem(_PLUS, "region where the law gives u = +Ω"),
        LegendItem(_MINUS, "region where the law gives u = −Ω"),
        LegendItem(css(COLORS["link"]), "the biped, trunk at $q_{15} = \\Delta q(t)$ (+ leans back)"),
        LegendItem("#999999", "the upright trunk (nominal)"),
    ]
    return Output(scene=cmds, camera=camera, numbers=numbers,
                  plots=[_phase_plot(tr, om, (dq_now, dqd_now), sampled), _time_plot(tr, t_now, sampled)],
                  legend=legend, message=msg)
