"""ZMP, CoP and the imaginary ZMP of a real humanoid (lesson 10; seed 000, 27.1): Talos or the
Unitree G1 of example-robot-data, posed in 3D.

The learner squats the robot (knees bent, feet planted), leans it forward or back about the
ankles, lifts its right foot, pushes its torso, and may put the squat in motion (one squat of
period T: the body accelerates, the ZMP and the normal force change). The library
(:class:`screwzmp.humanoids.Humanoid`) gives the ground wrench (pinocchio RNEA on the free-flyer
model; the centroidal-momentum route beside it), the ZMP, and judges it against the support
polygon of the soles on the floor (from the feet's collision geometry): inside → CoP = ZMP,
outside → imaginary ZMP, the CoP on the nearest edge, the unbalanced moment R_n·d.

Scene: the robot (decimated URDF meshes), the support polygon (green), each sole's contact patch,
the ZMP (blue) or IZMP (pink), the CoP (orange), the CoM with its plumb line, the ground
reaction as a screw, the push (purple arrow). Plot: the top view.

params: ``robot`` (default ``"talos"``; the learner may switch to ``"g1"``).
"""

from __future__ import annotations

import numpy as np

from screwzmp import scenes
from screwzmp.constants import G
from screwzmp.errors import ScrewZmpError
from screwzmp.humanoids import HUMANOIDS, load_humanoid
from screwzmp.humanoids.postures import _offsets, pitch_joints, plant, squat_motion
from screwzmp.models import push
from screwzmp.scenes.humanoid import humanoid, humanoid_zmp_scene
from screwzmp.scenes.style import COLORS, css

from . import LegendItem, Number, Output, Plot, checkbox, select, slider

TITLE = "A real humanoid: squat, lean, push"

_PUSH_COLOR = 0x9467BD
_PERIOD = 1.2


def controls(params: dict) -> list:
    """The controls of the ZMP, CoP and imaginary ZMP of a real humanoid (Talos, Unitree G1): the robot, the
    squat depth, the lean about the ankles (rad), one foot lifted, a squat in motion and its phase, the
    push at the torso (N)."""
    return [
        select("robot", "robot", [(n, HUMANOIDS[n].title.split(" (")[0]) for n in HUMANOIDS],
               params.get("robot", "talos"), group="robot"),
        slider("squat", "squat: knees bent by", 0.0, 0.8, 0.0, step=0.02, unit="rad", group="posture"),
        slider("lean", "lean forward about the ankles", -0.2, 0.3, 0.0, step=0.01, unit="rad",
               group="posture"),
        checkbox("one_foot", "lift the right foot", False, group="posture"),
        checkbox("moving", "squat in motion (one squat in 1.2 s)", False, group="motion",
                 help="the squat slider is then the depth; the phase slider the instant"),
        slider("phase", "instant of the squat", 0.0, 1.0, 0.25, step=0.05, unit="× T", group="motion"),
        slider("push_x", "push on the torso, $F_x$", -200.0, 200.0, 0.0, step=5.0, unit="N", group="push"),
        slider("push_y", "push on the torso, $F_y$", -200.0, 200.0, 0.0, step=5.0, unit="N", group="push"),
    ]


def presets(params: dict) -> list:
    """Named starting points: standing, squatting, leaning, leaning too far, a push, one foot, going down,
    the bottom."""
    return [
        ("stand", "standing (half sitting)", {}),
        ("squat", "a deep squat", {"squat": 0.7}),
        ("lean", "leaning forward: the ZMP runs to the toes", {"lean": 0.1}),
        ("too_far", "leaning too far: an imaginary ZMP", {"lean": 0.25}),
        ("push", "a push from behind", {"push_x": 60.0}),
        ("one_foot", "on one foot: an imaginary ZMP", {"one_foot": True}),
        ("down", "squatting down fast", {"squat": 0.6, "moving": True, "phase": 0.15}),
        ("bottom", "at the bottom of a fast squat", {"squat": 0.6, "moving": True, "phase": 0.5}),
    ]


def _torso(h) -> str:
    return "torso_2_link" if "torso_2_link" in h.link_placements(h.reference) else "torso_link"


def _state(h, values):
    depth, lean_a = values["squat"], values["lean"]
    v = a = None
    if values["moving"] and depth > 0:
        n = 61
        t, Q, V, A = squat_motion(h, depth, _PERIOD, n)
        k = int(round(values["phase"] * (n - 1)))
        q, v, a = Q[k], V[k], A[k]
        if lean_a:
            # the same lean on top of the moving squat (a static offset of the ankles)
            q = _lean_on(h, q, lean_a)
    else:
        q = _offsets(h, -depth / 2, depth, -depth / 2 - lean_a)
    if values["one_foot"]:
        hip, knee, _ = pitch_joints(h)["right"]
        q = q.copy()
        q[h._jq[hip]] -= 0.5
        q[h._jq[knee]] += 0.8
        q = plant(h, q, "left")
    return q, v, a


def _push(h, q, values):
    """The push of the lab on the torso: its point (0.25 m above the torso frame), its force and
    the external-force list for :meth:`Humanoid.zmp` (None without a push)."""
    f = np.array([values["push_x"], values["push_y"], 0.0])
    torso = _torso(h)
    point = h.frame_placement(q, torso).translation + np.array([0.0, 0.0, 0.25])
    return point, f, ([push(torso, f, point)] if np.any(f) else None)


def _lean_on(h, q, angle):
    q = q.copy()
    for side in ("left", "right"):
        q[h._jq[pitch_joints(h)[side][2]]] -= angle
    return plant(h, q, "left")


