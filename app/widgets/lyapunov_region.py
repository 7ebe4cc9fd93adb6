"""One decoupled subsystem, its Lyapunov function and its region (lesson 9; seed 000, eqs.
27.62-27.71, 27.82-27.85).

The learner picks a control law, a subsystem of the nine-DOF sagittal biped (S1..S7 powered
joints, S8* the composite of the unpowered foot-edge joint q2 and the stance ankle q4), the
design degree p of the powered joints' local loops (poles -p·(1, 1.3, 1.6), designed on the
26-state loop), the allowed deviation of its joint and the acceleration bound Ω_max. The
library (:func:`screwzmp.stability.analyse`, no sampling) gives the decoupled closed loop Ã_i,
its poles and stability degree Π_i (27.82), H_i of eq. 27.70 as chosen for the test (the
balanced or the modal solve, whichever makes G's Perron root smallest), its condition number
with each state in its own scale, the certified decay rate of V_i and the level V_io of the
largest region X̃_i = {V_i ≤ V_io} inside the limits (27.71), with the largest angle and
angular velocity it contains (rad, rad/s).

Plots: the shadow of the level sets V_i = ¼, ½, ¾, 1 × V_io on the plane (Δq, Δq̇) of the joint
(for S8*: of the unpowered joint), the allowed-deviation lines, and the decoupled trajectory from
the point of X̃_i with the largest angle; V_i(t)/V_io with its bound e^{-Π t}. 3D: the biped,
the subsystem's joints marked, its posture deflected by the trajectory at the time slider
(×10, so that a few hundredths of a radian can be seen).

params: none.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.linalg import expm

from screwzmp.stability import seed_example as se

from . import LegendItem, Number, Output, Plot, select, slider

TITLE = "A decoupled subsystem and its Lyapunov region"

_NAMES = [
    ("1", "S1 stance knee q5 (M1)"),
    ("2", "S2 stance hip q6 (M2)"),
    ("3", "S3 swing hip q11 (M2)"),
    ("4", "S4 swing knee q12 (M1)"),
    ("5", "S5 swing ankle q13 (M1)"),
    ("6", "S6 trunk frontal q16 (M2)"),
    ("7", "S7 trunk sagittal q15 (M2)"),
    ("8", "S8* unpowered q2 + stance ankle q4 (M1)"),
]
_MAGNIFY = 10.0
_SUB = "#1f77b4"
_LIMIT = "#d62728"


def controls(params: dict) -> list:
    """The controls of one decoupled subsystem and its region (seed 000, eqs. 27.62-27.71): the subsystem
    (S1..S8*), the control law (1, 2 or 3), the design degree p of the powered loops (1/s), the allowed
    deviation Δq_max (rad), the acceleration bound Ω_max (rad/s²) and the shown time as a fraction of the
    horizon."""
    return [
        select("sub", "subsystem", _NAMES, "1", group="subsystem"),
        select("law", "control law", [("1", "1: local + force + ZMP feedback"),
                                       ("2", "2: local + ZMP feedback"), ("3", "3: local only")],
               "1", group="subsystem"),
        slider("omega", "design degree $p$ of the powered loops", 10.0, 300.0, 100.0, step=5.0,
               unit="1/s", group="local control"),
        slider("dev", "allowed deviation $\\Delta q_{max}$ (S8*: of $q_2$)", 0.002, 0.1, 0.03,
               step=0.001, unit="rad", group="region"),
        slider("omega_max", "acceleration bound $\\Omega_{max}$", 0.5, 10.0, 5.0, step=0.5,
               unit="rad/s²", group="region"),
        slider("time", "time $t$, as a fraction of the plotted horizon", 0.0, 1.0, 0.0, step=0.01, group="scrub",
               play=4.0),
    ]


def presets(params: dict) -> list:
    """Named starting points: the knee, the hip, the composite S8*."""
    return [
        ("knee", "the stance knee with the seed's limit ±0.044 rad",
         {"sub": "1", "dev": 0.044, "omega": 100.0, "omega_max": 5.0}),
        ("hip", "the stance hip (M2): a softer motor", {"sub": "2", "dev": 0.0422, "omega": 100.0}),
        ("composite", "the composite subsystem, pendulum limit ±0.01 rad",
         {"sub": "8", "dev": 0.01, "omega": 100.0, "omega_max": 5.0}),
    ]


@lru_cache(maxsize=64)
def _analysis(law: int, sub: int, degree: float, dev: float, omega_max: float):
    from screwzmp.stability import analyse

    devs = list(se.DEVIATIONS_PRINTED)
    if sub == 8:
        devs[7] = (dev, devs[7][1])
    else:
        devs[sub - 1] = dev
    # one subsystem per joint (the seed's decomposition): each subsystem's own region
    r = analyse(laws=[law], powered_degree=degree, deviations=devs, omega_max=omega_max, samples=0,
                groups="seed", decomposition="loaded")
    return r.law(law).subsystems[sub - 1]


def _shadow(H, V0, idx):
    """Boundary (2, 200) of the projection of {xᵀHx ≤ V0²} on the coordinates idx."""
    S = np.linalg.inv(H)[np.ix_(idx, idx)]
    L = np.linalg.cholesky(S)
    th = np.linspace(0, 2 * np.pi, 200)
    return V0 * (L @ np.vstack([np.cos(th), np.sin(th)]))


def _free_response(A: np.ndarray, x0: np.ndarray, t: np.ndarray) -> np.ndarray:
    """x(t_k) = e^{A t_k} x0 (shape (len(t), n)) on the uniform grid ``t`` starting at 0: one
    matrix exponential Φ = e^{A Δt}, then x_{k+1} = Φ x_k (exact on the grid)."""
    phi = expm(A * (t[1] - t[0]))
    X = np.empty((len(t), len(x0)))
    X[0] = x0
    for k in range(1, len(t)):
        X[k] = phi @ X[k - 1]
    return X


def _biped_scene(s, sub: int, deflection: np.ndarray, color: int) -> tuple[list, list]:
    """The biped with the subsystem's joints marked (colour ``color``) and deflected by
    ``deflection`` (rad, one per angle of the subsystem, magnified ×10), and the camera."""
    from screwzmp import scenes
    from screwzmp.models import load_biped

    biped = load_biped("vukobratovic20")
    q = biped.neutral()
    for j, d in zip(s.joints, deflection):
        q[biped.index(j)] += _MAGNIFY * d
    cmds = list(scenes.biped("biped", biped, q, opacity=0.9))
    cmds += scenes.biped("ghost", biped, biped.neutral(), opacity=0.15, color=0x999999)
    pos = biped.joint_positions(q)
    for j in s.joints:
        cmds += scenes.point_marker(f"joints/{j}", pos[biped.index(j)], radius=0.035, color=color)
    cmds += scenes.label("joints/label", f"S{sub}{'*' if s.composite else ''}",
                         pos[biped.index(s.joints[-1])] + [0, -0.15, 0.05])
    camera = scenes.viewer_style(grid=True, background="light") + scenes.camera_frame(
        # biped_points are the joints: add the top of the head so that it is not cut off
        np.vstack([scenes.biped_points(biped, biped.neutral()), [[0.0, 0.135, 1.8]]]),
        direction=(0.35, -1.0, 0.3), margin=1.2)
    return cmds, camera


def _unstable(rep, sub: int, law: int, dev: float, time: float) -> Output:
    """The answer when the subsystem's decoupled loop Ã_i has a pole with Re σ ≥ 0: no H_i solves
    eq. 27.70 (Ã_iᵀH + HÃ_i = −G needs Ã_i Hurwitz), so there is no region; the plot shows the
    decoupled loop leaving a small deviation along its unstable mode instead (x0 = Re v of the
    eigenvector v of the pole with the largest real part σ + iω, so Δq(t) = e^{σt}·Re(e^{iωt} v_q)
    under the envelope e^{σt}|v_q|), and the joints are drawn red."""
    s = rep.subsystem
    A = rep.A_cl
    a = s.angle_index[0]
    growth = max(-rep.pole_degree, 1e-3)  # max Re σ (1/s)
    lam, vecs = np.linalg.eig(A)
    v = vecs[:, int(np.argmax(lam.real))]
    v = v / v[a] if abs(v[a]) > 1e-12 else v / np.max(np.abs(v))  # v_q = 1: Δq(0) = x0[a]
    # three e-foldings, and at least one and a half turns of an oscillating unstable mode
    omega_d = float(np.max(np.abs(rep.poles[rep.poles.real >= 0].imag), initial=0.0))
    turns = 1.5 * 2 * np.pi / omega_d if omega_d > 0 else 0.0
    t = np.linspace(0.0, min(max(3.0 / growth, turns), 5.0), 300)
    x0 = 0.1 * dev * v.real
    X = _free_response(A, x0, t)
    env = 0.1 * dev * abs(v[a]) * np.exp(growth * t)
    k_now = int(np.clip(round(time * (len(t) - 1)), 0, len(t) - 1))
    joint = s.joints[0]
    shown = np.clip(X[k_now, list(s.angle_index)], -0.05, 0.05)  # the figure stays readable
    cmds, camera = _biped_scene(s, sub, shown, 0xD62728)
    grow = Plot("grow", [
        {"x": t, "y": X[:, a], "type": "scatter", "mode": "lines", "name": f"Δ{joint}(t)",
         "line": {"color": _LIMIT, "width": 3}},
        {"x": t, "y": env, "type": "scatter", "mode": "lines",
         "name": "envelope ±e^(σt)", "line": {"color": "#444", "dash": "dash"}},
        {"x": t, "y": -env, "type": "scatter", "mode": "lines", "showlegend": False,
         "line": {"color": "#444", "dash": "dash"}},
        {"x": [t[k_now]] * 2, "y": [float(X[:, a].min()), float(X[:, a].max())], "type": "scatter",
         "mode": "lines", "showlegend": False, "line": {"color": "#aaa", "dash": "dot"}},
    ], {
        "title": {"text": f"The decoupled loop of {s.name.split()[0]} is unstable: a deviation "
                          f"of {x0[a]:.2g} rad along its unstable mode grows as e^(σt), σ = {growth:.2f} 1/s"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": f"Δ{joint} [rad]"}},
        "legend": {"orientation": "h", "y": -0.25}, "height": 320,
    })
    numbers = [
        Number("poles", "closed-loop poles, real parts", np.sort(rep.poles.real), "1/s", 2),
        Number("Pi", "max Re σ of $\\tilde A_i$ (positive: unstable)", -rep.pole_degree, "1/s", 3),
    ]
    msg = (f"{s.name}, law {law}: the decoupled closed loop $\\tilde A_i$ has a pole with real part "
           f"{-rep.pole_degree:+.2f} 1/s ≥ 0, so no Lyapunov function exists (eq. 27.70 needs every "
           "pole in the left half-plane) and there is no region $\\tilde X_i$ to draw. Raise the "
           "design degree $p$ of the local loops.")
    legend = [LegendItem(_LIMIT, "the subsystem's joints (3D; deflection ×10), and Δq(t)")]
    return Output(scene=cmds, camera=camera, numbers=numbers, plots=[grow], legend=legend,
                  message=msg)


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the subsystem's
    closed-loop poles, Π and its decay rate, the level sets of V with the region it proves (V0, the
    reachable deviation), V's decay over time, and the biped with the subsystem's joints."""
    sub = int(values["sub"])
    law = int(values.get("law", "1"))
    rep = _analysis(law, sub, float(values["omega"]), float(values["dev"]), float(values["omega_max"]))
    s = rep.subsystem
    if rep.H is None:
        return _unstable(rep, sub, law, float(values["dev"]), float(values["time"]))
    H, V0, A = rep.H, rep.V0, rep.A_cl
    a = s.angle_index[0]
    idx = [a, a + 1]
    # the point of X̃_i with the largest angle: x0 = V0 H⁻¹e / sqrt(eᵀH⁻¹e)
    Hi = np.linalg.inv(H)
    e = np.zeros(s.order)
    e[a] = 1.0
    x0 = V0 * Hi @ e / np.sqrt(e @ Hi @ e)
    horizon = 5.0 / max(rep.rate, 1e-3)
    t = np.linspace(0.0, horizon, 400)
    X = _free_response(A, x0, t)
    V = np.sqrt(np.einsum("ki,ij,kj->k", X, H, X))
    k_now = int(np.clip(round(values["time"] * (len(t) - 1)), 0, len(t) - 1))

    data = []
    for f, w in ((0.25, 1), (0.5, 1), (0.75, 1), (1.0, 3)):
        b = _shadow(H, V0 * f, idx)
        data.append({"x": b[0], "y": b[1], "type": "scatter", "mode": "lines",
                     "name": f"V = {f:g}·V_o" if f < 1 else "V = V_o (edge of X̃)",
                     "line": {"color": _SUB, "width": w, "dash": "solid" if f == 1 else "dot"}})
    dev = float(values["dev"])
    vmax = float(np.max(np.abs(_shadow(H, V0, idx)[1]))) * 1.3
    q_edge = float(np.max(np.abs(_shadow(H, V0, idx)[0])))
    # zoom on the region; the allowed-deviation lines only when they are in view
    qmax = (max(q_edge, dev) if dev <= 4 * q_edge else q_edge) * 1.3
    if dev <= qmax:
        for sgn in (-1, 1):
            data.append({"x": [sgn * dev, sgn * dev], "y": [-vmax, vmax], "type": "scatter",
                         "mode": "lines", "name": "allowed deviation" if sgn > 0 else None,
                         "showlegend": sgn > 0, "line": {"color": _LIMIT, "dash": "dash"}})
    data.append({"x": X[:, a], "y": X[:, a + 1], "type": "scatter", "mode": "lines",
                 "name": "decoupled trajectory", "line": {"color": "#2ca02c", "width": 2}})
    data.append({"x": [X[k_now, a]], "y": [X[k_now, a + 1]], "type": "scatter", "mode": "markers",
                 "name": "state at t", "marker": {"color": "#2ca02c", "size": 11}})
    joint = s.joints[0]
    phase = Plot("levels", data, {
        "title": {"text": f"Level sets of V on the plane of {joint} (shadow of the {s.order}-D ellipsoids)"},
        "xaxis": {"title": {"text": f"Δ{joint} [rad]"}, "range": [-qmax, qmax]},
        "yaxis": {"title": {"text": f"Δ{joint}' [rad/s]"}, "range": [-vmax, vmax]},
        "legend": {"orientation": "h", "y": -0.22}, "height": 420,
    })
    decay = Plot("decay", [
        {"x": t, "y": V / V0, "type": "scatter", "mode": "lines", "name": "V(t)/V_o",
         "line": {"color": _SUB, "width": 3}},
        {"x": t, "y": np.exp(-rep.rate * t), "type": "scatter", "mode": "lines",
         "name": "bound e^(−Π_V t), the certified rate", "line": {"color": "#444", "dash": "dash"}},
        {"x": [t[k_now]] * 2, "y": [0, 1], "type": "scatter", "mode": "lines", "showlegend": False,
         "line": {"color": "#aaa", "dash": "dot"}},
    ], {
        "title": {"text": "V decays at least as fast as e^(−Π t) (eq. 27.68)"},
        "xaxis": {"title": {"text": "t [s]"}}, "yaxis": {"title": {"text": "V/V_o"}, "range": [0, 1.05]},
        "legend": {"orientation": "h", "y": -0.25}, "height": 320,
    })

    cmds, camera = _biped_scene(s, sub, [X[k_now, ai] for ai in s.angle_index], 0x1F77B4)

    poles = rep.poles
    numbers = [
        Number("poles", "closed-loop poles, real parts", np.sort(poles.real), "1/s", 2),
        Number("Pi", "stability degree $\\Pi_i = \\min|\\mathrm{Re}\\,\\sigma|$ (27.82)", rep.pole_degree, "1/s", 3),
        Number("rate", "certified rate of $V_i$: $\\dot V \\le -\\Pi_V V$", rep.rate, "1/s", 3),
        Number("V0", "level $V_{io}$ of $\\tilde X_i$", V0, "", 4),
        Number("reach", f"largest |Δ{joint}| in $\\tilde X_i$", float(np.sqrt(e @ Hi @ e) * V0), "rad", 4),
        Number("reach_v", f"largest |Δ{joint}'| in $\\tilde X_i$", float(rep.reach[a + 1]), "rad/s", 4),
        Number("cond", "cond($H_i$), each state in its own scale", rep.condition_number, "", 2),
        Number("cond_floor", "a lower bound of cond($H$) for ANY Lyapunov matrix of this loop (its largest "
               "transient growth, squared)", rep.condition_floor, "", 2),
        Number("cond_si", "cond($H_i$) in SI units", rep.condition_number_si, "", 2),
        Number("choice", "$H_i$ chosen as", rep.lyapunov, ""),
    ]
    msg = (f"{s.name}, law {law}: $\\tilde X_i$ is limited by {rep.limited_by}. Every trajectory of the "
           f"decoupled loop that starts in $\\tilde X_i$ stays in it and $V_i$ shrinks at least as "
           f"$e^{{-{rep.rate:.2f}\\,t}}$. cond($H_i$) = {rep.condition_number:.2g} with each state in its "
           "own scale" + (" — a needle-shaped region: every coupling into it is amplified in the test; "
                          f"no Lyapunov matrix of this loop could be rounder than cond "
                          f"{rep.condition_floor:.2g}."
                          if rep.condition_number > 1e6 else "."))
    if dev > 4 * q_edge:
        msg += (f" The region reaches only {q_edge:.2g} rad of the allowed ±{dev:g} rad (the plot is "
                "zoomed on it): with stiff loops the acceleration bound Ω_max is met first.")
    legend = [
        LegendItem(_SUB, "level sets of $V_i$; thick: $V_i = V_{io}$"),
        LegendItem(_LIMIT, "allowed deviation"),
        LegendItem("#2ca02c", "decoupled trajectory from the edge of $\\tilde X_i$"),
        LegendItem("#1f77b4", "the subsystem's joints (3D; deflection ×10)"),
    ]
    return Output(scene=cmds, camera=camera, numbers=numbers, plots=[phase, decay],
                  legend=legend, message=msg)
