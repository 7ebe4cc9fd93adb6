"""Semi-inverse gait synthesis of the 14-link biped, and the same law by preview control (lesson 6;
seed 000, section 27.2.4, Figs. 27.15-27.18).

The learner picks a ZMP law of Fig. 27.16, the step length S and the half-step duration T/2.
:func:`screwzmp.synthesis.synthesize` walks the legs along the human synergy and solves the
trunk joints q9, q10 so that the ZMP follows the law, with the repeatability conditions (27.19);
:func:`screwzmp.synthesis.preview.preview_synthesize` plans the centre of mass by Kajita's
preview control for the same law and realises it by the legs (whole-body inverse kinematics:
the same feet, pelvis and trunk upright, bent knees, the CoM at the cart height; the trunk's
frontal joint q10 carries the CoM sideways), with 0, 1 or 3 passes of the two-stage correction.

3D view: the semi-inverse figure (left) and the preview-control figure (right, 1.6 m further
along x when shown), each over its stance sole (green), at time t; the prescribed ZMP (grey), the
ZMP each motion really produces (blue inside the sole, pink outside; full multibody dynamics)
and its trace over the half-step. Plots: q9 and q10 (degrees) for both methods; the ZMP's x
against the law; its y. Numbers: both ZMP errors measured the same way (away from the jumps),
for preview control also that of the plain cart-table plan (no correction).

params: none. A new law / S / T/2 computes both (≈ 1 s, with progress); the time slider reuses
them.
"""

from __future__ import annotations

import numpy as np

from app.widgets import LegendItem, Number, Output, Plot, checkbox, select, slider
from screwzmp.progress import report

TITLE = "Synthesising a gait: the trunk compensates, the ZMP follows the law"

_DX = 1.6  # m, the preview figure stands this far ahead (x) of the semi-inverse one
_COL = {"semi": "#1f77b4", "prev": "#ff7f0e", "law": "#555555"}


def controls(params: dict) -> list:
    laws = [("I", "I: Δx = 0"), ("II", "II: 0, then 3.5 cm at 0.3 s"), ("III", "III: 0, then 3.5 cm at 0.5 s"),
            ("IV", "IV: −2 cm until 0.2 s, then 0"), ("V", "V: −2 cm, 0 at 0.2 s, 3.5 cm at 0.6 s")]
    return [
        slider("time", "show the figures at $t$", 0.0, 0.9, 0.3, step=0.01, unit="s", group="view"),
        checkbox("preview", "preview control beside it", True, group="view"),
        select("law", "ZMP law (Fig. 27.16)", laws, "I", group="the gait"),
        slider("step", "step length $S$", 0.4, 0.7, 0.6, step=0.05, unit="m", group="the gait"),
        slider("half", "half-step $T/2$", 0.6, 0.9, 0.75, step=0.05, unit="s", group="the gait"),
        select("passes", "preview control: two-stage corrections", _PASSES, "1", group="the gait",
               help="passes that subtract the ZMP error of the full multibody dynamics from the "
                    "previewed reference and plan again (Kajita et al. 2003: one)"),
    ]


_PASSES = [("0", "none: the plain cart-table plan"), ("1", "one (Kajita et al. 2003)"),
           ("3", "three")]


def presets(params: dict) -> list:
    return [
        ("seed", "the seed's example: law I, S = 0.6 m, T = 1.5 s", {"law": "I", "step": 0.6, "half": 0.75}),
        ("law5", "law V: the ZMP moves heel → centre → toe", {"law": "V", "step": 0.6, "half": 0.75}),
        ("short", "a short step, S = 0.4 m", {"law": "I", "step": 0.4, "half": 0.75}),
        ("fast", "faster: law I with T/2 = 0.6 s", {"law": "I", "step": 0.6, "half": 0.6}),
    ]


_CACHE: dict = {}


def _cached(kind: str, law: str, S: float, T2: float, progress=None, lo: float = 0.0, hi: float = 1.0,
            passes: int = 1):
    """The synthesis of (law, S, T/2) by ``kind`` ("semi" or "prev", the latter with ``passes``
    two-stage corrections), computed once (the library reports its progress into [lo, hi] of
    the page's bar) and kept for the time slider."""
    from screwzmp.synthesis import synthesize
    from screwzmp.synthesis.preview import preview_synthesize

    key = (kind, law, S, T2, passes if kind == "prev" else None)
    if key not in _CACHE:
        cb = None if progress is None else (lambda f, m: progress(lo + (hi - lo) * f, m))
        kw = {} if kind == "semi" else {"corrections": passes}
        fn = synthesize if kind == "semi" else preview_synthesize
        if len(_CACHE) > 32:
            _CACHE.clear()
        _CACHE[key] = fn(None, law, step_length=S, half_step=T2, progress=cb, **kw)
    return _CACHE[key]


