"""More of the seeds' figures, redrawn from the library as 3D scenes (pure functions, no I/O).

Each function returns ``(scene, camera)``: the whole scene under ``/meshcat`` (declarative: the
same arguments give the same commands) and the camera/viewer commands for a page's first view.

* :func:`fig4a` — seed 001 Fig. 4a, DEC1: a pure force F decomposed into F′₁, F′₂ on two axes
  through one point of its line, in the plane they span (:func:`screwzmp.geometry.dec1`).
* :func:`fig4b` — Fig. 4b, DEC2: a pure moment M decomposed into M′₁, M′₂
  (:func:`screwzmp.geometry.dec2`).
* :func:`fig5` — Fig. 5, DEC3: a force F on (Δ) as the same force F′ on a parallel axis plus the
  moment M′ = −r ∧ F (:func:`screwzmp.geometry.dec3`).
* :func:`joint_map` — seed 000 Figs. 27.13-27.14 (the 14-link biped) and 27.22 (the 20-link
  one): the figure from its URDF, every joint's axis as an arrow labelled with its seed number,
  the unpowered foot-edge joints in pink.

The numbers of the seed 001 figures are our choice (the drawings carry none); the decompositions
are computed, not drawn by hand.
"""

from __future__ import annotations

import numpy as np

from screwzmp.geometry import Line, Wrench
from screwzmp.scenes.camera import camera_frame, viewer_style
from screwzmp.scenes.labels import label
from screwzmp.scenes.reference import reference_scale, screen_axes
from screwzmp.scenes.style import COLORS, Scale
from screwzmp.scenes.wrench import arrow_glyph, pure_force_glyph, pure_moment_glyph

__all__ = [
    "SEED_FIGURE_SCALE",
    "fig4a",
    "fig4b",
    "fig5",
    "figure_camera",
    "joint_axis_arrow",
    "joint_map",
]

#: reference lengths of the three decomposition figures: 10 N ↔ 0.1 m, 1 N·m ↔ 0.04 m
SEED_FIGURE_SCALE = Scale(newton=0.01, newton_metre=0.04, width=0.012)


_VIEW = (0.3, -1.0, 0.3)   # the figures lie mostly in the xz-plane: look from −y, a little from above


def _axis_line(path, point, direction, length=0.8, color=COLORS["axis"]):
    """A thin line (an axis is undirected: no arrow head) of ``length`` centred on ``point``."""
    from screwzmp.scenes.primitives import cylinder, material, mesh, place, segment_matrix

    d = np.asarray(direction, float) / np.linalg.norm(direction)
    a = np.asarray(point, float) - 0.5 * length * d
    return [mesh(f"{path}/line", cylinder(1.0, 0.0025), material(color)),
            place(f"{path}/line", segment_matrix(a, a + length * d))]


def _ends(point, direction, length=0.8):
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    return [np.asarray(point, float) - 0.5 * length * d, np.asarray(point, float) + 0.5 * length * d]


def _camera(points):
    """Frame the figure and leave room on the left for the reference scale."""
    pts = np.asarray(points, float)
    target = pts.mean(axis=0)
    along, up = screen_axes(target + np.asarray(_VIEW, float), target)
    span = float(np.ptp(pts, axis=0).max())
    ref_corner = target - 0.75 * span * along - 0.45 * span * up
    return viewer_style(grid=False) + camera_frame(np.vstack([pts, ref_corner]), direction=_VIEW, margin=1.0)


def _reference(points, scale: Scale):
    pts = np.asarray(points, float)
    target = pts.mean(axis=0)
    along, up = screen_axes(target + np.asarray(_VIEW, float), target)
    span = float(np.ptp(pts, axis=0).max())
    return reference_scale("reference", scale, origin=target - 0.75 * span * along - 0.4 * span * up,
                           along=along, up=up, length=0.1)


