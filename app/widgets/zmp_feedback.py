"""The disturbed 20-link biped with and without ZMP feedback, side by side (lesson 8; seed 000,
example 27.3.3).

Two simulations of one single-support half-step (:func:`screwzmp.control.simulate_half_step`):
the same initial trunk disturbance Δq15(0), the same DC motors and local law with the
acceleration bound Ω_max; on the left local control only, on the right with the global ZMP
feedback of eqs. 27.40-27.45 through the chosen joint with gain k_ZMP. The foot's contact is
unilateral: when the ZMP reaches an edge of the sole the foot would start to rotate about it —
the simulation stops there and the figure is shown at that instant, its ZMP red.

3D view: both figures at time t (the left one 0.6 m behind, the right one 0.6 m ahead; the
stance sole green, the ZMP blue, the nominal ZMP grey, the ZMP's path so far). Plots: the joint
deviations Δq15 (trunk), Δq4 (ankle), Δq6 (hip) and the ZMP's x coordinate against the sole's
heel and toe, for both runs; and the gain curve k_ZMP → (mean ZMP deviation, ankle drift) at
Ω_max = 3, 5, 7 for the chosen reading of eqs. 27.43-27.45 (the stored curves of
:mod:`screwzmp.control.curves`), with the seed's "about 1 cm" at k_ZMP = 0.5 marked and the
present (k_ZMP, Ω_max) ringed when it is on the grid.

The reading (a control): "measured" (eq. 27.43 with the backward-difference Δq̈, the ankle's own
law kept), "commanded" (Δq̈ = the local law's u*), "no-local" (no local Δu on the compensating
joint), "bang-bang" (the literal eq. 27.33 at every joint, in both runs).

params: none. Each new parameter set runs two simulations (≈ 0.1-0.3 s each, with progress);
moving only the time slider reuses them.
"""

from __future__ import annotations

import functools

import numpy as np

from screwzmp.control import READINGS, simulate_half_step
from screwzmp.control.curves import SEED_CLAIM, stored_curves
from screwzmp.control.nominal import synthesised_half_step
from screwzmp.progress import report

from . import LegendItem, Number, Output, Plot, ResultCache, checkbox, select, slider

TITLE = "Keeping the ZMP on the sole: local control vs ZMP feedback"

_OFFSET = 0.6  # m, along x: the left figure at -0.6, the right one at +0.6
_RUNS = ("local", "zmpfb")
_NAMES = {"local": "local control only", "zmpfb": "with ZMP feedback"}
_COL = {"local": "#ff7f0e", "zmpfb": "#1f77b4"}
_READING_OPTIONS = [
    ("measured", "measured Δq̈ (backward difference), local law kept"),
    ("commanded", "commanded Δq̈ = u* of the local law"),
    ("no-local", "no local Δu on the compensating joint"),
    ("bang-bang", "literal bang-bang law (eq. 27.33) everywhere"),
]
_OMEGA_COL = {"3": "#2ca02c", "5": "#1f77b4", "7": "#9467bd"}


def controls(params: dict) -> list:
    """The controls of the disturbed 20-link biped with and without ZMP feedback (seed 000, 27.3.3): Ω_max
    (rad/s²), the trunk disturbance Δq15(0), the force feedback, the gain k_ZMP, the compensating joint,
    the nominal, the sensor reading, the shown time (s) and the trace."""
    return [
        slider("omega", "acceleration bound $\\Omega_{max}$", 1.0, 10.0, 5.0, step=0.5,
               unit="rad/s²", group="local control (eq. 27.37)"),
        slider("disturbance", "trunk disturbance $\\Delta q_{15}(0)$ (+ leans back)", -0.3, 0.3, 0.2,
               step=0.01, unit="rad", group="local control (eq. 27.37)"),
        checkbox("force", "force feedback $k_4 \\Delta P$ (measured joint torque)", True,
                 group="local control (eq. 27.37)"),
        slider("k_zmp", "ZMP gain $k_{ZMP}$", 0.0, 1.0, 0.5, step=0.05,
               group="ZMP feedback (eqs. 27.40-27.45)"),
        select("joint", "compensating joint", [("ankle", "stance ankle (q4)"), ("hip", "stance hip (q6)")],
               "ankle", group="ZMP feedback (eqs. 27.40-27.45)"),
        select("nominal", "nominal half-step", [
            ("hand-made", "hand-made (inverted-pendulum hip)"),
            ("synthesised", "synthesised by the semi-inverse method (law I, 0.4 m)"),
        ], "hand-made", group="local control (eq. 27.37)",
            help="the synthesised gait keeps the ZMP under the ankle, 6 cm from the heel; its "
                 "first use runs the synthesis (some seconds)"),
        select("reading", "reading of eqs. 27.43-27.45", _READING_OPTIONS, "measured",
               group="ZMP feedback (eqs. 27.40-27.45)",
               help="which Δq̈ enters eq. 27.43, whether the compensating joint keeps its own "
                    "law, and which realisation of the time-optimal law runs"),
        slider("time", "show the figures at $t$", 0.0, 0.75, 0.1, step=0.005, unit="s", group="view",
               play=3.0),  # a player: the motion at 1/4 speed
        checkbox("trace", "draw the ZMP's path", True, group="view"),
    ]