def _figure(root: str, r, k: int, biped, offset: float, color: str) -> list:
    """One figure at sample k, its frame shifted by ``offset`` along x."""
    from screwzmp import scenes
    from screwzmp.scenes.primitives import frame_matrix, place

    cmds = [place(root, frame_matrix([offset, 0.0, 0.0]))]
    cmds += scenes.biped(f"{root}/biped", biped, r.q[k], opacity=0.9)
    sole = np.asarray(biped.table.sole.corners())[:, :2]
    cmds += scenes.support_polygon(f"{root}/sole", sole)
    z = r.zmp[k]
    inside = bool(np.all(np.isfinite(z)) and -biped.sole["heel"] <= z[0] <= biped.sole["toe"]
                  and abs(z[1]) <= 0.5 * biped.sole["width"])
    zz = np.nan_to_num(z)
    cmds += scenes.zmp_marker(f"{root}/zmp", zz, radius=0.014, visible=inside)
    cmds += scenes.izmp_marker(f"{root}/izmp", zz, radius=0.014, visible=not inside)
    cmds += scenes.point_marker(f"{root}/law", r.zmp_reference[k] + [0, 0, 0.003], radius=0.008, color=0x777777)
    pts = r.zmp[np.all(np.isfinite(r.zmp), axis=1)]
    cmds += scenes.polyline(f"{root}/trace", pts + [0, 0, 0.004], color=int(color[1:], 16))
    cmds += scenes.label(f"{root}/label", r.method, [0.0, 0.0, 1.85], color=color)
    return cmds


