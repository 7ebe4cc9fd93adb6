"""The aggregation test G·V_o < 0 and what a gain or an allowed deviation does to it (lesson 9;
seed 000, eqs. 27.73-27.77).

Two sources for G and V_o:

* ``seed``: Table 27.4 of the seed (G of the three control laws) with the levels V_io that the
  table's own rows imply (the printed list has extraction errors, see
  :mod:`screwzmp.stability.seed_example`). The learner scales one subsystem's diagonal entry
  −G_ii (a stiffer or softer local loop: a larger or smaller Π_i) and its level V_io (a larger
  or smaller allowed deviation: the region X̃_i grows or shrinks).
* ``model``: the same analysis from first principles on the project's nine-DOF sagittal biped
  with the seed's eight subsystems (:func:`screwzmp.stability.analyse`: gains designed on the
  26-state loop, each decoupled model with the other joints locked, each H_i chosen to minimise
  the Perron root of G, 150 exact states sampled in X̃): the factor scales the chosen
  subsystem's design degree p (S8*: the start poles of its design) and its allowed deviation.
  The eigenvalues of the linearised closed loop say, independently, whether the linearisation
  is stable; cond(H_i) (states in their own scales) is shown for every row.
* ``grouped``: the analysis's default — the same model with the stance chain
  S1+S2+S3+S7+S8* as one subsystem and S4, S5, S6 apart, each H_i then tuned by Powell's method
  (the decomposition that proves laws 1-3); the factors act on the same eight subsystems.

Plot: β_i = −(G·V_o)_i / V_io per subsystem (green: row < 0, red: the row fails), on a signed
log scale (the sign is kept: a failing row has β_i ≤ 0); the matrix G on a signed log scale
(sign(G)·log₁₀(1+|G|), blue < 0 < red). β = min β_i is printed only when the test passes.
3D: the biped with the analysed joints coloured by their row, and in
front of it one arrow per subsystem at its height, up (β_i > 0) or down, of length
∝ β_i (0.12 m per 50 1/s, capped at ±400 1/s). The verdict says "PROVEN" or "NOT PROVEN" — never "unstable".

params: none.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from screwzmp.stability import aggregation_test, largest_proven_levels
from screwzmp.stability import seed_example as se

from . import LegendItem, Number, Output, Plot, select, slider

#: The widget type the lessons use (the module is not named ``*_test.py``, which test runners collect).
NAME = "aggregation_test"
TITLE = "The aggregation test: is the whole system stable?"

_V_IMPLIED = (2.055, 0.6507, 0.4256, 0.1545, 0.7517, 0.7395, 0.1814, 0.3552)
_SUBS = [("1", "S1 stance knee"), ("2", "S2 stance hip"), ("3", "S3 swing hip"),
         ("4", "S4 swing knee"), ("5", "S5 swing ankle"), ("6", "S6 trunk frontal"),
         ("7", "S7 trunk sagittal"), ("8", "S8* foot edge + ankle")]
_JOINTS = ("q5", "q6", "q11", "q12", "q13", "q16", "q15", ("q2", "q4"))
_OK = "#2ca02c"
_BAD = "#d62728"


def controls(params: dict) -> list:
    """The controls of the G·V_o aggregation test (seed 000, eqs. 27.73-27.77): the source of G and V_o (the
    seed's Table 27.4 or the 9-DOF model), the control law (1, 2 or 3), the subsystem changed, its
    stability factor (seed: scales −G_ii; model: the design degree p) and its allowed deviation (seed:
    scales V_io; model: Δq_max)."""
    return [
        select("source", "G and $V_o$ from", [("seed", "the seed's Table 27.4"),
                                                  ("model", "our 9-DOF model, the seed's 8 subsystems"),
                                                  ("grouped", "our 9-DOF model, the stance chain grouped")],
               "seed", group="source"),
        select("law", "control law", [("1", "1: local + force + ZMP feedback"),
                                       ("2", "2: local + ZMP feedback"), ("3", "3: local only")],
               "3", group="source"),
        select("sub", "change subsystem", _SUBS, "8", group="change one subsystem"),
        slider("gain", "its local loop: stability factor", 0.25, 4.0, 1.0, step=0.05,
               unit="×", group="change one subsystem",
               help="seed: scales −G_ii; model: scales the design degree p (S8*: its start poles)"),
        slider("region", "its allowed deviation", 0.25, 4.0, 1.0, step=0.05, unit="×",
               group="change one subsystem", help="seed: scales V_io; model: scales Δq_max"),
    ]


def presets(params: dict) -> list:
    """Named starting points: the seed's three laws, a shrunk region, the model's law 1."""
    return [
        ("seed3", "the seed, law 3: proven", {"source": "seed", "law": "3", "gain": 1.0, "region": 1.0}),
        ("shrink", "the seed, law 3, composite region × 0.6: not proven",
         {"source": "seed", "law": "3", "sub": "8", "gain": 1.0, "region": 0.6}),
        ("model1", "our model, law 1", {"source": "model", "law": "1", "gain": 1.0, "region": 1.0}),
        ("grouped1", "our model, law 1, the stance chain grouped: proven",
         {"source": "grouped", "law": "1", "gain": 1.0, "region": 1.0}),
    ]


#: the design degree p (1/s) of the powered joints (the analysis default)
_P = 100.0


#: the subsystems of the grouped decomposition (labels, joints, arrow columns)
_GROUPED = [("S1+S2+S3+S7+S8* stance chain", ("q5", "q6", "q11", "q15", "q2", "q4"), 0),
            ("S4 swing knee", ("q12",), 1), ("S5 swing ankle", ("q13",), 1),
            ("S6 trunk frontal", ("q16",), 2)]


@lru_cache(maxsize=32)
def _model(law: int, sub: int, gain: float, region: float, grouped: bool = False):
    from screwzmp.stability import analyse

    devs = list(se.DEVIATIONS_PRINTED)
    kw = {}
    omega = 10.0
    if sub == 8:
        devs[7] = (devs[7][0] * region, devs[7][1] * region)
        kw["composite_poles"] = list(np.array([-0.3, -0.4, -0.5, -0.6, 0.0]) * omega * gain + [0, 0, 0, 0, -200.0])
    else:
        devs[sub - 1] = devs[sub - 1] * region
        kw["subsystem_degrees"] = {sub: _P * gain}
    if grouped:  # the analysis's default decomposition: the stance chain as one subsystem
        r = analyse(laws=[law], deviations=devs, omega=omega, samples=150, **kw)
    else:  # the seed's decomposition (one subsystem per joint, S8* the composite)
        r = analyse(laws=[law], deviations=devs, omega=omega, samples=150, groups="seed",
                    decomposition="loaded", **kw)
    return r.law(law)


def _signed_log(x):
    x = np.asarray(x, dtype=float)
    return np.sign(x) * np.log10(1.0 + np.abs(x))


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: β_i = −(G·V_o)_i / V_io
    per subsystem and the matrix G (signed log scales), the verdict (PROVEN / NOT PROVEN) and the biped
    with one arrow per subsystem."""
    from screwzmp import scenes
    from screwzmp.models import load_biped

    law, sub = int(values["law"]), int(values["sub"])
    gain, region = float(values["gain"]), float(values["region"])
    numbers = []
    extra = ""
    lr = None
    if values["source"] == "seed":
        G = se.G_TABLE_27_4[law - 1].copy()
        G[sub - 1, sub - 1] *= gain
        V0 = np.array(_V_IMPLIED)
        V0[sub - 1] *= region
        res = aggregation_test(G, V0)
        src = "the seed's Table 27.4"
    else:
        lr = _model(law, sub, gain, region, values["source"] == "grouped")
        numbers.append(Number("eig", "largest Re λ of the linearised closed loop",
                              lr.closed_loop_max_real, "1/s", 3))
        numbers.append(Number("cond", "cond($H_i$), states in their own scales",
                              np.array([s.condition_number for s in lr.subsystems]), "", 2))
        numbers.append(Number("cond_floor", "a lower bound of cond($H_i$) for ANY Lyapunov matrix of each "
                              "subsystem's loop", np.array([s.condition_floor for s in lr.subsystems]),
                              "", 2))
        numbers.append(Number("block", "largest Re λ of each subsystem's own block of the full loop "
                              "(a lower bound of $G_{ii}$)", np.array(lr.block_abscissa), "1/s", 3))
        extra = (" The linearised closed loop is " +
                 ("stable" if lr.closed_loop_max_real < 0 else "UNSTABLE") +
                 f" (largest Re λ = {lr.closed_loop_max_real:.3g} 1/s). cond(H_i): " +
                 ", ".join(f"{s.subsystem.name.split()[0]} {s.condition_number:.1e}" for s in lr.subsystems) + ".")
        bad_blocks = [lr.subsystems[r].subsystem.name.split()[0] for r, a in enumerate(lr.block_abscissa) if a >= 0]
        if bad_blocks:
            extra += (f" {', '.join(bad_blocks)}: its own block of the full loop is unstable, so its row of "
                      "G is positive whatever H is chosen — no test of this form can pass with these gains.")
        if lr.test is None:
            from screwzmp.errors import InvalidInputError

            raise InvalidInputError(lr.verdict + extra)
        res = lr.test
        G, V0 = res.G, res.V0
        src = "our 9-DOF model" + (", stance chain grouped" if values["source"] == "grouped" else "")

    if values["source"] == "grouped":
        labels = [lab for lab, _, _ in _GROUPED]
        joints = [js for _, js, _ in _GROUPED]
        columns = [c for _, _, c in _GROUPED]
    else:
        labels = [lab for _, lab in _SUBS]
        joints = [js if isinstance(js, tuple) else (js,) for js in _JOINTS]
        columns = (0, 0, 1, 1, 1, 2, 3, 0)  # stance leg, swing leg, trunk frontal, trunk sagittal
    colours = [_OK if g < 0 else _BAD for g in res.GV0]
    bars = Plot("beta", [
        {"x": labels, "y": _signed_log(res.beta), "type": "bar", "marker": {"color": colours},
         "customdata": res.beta, "hovertemplate": "β_i = %{customdata:.4g} 1/s<extra></extra>",
         "name": "β_i"},
    ], {
        "title": {"text": f"β_i = −(G·V_o)_i / V_io — {src}, law {law} (positive = row passes)"},
        "yaxis": {"title": {"text": "sign(β)·log₁₀(1+|β|)"}, "zeroline": True},
        "xaxis": {"title": {"text": "subsystem"}, "automargin": True},  # room for the slanted names
        "height": 400, "showlegend": False,
    })
    short = [lab.split()[0] for lab in labels]
    z = np.where(G != 0, _signed_log(G), np.nan)
    zmax = float(np.nanmax(np.abs(z))) if np.any(np.isfinite(z)) else 1.0
    heat = Plot("G", [
        {"z": z, "x": short, "y": short, "type": "heatmap", "colorscale": "RdBu",
         "zmin": -zmax, "zmax": zmax, "zmid": 0.0,
         "colorbar": {"title": {"text": "sign·log₁₀(1+|G_ij|)"}}, "customdata": G.tolist(),
         "hovertemplate": "G[%{y}, %{x}] = %{customdata:.4g}<extra></extra>"},
    ], {"title": {"text": "The aggregation matrix G: row i = what drives V_i (blank: 0)"},
        "xaxis": {"title": {"text": "column j: the subsystem that disturbs"}},
        "yaxis": {"title": {"text": "row i: the disturbed subsystem"}, "autorange": "reversed"}, "height": 400})

    numbers += [
        Number("GV0", "$G\\cdot V_o$", res.GV0, "", 3),
        Number("beta_i", "$\\beta_i = -(G V_o)_i / V_{io}$ (signs kept)", res.beta, "1/s", 3),
        Number("rate", "shrinkage rate $\\beta = \\min_i \\beta_i$ (27.77)",
               res.shrinkage_rate if res.stable else "— (no result: the test failed)",
               "1/s" if res.stable else "", 3),
        Number("proven", "proven", "yes" if res.stable else "not proven", ""),
    ]
    if not res.stable:
        smaller = largest_proven_levels(G, V0)
        numbers.append(Number("smaller", "smaller regions that would pass",
                              "none (G is not Hurwitz)" if smaller is None else smaller, "", 3))

    biped = load_biped("vukobratovic20")
    q = biped.neutral()
    pos = biped.joint_positions(q)
    cmds = list(scenes.biped("biped", biped, q, opacity=0.55))
    lengths = 0.12 * np.clip(res.beta / 50.0, -8.0, 8.0)  # 0.12 m per 50 1/s, capped at 400 1/s
    tails = []
    for i, js in enumerate(joints):
        colour = 0x2CA02C if res.GV0[i] < 0 else 0xD62728
        for j in js:
            cmds += scenes.point_marker(f"rows/{j}", pos[biped.index(j)], radius=0.03, color=colour)
        # an arrow in front of the figure at the subsystem's height: up = β_i > 0 (the row
        # passes), length ∝ β_i (0.12 m per 50 1/s, capped at ±400 1/s)
        j = js[-1]
        tail = np.array([0.35 + 0.22 * columns[i], 0.0, pos[biped.index(j)][2]])
        tails.append(tail)
        cmds += scenes.arrow_glyph(f"rows/beta{i + 1}", tail, [0.0, 0.0, float(lengths[i])],
                                   width=0.05, color=colour)
        cmds += scenes.label(f"rows/label{i + 1}", labels[i].split()[0], tail + [0.06, 0.0, -0.04])
    camera = scenes.viewer_style(grid=True, background="light") + scenes.camera_frame(
        np.vstack([scenes.biped_points(biped, q), np.array(tails) + [0.1, 0, 1.0],
                   np.array(tails) - [0, 0, 0.3]]), direction=(0.15, -1.0, 0.25), margin=1.05)
    legend = [LegendItem(_OK, "row i of $G V_o$ < 0 (arrow up, 0.12 m per 50 1/s of $\\beta_i$, capped)"),
              LegendItem(_BAD, "row i of $G V_o$ ≥ 0 (arrow down)")]
    return Output(scene=cmds, camera=camera, numbers=numbers, plots=[bars, heat], legend=legend,
                  message=res.verdict + extra)
