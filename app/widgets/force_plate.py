"""A real force-plate recording (lesson 5): the CoP the library computes from Fx..Mz, against
the lab's own COPx, COPy columns; the learner may upload a recording of their own.

The bundled trial is ``BDS00001`` (60 s of quiet standing, Santos & Duarte 2016, see
``screwzmp/data/force_plate/README.md``): plate origin in the surface, so ``dz = 0`` and
``COPx = −My/Fz``, ``COPy = Mx/Fz`` (plate axes). ``view`` picks the plot: the two coordinates
over time, the stabilogram (COPy against COPx), or the difference library − lab (µm). The 3D
view shows the plate and the CoP path.

The upload (client part ``app/static/js/widgets/force_plate.js``) posts the file to
``POST /api/recordings/cop`` and plots the answer, or shows the library's message for a file it
cannot read. params: ``step`` (plot every step-th sample, default 5).
"""

from __future__ import annotations

import functools

import numpy as np

from screwzmp.geometry import Plane
from screwzmp.zmp import BUNDLED, bundled_recording

from . import LegendItem, Number, Output, Plot, select

TITLE = "A force plate: CoP from Fx … Mz"


@functools.lru_cache(maxsize=4)
def _recording(name: str):
    return bundled_recording(name)


def controls(params: dict) -> list:
    """The controls of the force-plate widget: the recording (a bundled 60 s quiet-standing trial) and the
    plot (COPx, COPy over time, the stabilogram, or library − lab)."""
    return [
        select("recording", "recording", [(k, f"{k} (quiet standing, 60 s)") for k in BUNDLED], "BDS00001"),
        select("view", "plot", [("time", "COPx, COPy over time"), ("stabilogram", "stabilogram (COPy vs COPx)"),
                                ("difference", "library − lab")], "time"),
    ]


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the CoP (m) the library
    computes from Fx..Mz (COPx = −My/Fz, COPy = Mx/Fz for dz = 0) beside the lab's columns, and their
    largest difference."""
    from screwzmp import scenes
    from screwzmp.scenes import COLORS, css
    from screwzmp.scenes.ground import cop_marker, ground_plane, polyline

    step = int(params.get("step", 5))
    rec = _recording(values["recording"])
    cop = rec.cop()[:, :2]
    lab = rec.cop_lab
    t = rec.time if rec.time is not None else np.arange(len(rec)) / 100.0
    diff = cop - lab
    s = slice(None, None, step)
    view = values["view"]
    if view == "time":
        data = [
            {"x": t[s], "y": cop[s, 0] * 100, "type": "scatter", "mode": "lines", "name": "COPx, library",
             "line": {"color": "#1f77b4", "width": 2}},
            {"x": t[s], "y": lab[s, 0] * 100, "type": "scatter", "mode": "markers", "name": "COPx, lab",
             "marker": {"color": "#1f77b4", "size": 4, "symbol": "circle-open"}},
            {"x": t[s], "y": cop[s, 1] * 100, "type": "scatter", "mode": "lines", "name": "COPy, library",
             "line": {"color": "#ff7f0e", "width": 2}},
            {"x": t[s], "y": lab[s, 1] * 100, "type": "scatter", "mode": "markers", "name": "COPy, lab",
             "marker": {"color": "#ff7f0e", "size": 4, "symbol": "circle-open"}},
        ]
        layout = {"title": {"text": "CoP in plate axes: library (lines) and lab (circles)"},
                  "xaxis": {"title": {"text": "time [s]"}}, "yaxis": {"title": {"text": "CoP [cm]"}}}
    elif view == "stabilogram":
        data = [
            {"x": cop[s, 0] * 100, "y": cop[s, 1] * 100, "type": "scatter", "mode": "lines", "name": "library",
             "line": {"color": "#1f77b4", "width": 1.5}},
            {"x": lab[s, 0] * 100, "y": lab[s, 1] * 100, "type": "scatter", "mode": "markers", "name": "lab",
             "marker": {"color": "#ff7f0e", "size": 3, "symbol": "circle-open"}},
        ]
        layout = {"title": {"text": "Stabilogram: the CoP wanders a few millimetres"},
                  "xaxis": {"title": {"text": "COPx [cm]"}}, "yaxis": {"title": {"text": "COPy [cm]"},
                                                                       "scaleanchor": "x"}}
    else:
        data = [
            {"x": t[s], "y": diff[s, 0] * 1e6, "type": "scatter", "mode": "lines", "name": "x",
             "line": {"color": "#1f77b4"}},
            {"x": t[s], "y": diff[s, 1] * 1e6, "type": "scatter", "mode": "lines", "name": "y",
             "line": {"color": "#ff7f0e"}},
        ]
        worst = float(np.abs(diff).max()) * 1e6
        layout = {"title": {"text": f"Library − lab: at most {worst:.3f} µm, the rounding of the lab's file (1e-6 cm)"},
                  "xaxis": {"title": {"text": "time [s]"}}, "yaxis": {"title": {"text": "difference [µm]"}}}
    layout.update({"height": 380, "legend": {"orientation": "h", "y": -0.25}})

    mean = np.r_[cop.mean(axis=0), 0.0]
    path = np.column_stack([cop[::5] - mean[:2], np.full(len(cop[::5]), 0.001)]) * [10, 10, 1]
    cmds = ground_plane("plate", Plane.horizontal(), size=0.4, grid=0.05)
    cmds += polyline("cop_path", path, color=COLORS["cop"])
    cmds += cop_marker("cop_mean", [0.0, 0.0, 0.0], radius=0.006)
    camera = scenes.viewer_style(grid=False, background="light") + scenes.camera_frame(
        [[-0.12, -0.12, 0.0], [0.12, 0.12, 0.0]], direction=(0.25, -0.6, 1.0))
    numbers = [
        Number("n", "samples", len(rec), "", 0),
        Number("rate", "rate", rec.rate_hz, "Hz", 1),
        Number("mean", "mean CoP (plate axes)", mean[:2], "m", 4),
        Number("range", "range of COPx, COPy", np.ptp(cop, axis=0), "m", 4),
        Number("maxdiff", "largest $|$library $-$ lab$|$", float(np.abs(diff).max()), "m", 2),
    ]
    legend = [LegendItem(css(COLORS["ground"]), "force plate (grid 5 cm = 5 mm of CoP)"),
              LegendItem(css(COLORS["cop"]), "CoP path around its mean, magnified 10× (dot: the mean)")]
    return Output(scene=cmds, numbers=numbers, plots=[Plot("cop", data, layout)], legend=legend,
                  message="The library's $(-M_y/F_z,\\ M_x/F_z)$ reproduces the lab's CoP to the file's rounding.",
                  camera=camera)
