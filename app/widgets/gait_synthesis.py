"""Semi-inverse gait synthesis of the 14- and 20-link bipeds, walked over several steps, and the
same law by preview control (lesson 6; seed 000, section 27.2, Figs. 27.15-27.18).

The learner picks the model, the legs' synergy (the hip keeps moving through the exchange, or the
human joint angles whose hip stalls there), a double-support phase and how its ZMP travels to the
front foot, fixed or passive arms (unpowered arm joints,
:func:`screwzmp.synthesis.passive_arms.passive_arm_effect`), a ZMP law of Fig. 27.16, the step
length S and the half-step duration T/2. :func:`screwzmp.synthesis.synthesize` solves the
trunk joints (q9, q10; 20-link: q15, q16) so that the ZMP follows the law, with the
repeatability conditions (27.19); :func:`screwzmp.synthesis.walk` repeats the half-step mirrored
for four half-steps (two whole cycles). :func:`screwzmp.synthesis.preview.preview_synthesize`
(14-link, single support only) plans the centre of mass by Kajita's preview control for the same
law and realises it by the legs.

3D view: the walk at time t (the figure on its stance foot, mirrored on the left foot), its
soles, the prescribed ZMP (grey), the ZMP the motion really produces (blue on a sole, pink off;
full multibody dynamics) and its trace over the walk; the preview-control figure beside it
(1 m to the right), in its own half-step. Plots: the trunk's two angles over the walk (and
preview control's q10); the stance hip's forward speed; the ZMP along the foot against the law
for both methods, with the sole's heel and toe; its y.

params: none. A new model / synergy / law / S / T/2 computes (≈ 1-2 s, with progress; passive
arms a few seconds more); the time slider (with its player) reuses it.
"""

from __future__ import annotations

import numpy as np

from screwzmp.errors import ScrewZmpError
from screwzmp.models.support import SupportPolygon
from screwzmp.progress import report

from . import LegendItem, Number, Output, Plot, ResultCache, checkbox, select, slider

TITLE = "Synthesising a gait: the trunk compensates, the ZMP follows the law"

_DY = -1.0  # m, the preview figure walks this far to the right (y) of the semi-inverse one
_COL = {"semi": "#1f77b4", "prev": "#ff7f0e", "law": "#555555"}


def controls(params: dict) -> list:
    """The controls of the semi-inverse gait synthesis, walked over several steps (seed 000, 27.2): the shown
    instant, preview control beside it, the model (14 or 20 links), the synergy, double support, the ZMP
    law of Fig. 27.16, the step length S (m), the half-step duration (s) and the correction passes."""
    laws = [("I", "I: Δx = 0"), ("II", "II: 0, then 3.5 cm at 0.3 s"), ("III", "III: 0, then 3.5 cm at 0.5 s"),
            ("IV", "IV: −2 cm until 0.2 s, then 0"), ("V", "V: −2 cm, 0 at 0.2 s, 3.5 cm at 0.6 s")]
    return [
        slider("time", "show the walk at $t$ (four half-steps)", 0.0, 3.6, 0.3, step=0.01, unit="s",
               group="view", play=7.2),  # a player: the walk at half speed
        checkbox("preview", "preview control beside it (14-link, single support)", True, group="view"),
        select("model", "biped", _MODELS, "vukobratovic14", group="the gait"),
        select("synergy", "the legs' synergy", _SYNERGIES, "pendulum", group="the gait",
               help="pendulum: the hip keeps moving through the support exchange (fastest there, "
                    "slowest at mid-stance), the knees bent in double support; human angles: the "
                    "normative joint angles on the flat foot — the hip stalls at the exchange "
                    "(14-link, single support)"),
        checkbox("double", "double support: 20 % of each half-step, the ZMP moves to the front foot",
                 False, group="the gait"),
        select("transfer", "double support: how the ZMP travels to the front foot", _TRANSFERS, "smooth",
               group="the gait", help="along the straight line from the rear foot's point to the front "
                    "foot's, with its progress λ(s) over the phase s ∈ [0, 1]: smooth 3s² − 2s³ (rate "
                    "continuous too), linear s (its rate jumps at both ends), cosine (1 − cos πs)/2"),
        checkbox("arms", "arms swing passively (unpowered joints; a few seconds more)", False,
                 group="the gait"),
        select("law", "ZMP law (Fig. 27.16)", laws, "I", group="the gait"),
        slider("step", "step length $S$", 0.4, 0.7, 0.6, step=0.05, unit="m", group="the gait"),
        slider("half", "half-step $T/2$", 0.6, 0.9, 0.75, step=0.05, unit="s", group="the gait"),
        select("passes", "preview control: two-stage corrections", _PASSES, "1", group="the gait",
               help="passes that subtract the ZMP error of the full multibody dynamics from the "
                    "previewed reference and plan again (Kajita et al. 2003: one)"),
    ]