def _top(h, q, r) -> Plot:
    data = []
    for side, pts in h.sole_points(q).items():
        c = np.vstack([pts, pts[:1]])
        data.append({"x": c[:, 1].tolist(), "y": c[:, 0].tolist(), "type": "scatter", "mode": "lines",
                     "name": f"{side} sole", "line": {"color": css(COLORS[side]), "width": 1}})
    v = np.vstack([r.support.vertices, r.support.vertices[:1]])
    data.append({"x": v[:, 1].tolist(), "y": v[:, 0].tolist(), "type": "scatter", "mode": "lines",
                 "name": "support polygon", "fill": "toself", "fillcolor": "rgba(44,160,44,0.18)",
                 "line": {"color": "#2ca02c", "width": 2}})
    z, c = r.zmp, np.asarray(r.cop)
    data.append({"x": [c[1]], "y": [c[0]], "type": "scatter", "mode": "markers", "name": "CoP",
                 "marker": {"color": "#ff7f0e", "size": 18, "symbol": "circle-open", "line": {"width": 3}}})
    data.append({"x": [z[1]], "y": [z[0]], "type": "scatter", "mode": "markers",
                 "name": "ZMP" if r.inside else "imaginary ZMP",
                 "marker": {"color": "#1f77b4" if r.inside else "#e377c2", "size": 10}})
    data.append({"x": [r.com[1]], "y": [r.com[0]], "type": "scatter", "mode": "markers",
                 "name": "CoM projection", "marker": {"color": "#000", "size": 12, "symbol": "x-thin-open",
                                                      "line": {"width": 2, "color": "#000"}}})
    pts = np.vstack([v, [z[:2]], [r.com[:2]]])
    lo, hi = pts.min(axis=0) - 0.06, pts.max(axis=0) + 0.06
    return Plot("top", data, {
        "title": {"text": "Top view (x forward points up the page, y points left)"},
        "xaxis": {"title": {"text": "y [m]"}, "range": [float(hi[1]), float(lo[1])]},
        "yaxis": {"title": {"text": "x [m]"}, "range": [float(lo[0]), float(hi[0])],
                  "scaleanchor": "x", "scaleratio": 1},
        "legend": {"orientation": "h", "y": -0.2}, "height": 400,
    })


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the ZMP (m) from
    pinocchio's dynamics, whether it is inside the support polygon, the normal force (N), the imaginary
    ZMP when outside, and the robot in 3D."""
    h = load_humanoid(values["robot"])
    q, v, a = _state(h, values)
    robot = scenes.ground_plane("floor", None, size=1.4, grid=0.1) + humanoid("robot", h, q, opacity=0.55)
    point, f, ext = _push(h, q, values)
    top = 1.75 if h.name == "talos" else 1.3
    # from the robot's right, a little in front and above: a lean, a push from behind and the
    # ZMP running to the toes are seen in profile, the support polygon from above
    cam = scenes.viewer_style(grid=False) + scenes.camera_frame(
        [[-0.4, -0.3, 0.0], [0.4, 0.3, top]], direction=(0.3, -1.0, 0.4), margin=0.85)
    try:
        r = h.zmp(q, v, a, contact="auto", external=ext)
    except ScrewZmpError as exc:
        return Output.no_answer(exc, robot)
    w2 = h.ground_wrench_centroidal(q, v, a, external=ext)
    scene = robot + humanoid_zmp_scene("analysis", h, q, r)
    if ext:
        # 1 m per 250 N on the push's line of action, its tip just outside the torso, before the
        # pushed point (a force slides along its line; drawn up to the point, the arrow would be
        # inside the torso): Talos' torso is ~0.4 m deep, G1's ~0.15 m
        tip = point - (0.22 if h.name == "talos" else 0.1) * f / np.linalg.norm(f)
        scene += scenes.arrow_glyph("push", tip - f / 250.0, f / 250.0, width=0.02, color=_PUSH_COLOR)
    W = h.total_mass * G
    numbers = [
        Number("zmp", "ZMP (world)" if r.inside else "imaginary ZMP (world)", r.zmp[:2].tolist(), "m", 3),
        Number("cop", "CoP (world)", np.asarray(r.cop)[:2].tolist(), "m", 3),
        Number("margin", "balance margin (− outside)", float(r.margin), "m", 3),
        Number("normal", "normal force $R_n$ / weight $mg$", float(r.normal_force / W), "", 3),
        Number("com", "CoM (world)", r.com.tolist(), "m", 3),
        Number("routes", "RNEA − centroidal route, |Δm_O|",
               float(np.linalg.norm(r.ground_wrench.moment - w2.moment)), "N·m", 2),
    ]
    if not r.inside:
        numbers.append(Number("unbalanced", "unbalanced moment $R_n d$", float(r.unbalanced_moment), "N·m", 1))
    mode = "double support (both soles)" if r.support.mode == "double" else "single support (left sole)"
    msg = (f"{h.name}: {mode}; " + ("the ZMP is inside the support polygon: the CoP is the ZMP."
                                     if r.inside else
                                     f"the ZMP would be {r.distance_outside:.3f} m outside: it is an "
                                     "imaginary ZMP, the CoP sits on the edge and the robot starts to tip."))
    legend = [LegendItem(css(COLORS["support"]), "support polygon"),
              LegendItem(css(COLORS["zmp"]), "ZMP"), LegendItem(css(COLORS["izmp"]), "imaginary ZMP"),
              LegendItem(css(COLORS["cop"]), "CoP"), LegendItem(css(COLORS["com"]), "CoM and plumb line"),
              LegendItem(css(COLORS["wrench"]), "ground reaction (screw)"),
              LegendItem(css(_PUSH_COLOR), "push")]
    return Output(scene=scene, numbers=numbers, plots=[_top(h, q, r)], legend=legend, message=msg,
                  camera=cam)
