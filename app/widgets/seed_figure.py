"""A figure of the seeds, redrawn from the library (placed where a lesson cites it).

params: ``figure`` (default ``"001-fig2"``), one of :data:`FIGURES`:

* seed 001: ``"001-fig1a"`` (a screw and its pitch), ``"001-fig2"`` (a wrench with its reference
  scale: |F| = 35 N, |M| = 2.4 N·m, λ = −0.07 m), ``"001-fig3a"`` / ``"001-fig3b"`` (a pure force,
  a pure moment), ``"001-fig4a"`` (DEC1), ``"001-fig4b"`` (DEC2), ``"001-fig5"`` (DEC3),
  ``"001-fig6"`` (the ZMP construction on a tilted ground) — :mod:`screwzmp.scenes.figures`,
  :mod:`screwzmp.scenes.seed_figures`;
* seed 000: ``"000-fig27.3"`` (Figs. 27.2-27.3: ZMP and CoP in the three cases, on the 14-link
  biped pushed at the chest), ``"000-fig27.13"`` (the 14-link biped of Table 27.1 with its joints numbered, Figs.
  27.13-27.14), ``"000-fig27.20a"`` / ``"000-fig27.20b"`` (the two-body model of the ZMP
  compensation by the stance hip / ankle of the 20-link biped, with m, J_k*, ℓ, L and the gain of
  eq. 27.40 from :func:`screwzmp.control.zmp_feedback.two_body_of`), ``"000-fig27.22"`` (the
  20-link biped of Table 27.2, Fig. 27.22), ``"000-fig27.25"`` (its nine sagittal DOFs of the
  stability example, renumbered 1'-9' with their actuators of Table 27.3).

or ``figures`` (a list of them): then a menu picks one. One more control: whether to show
the labels. The decompositions are computed (the numbers under the
view), the bipeds are drawn from their URDF with every joint axis from pinocchio.
"""

from __future__ import annotations

import numpy as np

from screwzmp.errors import InvalidInputError

from . import LegendItem, Number, Output, checkbox, select

TITLE = "A figure of the seeds, redrawn"

FIGURES = ("001-fig1a", "001-fig2", "001-fig3a", "001-fig3b", "001-fig4a", "001-fig4b", "001-fig5", "001-fig6",
           "000-fig27.3", "000-fig27.13", "000-fig27.20a", "000-fig27.20b", "000-fig27.22", "000-fig27.25")

_TITLES = {
    "001-fig1a": "Seed 001, Fig. 1a: a screw",
    "001-fig2": "Seed 001, Figs. 1b and 2: a wrench and its reference lengths",
    "001-fig3a": "Seed 001, Fig. 3a: a pure force",
    "001-fig3b": "Seed 001, Fig. 3b: a pure moment",
    "001-fig4a": "Seed 001, Fig. 4a: DEC1, a force into two forces",
    "001-fig4b": "Seed 001, Fig. 4b: DEC2, a moment into two moments",
    "001-fig5": "Seed 001, Fig. 5: DEC3, a force into a force and a moment",
    "001-fig6": "Seed 001, Fig. 6: the ZMP constructed from the ground wrench",
    "000-fig27.3": "Seed 000, Figs. 27.2-27.3: ZMP and CoP — balanced, unbalanced (IZMP), on a pinpoint",
    "000-fig27.13": "Seed 000, Figs. 27.13-27.14: the 14-link biped and its joints",
    "000-fig27.20a": "Seed 000, Fig. 27.20a: the ZMP compensated by the hip — two bodies hinged at q6",
    "000-fig27.20b": "Seed 000, Fig. 27.20b: the ZMP compensated by the ankle — two bodies hinged at q4",
    "000-fig27.22": "Seed 000, Fig. 27.22: the 20-link biped and its joints",
    "000-fig27.25": "Seed 000, Fig. 27.25: the nine sagittal degrees of freedom of the stability example",
}


def _names(params: dict) -> list[str]:
    names = params.get("figures") or [params.get("figure", "001-fig2")]   # default: Fig. 2
    if not isinstance(names, list) or not names or any(n not in FIGURES for n in names):
        raise InvalidInputError(f"seed_figure needs params.figure (or a list params.figures) from {', '.join(FIGURES)}",
                                figure=params.get("figure"), figures=params.get("figures"))
    return names