def fig4a():
    """DEC1 (seed 001 Fig. 4a): F = (0, 0, 30) N through p = (0, 0, 0); axes (Δ)′₁, (Δ)′₂ through p
    in the xz-plane at ±35° from the vertical."""
    from screwzmp.geometry import dec1

    s = SEED_FIGURE_SCALE
    p = np.zeros(3)
    F = np.array([10.0, 0.0, 30.0])
    d1 = np.array([np.sin(0.6), 0.0, np.cos(0.6)])
    d2 = np.array([-np.sin(0.3), 0.0, np.cos(0.3)])
    r = dec1(Wrench(F, np.cross(p, F)), Line(p, d1), Line(p, d2))
    f1, f2 = (np.asarray(c.force) for c in r.components)
    cmds = _axis_line("axes/delta", p, F) + _axis_line("axes/d1", p, d1, color=COLORS["normal"]) \
        + _axis_line("axes/d2", p, d2, color=COLORS["perp"])
    cmds += pure_force_glyph("F", F, p, s) + pure_force_glyph("F1", f1, p, s, color=COLORS["normal"]) \
        + pure_force_glyph("F2", f2, p, s, color=COLORS["perp"])
    # the parallelogram's other two sides, thin
    cmds += arrow_glyph("sides/a", s.newton * f1, s.newton * f2, width=0.002, color=0x999999)
    cmds += arrow_glyph("sides/b", s.newton * f2, s.newton * f1, width=0.002, color=0x999999)
    cmds += label("labels/F", f"F = {np.linalg.norm(F):.1f} N", s.newton * F * 1.08, COLORS["force"])
    cmds += label("labels/F1", f"F′₁ = {np.linalg.norm(f1):.1f} N", s.newton * f1 * 1.1, COLORS["normal"])
    cmds += label("labels/F2", f"F′₂ = {np.linalg.norm(f2):.1f} N", s.newton * f2 * 1.1, COLORS["perp"])
    cmds += label("labels/p", "p", p + [0.02, 0, -0.03])
    pts = [*_ends(p, F), *_ends(p, d1), *_ends(p, d2), s.newton * F * 1.15]
    return cmds + _reference(pts, s), _camera(pts), r


def fig4b():
    """DEC2 (seed 001 Fig. 4b): M = (0, 0, 3) N·m decomposed along two directions in the xz-plane
    (a moment's axes may be anywhere: only their directions count)."""
    from screwzmp.geometry import dec2

    s = SEED_FIGURE_SCALE
    M = np.array([1.0, 0.0, 3.0])
    d1 = np.array([np.sin(0.6), 0.0, np.cos(0.6)])
    d2 = np.array([-np.sin(0.3), 0.0, np.cos(0.3)])
    r = dec2(Wrench(np.zeros(3), M), d1, d2)
    m1, m2 = (np.asarray(c.moment) for c in r.components)
    o, o1, o2 = np.zeros(3), np.array([0.35, 0.0, 0.0]), np.array([-0.35, 0.0, 0.0])
    cmds = pure_moment_glyph("M", M, o, s) + pure_moment_glyph("M1", m1, o1, s, color=COLORS["normal"]) \
        + pure_moment_glyph("M2", m2, o2, s, color=COLORS["perp"])
    cmds += _axis_line("axes/delta", o, M, 0.6) + _axis_line("axes/d1", o1, d1, 0.6, COLORS["normal"]) \
        + _axis_line("axes/d2", o2, d2, 0.6, COLORS["perp"])
    ends = [*_ends(o, M, 0.6), *_ends(o1, d1, 0.6), *_ends(o2, d2, 0.6)]
    cmds += label("labels/M", f"M = {np.linalg.norm(M):.2f} N·m", o + [0.05, 0, 0.3], COLORS["moment"])
    cmds += label("labels/M1", f"M′₁ = {np.linalg.norm(m1):.2f} N·m", o1 + [0.05, 0, 0.3], COLORS["normal"])
    cmds += label("labels/M2", f"M′₂ = {np.linalg.norm(m2):.2f} N·m", o2 + [0.05, 0, 0.3], COLORS["perp"])
    pts = ends + [o + [0, 0, 0.35]]
    return cmds + _reference(pts, s), _camera(pts), r