def presets(params: dict) -> list:
    """Named starting points: the seed's example, gentle, hard and strong disturbances, the hip, forward, no
    force feedback."""
    return [
        ("seed", "the seed's example: 0.2 rad, Ω = 5, ankle, k = 0.5",
         {"omega": 5.0, "disturbance": 0.2, "k_zmp": 0.5, "joint": "ankle", "force": True}),
        ("gentle", "Ω = 3: the local law alone keeps the foot flat",
         {"omega": 3.0, "disturbance": 0.2, "k_zmp": 0.5, "joint": "ankle", "force": True}),
        ("hard", "Ω = 7: k = 0.5 is not enough", {"joint": "ankle", "omega": 7.0, "disturbance": 0.2, "k_zmp": 0.5,
                                                  "force": True}),
        ("strong", "Ω = 7 with k = 1", {"joint": "ankle", "omega": 7.0, "disturbance": 0.2, "k_zmp": 1.0,
                                        "force": True}),
        ("hip", "compensating with the hip", {"omega": 5.0, "disturbance": 0.2, "joint": "hip", "force": True}),
        ("forward", "the trunk leans forward", {"joint": "ankle", "omega": 5.0, "disturbance": -0.2, "k_zmp": 0.5,
                                                "force": True}),
        ("no_force", "without the force feedback k4: Ω = 5 (closest to the seed's Fig. 27.23)",
         {"joint": "ankle", "omega": 5.0, "disturbance": 0.2, "k_zmp": 0.5, "force": False}),
    ]


CACHE = ResultCache(24)


def _run(omega: float, disturbance: float, force: bool, fb: bool, k_zmp: float, joint: str,
         reading: str = "measured", nominal: str = "hand-made"):
    key = (omega, disturbance, force, fb, k_zmp, joint, reading, nominal)
    return CACHE.get(key, lambda: _simulate(*key))


def _simulate(omega: float, disturbance: float, force: bool, fb: bool, k_zmp: float, joint: str,
              reading: str, nominal: str):
    opts = dict(READINGS[reading])
    if not fb:  # the local-only run shares the law; the other options concern the feedback
        opts = {"law": opts["law"]}
    nom = synthesised_half_step() if nominal == "synthesised" else None
    return simulate_half_step(omega_max=omega, disturbance={"q15": disturbance}, zmp_feedback=fb,
                              k_zmp=k_zmp, compensating_joint=joint, force_feedback=force,
                              nominal=nom, **opts)


def _run_args(values: dict) -> dict:
    """The arguments of :func:`_run` for the local-only and the ZMP-feedback runs."""
    key = (round(values["omega"], 4), round(values["disturbance"], 4), bool(values["force"]))
    reading = values.get("reading", "measured")
    nominal = values.get("nominal", "hand-made")
    out = {}
    for name, fb in (("local", False), ("zmpfb", True)):
        kz = round(values["k_zmp"], 4) if fb else 0.0
        out[name] = (*key, fb, kz, values["joint"] if fb else "ankle", reading, nominal)
    return out


def cache_keys(values: dict, params: dict) -> list:
    """The two simulations the update for ``values`` shows (the time slider and the trace
    change neither)."""
    return list(_run_args(values).values())


