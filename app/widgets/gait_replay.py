"""A real walk replayed in 3D (lesson 10): a gait-lab C3D trial over two force plates.

The learner scrubs (or plays) the time; the scene shows the subject's markers, the two plates,
each plate's ground reaction wrench as a screw (seed 001 Fig. 1b: the force arrow on the screw
axis, the two discs of the moment along it), the CoP of each foot with its trail and the
whole-body ZMP (seed 002 (A), (B) over the loaded plates) with its path. Numbers: the vertical
forces, CoPs, free moments, the tilt of each screw axis from the vertical, the ZMP. Plots: the
vertical forces and the CoP/ZMP along the walking direction over the trial, with the current
instant marked; a top view of the CoP trails and the ZMP path.

Everything comes from :mod:`screwzmp.gaitlab` (the bundled ``Gait.c3d``, read with ezc3d).

params: ``trial`` (default ``"Gait"``, a bundled trial).
"""

from __future__ import annotations

import functools

import numpy as np

from screwzmp import scenes
from screwzmp.errors import InvalidInputError
from screwzmp.gaitlab import BUNDLED_C3D, read_c3d, trial_reactions, whole_body_zmp
from screwzmp.scenes.gaitlab import FOOT_COLORS, GAIT_SCALE, trial_scene
from screwzmp.scenes.style import COLORS, css

from . import LegendItem, Number, Output, Plot, checkbox, slider

TITLE = "A real walk: two force plates, two screws, one ZMP"

_PLOT_STEP = 10  # the plots at 100 Hz (the scene and numbers at the analog rate)


@functools.lru_cache(maxsize=2)
def analysis(name: str = "Gait"):
    """(trial, plate reactions, whole-body ZMP) of a bundled trial, computed once."""
    if name not in BUNDLED_C3D:
        raise InvalidInputError(f"no bundled trial {name!r}; available: {sorted(BUNDLED_C3D)}")
    t = read_c3d(BUNDLED_C3D[name])
    rs = trial_reactions(t)
    return t, rs, whole_body_zmp(rs)


def _span(params):
    t, rs, body = analysis(params.get("trial", "Gait"))
    loaded = body.loaded.any(axis=1)
    idx = np.flatnonzero(loaded)
    return t, rs, body, float(t.time[idx[0]]), float(t.time[idx[-1]])


def controls(params: dict) -> list:
    """The controls of a gait-lab C3D walk over two force plates, replayed in 3D: the time (s), whether the
    markers and the CoP trails are drawn."""
    t, _, _, t0, t1 = _span(params)
    start = round(t0 + 0.35 * (t1 - t0), 2)
    return [
        slider("t", "time $t$", 0.0, round(float(t.time[-1]), 2), start, step=0.01, unit="s",
               group="replay", help="scrub, or press play"),
        checkbox("markers", "show the markers", True, group="view"),
        checkbox("trails", "show the CoP trails and the ZMP path", True, group="view"),
    ]