def controls(params: dict) -> list:
    """The controls of a seed figure: a menu of the figures when ``params`` allows more than one (``figure``,
    see :data:`FIGURES`), and whether the labels are shown."""
    names = _names(params)
    menu = [select("figure", "figure", [(n, _TITLES[n]) for n in names], names[0])] if len(names) > 1 else []
    return menu + [checkbox("labels", "show the labels", True)]


def _path(c) -> str:
    p = getattr(c, "path", None)
    return p.lower() if hasattr(p, "lower") else str(p)


def _split(cmds) -> tuple[list, list]:
    """(scene under /meshcat, viewer/camera commands elsewhere)."""
    scene, cam = [], []
    for c in cmds:
        (scene if _path(c).startswith("/meshcat") else cam).append(c)
    return scene, cam


def _no_labels(cmds) -> list:
    return [c for c in cmds if "/labels/" not in _path(c) and not _path(c).endswith("/labels")]


def update(values: dict, params: dict) -> Output:
    """The widget's answer for the control ``values`` and the lesson's ``params``: the 3D scene of the
    figure, its legend and the numbers the seed prints."""
    from screwzmp.scenes import COLORS, css

    names = _names(params)
    name = values.get("figure", names[0])
    numbers, legend, msg = [], [], _TITLES[name]
    if name in ("001-fig1a", "001-fig2", "001-fig3a", "001-fig3b", "001-fig6"):
        from screwzmp.scenes.figures import seed_figure

        scene, cam = _split(seed_figure({"001-fig2": "fig2"}.get(name, name[4:])))
        legend = [LegendItem(css(COLORS["wrench"]), "force (arrow) and moment along the axis (discs, large → small)"),
                  LegendItem(css(COLORS["axis"]), "the screw axis (Δ)"),
                  LegendItem(css(COLORS["scale"]), "reference lengths: m, N, N·m")]
        if name == "001-fig6":
            legend += [LegendItem(css(COLORS["point"]), "P: the axis meets the ground"),
                       LegendItem(css(COLORS["normal"]), "$W'_n$, normal to the ground"),
                       LegendItem(css(COLORS["perp"]), "$W'_\\perp$, perpendicular to $W^{grf}$"),
                       LegendItem(css(COLORS["lever"]), "$l$, from P to the ZMP"),
                       LegendItem(css(COLORS["zmp"]), "the ZMP and the force there"),
                       LegendItem(css(COLORS["moment"]), "$\\bar m_n$, the moment left about the normal")]
    elif name in ("001-fig4a", "001-fig4b", "001-fig5"):
        from screwzmp.scenes import seed_figures as sf

        scene, cam, r = {"001-fig4a": sf.fig4a, "001-fig4b": sf.fig4b, "001-fig5": sf.fig5}[name]()
        numbers = [Number("intensities", "the two (pseudo-)intensities $v'_1, v'_2$", list(r.intensities), "N or N·m",
                          3),
                   Number("residual", "$|W'_1 + W'_2 - W|$ (sum of the Plücker coordinates, eq. 5)",
                          float(np.linalg.norm(np.r_[(r.total().force - r.wrench.force),
                                                     (r.total().moment - r.wrench.moment)])),
                          "", 1)]
        legend = [LegendItem(css(COLORS["force"]), "the given force or moment"),
                  LegendItem(css(COLORS["normal"]), "first component"),
                  LegendItem(css(COLORS["perp"]), "second component (DEC1, DEC2)"),
                  LegendItem(css(COLORS["moment"]), "the moment $M'$ (DEC3)"),
                  LegendItem(css(COLORS["axis"]), "the axes"),
                  LegendItem(css(COLORS["scale"]), "reference lengths: m, N, N·m")]
        msg = f"{_TITLES[name]} — {r.why}"
    elif name == "000-fig27.3":
        from screwzmp.models import load_biped
        from screwzmp.scenes.seed_figures import fig27_3

        scene, cam, res = fig27_3(load_biped("vukobratovic14"))
        (ra, _, aa), (rb, _, ab), (rc, _, ac) = res
        numbers = [Number("zmp_a", "a) ZMP = CoP (world)", ra.zmp, "m", 3),
                   Number("izmp_b", "b) IZMP (world)", rb.zmp, "m", 3),
                   Number("cop_b", "b) CoP, on the front edge", ab.cop, "m", 3),
                   Number("moment_b", "b) unbalanced moment $R_z d$", ab.unbalanced_moment, "N·m", 1),
                   Number("zmp_c", "c) ZMP = CoP on the pinpoint", rc.zmp, "m", 3)]
        legend = [LegendItem(css(COLORS["support"]), "support polygon"),
                  LegendItem(css(COLORS["zmp"]), "ZMP (inside)"),
                  LegendItem(css(COLORS["izmp"]), "imaginary ZMP and its distance $d$ from the edge"),
                  LegendItem(css(COLORS["cop"]), "centre of pressure"),
                  LegendItem(css(COLORS["force"]), "the ground reaction, at the CoP"),
                  LegendItem("#9467bd", "the push at the chest")]
    elif name in ("000-fig27.20a", "000-fig27.20b"):
        from screwzmp.control.settings import COMPENSATING_JOINTS
        from screwzmp.models import load_biped
        from screwzmp.scenes.seed_figures import fig27_20

        joint = COMPENSATING_JOINTS["hip" if name.endswith("a") else "ankle"]
        scene, cam, tb = fig27_20(load_biped("vukobratovic20"), joint)
        numbers = [Number("m", "upper body's mass $m$ (all the joint carries)", tb.m, "kg", 2),
                   Number("J", "its inertia about the axis, $J_k^*$", tb.J, "kg·m²", 2),
                   Number("ell", "$\\ell = |kC|$ (normal to the axis)", tb.ell, "m", 3),
                   Number("L", "$L = |Ok|$", tb.L, "m", 3),
                   Number("cos", "$\\cos(\\varphi - \\alpha)$", tb.cos_phi_alpha, "", 3),
                   Number("gain", "$\\Delta P_{ZMP}/M_{ZMP} = 1/(1 + m\\ell L\\cos(\\varphi-\\alpha)/J_k^*)$ "
                          "(eq. 27.40)", tb.gain, "", 3)]
        legend = [LegendItem(css(COLORS["lever"]), "the compensating joint $k$ and its axis"),
                  LegendItem(css(COLORS["com"]), "C: mass centre of the upper body"),
                  LegendItem(css(COLORS["cop"]), "$\\ell$: from $k$ to C"),
                  LegendItem(css(COLORS["normal"]), "$L$: from the ZMP point O to $k$"),
                  LegendItem(css(COLORS["zmp"]), "O: the nominal ZMP point"),
                  LegendItem(css(COLORS["support"]), "the stance sole")]
    elif name == "000-fig27.25":
        from screwzmp.control.actuators import SEED_9DOF_TO_20LINK, TABLE_27_3_JOINTS
        from screwzmp.models import load_biped
        from screwzmp.scenes.seed_figures import fig27_25

        act = {j: kind for kind, js in TABLE_27_3_JOINTS.items() for j in js}
        b = load_biped("vukobratovic20")
        q = np.zeros(b.n)
        q[[10, 11, 12]] = (-0.4, 0.8, -0.4)   # the swing leg lifted, knee forward: the legs apart
        scene, cam = fig27_25(b, dict(SEED_9DOF_TO_20LINK), act, q=q)
        numbers = [Number("n", "degrees of freedom of the example ($n$)", len(SEED_9DOF_TO_20LINK), "", 0),
                   Number("m", "powered ($m$), with the motors M1/M2 of Table 27.3", len(act), "", 0)]
        legend = [LegendItem(css(COLORS["lever"]), "a powered joint: its new number, the 20-link joint, its motor"),
                  LegendItem(css(COLORS["izmp"]), "1': the unpowered rotation about the sole's edge"),
                  LegendItem(css(COLORS["link"]), "the 20-link biped (translucent)")]
    else:
        from screwzmp.models import load_biped
        from screwzmp.scenes.seed_figures import joint_map

        b = load_biped("vukobratovic14" if name == "000-fig27.13" else "vukobratovic20")
        scene, cam = joint_map(b)
        numbers = [Number("n", "joints (seed numbering)", b.n, "", 0),
                   Number("mass", "total mass", b.total_mass, "kg", 2)]
        legend = [LegendItem(css(COLORS["lever"]), "a powered joint's axis, with its number"),
                  LegendItem(css(COLORS["izmp"]), "an unpowered joint: the whole body tipping about the sole's edge"),
                  LegendItem(css(COLORS["link"]), "the links (URDF, translucent)")]
    if not values["labels"]:
        scene = _no_labels(scene)
    return Output(scene=scene, numbers=numbers, legend=legend, message=msg, camera=cam)