def _runs(values: dict, progress=None) -> dict:
    if values.get("nominal", "hand-made") == "synthesised":
        report(progress, 0.0, "synthesising the 20-link half-step (semi-inverse method)")
    out = {}
    for i, (name, args) in enumerate(_run_args(values).items()):
        report(progress, 0.5 * i, f"simulating: {_NAMES[name]}")
        out[name] = _run(*args)
    report(progress, 1.0, "done")
    return out


@functools.lru_cache(maxsize=1)
def _curves() -> dict:
    return stored_curves()


def _curve_plot(values: dict) -> Plot:
    """k_ZMP → mean |ΔZMP| (cm, solid) and max |Δq4| (rad, dotted, right axis) at Ω = 3, 5, 7
    for the chosen reading (ankle compensating, Δq15(0) = 0.2 rad); tipped runs as red × on the
    axis; the seed's claim as a star."""
    stored = _curves()
    nominal = values.get("nominal", "hand-made")
    data = stored.get(nominal, stored["hand-made"])
    reading = values.get("reading", "measured")
    curves = data["readings"][reading]["curves"]
    traces = []
    for om, pts in curves.items():
        col = _OMEGA_COL.get(om, "#444")
        ok = [p for p in pts if not p["tipped"]]
        traces.append({"x": [p["k_zmp"] for p in ok], "y": [100 * p["mean_zmp_deviation"] for p in ok],
                       "type": "scatter", "mode": "lines+markers", "name": f"mean |ΔZMP|, Ω = {om}",
                       "line": {"color": col, "width": 3}, "marker": {"size": 7}})
        traces.append({"x": [p["k_zmp"] for p in ok], "y": [p["ankle_drift"] for p in ok],
                       "type": "scatter", "mode": "lines", "name": f"ankle max |Δq4|, Ω = {om}",
                       "line": {"color": col, "width": 2, "dash": "dot"}, "yaxis": "y2"})
        tip = [p for p in pts if p["tipped"]]
        if tip:
            traces.append({"x": [p["k_zmp"] for p in tip], "y": [0.0] * len(tip), "type": "scatter",
                           "mode": "markers", "name": f"tips over, Ω = {om}",
                           "marker": {"color": col, "size": 11, "symbol": "x",
                                      "line": {"color": "#c0392b", "width": 2}},
                           "text": [f"tips over the {p['tip_edge']} at {p['tip_time']:.3f} s" for p in tip],
                           "hoverinfo": "text"})
    traces.append({"x": [SEED_CLAIM["k_zmp"]], "y": [100 * SEED_CLAIM["mean_zmp_deviation"]],
                   "type": "scatter", "mode": "markers+text", "name": "seed 000: about 1 cm at k = 0.5, "
                   "ankle not affected much", "text": ["seed: ≈ 1 cm"], "textposition": "top center",
                   "marker": {"color": "#e6a700", "size": 18, "symbol": "star",
                              "line": {"color": "#7a5a00", "width": 1}}})
    om_now = f"{values['omega']:g}"
    k_now = round(values["k_zmp"], 4)
    if om_now in curves and values.get("joint", "ankle") == "ankle" and \
            abs(values["disturbance"] - 0.2) < 1e-9 and values.get("force", True):
        hit = [p for p in curves[om_now] if abs(p["k_zmp"] - k_now) < 1e-9]
        if hit:
            y = 0.0 if hit[0]["tipped"] else 100 * hit[0]["mean_zmp_deviation"]
            traces.append({"x": [k_now], "y": [y], "type": "scatter", "mode": "markers",
                           "name": "the runs above (this k, Ω)",
                           "marker": {"color": "rgba(0,0,0,0)", "size": 20,
                                      "line": {"color": "#000", "width": 2}}})
    return Plot("curve", traces, {
        "title": {"text": f"The gain k_ZMP: ZMP held vs ankle moved (reading: {reading}; "
                          f"{nominal} nominal)"},
        "xaxis": {"title": {"text": "k_ZMP"}, "range": [-0.03, 1.03]},
        "yaxis": {"title": {"text": "mean |ZMP − nominal| [cm]"}, "rangemode": "tozero"},
        "yaxis2": {"title": {"text": "ankle max |Δq4| [rad]", "standoff": 8}, "overlaying": "y",
                   "side": "right", "rangemode": "tozero", "showgrid": False, "automargin": True,
                   "tickformat": ".2f"},
        "margin": {"r": 80},
        "shapes": [{"type": "line", "xref": "paper", "x0": 0, "x1": 1, "y0": 1.0, "y1": 1.0,
                    "line": {"color": "#e6a700", "dash": "dash", "width": 1}}],
        "legend": {"orientation": "h", "y": -0.3}, "height": 440,
    })