def fig5():
    """DEC3 (seed 001 Fig. 5): F = (0, 0, 30) N on the axis through a = (0, 0, 0), moved to the
    parallel axis through b = (0.25, 0.1, 0.05): F′ = F there plus M′ = −r ∧ F, r = b − a
    (F and r need not be perpendicular)."""
    from screwzmp.geometry import dec3

    s = SEED_FIGURE_SCALE
    a = np.zeros(3)
    b = np.array([0.25, 0.1, 0.05])
    F = np.array([0.0, 0.0, 30.0])
    rr = b - a
    mdir = np.cross(rr, F)
    r = dec3(Wrench(F, np.cross(a, F)), Line(b, F), mdir)
    comp = {("force" if np.linalg.norm(c.force) > 0 else "moment"): c for c in r.components}
    Mp = np.asarray(comp["moment"].moment)
    cmds = _axis_line("axes/delta", a, F, 0.9) + _axis_line("axes/delta_f", b, F, 0.9, COLORS["normal"])
    cmds += pure_force_glyph("F", F, a, s) + pure_force_glyph("Fp", F, b, s, color=COLORS["normal"])
    mid = 0.5 * (a + b) + [0, 0, 0.15]
    cmds += pure_moment_glyph("Mp", Mp, mid, s)
    cmds += arrow_glyph("r", a, rr, width=0.006, color=COLORS["lever"])
    cmds += label("labels/F", "F on (Δ)", a + [0, -0.03, 0.32], COLORS["force"])
    cmds += label("labels/Fp", "F′ = F on the parallel axis", b + [0, -0.03, 0.32], COLORS["normal"])
    cmds += label("labels/Mp", f"M′ = −r ∧ F: {np.linalg.norm(Mp):.2f} N·m", mid + [0, 0, -0.1], COLORS["moment"])
    cmds += label("labels/r", "r", 0.5 * rr + [0, 0, -0.03], COLORS["lever"])
    pts = [*_ends(a, F, 0.9), *_ends(b, F, 0.9), mid + [0, 0, 0.25]]
    return cmds + _reference(pts, s), _camera(pts), r


def joint_axis_arrow(name: str, text: str, position, axis, view, length: float, color, *,
                     back: float = 0.0, label_at: float = 1.25, width: float = 0.01,
                     lift: float = 0.0) -> list:
    """A joint's axis as an arrow and a label ``text``; ``name`` is the pair (arrow path, label
    path). The axis (3,) is undirected, so it is drawn along the unit d that points towards the
    camera direction ``view`` (3,) — no label then hides in the body: from ``position - back·d``
    (m, world) over ``length·d``, the label at ``position + label_at·length·d``, raised by ``lift``
    m. Returns meshcat commands."""
    arrow_path, label_path = name
    d = np.asarray(axis, float) / np.linalg.norm(axis)
    if d @ view < 0:
        d = -d
    start = position if back == 0.0 else position - back * d
    cmds = arrow_glyph(arrow_path, start, length * d, width=width, color=color)
    at = position + label_at * length * d
    if lift:
        at = at + [0.0, 0.0, lift]
    return cmds + label(label_path, text, at, color)


def figure_camera(model, q, view, *, joints: bool = True, extra=None, margin: float = 1.05,
                  head: float = 0.25) -> list:
    """Viewer style and camera that frame the biped ``model`` at ``q`` seen along ``view`` (3,):
    its link points (with its joint positions when ``joints``), a head ``head`` m above the top
    point, and any ``extra`` points (k, 3) (m, world)."""
    from screwzmp.scenes.biped import biped_points

    body = biped_points(model, q)
    if joints:
        body = np.vstack([body, model.joint_positions(q)])
    body = np.vstack([body, [body[:, 0].mean(), body[:, 1].mean(), body[:, 2].max() + head]])
    if extra is not None:
        body = np.vstack([body, extra])
    return viewer_style(grid=False) + camera_frame(body, direction=tuple(view), margin=margin)


def joint_map(model, q=None, axis_length: float = 0.18, opacity: float = 0.45):
    """The biped ``model`` (:func:`screwzmp.models.load_biped`) in posture ``q`` (default upright),
    translucent, with every joint q1..qn as an arrow along its world axis from its position,
    labelled with its seed number; powered joints dark blue, the unpowered ones pink. Joints at
    one point (an ankle with two axes) fan out along their different axes."""
    from screwzmp.scenes.biped import biped

    q = np.zeros(model.n) if q is None else np.asarray(q, float)
    cmds = biped("biped", model, q, opacity=opacity)
    pos = model.joint_positions(q)
    ax = model.joint_axes(q)
    view = np.array([1.0, -0.9, 0.35])
    for k in range(model.n):
        col = COLORS["lever"] if model.powered[k] else COLORS["izmp"]
        cmds += joint_axis_arrow((f"joints/{k + 1}", f"labels/{k + 1}"), str(k + 1), pos[k], ax[k], view,
                                 axis_length, col)
    return cmds, figure_camera(model, q, view)