_MODELS = [("vukobratovic14", "14 links (Table 27.1)"), ("vukobratovic20", "20 links (Table 27.2)")]
_SYNERGIES = [("pendulum", "hip keeps moving (pendulum-like)"), ("human-angles", "human angles (hip stalls)")]
_TRANSFERS = [("smooth", "smooth: 3s² − 2s³"), ("linear", "linear: s"), ("cosine", "cosine: (1 − cos πs)/2")]
_STEPS = 4  # half-steps of the walk
_PASSES = [("0", "none: the plain cart-table plan"), ("1", "one (Kajita et al. 2003)"),
           ("3", "three")]


def presets(params: dict) -> list:
    """Named starting points: the seed's gait, the hip that stalls, the 20-link model, a cycle, law V, a
    short step, a fast step."""
    return [
        ("seed", "the seed's example: law I, S = 0.6 m, T = 1.5 s", {"law": "I", "step": 0.6, "half": 0.75}),
        ("stall", "the stalling hip: human angles, S = 0.4 m",
         {"law": "I", "step": 0.4, "half": 0.75, "synergy": "human-angles", "model": "vukobratovic14"}),
        ("twenty", "20 links: the hips and ankles sway the pelvis",
         {"law": "I", "step": 0.4, "half": 0.75, "synergy": "pendulum", "model": "vukobratovic20"}),
        ("cycle", "a whole cycle with double support",
         {"law": "V", "step": 0.4, "half": 0.75, "synergy": "pendulum", "double": True}),
        ("law5", "law V: the ZMP moves heel → centre → toe", {"law": "V", "step": 0.6, "half": 0.75}),
        ("short", "a short step, S = 0.4 m", {"law": "I", "step": 0.4, "half": 0.75}),
        ("fast", "faster: law I with T/2 = 0.6 s", {"law": "I", "step": 0.6, "half": 0.6}),
    ]


CACHE = ResultCache(32)


def _key(kind: str, law: str, S: float, T2: float, passes: int = 1, model: str = "vukobratovic14",
         synergy: str = "pendulum", dsf: float = 0.0, transfer: str = "smooth") -> tuple:
    return (kind, law, S, T2, passes if kind == "prev" else None,
            (model, synergy, dsf, transfer if dsf else "smooth") if kind == "semi" else None)


def _settings(values: dict) -> tuple:
    """(law, S, T/2, model, synergy, double-support fraction, preview shown, transfer) of
    ``values``."""
    model = values.get("model", "vukobratovic14")
    dsf = 0.2 if values.get("double", False) else 0.0
    preview = bool(values["preview"]) and model == "vukobratovic14" and dsf == 0.0
    return (values["law"], round(values["step"], 4), round(values["half"], 4), model,
            values.get("synergy", "pendulum"), dsf, preview, values.get("transfer", "smooth"))


def cache_keys(values: dict, params: dict) -> list:
    """The heavy results the update for ``values`` reads: the semi-inverse synthesis, and the
    preview-control one when it is shown (the time slider changes neither)."""
    law, S, T2, model, synergy, dsf, preview, transfer = _settings(values)
    keys = [_key("semi", law, S, T2, model=model, synergy=synergy, dsf=dsf, transfer=transfer)]
    if values.get("arms", False):
        keys.append(("arms",) + keys[0])
    if preview:
        keys.append(_key("prev", law, S, T2, passes=int(values.get("passes", "1"))))
    return keys