def _figure(name: str, r, t: float, trace: bool, biped) -> list:
    from screwzmp import scenes
    from screwzmp.scenes.primitives import frame_matrix, place

    k = int(np.clip(np.searchsorted(r.t, t - 1e-12), 0, len(r.t) - 1))
    root = f"{name}"
    cmds = [place(root, frame_matrix([(-1 if name == "local" else 1) * _OFFSET, 0.0, 0.0]))]
    cmds += scenes.biped(f"{root}/biped", biped, r.q[k], opacity=0.95)
    s = r.parameters["sole"]
    sole = np.array([[s["x_min"], s["y_min"]], [s["x_max"], s["y_min"]], [s["x_max"], s["y_max"]],
                     [s["x_min"], s["y_max"]]])
    cmds += scenes.support_polygon(f"{root}/sole", sole)
    z = r.zmp[k]
    ok = bool(np.all(np.isfinite(z)))
    tipped_now = r.tipped and k == len(r.t) - 1
    zz = np.nan_to_num(z)
    cmds += scenes.zmp_marker(f"{root}/zmp", zz, visible=ok and not tipped_now)
    cmds += scenes.izmp_marker(f"{root}/izmp", zz, radius=0.02, visible=ok and tipped_now)
    cmds += scenes.point_marker(f"{root}/zmp_nominal", r.zmp_nominal[k], radius=0.008, color=0x888888)
    if trace and k > 1:
        pts = r.zmp[: k + 1]
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        cmds += scenes.polyline(f"{root}/trace", pts + [0, 0, 0.002], color=0x1F77B4)
    short = {"local": "local only", "zmpfb": "ZMP feedback"}[name]
    label = short + (f": tipped at {r.tip_time:.3f} s" if r.tipped else "")
    # the left label (the longer one when it tipped) sits a little further left, the right
    # one a little further right, so that the two do not run into each other
    cmds += scenes.label(f"{root}/label", label, [-0.45 if name == "local" else 0.0, 0.0, 1.95],
                         color="#c0392b" if r.tipped else "#222222")
    return cmds


def _plots(runs: dict, t: float) -> list:
    joints = (("q15", 14, "trunk Δq15"), ("q4", 3, "ankle Δq4"), ("q6", 5, "hip Δq6"))
    dash = {"q15": "solid", "q4": "dash", "q6": "dot"}
    data = []
    for name in _RUNS:
        r = runs[name]
        for j, idx, lab in joints:
            data.append({"x": r.t, "y": r.dq[:, idx], "type": "scatter", "mode": "lines",
                         "name": f"{lab}, {_NAMES[name]}",
                         "line": {"color": _COL[name], "dash": dash[j], "width": 2}})
    data.append({"x": [t, t], "y": [-0.3, 0.3], "type": "scatter", "mode": "lines", "showlegend": False,
                 "line": {"color": "#aaa", "dash": "dot"}})
    dq_plot = Plot("dq", data, {
        "title": {"text": "Joint deviations from the nominal"},
        "xaxis": {"title": {"text": "t [s]"}, "range": [0, 0.75]},
        "yaxis": {"title": {"text": "Δq [rad]"}},
        "legend": {"orientation": "h", "y": -0.3}, "height": 380,
    })
    s = runs["local"].parameters["sole"]
    zdata = []
    for name in _RUNS:
        r = runs[name]
        zdata.append({"x": r.t, "y": r.zmp[:, 0], "type": "scatter", "mode": "lines",
                      "name": f"ZMP x, {_NAMES[name]}", "line": {"color": _COL[name], "width": 3}})
        if r.tipped:
            zdata.append({"x": [r.tip_time], "y": [r.zmp[-1, 0]], "type": "scatter", "mode": "markers",
                          "name": f"tipped ({_NAMES[name]})",
                          "marker": {"color": "#c0392b", "size": 12, "symbol": "x"}})
    rn = runs["zmpfb"] if len(runs["zmpfb"].t) >= len(runs["local"].t) else runs["local"]
    zdata.append({"x": rn.t, "y": rn.zmp_nominal[:, 0], "type": "scatter", "mode": "lines",
                  "name": "nominal ZMP x", "line": {"color": "#888", "dash": "dash"}})
    for edge, y in (("heel", s["x_min"]), ("toe", s["x_max"])):
        zdata.append({"x": [0, 0.75], "y": [y, y], "type": "scatter", "mode": "lines",
                      "name": f"sole edge ({edge})", "line": {"color": "#2ca02c", "width": 2}})
    zmp_plot = Plot("zmp", zdata, {
        "title": {"text": "The ZMP along the foot (x forward, world)"},
        "xaxis": {"title": {"text": "t [s]"}, "range": [0, 0.75]},
        "yaxis": {"title": {"text": "x [m]"}, "range": [s["x_min"] - 0.04, s["x_max"] + 0.04]},
        "legend": {"orientation": "h", "y": -0.3}, "height": 380,
    })
    return [dq_plot, zmp_plot]


