"""The ZMP from measured contacts (lesson 5): seed 002's general formula (A), (B) and its
double-support special case, next to the naive centre of pressure ``Σ p_i f_iz / Σ f_iz``.

``mode = "contacts"``: one foot; three contact forces measured at points of a rigid sole insert
(heel, two toe points) lying ``h`` above the ground (the ZMP height p_z = 0), each with the same
tangential force ``f_x`` and the heel with a measured moment ``τ_y``. (A), (B) account for the
lever ``(p_jz − p_z) f_jx`` and the moment; the naive CoP does not, so the two differ as soon as
``h f_x ≠ 0`` or ``τ_y ≠ 0``.

``mode = "double"``: two feet on the ground (p_Rz = p_Lz = p_z = 0), no contact moments: the
double-support formula ``p = (p_R f_Rz + p_L f_Lz)/(f_Rz + f_Lz)`` (seed 002 part 2, typos
corrected) equals (A), (B) whatever the tangential forces.

Every number comes from :mod:`screwzmp.zmp` (``zmp_from_contacts``, ``center_of_pressure``,
``double_support_zmp``, and ``explicit_zmp`` of the summed wrench as a check). params: none.
"""

from __future__ import annotations

import numpy as np

from screwzmp.errors import ScrewZmpError
from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import SOLE, center_of_pressure, double_support_zmp, explicit_zmp, zmp_from_contacts

from . import LegendItem, Number, Output, select, slider

TITLE = "Measured contacts → ZMP"

#: Contact points of one sole in the sole frame (x forward, y left), metres.
SINGLE = np.array([[-0.05, 0.0], [0.13, 0.035], [0.13, -0.035]])
#: Foot centres in double support (right, left), metres.
FEET = np.array([[0.04, -0.11], [0.04, 0.11]])
SCALE = dict(newton=0.0004, newton_metre=0.004, width=0.006)


def controls(params: dict) -> list:
    """The controls of the ZMP from measured contacts (seed 002 (A), (B)): the situation (one foot with three
    contacts, or double support), the three vertical forces f_1z, f_2z, f_3z (N), each tangential force
    f_jx (N), the height p_jz where the forces are measured (m) and the heel moment τ_1y (N·m)."""
    g = "contact forces (ground on foot)"
    return [
        select("mode", "situation", [("contacts", "one foot, three contacts"), ("double", "double support")],
               "contacts"),
        slider("f1", "$f_{1z}$: heel (double support: right foot)", 0, 600, 300, step=10, unit="N", group=g),
        slider("f2", "$f_{2z}$: left toe (double support: left foot)", 0, 600, 150, step=10, unit="N", group=g),
        slider("f3", "$f_{3z}$: right toe (one foot only)", 0, 600, 150, step=10, unit="N", group=g),
        slider("fx", "each $f_{jx}$", -100, 100, 40, step=5, unit="N", group=g),
        slider("h", "height $p_{jz}$", 0, 0.1, 0.04, step=0.005, unit="m",
               group="where the forces are measured"),
        slider("tau", "heel $\\tau_{1y}$", -20, 20, 0, step=0.5, unit="N·m",
               group="where the forces are measured"),
    ]


def presets(params: dict) -> list:
    """Named starting points: a normal stance, the lever of a high insert, double support."""
    return [
        ("normal", "all forces normal, measured on the ground", {"mode": "contacts", "fx": 0, "h": 0, "tau": 0}),
        ("lever", "friction measured 4 cm up", {"mode": "contacts", "fx": 60, "h": 0.04, "tau": 0}),
        ("double", "double support", {"mode": "double", "f1": 400, "f2": 200, "fx": 30}),
    ]