def fig27_3(model, push_ok: float = 60.0, push_tip: float = 130.0, height: float = 1.40, gap: float = 1.1):
    """Seed 000 Fig. 27.3 (with 27.2), the three relative positions of ZMP and CoP, on the 14-link
    ``model`` standing upright on both feet, side by side ``gap`` m apart along y:

    (a) a forward push of ``push_ok`` N at the chest (``height``): the ZMP inside the polygon, the
        CoP on it — the balanced case;
    (b) a push of ``push_tip`` N: the ZMP beyond the toes is imaginary (IZMP, pink), the CoP stays
        on the polygon's front edge, and ``R_z·d`` is the unbalanced moment (the arrow d from
        the CoP to the IZMP);
    (c) no push, on a pinpoint support 2 cm wide under the centre of mass (balletic locomotion):
        small, and balanced — ZMP and CoP coincide.

    Every point is the library's (:meth:`Biped.zmp` with the support analysis of
    :func:`screwzmp.models.support.assess`). Returns ``(scene, camera, results)`` with the three
    :class:`~screwzmp.models.multibody_zmp.ZmpResult`."""
    from screwzmp.models import push
    from screwzmp.models.support import SupportPolygon, assess
    from screwzmp.scenes.biped import biped
    from screwzmp.scenes.ground import cop_marker, ground_plane, izmp_marker, support_polygon, zmp_marker
    from screwzmp.scenes.primitives import frame_matrix, place

    q = np.zeros(model.n)
    com = model.com(q)
    pushes = [push("link10", [push_ok, 0, 0], [0, com[1], height]),
              push("link10", [push_tip, 0, 0], [0, com[1], height]), None]
    cmds, results = [], []
    scale = Scale(newton=0.001, newton_metre=0.004, width=0.014)
    titles = ["a) balanced: ZMP = CoP", "b) unbalanced: the IZMP, d outside", "c) a pinpoint support: ZMP = CoP"]
    for k, ext in enumerate(pushes):
        panel = f"panel{k}"
        cmds.append(place(panel, frame_matrix([k * gap, 0.0, 0.0])))
        if ext is None:
            r0 = model.zmp(q)
            z = r0.zmp
            sq = np.array([[-0.01, -0.01], [0.01, -0.01], [0.01, 0.01], [-0.01, 0.01]]) + z[:2]
            poly = SupportPolygon.from_points(sq)
            a = assess(poly, z, r0.ground_wrench.force)
            res = (r0, poly, a)
        else:
            r0 = model.zmp(q, external=[ext], support="double")
            res = (r0, r0.support, r0.assessment)
        results.append(res)
        r, poly, a = res
        z = np.asarray(r.zmp, float)
        f = np.asarray(r.ground_wrench.force, float)
        cmds += biped(f"{panel}/biped", model, q, opacity=0.35)
        cmds += ground_plane(f"{panel}/ground", None, size=0.8, center=(0.1, com[1], 0.0), grid=0.1, opacity=0.25)
        cmds += support_polygon(f"{panel}/support", poly.vertices)
        cop = np.asarray(a.cop, float)
        cmds += cop_marker(f"{panel}/cop", cop, radius=0.025)
        if a.inside:
            cmds += zmp_marker(f"{panel}/zmp", z, radius=0.014)
        else:
            cmds += izmp_marker(f"{panel}/izmp", z, radius=0.014)
            cmds += arrow_glyph(f"{panel}/d", cop + [0, 0, 0.01], z - cop, width=0.008, color=COLORS["izmp"])
            cmds += label(f"{panel}/labels/d", f"d = {a.distance_outside:.3f} m, R_z·d = {a.unbalanced_moment:.0f} N·m",
                          z + [0.0, 0, -0.12], COLORS["izmp"])
        # the ground's force where it can act: at the CoP
        cmds += pure_force_glyph(f"{panel}/R", f, cop, scale)
        if ext is not None:
            pf = np.asarray(ext.wrench.force, float)
            pp = np.array([0.0, com[1], height])
            cmds += arrow_glyph(f"{panel}/push", pp - scale.newton * 2 * pf, scale.newton * 2 * pf, width=0.012,
                                color=0x9467BD)
        cmds += label(f"{panel}/labels/title", titles[k], [-0.25, com[1], 1.95 - 0.12 * (k % 2)], COLORS["axis"])
    pts = np.array([[-0.35, com[1], -0.1], [2 * gap + 0.45, com[1], 2.0]])
    cam = viewer_style(grid=False) + camera_frame(pts, direction=(0.15, -1.0, 0.25), margin=1.0)
    return cmds, cam, results