def update(values: dict, params: dict, progress=None) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the two simulations of
    :func:`screwzmp.control.simulate_half_step` side by side: the ZMP deviation (m), the joints and
    currents over time, and both bipeds in 3D (runs as a job: ``progress`` reports)."""
    from screwzmp import scenes
    from screwzmp.models import load_biped
    from screwzmp.scenes import COLORS, css

    runs = _runs(values, progress)
    biped = load_biped("vukobratovic20")
    t = values["time"]
    cmds = []
    for name in _RUNS:
        cmds += _figure(name, runs[name], t, values["trace"], biped)
    pts = np.vstack([scenes.biped_points(biped, runs["local"].q[0]) + [-_OFFSET, 0, 0],
                     scenes.biped_points(biped, runs["local"].q[0]) + [_OFFSET, 0, 0],
                     # the joints leave out the heads and the labels above them
                     [[-_OFFSET - 0.45, 0.0, 2.0], [_OFFSET, 0.0, 2.0]]])
    camera = scenes.viewer_style(grid=True, background="light") + scenes.camera_frame(
        pts, direction=(0.25, -1.0, 0.35))
    numbers = []
    for name in _RUNS:
        r = runs[name]
        s = r.summary()
        tag = "local" if name == "local" else "fb"
        numbers += [
            # None (shown "—", null over REST) when the foot never tipped: "0.000 s" read as
            # "it tipped at once"
            Number(f"tipped_{tag}", f"{_NAMES[name]}: tipped at (— = never)",
                   r.tip_time if r.tipped else None, "s" if r.tipped else "", 3),
            Number(f"mean_dev_{tag}", f"{_NAMES[name]}: mean $|\\Delta ZMP|$", s["mean_zmp_deviation"] * 100,
                   "cm", 2),
            Number(f"max_dev_{tag}", f"{_NAMES[name]}: max $|\\Delta ZMP|$", s["max_zmp_deviation"] * 100,
                   "cm", 2),
            Number(f"ankle_{tag}", f"{_NAMES[name]}: max $|\\Delta q_4|$", s["max_abs_dq"]["q4"], "rad", 4),
        ]
    a, b = runs["local"], runs["zmpfb"]

    def words(r):
        return (f"tips over the {r.tip_edge} at t = {r.tip_time:.3f} s" if r.tipped else
                f"keeps its foot flat (closest {100 * float(np.min(r.margin)):.1f} cm from an edge)")

    msg = f"Local control only: the biped {words(a)}. With ZMP feedback: it {words(b)}."
    legend = [
        LegendItem(css(COLORS["support"]), "the stance sole (support polygon)"),
        LegendItem(css(COLORS["zmp"]), "ZMP (inside the sole)"),
        LegendItem(css(COLORS["izmp"]), "ZMP at the edge: the foot tips"),
        LegendItem("#888888", "nominal ZMP"),
        LegendItem(_COL["local"], "local control only (left figure, plots)"),
        LegendItem(_COL["zmpfb"], "with ZMP feedback (right figure, plots)"),
    ]
    return Output(scene=cmds, camera=camera, numbers=numbers,
                  plots=_plots(runs, t) + [_curve_plot(values)], legend=legend, message=msg)
