"""ZMP, CoP and the imaginary ZMP of the seed's 14-link biped (lesson 4; seed 000, 27.1).

The learner sets a posture (a sagittal step with both soles flat, the left foot lifted or not,
the trunk's two angles), accelerations of the trunk and of the stance ankle at an instant where
the mechanism is at rest (q̇ = 0), and a push at the chest. The library
(:meth:`screwzmp.models.Biped.zmp`) gives the ground wrench of that motion (pinocchio RNEA,
seed eq. 27.2), its ZMP (seed 001's construction), and judges it against the support polygon:
in double support the other leg joints' accelerations follow so that the left foot stays planted
(:func:`screwzmp.models.postures.planted_accelerations`);
single support = the right sole; double support = convex hull of both soles. Inside: the
CoP is the ZMP. Outside: an imaginary ZMP, the CoP on the nearest edge, the balance margin
negative and the unbalanced moment ``R_z·d``.

The 3D view: the figure from its URDF, the support polygon (green), the ZMP (blue) or IZMP
(pink), the CoP (orange disc), the CoM with its plumb line (black), the ground reaction force
drawn through the ZMP (red), the push (purple). Plots: a top view of the sole(s) and the
points; the balance margin over a sweep of the trunk's sagittal acceleration.

params: ``model`` (default ``"vukobratovic14"``), ``sweep`` (default true).
"""

from __future__ import annotations

import numpy as np

from screwzmp.constants import G
from screwzmp.errors import ScrewZmpError
from screwzmp.models import load_biped, push
from screwzmp.models.postures import planted_accelerations, step_posture

from . import LegendItem, Number, Output, Plot, select, slider

TITLE = "ZMP, CoP and the imaginary ZMP of a biped"

_PUSH_COLOR = 0x9467BD
_G = G


def controls(params: dict) -> list:
    """The controls of the ZMP, CoP and imaginary ZMP of the 14-link seed biped (seed 000, 27.1): the
    support, the step and the lifted foot, the trunk's two angles (rad), the trunk and stance-ankle
    accelerations (rad/s²) and the push at the chest (N)."""
    return [
        select("support", "support", [("double", "double: both feet on the ground"),
                                      ("single", "single: on the right foot")], "double", group="support"),
        slider("step", "step: left foot ahead by", -0.5, 0.6, 0.0, step=0.01, unit="m", group="posture",
               help="a sagittal step, both soles flat (legs solved by inverse kinematics)"),
        slider("shift", "pelvis from the right foot (0) to the left (1)", 0.0, 1.0, 0.5, step=0.05,
               group="posture"),
        slider("lift", "left foot lifted by", 0.0, 0.15, 0.0, step=0.005, unit="m", group="posture"),
        slider("trunk_pitch", "trunk, sagittal $q_9$ (+ leans back)", -0.8, 0.8, 0.0, step=0.01,
               unit="rad", group="posture"),
        slider("trunk_roll", "trunk, frontal $q_{10}$ (+ leans right)", -1.2, 1.2, 0.0, step=0.01,
               unit="rad", group="posture"),
        slider("acc_pitch", "trunk, sagittal $\\ddot q_9$", -30.0, 30.0, 0.0, step=0.5, unit="rad/s²",
               group="accelerations (at rest, $\\dot q = 0$)"),
        slider("acc_roll", "trunk, frontal $\\ddot q_{10}$", -30.0, 30.0, 0.0, step=0.5, unit="rad/s²",
               group="accelerations (at rest, $\\dot q = 0$)"),
        slider("acc_ankle", "right ankle $\\ddot q_3$ (+ body tips back)", -10.0, 10.0, 0.0, step=0.1,
               unit="rad/s²", group="accelerations (at rest, $\\dot q = 0$)"),
        slider("push_x", "push $F_x$ at the trunk's mass centre", -300.0, 300.0, 0.0, step=5.0, unit="N",
               group="push"),
        slider("push_y", "push $F_y$ at the trunk's mass centre", -300.0, 300.0, 0.0, step=5.0, unit="N",
               group="push"),
    ]


def presets(params: dict) -> list:
    """Named starting points: standing, one foot, leaning, a step, a push, a throw."""
    return [
        ("stand", "standing on both feet", {"support": "double"}),
        ("one_foot", "the same posture on one foot: an IZMP", {"support": "single", "lift": 0.05}),
        ("lean", "on one foot, trunk leant over it", {"support": "single", "lift": 0.05, "trunk_roll": 0.8}),
        ("step", "a step: double support", {"support": "double", "step": 0.5, "shift": 0.5}),
        ("push", "a push from behind", {"support": "double", "push_x": 150.0}),
        ("throw", "on one foot, throwing the trunk forward",
         {"support": "single", "lift": 0.05, "trunk_roll": 0.8, "acc_pitch": -10.0}),
    ]


