"""The ZMP from force sensors in the sole (lesson 5).

``sensor = "three"``: seed 000's three vertical force sensors A (heel, x = −d₂), B and C (front,
x = d₁, y = ±s) of Fig. 27.19, with this library's human-like layout
(:data:`screwzmp.zmp.HUMAN_LAYOUT`: d₁ = 0.12 m, d₂ = 0.06 m, s = 0.04 m). The ZMP is the CoP of
the three forces; eq. 27.39 gives its displacement from the nominal point 0 from the force
deviations ΔR from the balanced forces of the same total (those whose CoP is 0).

``sensor = "six"``: a 6-axis force/torque sensor whose origin lies ``dz`` above the sole (an ankle
sensor), axes parallel to the sole. It measures F and M about its own origin; the CoP on the sole
is ``((−M_y − F_x dz)/F_z, (M_x − F_y dz)/F_z)`` (seed 001 §VI-B, seed 002 (A),(B) with N = 1).
Leaving out the depth term ``F_x dz`` is the classic mistake; the widget shows both.
params: none.
"""

from __future__ import annotations

import numpy as np

from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import HUMAN_LAYOUT, SOLE, explicit_zmp, sensor_cop, three_sensor_deviation, three_sensor_zmp

from . import LegendItem, Number, Output, select, slider

TITLE = "Force sensors → ZMP"
SCALE = dict(newton=0.0004, newton_metre=0.004, width=0.006)


def controls(params: dict) -> list:
    """The controls of the ZMP from force sensors in the sole (seed 000, Fig. 27.19, eq. 27.39): the sensor
    (three vertical force sensors or one 6-axis sensor above the sole), the reactions R_A, R_B, R_C (N),
    or the 6-axis sensor's F_x, F_z (N), M_x, M_y (N·m) and its height dz (m)."""
    return [
        select("sensor", "sensor", [("three", "three force sensors A, B, C (seed 000)"),
                                    ("six", "one 6-axis sensor above the sole")], "three"),
        slider("ra", "$R_A$ (heel)", 0, 600, 300, step=10, unit="N", group="three sensors"),
        slider("rb", "$R_B$ (front, left)", 0, 600, 200, step=10, unit="N", group="three sensors"),
        slider("rc", "$R_C$ (front, right)", 0, 600, 100, step=10, unit="N", group="three sensors"),
        slider("fx", "$F_x$", -150, 150, 40, step=5, unit="N", group="6-axis sensor (ground on foot, sensor axes)"),
        slider("fz", "$F_z$", 50, 800, 600, step=10, unit="N", group="6-axis sensor (ground on foot, sensor axes)"),
        slider("mx", "$M_x$", -40, 40, 3, step=0.5, unit="N·m", group="6-axis sensor (ground on foot, sensor axes)"),
        slider("my", "$M_y$", -60, 60, -15, step=0.5, unit="N·m", group="6-axis sensor (ground on foot, sensor axes)"),
        slider("dz", "height $dz$", 0, 0.12, 0.08, step=0.005, unit="m",
               group="6-axis sensor (ground on foot, sensor axes)"),
    ]


