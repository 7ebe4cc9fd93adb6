"""The checks of the lessons' design tasks (exercise kind ``design``, see :mod:`app.exercises`).

A design task gives the learner a goal ("choose k_ZMP and Ω_max so that the disturbed biped
does not tip and its ankle drifts less than 0.03 rad"); the learner tries designs in the
lesson's lab and submits one. Each function here takes the lab's control values of the
submitted design (``values``: every control of the widget, validated by the widget, the
task's fixed ones included) and the goal's numbers (keyword arguments from the exercise's
``goal`` table), computes the outcome **with the library** — the screw of a wrench, a
decomposition, a ZMP, a synthesis, a simulation, the aggregation test — and returns a
:class:`Verdict`: one criterion per part of the goal, each with what was measured.

They are plain module-level functions of plain data (dicts of floats, strings and bools in,
a dataclass of strings and bools out), so a heavy one (``synthesis``, ``simulation``: the
exercise says ``heavy = true``) can run in a worker process unchanged. A design the library
refuses (no periodic gait, a ZMP outside the polygon) raises its ``ScrewZmpError``; the
exercise shows that message as the outcome.

Every function states its seed equation and the widget whose controls it reads.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "Verdict",
    "feedback_design",
    "lean_into_push",
    "lever_split",
    "load_cells",
    "periodic_gait",
    "push_to_edge",
    "screw_through_point",
    "soft_composite",
    "weight_transfer",
    "zmp_at_origin",
]


@dataclass
class Verdict:
    """``met``: every criterion holds. ``criteria``: (Markdown text, met) per part of the goal,
    saying what the design achieved. ``hint``: a diagnosis of this design (Markdown) or None."""

    criteria: list[tuple[str, bool]] = field(default_factory=list)
    hint: str | None = None

    @property
    def met(self) -> bool:
        """True iff there is a criterion and every criterion holds."""
        return bool(self.criteria) and all(m for _, m in self.criteria)

    def add(self, text: str, met: bool) -> "Verdict":
        """Append the criterion ``text`` (Markdown) with whether it is ``met``; returns self, for chaining."""
        self.criteria.append((text, bool(met)))
        return self


def _mm(x: float) -> str:
    return f"{x * 1000:.1f} mm"


# -- lesson 1: a wrench on a screw of your choice ---------------------------------------------


def screw_through_point(values: dict, point=(0.1, -0.05, 0.0), pitch: float = 0.02,
                        tol: float = 0.005, pitch_tol: float = 0.002) -> Verdict:
    """Widget ``wrench``: the wrench ``f = (fx, fy, fz)``, ``m = (mx, my, mz)`` about the world
    origin (scaled by ``s``: f → s f). Goal: its screw axis passes within ``tol`` of ``point``
    and its pitch λ = m·f/|f|² (seed 001, eq. 2) is within ``pitch_tol`` of ``pitch``."""
    from screwzmp.geometry import Line, Wrench

    f = values["s"] * np.array([values["fx"], values["fy"], values["fz"]])
    m = np.array([values["mx"], values["my"], values["mz"]])
    w = Wrench(f, m)
    screw = w.screw()  # raises for f = 0: a pure moment has no axis
    d = Line(screw.r, screw.omega).distance_to_point(np.asarray(point, float))
    v = Verdict()
    v.add(f"the axis passes {_mm(d)} from the point (goal: at most {_mm(tol)})", d <= tol)
    lam = float(w.pitch)
    v.add(f"the pitch is $\\lambda = {lam:.4f}$ m (goal: ${pitch:g} \\pm {pitch_tol:g}$ m)",
          abs(lam - pitch) <= pitch_tol)
    if d > tol and abs(lam - pitch) <= pitch_tol:
        v.hint = ("The pitch is right; the axis is in the wrong place. Only the part of $m$ "
                  "perpendicular to $f$ moves the axis: $r = f \\times m / |f|^2$.")
    elif d <= tol and abs(lam - pitch) > pitch_tol:
        v.hint = ("The axis is right; now the moment **along** $f$ sets the pitch: "
                  "$\\lambda = m\\cdot f/|f|^2$.")
    return v


# -- lesson 2: a lever split of your choice ---------------------------------------------------


def lever_split(values: dict, first=(18.0, 20.0), min_gap: float = 0.3) -> Verdict:
    """Widget ``decomposition`` (rule DEC1): the wrench and two target screws of the lab
    (``app.widgets.decomposition.build``). Goal: DEC1 (seed 001) splits the force into two
    **pushing** forces (intensities > 0), the first between ``first[0]`` and ``first[1]`` N,
    on lines at least ``min_gap`` m apart."""
    from screwzmp.geometry import Line
    from screwzmp.geometry.decomposition import dec1

    from .widgets.decomposition import build

    w, s1, s2 = build(values)
    d = dec1(w, Line(s1.r, s1.omega), Line(s2.r, s2.omega))
    v1, v2 = (float(x) for x in d.intensities)
    gap = abs(values["x2"] - values["x1"])
    v = Verdict()
    v.add(f"both forces push: $v'_1 = {v1:.2f}$ N, $v'_2 = {v2:.2f}$ N", v1 > 0 and v2 > 0)
    v.add(f"the first line carries {v1:.2f} N (goal: {first[0]:g} to {first[1]:g} N)",
          first[0] <= v1 <= first[1])
    v.add(f"the lines are {gap:.2f} m apart (goal: at least {min_gap:g} m)", gap >= min_gap - 1e-9)
    if v1 > first[1]:
        v.hint = "The first line carries too much: move it **away** from the force, or the second one nearer."
    elif 0 < v1 < first[0]:
        v.hint = "The first line carries too little: the line **nearer** the force takes the larger share."
    return v


# -- lesson 3: tilt the ground until the ZMP is where you want it -----------------------------


def zmp_at_origin(values: dict, tol: float = 0.005) -> Verdict:
    """Widget ``zmp_construction``: the ground through the origin tilted by α about x, then β
    about y (``ground_normal``), the wrench ``f``, ``m`` about the origin. Goal: the ZMP
    z = p₀ + n × m₀ / (n·f) (seed 001, eq. 15 in the ground's frame) lies within ``tol`` of the
    origin."""
    from screwzmp.geometry import Plane, Wrench
    from screwzmp.zmp import explicit_zmp

    from .widgets.zmp_construction import ground_normal

    n = ground_normal(values["alpha"], values["beta"])
    w = Wrench([values["fx"], values["fy"], values["fz"]], [values["mx"], values["my"], values["mz"]])
    z = np.asarray(explicit_zmp(w, Plane([0.0, 0.0, 0.0], n)), float)
    d = float(np.linalg.norm(z))
    v = Verdict().add(f"the ZMP is {_mm(d)} from the origin (goal: at most {_mm(tol)})", d <= tol)
    if d > tol:
        m = np.array([values["mx"], values["my"], values["mz"]])
        ang = float(np.arccos(np.clip(n @ m / np.linalg.norm(m), -1, 1)))
        v.hint = (f"The ground's normal makes {ang:.2f} rad with the moment $m_0$. "
                  "When is $n \\times m_0 = 0$?")
    return v


# -- lesson 4: the push that brings the ZMP to the edge ---------------------------------------


def push_to_edge(values: dict, tol: float = 0.005) -> Verdict:
    """Widget ``biped_zmp``: the posture, accelerations and the push of the lab
    (``app.widgets.biped_zmp._state``). Goal: the ZMP of the 14-link biped (seed 000,
    eqs. 27.2-27.7) lies on the edge of the support polygon, its signed margin within ``tol``."""
    from screwzmp.models import load_biped

    from .widgets.biped_zmp import _state

    b = load_biped("vukobratovic14")
    q, a, f, _, ext = _state(b, values)
    r = b.zmp(q, np.zeros(b.n), a, external=ext, support=values["support"])
    margin = float(r.margin)
    where = "inside" if margin >= 0 else "outside"
    v = Verdict().add(f"the ZMP is {_mm(abs(margin))} {where} the edge of the support polygon "
                      f"(goal: on the edge, within {_mm(tol)})", abs(margin) <= tol)
    if not np.any(f):
        v.hint = "Nobody pushes yet: set a push $F_x$, $F_y$."
    elif margin > tol:
        v.hint = "Still inside: push harder, or in a direction that moves the ZMP towards the nearest edge."
    elif margin < -tol:
        v.hint = ("Too far: the ZMP is imaginary now, the biped would tip about the edge. "
                  "Push less.")
    return v


# -- lesson 5: load cells that put the ZMP where it should be ---------------------------------


def load_cells(values: dict, total=(690.0, 710.0), min_cell: float = 100.0,
               x_min: float = 0.04, y_tol: float = 0.005) -> Verdict:
    """Widget ``force_sensors`` (three load cells, seed 000, eq. 27.39 with the layout
    ``HUMAN_LAYOUT``): readings R_A (heel), R_B, R_C (front). Goal: the vertical reaction R_z
    between ``total``, every cell at least ``min_cell`` N (none lifts off), the ZMP at least
    ``x_min`` ahead of point 0 and within ``y_tol`` of the sole's centre line."""
    from screwzmp.zmp import three_sensor_zmp

    ra, rb, rc = values["ra"], values["rb"], values["rc"]
    Rz = ra + rb + rc
    v = Verdict()
    v.add(f"$R_z = {Rz:.0f}$ N (goal: {total[0]:g} to {total[1]:g} N)", total[0] <= Rz <= total[1])
    low = min(ra, rb, rc)
    v.add(f"the least loaded cell carries {low:.0f} N (goal: at least {min_cell:g} N)", low >= min_cell)
    if Rz <= 0:
        return v.add("the ZMP is not defined without a vertical force", False)
    x, y = (float(c) for c in np.asarray(three_sensor_zmp(ra, rb, rc), float)[:2])
    v.add(f"the ZMP is {x * 100:.1f} cm ahead of point 0 (goal: at least {x_min * 100:g} cm)", x >= x_min - 1e-12)
    v.add(f"it is {_mm(abs(y))} off the centre line (goal: at most {_mm(y_tol)})", abs(y) <= y_tol + 1e-12)
    if x < x_min:
        v.hint = "The heel cell A pulls the ZMP back ($-d_2 R_A$): shift load from A to the front cells."
    elif abs(y) > y_tol:
        v.hint = "Sideways, only the difference $R_B - R_C$ counts: $s(R_B - R_C) = R_z\\,y$."
    return v


# -- lesson 6: a law and a half-step the trunk can follow -------------------------------------


def periodic_gait(values: dict, sagittal_max: float = 0.05, frontal_max: float = 0.25) -> Verdict:
    """Widget ``gait_synthesis``: ZMP law (Fig. 27.16), step length S, half-step T/2. Runs the
    semi-inverse synthesis (seed 000, eqs. 27.12-27.19; :func:`screwzmp.synthesis.synthesize`,
    about a second). Goal: a periodic gait exists (else the library's SolverError is the
    outcome) with the trunk inside ±``sagittal_max`` (q9) and ±``frontal_max`` (q10) rad."""
    from screwzmp.synthesis import synthesize

    r = synthesize(None, values["law"], step_length=values["step"], half_step=values["half"])
    q9 = float(np.max(np.abs(r.q[:, 8])))
    q10 = float(np.max(np.abs(r.q[:, 9])))
    v = Verdict()
    v.add(f"a periodic gait exists (repeatability residual {np.max(np.abs(r.repeatability)):.1e})", True)
    v.add(f"the sagittal trunk angle reaches $|q_9| = {q9:.3f}$ rad (goal: at most {sagittal_max:g})",
          q9 <= sagittal_max)
    v.add(f"the frontal trunk angle reaches $|q_{{10}}| = {q10:.3f}$ rad (goal: at most {frontal_max:g})",
          q10 <= frontal_max)
    if q10 > frontal_max:
        v.hint = "The frontal lean grows with the time the body spends over one foot: a shorter half-step."
    elif q9 > sagittal_max:
        q9min, q9max = float(np.min(r.q[:, 8])), float(np.max(r.q[:, 8]))
        k = int(np.argmax(np.abs(r.q[:, 8])))
        fwd = -q9min > q9max
        v.hint = (f"The trunk leans furthest {'forward' if fwd else 'backward'} "
                  f"($q_9 = {r.q[k, 8]:.2f}$ rad at $t = {r.t[k]:.2f}$ s). Compare what the laws of "
                  "Fig. 27.16 do with the ZMP around that moment, and after it: the trunk must also "
                  "come back to its start (27.19), so the whole law shapes the periodic solution.")
    return v


# -- lesson 7: weight onto the front foot -----------------------------------------------------


def weight_transfer(values: dict, share_b=(0.60, 0.65), across_min: float = 0.03,
                    inset: float = 0.01) -> Verdict:
    """Widget ``double_support``: the feet and the ZMP of the lab (``_feet``, ``_zmp``), the
    total reaction (T_x, T_y, R_z), μ. Distributes it (seed 000, eqs. 27.20-27.26,
    :func:`screwzmp.synthesis.double_support.distribute`). Goal: foot b carries a share in
    ``share_b`` of R_z, the ZMP lies at least ``across_min`` to the left of the line AB, and
    both pressure centres stay at least ``inset`` inside their soles."""
    from screwzmp.synthesis.double_support import distribute

    from .widgets.double_support import _feet, _zmp

    fa, fb = _feet(values)
    p = _zmp(values, fa, fb)
    r = distribute(p, (values["Tx"], values["Ty"], values["Rz"]), fa, fb, mu=values["mu"])
    share = 1.0 - float(r.share_a)

    def depth(foot, x):
        N, c = foot.halfplanes()
        return float(np.min(c - N @ x))

    deep = min(depth(fa, r.p_a), depth(fb, r.p_b))
    v = Verdict()
    v.add(f"foot b carries {share * 100:.1f} % of $R_z$ (goal: {share_b[0] * 100:g} to "
          f"{share_b[1] * 100:g} %)", share_b[0] - 1e-9 <= share <= share_b[1] + 1e-9)
    v.add(f"the ZMP is {values['d'] * 100:.0f} cm to the left of the line $AB$ (goal: at least "
          f"{across_min * 100:g} cm)", values["d"] >= across_min - 1e-9)
    v.add(f"the pressure centres are at least {_mm(deep)} inside their soles (goal: {_mm(inset)})",
          deep >= inset - 1e-9)
    if deep < inset:
        v.hint = ("A ZMP off the line $AB$ drags both pressure centres sideways by the same amount: "
                  "they reach the soles' edges first.")
    return v


# -- lesson 8: feedback that keeps the foot flat ----------------------------------------------


def feedback_design(values: dict, ankle_max: float = 0.03, margin_min: float = 0.02) -> Verdict:
    """Widget ``zmp_feedback``: Ω_max, the disturbance, force feedback, k_ZMP, the compensating
    joint. Simulates the half-step with ZMP feedback (seed 000, example 27.3.3,
    :func:`screwzmp.control.simulate_half_step`, under a second). Goal: the foot does not tip,
    the ZMP keeps ``margin_min`` from the sole's edges, the ankle q4 stays within ``ankle_max``
    rad of its nominal."""
    from screwzmp.control import simulate_half_step

    r = simulate_half_step(omega_max=values["omega"], disturbance={"q15": values["disturbance"]},
                           zmp_feedback=values["k_zmp"] > 0, k_zmp=values["k_zmp"],
                           compensating_joint=values["joint"], force_feedback=values["force"])
    s = r.summary()
    ankle = s["max_abs_dq"]["q4"]
    v = Verdict()
    if s["tipped"]:
        v.add(f"the foot tips over its {s['tip_edge']} at $t = {s['tip_time']:.3f}$ s", False)
    else:
        v.add("the foot stays flat for the whole half-step", True)
    v.add(f"the ZMP comes within {_mm(s['min_margin'])} of the sole's edge (goal: no closer than "
          f"{_mm(margin_min)})", s["min_margin"] >= margin_min)
    v.add(f"the ankle leaves its nominal by up to {ankle:.3f} rad (goal: at most {ankle_max:g} rad)",
          ankle <= ankle_max)
    if s["tipped"] or s["min_margin"] < margin_min:
        v.hint = ("The trunk's recovery throws the ZMP towards the heel: a lower bound $\\Omega_{max}$ "
                  "on its acceleration, or more ZMP feedback.")
    elif ankle > ankle_max:
        v.hint = "The ZMP feedback takes its correction from the ankle: the larger $k_{ZMP}$, the further it drifts."
    return v


# -- lesson 9: the softest local loop the test still proves -----------------------------------


def soft_composite(values: dict, gain_max: float = 0.6, region_max: float = 2.0) -> Verdict:
    """Widget ``aggregation_test`` with the seed's Table 27.4: subsystem ``sub``'s −G_ii scaled
    by ``gain`` (a softer or stiffer local loop), its level V_io by ``region`` (seed 000,
    eqs. 27.74-27.77, :func:`screwzmp.stability.aggregation_test`). Goal: a loop at most
    ``gain_max`` × the seed's, a region at most ``region_max`` × the seed's, and the test proves
    stability (every row of G V_o < 0)."""
    from screwzmp.stability import aggregation_test
    from screwzmp.stability import seed_example as se

    from .widgets.aggregation_lab import _V_IMPLIED

    law, sub = int(values["law"]), int(values["sub"])
    G = np.array(se.G_TABLE_27_4[law - 1], float)
    G[sub - 1, sub - 1] *= values["gain"]
    V0 = np.array(_V_IMPLIED, float)
    V0[sub - 1] *= values["region"]
    res = aggregation_test(G, V0)
    rows = np.asarray(G @ V0)
    bad = [f"S{i + 1}" for i in range(len(rows)) if rows[i] >= 0]
    v = Verdict()
    v.add(f"the local loop is {values['gain']:g} × the seed's (goal: at most {gain_max:g} ×)",
          values["gain"] <= gain_max + 1e-9)
    v.add(f"the allowed deviation is {values['region']:g} × the seed's (goal: at most {region_max:g} ×)",
          values["region"] <= region_max + 1e-9)
    v.add("the test proves stability: every row of $G V_o$ is negative" if res.stable else
          "the test does not prove stability: rows " + ", ".join(bad) + " are not negative", res.stable)
    if not res.stable and bad == [f"S{sub}"]:
        v.hint = (f"Only S{sub}'s own row fails: $-\\Pi_{sub} V_{{{sub}o}} + \\sum_j \\xi_{{{sub}j}} V_{{jo}}$. "
                  f"Which term does a larger $V_{{{sub}o}}$ grow, and which not?")
    return v


# -- lesson 10: lean a real humanoid into a push ----------------------------------------------


def lean_into_push(values: dict, margin_min: float = 0.08) -> Verdict:
    """Widget ``humanoid_lab``: the robot, its posture (squat, lean about the ankles, a foot
    lifted), the squat in motion, the push on the torso (``app.widgets.humanoid_lab._state``,
    ``_push``). Computes the ZMP of the free-flyer model (pinocchio RNEA; seed 000, 27.1,
    :meth:`screwzmp.humanoids.Humanoid.zmp`) and its balance margin to the support polygon of
    the soles on the floor. Goal: the ZMP inside with a margin of at least ``margin_min``."""
    from screwzmp.humanoids import load_humanoid

    from .widgets.humanoid_lab import _push, _state

    h = load_humanoid(values["robot"])
    q, vel, acc = _state(h, values)
    _, f, ext = _push(h, q, values)
    r = h.zmp(q, vel, acc, contact="auto", external=ext)
    margin = float(r.margin)
    where = "inside" if margin >= 0 else "outside"
    v = Verdict().add(f"the ZMP is {abs(margin) * 100:.1f} cm {where} the edge of the support polygon "
                      f"(goal: at least {margin_min * 100:g} cm inside)", margin >= margin_min)
    if margin < margin_min:
        xs = np.asarray(r.support.vertices, float)[:, 0]
        x = float(r.zmp[0])
        front, back = float(xs.max()) - x, x - float(xs.min())
        where = (f"{abs(front) * 100:.1f} cm {'behind' if front >= 0 else 'beyond'} the front edge of "
                 f"the polygon, {back * 100:.1f} cm ahead of its back edge")
        if not np.any(f):
            v.hint = "Nobody pushes: the task's push is missing (set the lab up for this task)."
        elif front < back:
            v.hint = (f"The ZMP is {where}: the push still carries it towards the toes. "
                      "Lean further back (a negative lean).")
        else:
            v.hint = f"Now the ZMP is {where}: you leant back too far."
    return v
