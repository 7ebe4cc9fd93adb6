"""Push recovery in the linear inverted pendulum: the capture point, and why a ZMP inside the
sole is neither sufficient nor necessary for not falling (lessons 4 and 6; seed 001 §II and its
ref. [12]; :mod:`screwzmp.models.lipm`).

The learner pushes the body (the CoM's initial velocity ``v0``), chooses the foot (the models'
0.24 m sole, the ankle 0.06 m in front of the heel, or a point foot), what the ankle does with
the CoP (as near the capture point as the sole allows, or held at a chosen point), and whether
and where the other foot lands (at the capture point of that instant, or off it). The library
gives the motion in closed form (``c = p + (c₀−p) cosh ωt + (v₀/ω) sinh ωt`` per phase) and the
outcome.

3D view: the soles, the leg from the CoP to the CoM at the chosen instant, the CoM's path, the
CoP (orange) and the capture point ξ (brown). Plots: CoM, capture point and CoP along x over
time, with the soles as bands; the phase plane (c, ċ) with the line of capture ξ = p.

params: ``z_c`` (default 1.0 m, the CoM height), ``duration`` (default 2.5 s).
"""

from __future__ import annotations

import numpy as np

from screwzmp.models.lipm import recover
from screwzmp.scenes.lipm import CAPTURE_COLOR, lipm_scene

from . import LegendItem, Number, Output, Plot, checkbox, select, slider

TITLE = "Pushed on one foot: the capture point"

_SOLE = (-0.06, 0.18)   # heel, toe relative to the ankle [m] (the models' sole)


def controls(params: dict) -> list:
    """The controls of push recovery in the linear inverted pendulum (seed 001 §II, ref. [12]): the push (CoM
    velocity v0, m/s), the foot (sole or point), the ankle strategy, the CoP, and an optional step (time,
    s; offset, m) and the shown instant (s)."""
    return [
        slider("v0", "push: CoM velocity $\\dot c(0)$", -1.0, 1.5, 0.4, step=0.02, unit="m/s", group="the push",
               help="the CoM starts above the ankle, c(0) = 0"),
        select("foot", "foot", [("sole", "a sole, heel −0.06 m to toe +0.18 m"), ("point", "a point foot")],
               "sole", group="the foot"),
        select("strategy", "the ankle puts the CoP", [("ankle", "as near the capture point as the sole allows"),
                                                     ("fixed", "at a fixed point of the sole")],
               "ankle", group="the foot"),
        slider("cop", "fixed CoP (from the ankle)", -0.06, 0.18, 0.17, step=0.01, unit="m", group="the foot"),
        checkbox("step", "take a step", False, group="the step"),
        slider("step_time", "the other foot lands at", 0.05, 1.5, 0.35, step=0.05, unit="s", group="the step"),
        slider("step_off", "lands off the capture point by", -0.4, 0.4, 0.0, step=0.01, unit="m",
               group="the step", help="0: the new ankle exactly at the capture point of that instant"),
        slider("time", "show the instant", 0.0, 1.0, 0.3, step=0.01, unit="× duration", group="view"),
    ]


def presets(params: dict) -> list:
    """Named starting points: a small push, a ZMP inside the sole that still falls, a step, a short step, a
    point foot."""
    return [
        ("small", "a small push: the ankle stops it", {"v0": 0.4, "foot": "sole", "strategy": "ankle", "step": False}),
        ("inside_falls", "the CoP strictly inside the sole, and yet it falls",
         {"v0": 0.7, "foot": "sole", "strategy": "fixed", "cop": 0.17, "step": False, "time": 0.5}),
        ("step", "a big push: step to the capture point",
         {"v0": 1.0, "foot": "sole", "strategy": "ankle", "step": True, "step_time": 0.35, "step_off": 0.0,
          "time": 0.8}),
        ("short", "a step too short: it falls over the new foot",
         {"v0": 1.0, "foot": "sole", "strategy": "ankle", "step": True, "step_time": 0.35, "step_off": -0.25,
          "time": 0.9}),
        ("point", "a point foot: no polygon to be inside, and it stops",
         {"v0": 0.8, "foot": "point", "strategy": "ankle", "step": True, "step_time": 0.3, "step_off": 0.0,
          "time": 0.8}),
    ]


def _run(values: dict, params: dict):
    z_c = float(params.get("z_c", 1.0))
    duration = float(params.get("duration", 2.5))
    sole = _SOLE if values["foot"] == "sole" else (0.0, 0.0)
    step_to = None
    if values["step"]:
        probe = recover(values["v0"], z_c, sole=sole, strategy=values["strategy"], cop=values["cop"],
                        step_time=values["step_time"], duration=duration)
        step_to = probe.phases[1].foot + values["step_off"]      # the capture point + the offset
    return recover(values["v0"], z_c, sole=sole, strategy=values["strategy"], cop=values["cop"],
                   step_time=values["step_time"] if values["step"] else None, step_to=step_to,
                   duration=duration)