def _state(b, values: dict):
    """Posture (step IK + trunk angles), accelerations and the push, seed order."""
    base = b.neutral()
    base[b.index("trunk_sagittal")] = values["trunk_pitch"]
    base[b.index("trunk_frontal")] = values["trunk_roll"]
    q = step_posture(b, values["step"], values["shift"], 0.02, values["lift"], base=base)
    a = np.zeros(b.n)
    a[b.index("trunk_sagittal")] = values["acc_pitch"]
    a[b.index("trunk_frontal")] = values["acc_roll"]
    ankle = "stance_ankle" if "stance_ankle" in b.roles else "stance_ankle_sagittal"
    a[b.index(ankle)] = values["acc_ankle"]
    if values["support"] == "double" and values["lift"] == 0.0 and np.any(a):
        a = planted_accelerations(b, q, a)  # both feet stay on the ground: a closed chain
    trunk = b.roles["trunk_frontal"]
    X = b.link_placements(q)[f"link{trunk}"]
    point = X.act(-b.table.link(trunk).r_own)  # the trunk's mass centre, world
    f = np.array([values["push_x"], values["push_y"], 0.0])
    ext = [push(f"link{trunk}", f, point)] if np.any(f) else None
    return q, a, f, point, ext


def _top_view(r, com) -> Plot:
    data = []
    for name, corners in r.support.soles.items():
        c = np.vstack([corners, corners[:1]])
        data.append({"x": c[:, 1].tolist(), "y": c[:, 0].tolist(), "type": "scatter", "mode": "lines",
                     "name": "right sole" if name == "stance_sole" else "left sole",
                     "line": {"color": "#777", "width": 1}})
    v = np.vstack([r.support.vertices, r.support.vertices[:1]])
    data.append({"x": v[:, 1].tolist(), "y": v[:, 0].tolist(), "type": "scatter", "mode": "lines",
                 "name": "support polygon", "fill": "toself", "fillcolor": "rgba(44,160,44,0.18)",
                 "line": {"color": "#2ca02c", "width": 2}})
    z, c = r.zmp, r.cop
    data.append({"x": [c[1]], "y": [c[0]], "type": "scatter", "mode": "markers", "name": "CoP",
                 "marker": {"color": "#ff7f0e", "size": 18, "symbol": "circle-open", "line": {"width": 3}}})
    data.append({"x": [z[1]], "y": [z[0]], "type": "scatter", "mode": "markers",
                 "name": "ZMP" if r.inside else "imaginary ZMP",
                 "marker": {"color": "#1f77b4" if r.inside else "#e377c2", "size": 10}})
    data.append({"x": [com[1]], "y": [com[0]], "type": "scatter", "mode": "markers",
                 "name": "CoM projection", "marker": {"color": "#000", "size": 12, "symbol": "x-thin-open",
                                                      "line": {"width": 2, "color": "#000"}}})
    if not r.inside:
        data.append({"x": [c[1], z[1]], "y": [c[0], z[0]], "type": "scatter", "mode": "lines",
                     "name": f"d = {r.distance_outside:.3f} m", "line": {"color": "#e377c2", "dash": "dot"}})
    pts = np.vstack([v, [z[:2]], [com[:2]]])
    lo, hi = pts.min(axis=0) - 0.08, pts.max(axis=0) + 0.08
    return Plot("top", data, {
        "title": {"text": "Top view (x forward points up the page, y points left)"},
        "xaxis": {"title": {"text": "y [m]"}, "range": [float(hi[1]), float(lo[1])]},
        "yaxis": {"title": {"text": "x [m]"}, "range": [float(lo[0]), float(hi[0])],
                  "scaleanchor": "x", "scaleratio": 1},
        "legend": {"orientation": "h", "y": -0.2}, "height": 420,
    })