def _plots(semi, prev, t: float) -> list:
    data = []
    for r, tag in ((semi, "semi"), (prev, "prev")):
        if r is None:
            continue
        for j, dash, lab in ((8, "solid", "q9 sagittal (+ back)"), (9, "dash", "q10 frontal (+ right)")):
            data.append({"x": r.t, "y": np.rad2deg(r.q[:, j]), "type": "scatter", "mode": "lines",
                         "name": f"{lab}, {r.method}", "line": {"color": _COL[tag], "dash": dash, "width": 2}})
    data.append({"x": [t, t], "y": [-30, 30], "type": "scatter", "mode": "lines", "showlegend": False,
                 "line": {"color": "#aaa", "dash": "dot"}})
    trunk = Plot("trunk", data, {
        "title": {"text": "The compensating trunk joints q9, q10 (Fig. 27.17)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "angle [deg]"}},
        "legend": {"orientation": "h", "y": -0.3}, "height": 380})
    zx = [{"x": semi.t, "y": semi.zmp_reference[:, 0], "type": "scatter", "mode": "lines", "name": "the law",
           "line": {"color": _COL["law"], "width": 5, "shape": "hv"}}]
    zy = []
    for r, tag in ((semi, "semi"), (prev, "prev")):
        if r is None:
            continue
        zx.append({"x": r.t, "y": r.zmp[:, 0], "type": "scatter", "mode": "lines+markers",
                   "name": f"ZMP x, {r.method}", "marker": {"size": 3}, "line": {"color": _COL[tag]}})
        zy.append({"x": r.t, "y": r.zmp[:, 1], "type": "scatter", "mode": "lines",
                   "name": f"ZMP y, {r.method}", "line": {"color": _COL[tag]}})
    for edge, y in (("heel", -0.06), ("toe", 0.18)):
        zx.append({"x": [0, semi.t[-1]], "y": [y, y], "type": "scatter", "mode": "lines",
                   "name": f"sole ({edge})", "line": {"color": "#2ca02c"}})
    zmpx = Plot("zmpx", zx, {
        "title": {"text": "The ZMP along the foot (x forward; from the full multibody dynamics)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "x [m]"}, "range": [-0.3, 0.4]},
        "legend": {"orientation": "h", "y": -0.3}, "height": 380})
    for edge, y in (("right edge", -0.05), ("left edge", 0.05)):
        zy.append({"x": [0, semi.t[-1]], "y": [y, y], "type": "scatter", "mode": "lines",
                   "name": f"sole ({edge})", "line": {"color": "#2ca02c"}})
    zmpy = Plot("zmpy", zy, {
        "title": {"text": "The ZMP across the foot (y to the left)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "y [m]"}, "range": [-0.3, 0.3]},
        "legend": {"orientation": "h", "y": -0.3}, "height": 320})
    return [trunk, zmpx, zmpy]


def update(values: dict, params: dict, progress=None) -> Output:
    from screwzmp import scenes
    from screwzmp.models import load_biped
    from screwzmp.scenes import COLORS, css
    from screwzmp.synthesis.preview import compare

    law, S, T2 = values["law"], round(values["step"], 4), round(values["half"], 4)
    report(progress, 0.0, "semi-inverse synthesis (multiple shooting)")
    semi = _cached("semi", law, S, T2, progress, 0.0, 0.75)
    prev = None
    if values["preview"]:
        report(progress, 0.75, "preview control of the same law")
        prev = _cached("prev", law, S, T2, progress, 0.75, 0.95, passes=int(values.get("passes", "1")))
    report(progress, 0.95, "drawing")
    b = load_biped("vukobratovic14")
    t = min(values["time"], T2)
    k = int(np.argmin(np.abs(semi.t - t)))
    cmds = _figure("semi", semi, k, b, 0.0, _COL["semi"])
    if prev is not None:
        cmds += _figure("prev", prev, k, b, _DX, _COL["prev"])
    pts = np.array([[-0.7, -0.1, 0.0], [0.7 + _DX, 0.4, 0.0], [-0.7, 0.1, 1.8], [0.7 + _DX, 0.1, 1.8]])
    camera = scenes.viewer_style(grid=True, background="light") + scenes.camera_frame(
        pts, direction=(0.25, -1.0, 0.3), margin=0.85)
    numbers = [
        Number("t_now", "shown at $t$", float(semi.t[k]), "s", 2),
        Number("trunk_now", "semi-inverse: $q_9$, $q_{10}$ at $t$", np.rad2deg(semi.q[k, 8:10]), "deg", 1),
        Number("zmp_now", "semi-inverse: ZMP at $t$ (world)", semi.zmp[k], "m", 3),
        Number("zmp_err_semi", "semi-inverse: max ZMP error (all samples)", 1000 * float(np.max(semi.zmp_error)),
               "mm", 4),
        Number("repeat", "repeatability residual (27.19), max", float(np.max(np.abs(semi.repeatability))), "", 2),
        Number("q9_range", "semi-inverse: q9 from / to", np.rad2deg([semi.q[:, 8].min(), semi.q[:, 8].max()]),
               "deg", 1),
        Number("q10_range", "semi-inverse: q10 from / to", np.rad2deg([semi.q[:, 9].min(), semi.q[:, 9].max()]),
               "deg", 1),
        Number("rz_max", "vertical reaction, max", float(semi.vertical_reaction.max()), "N", 0),
        Number("mu_need", "friction needed, max $|T|/R_z$", float(semi.friction_demand.max()), "", 2),
    ]
    msg = (f"Law {law}: the trunk keeps the multibody ZMP on the law within "
           f"{1000 * float(np.max(semi.zmp_error)):.1e} mm; q9 spans "
           f"{np.rad2deg(np.ptp(semi.q[:, 8])):.0f}°, q10 {np.rad2deg(np.ptp(semi.q[:, 9])):.0f}°.")
    if prev is not None:
        c = compare(semi, prev)
        numbers += [
            Number("cmp_semi", "semi-inverse: ZMP error away from jumps, max / RMS",
                   [1000 * c["semi_inverse"]["max"], 1000 * c["semi_inverse"]["rms"]], "mm", 4),
            Number("cmp_prev", "preview control: ZMP error away from jumps, max / RMS",
                   [1000 * c["preview_control"]["max"], 1000 * c["preview_control"]["rms"]], "mm", 0),
            Number("cmp_plain", "preview control, plain cart-table plan (no correction): max / RMS",
                   [1000 * prev.passes[0]["max"], 1000 * prev.passes[0]["rms"]], "mm", 0),
            Number("prev_q10", "preview control: q10 from / to (q9 stays 0)",
                   np.rad2deg([prev.q[:, 9].min(), prev.q[:, 9].max()]), "deg", 1),
        ]
        n = prev.corrections
        msg += (f" Preview control, realised by the legs (trunk upright, knees bent, CoM at "
                f"{prev.zc:.2f} m), misses it by {1000 * c['preview_control']['rms']:.0f} mm RMS "
                f"after {n} correction{'' if n == 1 else 's'}; the plain cart-table plan by "
                f"{100 * prev.passes[0]['rms']:.0f} cm: the cart has no angular momentum, the "
                "swinging leg and the leaning trunk do.")
    legend = [
        LegendItem(css(COLORS["support"]), "the stance sole"),
        LegendItem("#777777", "the prescribed ZMP (the law)"),
        LegendItem(css(COLORS["zmp"]), "ZMP of the motion, on the sole"),
        LegendItem(css(COLORS["izmp"]), "ZMP of the motion, off the sole"),
        LegendItem(_COL["semi"], "semi-inverse method (trace, plots)"),
        LegendItem(_COL["prev"], "preview control (trace, plots)"),
    ]
    return Output(scene=cmds, numbers=numbers, plots=_plots(semi, prev, t), legend=legend, message=msg,
                  camera=camera)