def _cached(kind: str, law: str, S: float, T2: float, progress=None, lo: float = 0.0, hi: float = 1.0,
            passes: int = 1, model: str = "vukobratovic14", synergy: str = "pendulum",
            dsf: float = 0.0, transfer: str = "smooth"):
    """The synthesis of (law, S, T/2) by ``kind`` ("semi" on ``model`` with ``synergy`` and a
    double-support fraction ``dsf`` and its ZMP ``transfer``, or "prev" with ``passes`` two-stage corrections), computed
    once (the library reports its progress into [lo, hi] of the page's bar) and kept for the
    time slider."""
    from screwzmp.models import load_biped
    from screwzmp.synthesis import synthesize
    from screwzmp.synthesis.preview import preview_synthesize

    cb = None if progress is None else (lambda f, m: progress(lo + (hi - lo) * f, m))
    if kind == "semi":
        transfer = transfer if dsf else "smooth"
        return CACHE.get(_key(kind, law, S, T2, model=model, synergy=synergy, dsf=dsf, transfer=transfer),
                         lambda: synthesize(load_biped(model), law, step_length=S, half_step=T2,
                                            progress=cb, synergy=synergy, double_support_fraction=dsf,
                                            transfer=transfer))
    return CACHE.get(_key(kind, law, S, T2, passes=passes),
                     lambda: preview_synthesize(None, law, step_length=S, half_step=T2, progress=cb,
                                                corrections=passes))


def _passive(semi, key: tuple):
    """The half-step ``semi`` with the arms swinging passively (unpowered arm joints, eq. 27.27
    rows = 0; :func:`screwzmp.synthesis.passive_arms.passive_arm_effect`), computed once: the
    result with the trunk and arm columns of q and v replaced (its ZMP still follows the law,
    tested to 1e-6 m), and the effect (the trunk's change, the arms' swing)."""
    from dataclasses import replace

    from screwzmp.synthesis.passive_arms import passive_arm_effect

    def compute():
        e = passive_arm_effect(semi)
        it = semi.trunk[0] - 1
        q, v = semi.q.copy(), semi.v.copy()
        q[:, it:it + 2], q[:, it + 2:it + 6] = e["trunk_passive"], e["arms_passive"]
        v[:, it:it + 6] = e["rates_passive"]
        return replace(semi, q=q, v=v), e

    return CACHE.get(("arms",) + key, compute)


def _figure(root: str, r, k: int, biped, offset, color: str) -> list:
    """The preview-control figure at sample k of its half-step, its frame shifted by ``offset``."""
    from screwzmp import scenes
    from screwzmp.scenes.primitives import frame_matrix, place

    cmds = [place(root, frame_matrix(list(offset)))]
    cmds += scenes.biped(f"{root}/biped", biped, r.q[k], opacity=0.9)
    sole = np.asarray(biped.table.sole.corners())[:, :2]
    cmds += scenes.support_polygon(f"{root}/sole", sole)
    z = r.zmp[k]
    inside = bool(np.all(np.isfinite(z)) and SupportPolygon.of_sole(biped.sole).contains(z)[0])
    zz = np.nan_to_num(z)
    cmds += scenes.zmp_marker(f"{root}/zmp", zz, radius=0.014, visible=inside)
    cmds += scenes.izmp_marker(f"{root}/izmp", zz, radius=0.014, visible=not inside)
    cmds += scenes.point_marker(f"{root}/law", r.zmp_reference[k] + [0, 0, 0.003], radius=0.008, color=0x777777)
    pts = r.zmp[np.all(np.isfinite(r.zmp), axis=1)]
    cmds += scenes.polyline(f"{root}/trace", pts + [0, 0, 0.004], color=int(color[1:], 16))
    cmds += scenes.label(f"{root}/label", r.method, [0.0, 0.0, 1.85], color=color)
    return cmds