def _sole() -> np.ndarray:
    x0, x1, y0, y1 = SOLE["x_min"], SOLE["x_max"], SOLE["y_min"], SOLE["y_max"]
    return np.array([[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]], dtype=float)


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the ZMP (m) of the
    readings (the CoP of the three forces, or :func:`screwzmp.zmp.sensor_cop`), its displacement from the
    nominal point and the sole's drawing."""
    from screwzmp import scenes
    from screwzmp.scenes import COLORS, css
    from screwzmp.scenes.ground import cop_marker, ground_plane, point_marker, support_polygon, zmp_marker

    scale = scenes.Scale(**SCALE)
    cmds = ground_plane("ground", Plane.horizontal(), size=0.45, grid=0.05)
    cmds += support_polygon("sole", _sole())
    camera = scenes.viewer_style(grid=False, background="light") + scenes.camera_frame(
        [[-0.09, -0.06, 0.0], [0.2, 0.06, 0.0], [0.0, 0.0, 0.14]], direction=(0.9, -1.2, 0.9), margin=1.0)
    legend = [LegendItem(css(COLORS["support"]), "sole (0.24 m × 0.10 m)"),
              LegendItem(css(COLORS["zmp"]), "ZMP")]
    L = HUMAN_LAYOUT
    if values["sensor"] == "three":
        R = np.array([values["ra"], values["rb"], values["rc"]])
        pos = L.positions()
        for i, name in enumerate("ABC"):
            cmds += point_marker(f"sensors/{name}", pos[i], radius=0.007, color=COLORS["point"])
            if R[i] > 0:
                cmds += scenes.pure_force_glyph(f"forces/{name}", [0, 0, R[i]], pos[i], scale)
            cmds += scenes.label(f"labels/{name}", name, pos[i] + [0, 0.012, 0.012])
        z = three_sensor_zmp(*R, layout=L)
        Rz = float(R.sum())
        nominal = Rz * np.array([L.d1, L.d2 / 2, L.d2 / 2]) / (L.d1 + L.d2)  # CoP at 0
        dev = three_sensor_deviation(*(R - nominal), Rz, layout=L)
        cmds += zmp_marker("zmp", z)
        legend.insert(1, LegendItem(css(COLORS["force"]), "vertical forces $R_A, R_B, R_C$"))
        numbers = [
            Number("zmp", "ZMP (sole frame, origin = nominal point 0)", z, "m", 4),
            Number("Rz", "$R_z = R_A + R_B + R_C$", Rz, "N", 1),
            Number("nominal", "balanced forces of the same $R_z$ ($R_A^0, R_B^0, R_C^0$)", nominal, "N", 1),
            Number("deviation", "eq. 27.39: $(\\Delta x, \\Delta y)$ from $\\Delta R$", dev[:2], "m", 4),
            Number("layout", "layout $d_1, d_2, s$", [L.d1, L.d2, L.s], "m", 3),
        ]
        msg = ("The ZMP of three vertical forces is their centre of pressure; eq. 27.39 gives the same "
               "point as a displacement from the nominal point 0.")
        return Output(scene=cmds, numbers=numbers, legend=legend, message=msg, camera=camera)

    F = np.array([values["fx"], 0.0, values["fz"]])
    M = np.array([values["mx"], values["my"], 0.0])
    dz = values["dz"]
    origin = np.array([0.0, 0.0, dz])
    cop = sensor_cop(F, M, dz=dz) + origin  # sensor axes = world axes, origin dz above the sole
    naive = np.array([-M[1] / F[2], M[0] / F[2], 0.0])
    measured = Wrench.from_moment_about(F, M, origin)  # M about the sensor origin -> about O
    z15 = explicit_zmp(measured, Plane.horizontal())
    cmds += point_marker("six/origin", origin, radius=0.01, color=COLORS["point"])
    cmds += scenes.wrench_glyph("six/wrench", measured, scale, near=origin)
    cmds += scenes.label("six/label", "sensor", origin + [0, 0.02, 0.02])
    cmds += zmp_marker("zmp", cop)
    cmds += cop_marker("cop_naive", naive, color=0x999999)
    legend += [LegendItem(css(COLORS["point"]), "sensor origin, $dz$ above the sole"),
               LegendItem(css(COLORS["wrench"]), "measured wrench (its screw axis)"),
               LegendItem("#999999", "$-M_y/F_z$ without the depth term (wrong)")]
    numbers = [
        Number("cop", "CoP with the depth term (world)", cop, "m", 4),
        Number("naive", "without it: $(-M_y/F_z, M_x/F_z)$", naive[:2], "m", 4),
        Number("error", "error of leaving it out, $F_x dz/F_z$", float(np.linalg.norm(cop - naive)), "m", 4),
        Number("eq15", "check: eq. 15 in the sole frame", z15, "m", 4),
    ]
    msg = (f"The sensor measures its moment {dz:.3f} m above the sole: moving it down to the sole adds "
           "$-F_x\\,dz$ to $-M_y$.")
    return Output(scene=cmds, numbers=numbers, legend=legend, message=msg, camera=camera)