def presets(params: dict) -> list:
    """Named starting points: an instant of single support, an instant of double support."""
    t, rs, body, t0, t1 = _span(params)
    ds = np.flatnonzero(body.double_support)
    single = np.flatnonzero(body.loaded[:, 0] & ~body.loaded[:, 1])
    out = []
    if single.size:
        out.append(("single", "single support on plate 1", {"t": round(float(t.time[single[single.size // 2]]), 2)}))
    if ds.size:
        out.append(("double", "double support: both plates loaded",
                    {"t": round(float(t.time[ds[ds.size // 2]]), 2)}))
    return out


def _axis_tilt(r, i) -> float:
    """Angle (rad) between the screw axis of plate reaction ``r`` at sample ``i`` and the
    plate normal (= the angle of the force from the vertical: the axis is along f)."""
    f = r.force[i]
    return float(np.arccos(np.clip(f @ r.plate.normal / np.linalg.norm(f), -1, 1)))


def _plots(t, rs, body, i) -> list:
    sl = slice(None, None, _PLOT_STEP)
    tt = t.time[sl].tolist()
    now = float(t.time[i])
    fz = [{"x": tt, "y": np.round(r.normal_force[sl], 2).tolist(), "type": "scatter", "mode": "lines",
           "name": f"plate {k + 1}: Fz", "line": {"color": css(FOOT_COLORS[k % 2])}}
          for k, r in enumerate(rs)]
    total = sum(np.where(r.loaded, r.normal_force, 0.0) for r in rs)
    fz.append({"x": tt, "y": np.round(total[sl], 2).tolist(), "type": "scatter", "mode": "lines",
               "name": "sum (loaded plates)", "line": {"color": "#333", "dash": "dot"}})
    top = max(float(np.max(total)), 1.0)
    fz.append({"x": [now, now], "y": [0, top], "type": "scatter", "mode": "lines", "name": "now",
               "line": {"color": "#888"}, "showlegend": False})
    ds = body.double_support
    f1 = Plot("forces", fz, {
        "title": {"text": "Vertical ground reaction of each plate (N)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "F_z [N]"}},
        "legend": {"orientation": "h", "y": -0.25}, "height": 300,
        "shapes": _ds_bands(t.time, ds)})
    cop = []
    for k, r in enumerate(rs):
        y = np.where(r.loaded, r.cop[:, 0], np.nan)[sl]
        cop.append({"x": tt, "y": [None if not np.isfinite(v) else round(float(v), 4) for v in y],
                    "type": "scatter", "mode": "lines", "name": f"CoP plate {k + 1}",
                    "line": {"color": css(FOOT_COLORS[k % 2])}})
    zx = body.zmp[sl, 0]
    cop.append({"x": tt, "y": [None if not np.isfinite(v) else round(float(v), 4) for v in zx],
                "type": "scatter", "mode": "lines", "name": "ZMP (whole body)",
                "line": {"color": css(COLORS["zmp"]), "dash": "dash"}})
    xs = np.concatenate([r.cop[r.loaded, 0] for r in rs])
    cop.append({"x": [now, now], "y": [float(xs.min()), float(xs.max())], "type": "scatter",
                "mode": "lines", "line": {"color": "#888"}, "showlegend": False, "name": "now"})
    f2 = Plot("cop", cop, {
        "title": {"text": "CoP and ZMP along the walk, x (m, lab frame)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "x [m]"}},
        "legend": {"orientation": "h", "y": -0.25}, "height": 300,
        "shapes": _ds_bands(t.time, ds)})
    tv = []
    for k, r in enumerate(rs):
        c = r.plate.corners
        cc = np.vstack([c, c[:1]])
        tv.append({"x": cc[:, 0].tolist(), "y": cc[:, 1].tolist(), "type": "scatter", "mode": "lines",
                   "name": f"plate {k + 1}", "line": {"color": "#999", "width": 1}})
        L = r.loaded
        tv.append({"x": np.round(r.cop[L, 0][::5], 4).tolist(), "y": np.round(r.cop[L, 1][::5], 4).tolist(),
                   "type": "scatter", "mode": "markers", "name": f"CoP plate {k + 1}",
                   "marker": {"size": 3, "color": css(FOOT_COLORS[k % 2])}})
    ok = np.isfinite(body.zmp[:, 0])
    tv.append({"x": np.round(body.zmp[ok, 0][::5], 4).tolist(), "y": np.round(body.zmp[ok, 1][::5], 4).tolist(),
               "type": "scatter", "mode": "lines", "name": "ZMP path", "line": {"color": css(COLORS["zmp"])}})
    if np.all(np.isfinite(body.zmp[i])):
        tv.append({"x": [float(body.zmp[i, 0])], "y": [float(body.zmp[i, 1])], "type": "scatter",
                   "mode": "markers", "name": "ZMP now", "marker": {"size": 10, "color": css(COLORS["zmp"])}})
    f3 = Plot("top", tv, {
        "title": {"text": "Top view of the plates (lab x, y in m)"},
        "xaxis": {"title": {"text": "x [m]"}, "range": [-0.45, 1.05], "constrain": "domain"},
        "yaxis": {"title": {"text": "y [m]"}, "range": [-0.7, 0.7], "scaleanchor": "x"},
        "legend": {"orientation": "h", "y": -0.3}, "height": 460})
    return [f1, f2, f3]


def _ds_bands(time, ds) -> list:
    """Grey bands over the double-support intervals."""
    out = []
    d = np.diff(np.concatenate([[0], ds.astype(int), [0]]))
    for a, b in zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)):
        out.append({"type": "rect", "xref": "x", "yref": "paper", "x0": float(time[a]),
                    "x1": float(time[b - 1]), "y0": 0, "y1": 1, "fillcolor": "rgba(0,0,0,0.08)",
                    "line": {"width": 0}})
    return out


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the scene at time ``t``:
    markers, plates, each plate's wrench as a screw, the feet's CoPs and the whole-body ZMP (seed 002 (A),
    (B)), with the curves over the trial."""
    t, rs, body = analysis(params.get("trial", "Gait"))
    i = int(np.clip(round(values["t"] * t.analog_rate), 0, len(t) - 1))
    scene = trial_scene("walk", t, rs, body, i, show_markers=values["markers"],
                        show_trails=values["trails"])
    # the scale in front of plate 1, to the right, where nobody walks (not behind the subject)
    scene += scenes.reference_scale("reference", GAIT_SCALE, origin=[0.95, -0.3, 0.0], length=0.4)
    # time and ZMP first, then plate 1's numbers, then plate 2's (the page keeps this order)
    z = body.zmp[i]
    numbers = [Number("time", "time $t$", float(t.time[i]), "s", 3)]
    if np.all(np.isfinite(z)):
        numbers.append(Number("zmp", "ZMP of the whole body (lab)", z[:2].tolist(), "m", 3))
    loaded = []
    for k, r in enumerate(rs):
        if r.loaded[i]:
            loaded.append(k)
            numbers += [
                Number(f"fz{k + 1}", f"plate {k + 1}: normal force $F_z$", float(r.normal_force[i]), "N", 1),
                Number(f"cop{k + 1}", f"plate {k + 1}: CoP (lab)", r.cop[i, :2].tolist(), "m", 3),
                Number(f"tn{k + 1}", f"plate {k + 1}: free moment $T_n$", float(r.free_moment[i]), "N·m", 2),
                Number(f"tilt{k + 1}", f"plate {k + 1}: screw axis from the vertical",
                       float(np.degrees(_axis_tilt(r, i))), "°", 1),
            ]
        else:
            numbers.append(Number(f"fz{k + 1}", f"plate {k + 1}: normal force $F_z$ (unloaded)",
                                  float(r.normal_force[i]), "N", 1))
    phase = ("double support: the ZMP lies between the two CoPs" if len(loaded) == 2 else
             f"single support on plate {loaded[0] + 1}: the ZMP is that foot's CoP" if loaded else
             "no plate is loaded (the subject is off the plates): no ZMP measured")
    legend = [LegendItem(css(FOOT_COLORS[0]), "plate 1's ground reaction (screw)"),
              LegendItem(css(FOOT_COLORS[1]), "plate 2's ground reaction (screw)"),
              LegendItem(css(COLORS["axis"]), "screw axis"),
              LegendItem(css(COLORS["cop"]), "CoP of each foot"),
              LegendItem(css(COLORS["zmp"]), "ZMP of the whole body and its path"),
              LegendItem("#444", "markers on the subject")]
    cam = scenes.viewer_style(grid=False) + scenes.camera_frame(
        [[-0.3, -0.6, -0.2], [1.1, 0.6, 1.5]], direction=(0.35, -1.0, 0.4), margin=0.75)
    return Output(scene=scene, numbers=numbers, plots=_plots(t, rs, body, i), legend=legend,
                  message=f"t = {t.time[i]:.2f} s — {phase}.", camera=cam)