def _on_sole(biped, z, foot, mirror) -> bool:
    """Is the world point z on the sole of the stance foot at ``foot`` (mirrored or not)?"""
    x, y = z[0] - foot[0], mirror * (z[1] - foot[1])
    return bool(SupportPolygon.of_sole(biped.sole).contains([x, y])[0])


def _camera(S: float) -> list:
    """The camera framing the whole walk of step length ``S`` (and the preview figure beside it)."""
    from screwzmp import scenes

    span = _STEPS * S
    pts = np.array([[-0.7, -0.2 + min(0.0, _DY), 0.0], [span + 0.5, 0.5, 0.0], [-0.7, 0.1, 1.8],
                    [span + 0.5, 0.1, 1.8]])
    return scenes.viewer_style(grid=True, background="light") + scenes.camera_frame(
        pts, direction=(0.25, -1.0, 0.3), margin=0.85)


def _no_gait(b, S: float, why: str) -> Output:
    """The answer when the library finds no gait for the chosen values: the model standing
    upright on its first sole (so the view is not empty and shows which model it is), and the
    library's sentence saying why, shown in red."""
    from screwzmp import scenes
    from screwzmp.scenes import COLORS, css

    sole = np.asarray(b.table.sole.corners())[:, :2]
    cmds = scenes.biped("semi/biped", b, None, opacity=0.9) + scenes.support_polygon("semi/sole0", sole)
    return Output(scene=cmds, camera=_camera(S), error=f"No gait: {why}",
                  legend=[LegendItem(css(COLORS["support"]), "the stance sole")])


def _walk_scene(root: str, w, k: int, biped, color: str) -> list:
    """The walk at sample k: the figure on its stance foot (mirrored on the left foot), every
    sole of the walk, the law's ZMP, the motion's ZMP and its trace."""
    from screwzmp import scenes
    from screwzmp.scenes.walk import walk_figure

    cmds = walk_figure(f"{root}/biped", biped, w.q[k], w.stance_foot[k], w.mirror[k], opacity=0.9)
    sole = np.asarray(biped.table.sole.corners())[:, :2]
    feet = [np.array([j * w.step_length, 0.0 if j % 2 == 0 else w.step_width])
            for j in range(int(w.step.max()) + 2)]
    for j, f in enumerate(feet):
        cmds += scenes.support_polygon(f"{root}/sole{j}", sole * [1, 1 if j % 2 == 0 else -1] + f)
    z = w.zmp[k]
    dbl = w.phase[k] == "double"
    inside = _on_sole(biped, z, w.stance_foot[k], w.mirror[k]) or dbl
    cmds += scenes.zmp_marker(f"{root}/zmp", z, radius=0.014, visible=inside)
    cmds += scenes.izmp_marker(f"{root}/izmp", z, radius=0.014, visible=not inside)
    cmds += scenes.point_marker(f"{root}/law", w.zmp_reference[k] + [0, 0, 0.003], radius=0.008, color=0x777777)
    cmds += scenes.polyline(f"{root}/trace", w.zmp + [0, 0, 0.004], color=int(color[1:], 16))
    cmds += scenes.label(f"{root}/label", "semi-inverse", w.stance_foot[k].tolist() + [1.85], color=color)
    return cmds