def fig27_20(model, joint: str, q=None, zmp_point=(0.0, 0.0, 0.0)):
    """Seed 000 Fig. 27.20, the two-body model of the ZMP compensation by one joint (a: the hip,
    b: the ankle), on ``model`` in posture ``q`` (default upright): every other joint frozen, the
    upper body (everything ``joint`` carries: mass m, mass centre C, J_k* about the axis) turns
    about the joint's axis, at L from the nominal ZMP point O; ℓ = |kC|. Returns (commands,
    camera, :class:`~screwzmp.control.zmp_feedback.TwoBodyModel`)."""
    from screwzmp.control.zmp_feedback import two_body_of
    from screwzmp.scenes.biped import biped, biped_points
    from screwzmp.scenes.ground import point_marker, support_polygon, zmp_marker

    q = np.zeros(model.n) if q is None else np.asarray(q, float)
    tb = two_body_of(model, q, joint, zmp_point)
    k, c, o, a = tb.joint_point, tb.com, tb.zmp_point, tb.axis
    view = np.array([1.0, -0.9, 0.35])
    d = a if a @ view >= 0 else -a
    cmds = biped("biped", model, q, opacity=0.35)
    sole = np.asarray(model.table.sole.corners())[:, :2]
    cmds += support_polygon("sole", sole)
    cmds += arrow_glyph("axis", k - 0.2 * d, 0.4 * d, width=0.012, color=COLORS["lever"])
    cmds += label("labels/axis", f"k = {joint}", k + 0.3 * d, COLORS["lever"])
    cmds += arrow_glyph("ell", k, c - k, width=0.009, color=COLORS["cop"])
    cmds += label("labels/ell", "ℓ", k + 0.55 * (c - k) + 0.06 * d, COLORS["cop"])
    cmds += point_marker("C", c, radius=0.025, color=COLORS["com"])
    cmds += label("labels/C", "C (m, J*)", c + 0.08 * d, COLORS["com"])
    cmds += zmp_marker("O", o, radius=0.016)
    cmds += label("labels/O", "O", o - 0.08 * d, COLORS["zmp"])
    if np.linalg.norm(k - o) > 1e-6:
        cmds += arrow_glyph("L", o, k - o, width=0.009, color=COLORS["normal"])
        cmds += label("labels/L", "L", o + 0.5 * (k - o) - 0.08 * d, COLORS["normal"])
    body = np.vstack([biped_points(model, q), c, o])
    body = np.vstack([body, [body[:, 0].mean(), body[:, 1].mean(), body[:, 2].max() + 0.25]])
    cam = viewer_style(grid=False) + camera_frame(body, direction=tuple(view), margin=1.05)
    return cmds, cam, tb


def fig27_25(model, joints: dict, actuators: dict | None = None, q=None, axis_length: float = 0.18):
    """Seed 000 Fig. 27.25, the mechanism of the stability example redrawn: ``model`` (the 20-link
    biped) with only the joints of the analysis, renumbered — ``joints`` maps the seed's new
    numbers 1..9 to the model's joint names — each an arrow along its world axis labelled with
    its new number (and its actuator type from ``actuators``, number -> "M1"/"M2"); the
    unpowered one pink. Returns (commands, camera)."""
    from screwzmp.scenes.biped import biped

    q = np.zeros(model.n) if q is None else np.asarray(q, float)
    cmds = biped("biped", model, q, opacity=0.4)
    pos, ax = model.joint_positions(q), model.joint_axes(q)
    view = np.array([1.0, -0.9, 0.35])
    act = actuators or {}
    placed: list = []
    for new, name in sorted(joints.items()):
        i = model.index(name)
        col = COLORS["lever"] if model.powered[i] else COLORS["izmp"]
        text = f"{new}' ({name}{', ' + act[new] if new in act else ''})"
        # joints at one point (the trunk's two) get their labels one above the other
        same = sum(1 for p in placed if np.linalg.norm(p - pos[i]) < 0.01)
        placed.append(pos[i])
        cmds += joint_axis_arrow((f"joints/{new}", f"labels/{new}"), text, pos[i], ax[i], view, axis_length,
                                 col, label_at=1.3, lift=0.08 * same)
    return cmds, figure_camera(model, q, view)
