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
heel and toe, for both runs.

params: none. Each new parameter set runs two simulations (≈ 0.1-0.3 s each, with progress);
moving only the time slider reuses them.
"""

from __future__ import annotations

import functools

import numpy as np

from app.widgets import LegendItem, Number, Output, Plot, checkbox, select, slider
from screwzmp.control import simulate_half_step
from screwzmp.progress import report

TITLE = "Keeping the ZMP on the sole: local control vs ZMP feedback"

_OFFSET = 0.6  # m, along x: the left figure at -0.6, the right one at +0.6
_RUNS = ("local", "zmpfb")
_NAMES = {"local": "local control only", "zmpfb": "with ZMP feedback"}
_COL = {"local": "#ff7f0e", "zmpfb": "#1f77b4"}


def controls(params: dict) -> list:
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
        slider("time", "show the figures at $t$", 0.0, 0.75, 0.1, step=0.005, unit="s", group="view"),
        checkbox("trace", "draw the ZMP's path", True, group="view"),
    ]


def presets(params: dict) -> list:
    return [
        ("seed", "the seed's example: 0.2 rad, Ω = 5, ankle, k = 0.5",
         {"omega": 5.0, "disturbance": 0.2, "k_zmp": 0.5, "joint": "ankle", "force": True}),
        ("gentle", "Ω = 3: the local law alone keeps the foot flat",
         {"omega": 3.0, "disturbance": 0.2, "k_zmp": 0.5, "joint": "ankle", "force": True}),
        ("hard", "Ω = 7: k = 0.5 is not enough", {"joint": "ankle", "omega": 7.0, "disturbance": 0.2, "k_zmp": 0.5, "force": True}),
        ("strong", "Ω = 7 with k = 1", {"joint": "ankle", "omega": 7.0, "disturbance": 0.2, "k_zmp": 1.0, "force": True}),
        ("hip", "compensating with the hip", {"omega": 5.0, "disturbance": 0.2, "joint": "hip", "force": True}),
        ("forward", "the trunk leans forward", {"joint": "ankle", "omega": 5.0, "disturbance": -0.2, "k_zmp": 0.5, "force": True}),
        ("no_force", "without the force feedback k4: Ω = 5 (closest to the seed's Fig. 27.23)",
         {"joint": "ankle", "omega": 5.0, "disturbance": 0.2, "k_zmp": 0.5, "force": False}),
    ]


@functools.lru_cache(maxsize=24)
def _run(omega: float, disturbance: float, force: bool, fb: bool, k_zmp: float, joint: str):
    return simulate_half_step(omega_max=omega, disturbance={"q15": disturbance}, zmp_feedback=fb,
                              k_zmp=k_zmp, compensating_joint=joint, force_feedback=force)


def _runs(values: dict, progress=None) -> dict:
    key = (round(values["omega"], 4), round(values["disturbance"], 4), bool(values["force"]))
    out = {}
    for i, (name, fb) in enumerate((("local", False), ("zmpfb", True))):
        report(progress, 0.5 * i, f"simulating: {_NAMES[name]}")
        kz = round(values["k_zmp"], 4) if fb else 0.0
        out[name] = _run(*key, fb, kz, values["joint"] if fb else "ankle")
    report(progress, 1.0, "done")
    return out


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
    return Output(scene=cmds, camera=camera, numbers=numbers, plots=_plots(runs, t), legend=legend,
                  message=msg)
