"""Seed 000, Figs. 27.15-27.18 redrawn from the library: the prescribed synergy, the five ZMP laws
of the single-support phase, the compensating degrees of freedom and the compensating movements
they need (lesson 6).

The seed's example (27.2.3): the 14-link biped of Table 27.1, T = 1.5 s (a half-step T/2 =
0.75 s), S = 0.6 m; the legs follow a prescribed synergy (Fig. 27.15), the ZMP one of the laws
I-V of Fig. 27.16, and the trunk's two joints q9 (sagittal) and q10 (frontal) (Fig. 27.17) are
synthesised by the semi-inverse method so that it does (Fig. 27.18). All five laws are synthesised
(:func:`screwzmp.synthesis.synthesize`, a second each, kept in the widget's cache), with the
library's moving-hip synergy or with the human joint angles the seed prescribed.

3D view (Fig. 27.17): the biped of the highlighted law at time t, translucent, with the axes of
its two compensating joints q9 and q10 drawn and numbered; its sole, the law's ZMP (grey) and the
ZMP the motion produces (full multibody dynamics). Plots: Fig. 27.16 (Δx of the five laws),
Fig. 27.18 (q9 and q10 of the five laws), Fig. 27.15 (the legs' prescribed joints q3-q8 over the
half-step), each with the time cursor.

params: none.
"""

from __future__ import annotations

import numpy as np

from screwzmp.progress import report

from . import LegendItem, Number, Output, Plot, ResultCache, select, slider

TITLE = "Seed 000, Figs. 27.15-27.18 redrawn: five ZMP laws and the trunk that follows them"

LAWS = ("I", "II", "III", "IV", "V")
_COLOR = {"I": "#1f77b4", "II": "#d62728", "III": "#ff7f0e", "IV": "#2ca02c", "V": "#9467bd"}
_SYNERGIES = [("pendulum", "the library's: the hip keeps moving (pendulum-like)"),
              ("human-angles", "the seed's: human joint angles (the hip stalls)")]
_S, _HALF = 0.6, 0.75  # the seed's example: S = 0.6 m, T = 1.5 s

CACHE = ResultCache(12)


def controls(params: dict) -> list:
    """The law whose figure is drawn (all five are plotted), the legs' synergy, and the instant."""
    return [
        slider("time", "show the half-step at $t$", 0.0, _HALF, 0.38, step=0.01, unit="s", play=4.0),
        select("law", "the law drawn in 3D (all five are plotted)",
               [(k, f"law {k}") for k in LAWS], "I"),
        select("synergy", "the legs' synergy (Fig. 27.15)", _SYNERGIES, "pendulum"),
    ]


def presets(params: dict) -> list:
    """The seed's own synergy, and the law that leans the trunk furthest forward."""
    return [
        ("pendulum", "the library's synergy, law I at mid-stance",
         {"law": "I", "synergy": "pendulum", "time": 0.38}),
        ("seed", "the seed's human synergy: the trunk swings much more",
         {"law": "I", "synergy": "human-angles", "time": 0.38}),
        ("forward", "law II late in the step: the ZMP ahead, the trunk forward",
         {"law": "II", "synergy": "pendulum", "time": 0.6}),
    ]


def _key(synergy: str, law: str) -> tuple:
    return ("zmp_laws", synergy, law)


def cache_keys(values: dict, params: dict) -> list:
    """The five syntheses the update reads (the time and the drawn law change none of them)."""
    return [_key(values["synergy"], law) for law in LAWS]


def syntheses(synergy: str, progress=None) -> dict:
    """The semi-inverse half-step of each law of Fig. 27.16 on the 14-link biped (S = 0.6 m,
    T/2 = 0.75 s) with ``synergy``: law -> :class:`~screwzmp.synthesis.semi_inverse.SynthesisResult`."""
    from screwzmp.synthesis import synthesize

    out = {}
    for i, law in enumerate(LAWS):
        report(progress, i / len(LAWS), f"law {law}: semi-inverse synthesis")
        out[law] = CACHE.get(_key(synergy, law),
                             lambda law=law: synthesize(None, law, step_length=_S, half_step=_HALF,
                                                        synergy=synergy))
    return out