def _sole(center_xy) -> np.ndarray:
    x0, x1, y0, y1 = SOLE["x_min"], SOLE["x_max"], SOLE["y_min"], SOLE["y_max"]
    c = np.asarray(center_xy)
    return np.array([[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]]) + [c[0], c[1], 0.0]


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the ZMP of seed 002's
    formula beside the naive CoP Σ p_i f_iz / Σ f_iz (m), their gap, and the sole with the contact forces."""
    from screwzmp import scenes
    from screwzmp.scenes import COLORS, css
    from screwzmp.scenes.ground import cop_marker, ground_plane, point_marker, support_polygon, zmp_marker

    mode = values["mode"]
    scale = scenes.Scale(**SCALE)
    fx, h, tau = values["fx"], values["h"], values["tau"]
    if mode == "double":
        P = np.column_stack([FEET, np.zeros(2)])
        fz = np.array([values["f1"], values["f2"]])
        T = np.zeros((2, 3))
        soles = [_sole(FEET[0] - [0.04, 0]), _sole(FEET[1] - [0.04, 0])]
    else:
        P = np.column_stack([SINGLE, np.full(3, h)])
        fz = np.array([values["f1"], values["f2"], values["f3"]])
        T = np.zeros((3, 3))
        T[0, 1] = tau
        soles = [_sole([0.0, 0.0])]
    F = np.column_stack([np.full(len(fz), fx), np.zeros(len(fz)), fz])

    cmds = ground_plane("ground", Plane.horizontal(), size=0.6, grid=0.05)
    cmds += support_polygon("sole_a", soles[0])
    cmds += support_polygon("sole_b", soles[-1]) if len(soles) > 1 else []
    for i in range(3):
        if i < len(P) and fz[i] > 0:
            cmds += point_marker(f"contacts/p{i}", P[i], radius=0.006, color=COLORS["point"])
            cmds += scenes.pure_force_glyph(f"contacts/f{i}", F[i], P[i], scale)
    if mode == "contacts" and tau != 0:
        cmds += scenes.pure_moment_glyph("contacts/tau", T[0], P[0] + [0, 0, 0.03], scale)
    legend = [
        LegendItem(css(COLORS["support"]), "sole(s)"),
        LegendItem(css(COLORS["force"]), "measured contact forces $f_j$ at $p_j$"),
        LegendItem(css(COLORS["zmp"]), "ZMP, seed 002 (A), (B)"),
        LegendItem(css(COLORS["cop"]), "naive CoP $\\sum p_j f_{jz} / \\sum f_{jz}$"),
    ]
    if mode == "contacts" and tau != 0:
        legend.insert(2, LegendItem(css(COLORS["moment"]), "measured moment $\\tau_{1}$"))
    camera = scenes.viewer_style(grid=False, background="light") + scenes.camera_frame(
        [[-0.1, -0.14, 0.0], [0.18, 0.14, 0.0], [0.0, 0.0, 0.12]], direction=(0.9, -1.2, 0.9), margin=1.0)

    try:
        z = zmp_from_contacts(P, F, T, height=0.0)
        cop = center_of_pressure(P * [1, 1, 0], fz)
    except ScrewZmpError as exc:  # no load at all: the library says why
        return Output.no_answer(exc, cmds)  # the soles and forces; no ZMP, no CoP
    total = Wrench.total([Wrench.from_moment_about(f, t, p) for p, f, t in zip(P, F, T)])
    z15 = explicit_zmp(total, Plane.horizontal())
    cmds += zmp_marker("zmp", z)
    cmds += cop_marker("cop", cop)
    numbers = [
        Number("zmp", "ZMP by (A), (B) (world)", z, "m", 4),
        Number("cop", "naive CoP $\\sum p_j f_{jz}/\\sum f_{jz}$", cop, "m", 4),
        Number("gap", "$|$ZMP $-$ naive CoP$|$", float(np.linalg.norm(z - cop)), "m", 4),
        Number("eq15", "check: eq. 15 of the summed wrench", z15, "m", 4),
    ]
    if mode == "double":
        ds = double_support_zmp(P[0], F[0], P[1], F[1])
        numbers.insert(1, Number("double", "double-support formula", ds, "m", 4))
        msg = ("Both feet on the ground and no contact moments: the double-support formula, (A)-(B) "
               "and the CoP all agree, whatever the tangential forces.")
    elif abs(h * fx) > 0 or tau != 0:
        msg = (f"The forces are measured {h:.3f} m above the ground: each tangential force adds the "
               "lever term $-(p_{jz} - p_z) f_{jx}$ (and $\\tau_{1y}$ enters too), so the ZMP moves away "
               "from the naive CoP.")
    else:
        msg = "All forces normal, measured on the ground, no moments: the ZMP is the centre of pressure."
    return Output(scene=cmds, numbers=numbers, legend=legend, message=msg, camera=camera)