def _time_plot(r, k: int) -> Plot:
    keep = np.abs(r.c - r.p) < 1.5 * r.z_c
    t = r.t[keep]
    data = []
    for i, ph in enumerate(r.phases):
        t1 = r.phases[i + 1].t0 if i + 1 < len(r.phases) else r.t[-1]
        data.append({"x": [ph.t0, t1, t1, ph.t0, ph.t0], "y": [ph.heel, ph.heel, ph.toe, ph.toe, ph.heel],
                     "type": "scatter", "mode": "lines", "fill": "toself", "fillcolor": "rgba(44,160,44,0.18)",
                     "line": {"color": "#2ca02c", "width": 1},
                     "name": "the sole that stands" if i == 0 else "the new sole",
                     "hoverinfo": "skip"})
    data += [
        {"x": t, "y": r.c[keep], "type": "scatter", "mode": "lines", "name": "CoM c", "line": {"color": "#000",
                                                                                               "width": 3}},
        {"x": t, "y": r.xi[keep], "type": "scatter", "mode": "lines", "name": "capture point ξ = c + ċ/ω",
         "line": {"color": "#8c564b", "width": 2, "dash": "dash"}},
        {"x": t, "y": r.p[keep], "type": "scatter", "mode": "lines", "name": "CoP = ZMP p",
         "line": {"color": "#ff7f0e", "width": 3}},
        {"x": [r.t[k], r.t[k]], "y": [float(min(r.c.min(), r.p.min(), -0.1)), float(max(r.xi[keep].max(), 0.3))],
         "type": "scatter", "mode": "lines", "name": "shown instant", "line": {"color": "#888", "dash": "dot"}},
    ]
    return Plot("x_t", data, {"title": {"text": "Along x (forward) over time"},
                              "xaxis": {"title": {"text": "t [s]"}, "range": [0, float(r.t[-1])]},
                              "yaxis": {"title": {"text": "x [m] (world, from the first ankle)"}},
                              "legend": {"orientation": "h", "y": -0.25}, "height": 380})


def _phase_plot(r) -> Plot:
    keep = np.abs(r.c - r.p) < 1.5 * r.z_c
    c, v = r.c[keep], r.v[keep]
    cmin, cmax = float(min(c.min(), -0.2)), float(max(c.max(), 0.6))
    data = [{"x": c, "y": v, "type": "scatter", "mode": "lines", "name": "the motion (c, ċ)",
             "line": {"color": "#000", "width": 2}}]
    for i, ph in enumerate(r.phases):
        xs = np.array([cmin, cmax])
        data.append({"x": xs, "y": -r.omega * (xs - ph.p), "type": "scatter", "mode": "lines",
                     "name": (f"ξ = p (comes to rest over p = {ph.p:.3f} m)" if i == 0
                              else f"ξ = p after the step ({ph.p:.3f} m)"),
                     "line": {"color": "#8c564b", "dash": "dash" if i == 0 else "dot"}})
    return Plot("phase", data, {"title": {"text": "Phase plane: the body stops only on the line ξ = p"},
                                "xaxis": {"title": {"text": "CoM c [m]"}, "range": [cmin, cmax]},
                                "yaxis": {"title": {"text": "ċ [m/s]"}},
                                "legend": {"orientation": "h", "y": -0.25}, "height": 340})


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the CoM c, the CoP p and
    the capture point ξ = c + ċ/ω over time (m), the sole(s), and whether the body comes to rest
    (:mod:`screwzmp.models.lipm`)."""
    from screwzmp import scenes
    from screwzmp.scenes import COLORS, css

    r = _run(values, params)
    k = int(round(values["time"] * (len(r.t) - 1)))
    cmds = lipm_scene("lipm", r, k)
    camera = scenes.viewer_style(grid=False, background="light") + scenes.camera_frame(
        np.array([[-0.3, -0.3, 0.0], [1.0, 0.3, r.z_c + 0.1]]), direction=(0.15, -1.0, 0.3), margin=1.0)
    first = r.phases[0]
    numbers = [
        Number("omega", "$\\omega = \\sqrt{g/z_c}$", r.omega, "1/s", 3),
        Number("xi0", "capture point at the push, $\\xi(0) = \\dot c(0)/\\omega$", float(r.xi[0]), "m", 3),
        Number("cop0", "CoP on the first foot", first.p, "m", 3),
    ]
    if len(r.phases) > 1:
        numbers.append(Number("foot2", "the new ankle at", r.phases[1].foot, "m", 3))
    inside = ("strictly inside the sole all the time" if r.strictly_inside
              else "not strictly inside a sole at every instant")
    if r.outcome == "rest":
        msg = (f"The body comes to rest above x = {r.rest_at:.3f} m: the capture point was put under the CoP."
               f" The CoP was {inside}.")
    else:
        when = "" if np.isnan(r.fall_time) else f" (the CoM is 0.5 m past the CoP at t = {r.fall_time:.2f} s)"
        msg = (f"It {r.outcome}{when}: the capture point ξ stayed off the CoP and ran away from it, "
               f"although the CoP was {inside}.")
    legend = [
        LegendItem(css(COLORS["support"]), "the soles that stand"),
        LegendItem(css(COLORS["com"]), "centre of mass and its path (height $z_c$)"),
        LegendItem("#7f7f7f", "the leg, from the CoP to the CoM"),
        LegendItem(css(COLORS["cop"]), "CoP = ZMP"),
        LegendItem(css(CAPTURE_COLOR), "capture point $\\xi = c + \\dot c/\\omega$"),
    ]
    return Output(scene=cmds, numbers=numbers, plots=[_time_plot(r, k), _phase_plot(r)], legend=legend,
                  message=msg, camera=camera)