def _cursor(t: float, lo: float, hi: float) -> dict:
    return {"x": [t, t], "y": [lo, hi], "type": "scatter", "mode": "lines", "showlegend": False,
            "line": {"color": "#999", "dash": "dot", "width": 1}}


def _plots(rs: dict, drawn: str, t: float) -> list:
    def width(law):
        return 4 if law == drawn else 1.5

    laws = []
    for law, r in rs.items():
        laws.append({"x": r.t, "y": 100 * (r.zmp_reference[:, 0] - r.law.single.nominal[0]), "type": "scatter",
                     "mode": "lines", "name": f"law {law}", "line": {"color": _COLOR[law], "width": width(law),
                                                                    "shape": "hv"}})
    laws.append(_cursor(t, -3, 4.5))
    fig16 = Plot("laws", laws, {
        "title": {"text": "Fig. 27.16: the ZMP laws, Δx ahead of the ankle over the single-support half-step"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "Δx [cm]"}, "range": [-3, 4.5]},
        "legend": {"orientation": "h", "y": -0.3}, "height": 320})
    comp = []
    for law, r in rs.items():
        for j, dash, name in ((8, "solid", "q9 sagittal (+ back)"), (9, "dash", "q10 frontal (+ to the stance foot)")):
            comp.append({"x": r.t, "y": np.rad2deg(r.q[:, j]), "type": "scatter", "mode": "lines",
                         "name": f"law {law}: {name}", "legendgroup": law, "showlegend": j == 8,
                         "line": {"color": _COLOR[law], "dash": dash, "width": width(law)}})
    lo = min(float(np.rad2deg(r.q[:, 8:10]).min()) for r in rs.values()) - 2
    hi = max(float(np.rad2deg(r.q[:, 8:10]).max()) for r in rs.values()) + 2
    comp.append(_cursor(t, lo, hi))
    fig18 = Plot("compensation", comp, {
        "title": {"text": "Fig. 27.18: the compensating movements, q9 (solid) and q10 (dashed), T = 1.5 s, S = 0.6 m"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "angle [deg]"}, "range": [lo, hi]},
        "legend": {"orientation": "h", "y": -0.3}, "height": 380})
    r = rs[drawn]
    syn = []
    palette = ("#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79")
    for k, c in zip(range(2, 8), palette):
        syn.append({"x": r.t, "y": np.rad2deg(r.q[:, k]), "type": "scatter", "mode": "lines",
                    "name": f"q{k + 1}", "line": {"color": c, "width": 2}})
    qlo, qhi = float(np.rad2deg(r.q[:, 2:8]).min()) - 3, float(np.rad2deg(r.q[:, 2:8]).max()) + 3
    syn.append(_cursor(t, qlo, qhi))
    fig15 = Plot("synergy", syn, {
        "title": {"text": f"Fig. 27.15: the prescribed synergy, the legs' joints q3-q8 ({r.synergy.kind}; "
                           "numbers of Fig. 27.13)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "angle [deg]"}, "range": [qlo, qhi]},
        "legend": {"orientation": "h", "y": -0.3}, "height": 320})
    return [fig16, fig18, fig15]


def _scene(r, k: int) -> tuple[list, list]:
    """The biped of ``r`` at sample k with its compensating joints' axes (Fig. 27.17), the sole
    and both ZMPs; (commands, camera)."""
    from screwzmp import scenes
    from screwzmp.models import load_biped
    from screwzmp.models.support import SupportPolygon
    from screwzmp.scenes import COLORS
    from screwzmp.scenes.seed_figures import figure_camera, joint_axis_arrow

    b = load_biped("vukobratovic14")
    q = r.q[k]
    cmds = scenes.biped("figure", b, q, opacity=0.4)
    sole = np.asarray(b.table.sole.corners())[:, :2]
    cmds += scenes.support_polygon("sole", sole)
    pos, ax = b.joint_positions(q), b.joint_axes(q)
    view = np.array([0.9, -1.0, 0.45])
    for j, col in ((8, COLORS["lever"]), (9, COLORS["izmp"])):
        cmds += joint_axis_arrow((f"axes/q{j + 1}", f"labels/q{j + 1}"), f"q{j + 1}", pos[j], ax[j], view, 0.6,
                                 col, back=0.25, label_at=0.7, width=0.014)
    z = r.zmp[k]
    inside = bool(SupportPolygon.of_sole(b.sole).contains(z)[0])
    cmds += scenes.zmp_marker("zmp", z, radius=0.02, visible=inside)
    cmds += scenes.izmp_marker("izmp", z, radius=0.02, visible=not inside)
    cmds += scenes.point_marker("law", r.zmp_reference[k] + [0, 0, 0.004], radius=0.008, color=0x777777)
    camera = figure_camera(b, q, view, joints=False, extra=[[-0.15, -0.2, 0.0], [0.35, 0.2, 0.0]], margin=1.1)
    return cmds, camera


def update(values: dict, params: dict, progress=None) -> Output:
    """The five laws synthesised with the chosen synergy (a job the first time), the drawn law's
    figure at ``time`` with its compensating joints, and Figs. 27.15, 27.16, 27.18 as plots."""
    from screwzmp.scenes import COLORS, css

    rs = syntheses(values["synergy"], progress)
    report(progress, 0.97, "drawing")
    drawn = values["law"]
    r = rs[drawn]
    t = min(float(values["time"]), float(r.t[-1]))
    k = int(np.argmin(np.abs(r.t - t)))
    cmds, camera = _scene(r, k)
    q9 = {law: np.rad2deg(x.q[:, 8]) for law, x in rs.items()}
    fwd = min(LAWS, key=lambda law: q9[law].min())
    back = max(LAWS, key=lambda law: q9[law].max())
    numbers = [
        Number("t_now", "shown at $t$", float(r.t[k]), "s", 2),
        Number("dx_now", f"law {drawn}: $\\Delta x$ at $t$", float(r.zmp_reference[k, 0] - r.law.single.nominal[0]),
               "m", 3),
        Number("trunk_now", f"law {drawn}: $q_9$, $q_{{10}}$ at $t$", np.rad2deg(r.q[k, 8:10]), "deg", 1),
        Number("q9_range", f"law {drawn}: $q_9$ over the half-step (min, max)",
               [round(float(q9[drawn].min()), 1), round(float(q9[drawn].max()), 1)], "deg", 1),
        Number("q10_max", f"law {drawn}: largest $q_{{10}}$", float(np.rad2deg(r.q[:, 9]).max()), "deg", 1),
        Number("zmp_error", "largest |ZMP − law| over the five laws (full dynamics)",
               max(float(x.zmp_error.max()) for x in rs.values()), "m", 2),
    ]
    legend = [LegendItem(css(COLORS["lever"]), "axis of $q_9$ (sagittal trunk joint)"),
              LegendItem(css(COLORS["izmp"]), "axis of $q_{10}$ (frontal trunk joint)"),
              LegendItem(css(COLORS["zmp"]), "ZMP of the motion (full dynamics)"),
              LegendItem("#777777", "ZMP the law prescribes"),
              LegendItem(css(COLORS["support"]), "the stance sole")]
    msg = (f"Law {drawn}, {'the human joint angles' if values['synergy'] == 'human-angles' else 'the moving hip'}: "
           f"$q_9$ sweeps {np.ptp(q9[drawn]):.1f}° over the half-step. Of the five laws, law {fwd} leans the trunk "
           f"furthest forward ({q9[fwd].min():.1f}°) and law {back} furthest back ({q9[back].max():.1f}°); "
           f"$q_{{10}}$ is nearly the same for all five.")
    return Output(scene=cmds, numbers=numbers, plots=_plots(rs, drawn, t), legend=legend, message=msg,
                  camera=camera)