def _sweep(b, q, a, ext, support, current: float) -> Plot:
    acc = np.linspace(-30.0, 30.0, 61)
    A = np.repeat(a[None, :], acc.size, axis=0)
    A[:, b.index("trunk_sagittal")] = acc
    Q = np.repeat(q[None, :], acc.size, axis=0)
    batch = b.zmp_many(Q, np.zeros_like(Q), A, external=ext, support=support)
    margin = batch.margin
    return Plot("sweep", [
        {"x": acc.tolist(), "y": margin, "type": "scatter", "mode": "lines", "name": "balance margin",
         "line": {"color": "#2ca02c", "width": 3}},
        {"x": acc.tolist(), "y": batch.zmp[:, 0], "type": "scatter", "mode": "lines", "name": "ZMP x",
         "line": {"color": "#1f77b4", "dash": "dash"}},
        {"x": [current, current], "y": [float(np.nanmin(margin)), float(np.nanmax(batch.zmp[:, 0]))],
         "type": "scatter", "mode": "lines", "name": "now", "line": {"color": "#888", "dash": "dot"}},
    ], {
        "title": {"text": "Balance margin over the trunk's sagittal acceleration (negative: IZMP)"},
        "xaxis": {"title": {"text": "trunk acceleration q̈9 [rad/s²]"}},
        "yaxis": {"title": {"text": "margin, ZMP x [m]"}, "zeroline": True},
        "legend": {"orientation": "h", "y": -0.25}, "height": 360,
    })


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the ground reaction of
    :meth:`screwzmp.models.Biped.zmp` at rest (q̇ = 0): the ZMP (m), whether it is inside the support
    polygon, the imaginary ZMP when it is not, and the 3D scene."""
    from screwzmp import scenes
    from screwzmp.scenes import COLORS, css

    b = load_biped(params.get("model", "vukobratovic14"))
    q, a, f_push, p_push, ext = _state(b, values)
    com = b.com(q)
    fig = scenes.biped("biped", b, q, opacity=0.7)
    cmds = scenes.ground_plane("ground", None, size=1.2, center=(0.1, 0.135, 0.0), grid=0.1, opacity=0.35)
    cmds += list(fig) + scenes.com_marker("com", com)
    scale = scenes.Scale(newton=0.0007, newton_metre=0.004, width=0.012)
    if ext:
        v = 0.35 * f_push / np.linalg.norm(f_push)  # direction only: 0.35 m long, ending at the point
        cmds += scenes.arrow_glyph("push", p_push - v, v, width=0.03, color=_PUSH_COLOR)
    camera = scenes.viewer_style(grid=False, background="light") + scenes.camera_frame(
        np.vstack([scenes.biped_points(b, q), [[0.35, 0.4, 0.0], [-0.15, -0.1, 0.0], [0.0, 0.135, 1.85]]]),
        direction=(0.55, -1.4, 0.6), margin=0.9)
    legend = [
        LegendItem(css(COLORS["support"]), "support polygon"),
        LegendItem(css(COLORS["zmp"]), "ZMP (inside the polygon: it is the CoP)"),
        LegendItem(css(COLORS["izmp"]), "imaginary ZMP (outside)"),
        LegendItem(css(COLORS["cop"]), "CoP (never outside the polygon)"),
        LegendItem(css(COLORS["com"]), "centre of mass and its vertical"),
        LegendItem(css(COLORS["wrench"]), "ground reaction force, drawn through the ZMP"),
        LegendItem(css(COLORS["ground"]), "the floor $z = 0$ (grid: 0.1 m)"),
        LegendItem(css(_PUSH_COLOR), "the push (its direction; it acts at the arrow's tip)"),
    ]
    try:
        r = b.zmp(q, None, a, external=ext, support=values["support"])
    except ScrewZmpError as exc:
        return Output.no_answer(exc, cmds)  # the figure without support, ZMP, CoP, force
    cmds += scenes.support_polygon("support", r.support)
    cmds += scenes.zmp_marker("zmp", r.zmp, radius=0.022, visible=bool(r.inside))
    cmds += scenes.izmp_marker("izmp", r.zmp, radius=0.022, visible=not r.inside)
    cmds += scenes.cop_marker("cop", r.cop, radius=0.045)
    cmds += scenes.pure_force_glyph("grf", r.ground_wrench.force, r.zmp, scale)
    if not r.inside:  # the distance d from the CoP on the edge to the IZMP
        cmds += scenes.arrow_glyph("gap", r.cop + [0, 0, 0.01], r.zmp - r.cop, width=0.012,
                                   color=COLORS["izmp"])
    Rz = r.normal_force
    numbers = [
        Number("zmp", "ZMP (world)", r.zmp, "m", 3),
        Number("cop", "CoP (world)", r.cop, "m", 3),
        Number("com", "CoM (world)", com, "m", 3),
        Number("margin", "balance margin (+ inside, − outside)", r.margin, "m", 3),
        Number("distance", "distance $d$ of the ZMP outside the polygon", r.distance_outside, "m", 3),
        Number("unbalanced", "unbalanced moment $R_z d$", r.unbalanced_moment, "N·m", 1),
        Number("Rz", "normal force $R_z$", Rz, "N", 1),
        Number("ground_force", "ground reaction force $R$", r.ground_wrench.force, "N", 1),
        Number("unpowered", "torques the foot-edge joints need, $P_1, P_2$", r.torques[:2], "N·m", 1),
    ]
    plots = [_top_view(r, com)]
    if params.get("sweep", True):
        plots.append(_sweep(b, q, a, ext, r.support, values["acc_pitch"]))
    where = "both soles" if values["support"] == "double" else "the right sole"
    if r.inside:
        msg = (f"Balanced: the ZMP lies inside the support polygon ({where}), {r.margin * 100:.1f} cm "
               "from its nearest edge, and it **is** the centre of pressure.")
    else:
        msg = (f"Not balanced: the ZMP has left the support polygon ({where}) by $d$ = "
               f"{r.distance_outside * 100:.1f} cm. It is an **imaginary ZMP**; the CoP stays on the edge, "
               f"and the sole cannot supply the moment $R_z d$ = {r.unbalanced_moment:.1f} N·m: "
               "the body starts to rotate about that edge.")
    return Output(scene=cmds, numbers=numbers, plots=plots, legend=legend, message=msg, camera=camera)