def _hip_speed(biped, q, v) -> np.ndarray:
    """Forward speed [m/s] of the stance hip joint (pinocchio, world) along (N, n) states."""
    import pinocchio as pin

    role = "stance_hip" if biped.n == 14 else "stance_hip_frontal"
    j = biped.joint_id(role)
    m, d = biped.model, biped.data
    out = np.empty(len(q))
    for k, (qk, vk) in enumerate(zip(q, v)):
        pin.forwardKinematics(m, d, biped.to_pin_order(qk), biped.to_pin_order(vk))
        out[k] = pin.getVelocity(m, d, j, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear[0]
    return out


def _plots(semi, w, prev, t: float, biped, w_fixed=None) -> list:
    it = semi.trunk[0] - 1
    names = (f"q{it + 1} sagittal (+ back)", f"q{it + 2} frontal (+ towards the stance foot)")
    data = []
    for j, dash, lab in ((it, "solid", names[0]), (it + 1, "dash", names[1])):
        data.append({"x": w.t, "y": np.rad2deg(w.q[:, j]), "type": "scatter", "mode": "lines",
                     "name": f"{lab}, semi-inverse", "line": {"color": _COL["semi"], "dash": dash, "width": 2}})
    if w_fixed is not None:
        for j, dash, lab in ((it, "solid", names[0]), (it + 1, "dash", names[1])):
            data.append({"x": w_fixed.t, "y": np.rad2deg(w_fixed.q[:, j]), "type": "scatter", "mode": "lines",
                         "name": f"{lab}, arms fixed", "line": {"color": "#999", "dash": dash, "width": 1}})
    if prev is not None:
        for j, dash, lab in ((8, "solid", "q9"), (9, "dash", "q10")):
            data.append({"x": prev.t, "y": np.rad2deg(prev.q[:, j]), "type": "scatter", "mode": "lines",
                         "name": f"{lab}, preview control (first half-step)",
                         "line": {"color": _COL["prev"], "dash": dash, "width": 2}})
    data.append({"x": [t, t], "y": [-30, 30], "type": "scatter", "mode": "lines", "showlegend": False,
                 "line": {"color": "#aaa", "dash": "dot"}})
    trunk = Plot("trunk", data, {
        "title": {"text": "The compensating trunk joints over the walk (Fig. 27.17)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "angle [deg]"}},
        "legend": {"orientation": "h", "y": -0.3}, "height": 380})
    vx = _hip_speed(biped, semi.q, semi.v)
    T2 = float(semi.t[-1])
    mean = semi.synergy.step_length / T2
    hs = [{"x": w.t, "y": np.concatenate([vx[:-1]] * (_STEPS - 1) + [vx]), "type": "scatter", "mode": "lines",
           "name": f"stance hip, {semi.synergy.kind}", "line": {"color": _COL["semi"], "width": 2}},
          {"x": [0, w.t[-1]], "y": [mean, mean], "type": "scatter", "mode": "lines",
           "name": "its mean S/(T/2)", "line": {"color": "#555", "dash": "dash"}},
          {"x": [0, w.t[-1]], "y": [0.5 * mean, 0.5 * mean], "type": "scatter", "mode": "lines",
           "name": "half the mean", "line": {"color": "#bbb", "dash": "dot"}}]
    hip = Plot("hip", hs, {
        "title": {"text": "The stance hip's forward speed (a stall at the exchange costs trunk swing)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "speed [m/s]"}},
        "legend": {"orientation": "h", "y": -0.3}, "height": 320})
    zx = [{"x": semi.t, "y": semi.zmp_reference[:, 0], "type": "scatter", "mode": "lines", "name": "the law",
           "line": {"color": _COL["law"], "width": 5}}]
    zy = []
    for r, tag in ((semi, "semi"), (prev, "prev")):
        if r is None:
            continue
        zx.append({"x": r.t, "y": r.zmp[:, 0], "type": "scatter", "mode": "lines+markers",
                   "name": f"ZMP x, {r.method}", "marker": {"size": 3}, "line": {"color": _COL[tag]}})
        zy.append({"x": r.t, "y": r.zmp[:, 1], "type": "scatter", "mode": "lines",
                   "name": f"ZMP y, {r.method}", "line": {"color": _COL[tag]}})
    for edge, y in (("heel", -0.06), ("toe", 0.18)):
        zx.append({"x": [0, T2], "y": [y, y], "type": "scatter", "mode": "lines",
                   "name": f"stance sole ({edge})", "line": {"color": "#2ca02c"}})
    zmpx = Plot("zmpx", zx, {
        "title": {"text": "The ZMP along the foot over one half-step (x forward; full multibody dynamics)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "x [m]"}, "range": [-0.3, 0.7]},
        "legend": {"orientation": "h", "y": -0.3}, "height": 380})
    for edge, y in (("right edge", -0.05), ("left edge", 0.05)):
        zy.append({"x": [0, T2], "y": [y, y], "type": "scatter", "mode": "lines",
                   "name": f"stance sole ({edge})", "line": {"color": "#2ca02c"}})
    zmpy = Plot("zmpy", zy, {
        "title": {"text": "The ZMP across the foot (y to the left)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "y [m]"}, "range": [-0.3, 0.4]},
        "legend": {"orientation": "h", "y": -0.3}, "height": 320})
    return [trunk, hip, zmpx, zmpy]


def update(values: dict, params: dict, progress=None) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the synthesised joint
    angles (rad), the ZMP against its law (m), the torques and the friction demand, and the walking biped
    in 3D (runs as a job: ``progress`` reports)."""
    from screwzmp.models import load_biped
    from screwzmp.scenes import COLORS, css
    from screwzmp.synthesis import walk
    from screwzmp.synthesis.preview import compare

    law, S, T2 = values["law"], round(values["step"], 4), round(values["half"], 4)
    model = values.get("model", "vukobratovic14")
    synergy = values.get("synergy", "pendulum")
    dsf = 0.2 if values.get("double", False) else 0.0
    b = load_biped(model)
    report(progress, 0.0, "semi-inverse synthesis (multiple shooting)")
    try:
        semi = _cached("semi", law, S, T2, progress, 0.0, 0.75, model=model, synergy=synergy, dsf=dsf,
                       transfer=values.get("transfer", "smooth"))
    except ScrewZmpError as exc:  # no gait for these values: the figure stands, the sentence says why
        return _no_gait(b, S, exc.message)
    w_fixed, effect, arms_note = None, None, ""
    if values.get("arms", False):
        report(progress, 0.6, "the same half-step with passive arms (collocation, scipy solve_bvp)")
        key = _key("semi", law, S, T2, model=model, synergy=synergy, dsf=dsf,
                   transfer=values.get("transfer", "smooth"))
        try:
            shown, effect = _passive(semi, key)
        except ScrewZmpError as exc:
            arms_note = f" No periodic passive arm swing ({exc.message}): the arms stay fixed."
        else:
            w_fixed, semi = walk(semi, _STEPS), shown
            arms_note = (f" Passive arms swing sideways by up to {np.rad2deg(effect['arm_swing']):.0f}° and "
                         f"change the trunk's frontal compensation by "
                         f"{np.rad2deg(effect['trunk_frontal_change']):.1f}° (sagittal "
                         f"{np.rad2deg(effect['trunk_sagittal_change']):.1f}°).")
    w = walk(semi, _STEPS)
    prev = None
    note = arms_note
    if values["preview"]:
        if model == "vukobratovic14" and dsf == 0.0:
            report(progress, 0.75, "preview control of the same law")
            prev = _cached("prev", law, S, T2, progress, 0.75, 0.95, passes=int(values.get("passes", "1")))
        else:
            note += " (Preview control is shown for the 14-link single-support half-step only.)"
    report(progress, 0.95, "drawing")
    t = min(values["time"], float(w.t[-1]))
    k = int(np.argmin(np.abs(w.t - t)))
    cmds = _walk_scene("semi", w, k, b, _COL["semi"])
    if prev is not None:
        kp = int(np.argmin(np.abs(prev.t - min(t, T2))))
        cmds += _figure("prev", prev, kp, load_biped("vukobratovic14"), (0.0, _DY, 0.0), _COL["prev"])
    camera = _camera(S)
    it = semi.trunk[0] - 1
    vx = _hip_speed(b, semi.q[[0, -1]], semi.v[[0, -1]])
    mean = S / float(semi.t[-1])
    ptp = np.rad2deg(np.ptp(semi.q[:, it:it + 2], axis=0))
    numbers = [
        Number("t_now", "shown at $t$ (half-step, phase)", [float(w.t[k]), int(w.step[k])], "s", 2),
        Number("trunk_now", "semi-inverse: trunk sagittal, frontal at $t$",
               np.rad2deg(w.q[k, it:it + 2]), "deg", 1),
        Number("zmp_now", "semi-inverse: ZMP at $t$ (world)", w.zmp[k], "m", 3),
        Number("zmp_err_semi", "semi-inverse: max ZMP error (all samples)", 1000 * float(np.max(semi.zmp_error)),
               "mm", 4),
        Number("repeat", "repeatability residual (27.19), max", float(np.max(np.abs(semi.repeatability))), "", 2),
        Number("q9_range", f"semi-inverse: $q_{{{it + 1}}}$ from / to",
               np.rad2deg([semi.q[:, it].min(), semi.q[:, it].max()]), "deg", 1),
        Number("q10_range", f"semi-inverse: $q_{{{it + 2}}}$ from / to",
               np.rad2deg([semi.q[:, it + 1].min(), semi.q[:, it + 1].max()]), "deg", 1),
        Number("hip_ratio", "stance hip speed at the exchange / its mean", float(vx[0] / mean), "", 2),
        Number("rz_max", "vertical reaction, max", float(semi.vertical_reaction.max()), "N", 0),
        Number("mu_need", "friction needed, max $|T|/R_z$", float(semi.friction_demand.max()), "", 2),
        Number("mv_max", "vertical friction moment $M_V$ about the ZMP, max $|M_V|$ (27.13)",
               float(np.max(np.abs(semi.vertical_moment))), "N m", 1),
        Number("mv_mu", "friction $M_V$ alone needs, max (sole torsion; double support: "
               "the cheaper of a couple between the feet and torsion)",
               float(np.nanmax(semi.torsion_demand)), "", 2),
    ]
    ds_note = f", double support 20 % ({semi.law.transfer} transfer)" if dsf else ""
    msg = (f"Law {law}, {model[-2:]} links, {semi.synergy.kind} synergy{ds_note}: the trunk keeps "
           "the multibody ZMP on the law "
           f"within {1000 * float(np.max(semi.zmp_error)):.1e} mm; the hip crosses the exchange at "
           f"{vx[0] / mean:.2f} × its mean speed; the trunk swings {ptp[0]:.0f}° sagittally, "
           f"{ptp[1]:.0f}° frontally." + note)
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
            Number("prev_mv", "preview control: max $|M_V|$ about its own ZMP (27.13)",
                   float(np.nanmax(np.abs(prev.vertical_moment))), "N m", 1),
        ]
        n = prev.corrections
        zp = prev.zmp
        # a NaN coordinate counts as on the sole (nan → 0, the point under the ankle)
        off = ~SupportPolygon.of_sole(b.sole).contains(np.nan_to_num(zp, nan=0.0)) & (prev.t > 0.5 * T2)
        late = f" and leaves the stance sole from t = {prev.t[np.argmax(off)]:.2f} s" if off.any() else ""
        msg += (f" Preview control, realised by the legs (trunk upright, knees bent, CoM at "
                f"{prev.zc:.2f} m), misses it by {1000 * c['preview_control']['rms']:.0f} mm RMS "
                f"after {n} correction{'' if n == 1 else 's'}{late}: it previews the jump of the "
                "reference to the next foot and starts moving the ZMP there before the exchange.")
    legend = [
        LegendItem(css(COLORS["support"]), "the soles of the walk"),
        LegendItem("#777777", "the prescribed ZMP (the law)"),
        LegendItem(css(COLORS["zmp"]), "ZMP of the motion, on a sole (or between both feet in double support)"),
        LegendItem(css(COLORS["izmp"]), "ZMP of the motion, off the sole"),
        LegendItem(_COL["semi"], "semi-inverse method (trace, plots)"),
        LegendItem(_COL["prev"], "preview control (trace, plots)"),
    ]
    if effect is not None:
        numbers.append(Number("arms_effect", "passive arms: change of the trunk's sagittal, frontal angle; "
                              "the arms' swing", np.rad2deg([effect["trunk_sagittal_change"],
                                                            effect["trunk_frontal_change"], effect["arm_swing"]]),
                              "deg", 1))
    return Output(scene=cmds, numbers=numbers, plots=_plots(semi, w, prev, t, b, w_fixed), legend=legend,
                  message=msg, camera=camera)
