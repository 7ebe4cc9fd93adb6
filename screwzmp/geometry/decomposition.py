"""Decomposition of a wrench into two wrenches on given screws (seed 001, section IV).

Each rule is a function that either returns a :class:`Decomposition` — the (pseudo-)
intensities, the component wrenches (which sum back to the input, eq. 5), whether the answer is
unique and why — or raises :class:`~screwzmp.errors.DecompositionError` whose ``condition``
names the condition of the seed's rule that fails:

=============  ==========================================================================
rule           conditions (``condition`` values)
=============  ==========================================================================
:func:`dec1`   pure force (``"pure_force"``); given axes pure-force screws (``"pitch"``);
               axes meet in one point (``"concurrent"``) and ω in the plane of ω'_1, ω'_2
               (``"coplanar_directions"``) — or all parallel (``"parallel"``) and in one
               plane (``"coplanar"``); coinciding given axes must be the force's axis
               (``"axes"``).
:func:`dec2`   pure moment (``"pure_moment"``); pure-moment screws (``"pitch"``); ω in the
               plane of ω'_1, ω'_2 (``"coplanar_directions"``) or all parallel
               (``"parallel"``).
:func:`dec3`   pure force; (Δ) ∥ (Δ)'_f (``"parallel"``); (Δ)'_m ⊥ the plane of (Δ) and
               (Δ)'_f (``"perpendicular"``).
:func:`theorem1`  force present (``"force"``); (Δ)'_f = (Δ) (``"force_axis_coincides"``);
               (Δ)'_m ∥ (Δ) (``"moment_axis_parallel"``); pitches 0 and ∞ (``"pitch"``).
:func:`theorem2`  finite pitch (``"finite_pitch"``); λ'_1 = λ'_2 = λ (``"pitches"``); the axes
               satisfy DEC1 (its conditions above).
:func:`theorem3`  (Δ) ∥ (Δ)'_f (``"parallel"``); condition (7) (``"condition_7"``).
=============  ==========================================================================

Theorems 1 and 2 are *sufficient* conditions only (the seed notes their converses are false):
a refusal means "this theorem does not apply", not "no decomposition exists". The general
linear solve :func:`decompose` answers the latter for any two screws.

All computations happen in the wrench's frame; axes given in other frames are converted.
Intensities are signed along each screw's direction ω'_i; for a pure-moment screw (λ = ∞) the
number is the pseudo-intensity v* (seed 001 eq. 4) and ``pseudo[i]`` is True.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Union

import numpy as np

from screwzmp.checks import TOL, as_vec3, cross3, unit
from screwzmp.errors import DecompositionError, DegenerateGeometryError, InvalidInputError
from screwzmp.geometry.frames import same_frame
from screwzmp.geometry.line import Line
from screwzmp.geometry.screw import Screw
from screwzmp.geometry.wrench import Wrench

__all__ = [
    "RULES",
    "Decomposition",
    "dec1",
    "dec2",
    "dec3",
    "decompose",
    "theorem1",
    "theorem2",
    "theorem3",
    "theorem3_moment_direction",
]

AxisLike = Union[Line, Screw]


@dataclass(frozen=True)
class Decomposition:
    """The result of a decomposition rule.

    ``intensities[i]`` is the signed (pseudo-)intensity on ``screws[i]`` (along its ω);
    ``components[i] = Wrench.on_screw(screws[i], intensities[i])``; ``unique`` says whether the
    seed's rule makes the answer unique, ``why`` says why (or why not) in words; ``case`` names
    the branch of the rule that applied.
    """

    rule: str
    wrench: Wrench
    screws: tuple[Screw, Screw]
    intensities: tuple[float, float]
    components: tuple[Wrench, Wrench]
    pseudo: tuple[bool, bool]
    unique: bool
    why: str
    case: str

    def total(self) -> Wrench:
        """``components[0] + components[1]`` (equals ``wrench``, seed 001 eq. 5)."""
        return self.components[0] + self.components[1]

    def as_dict(self) -> dict:
        """The decomposition as JSON: rule, case, uniqueness and why, and the two component
        wrenches with their intensities."""
        return {
            "rule": self.rule,
            "case": self.case,
            "unique": self.unique,
            "why": self.why,
            "intensities": list(self.intensities),
            "pseudo": list(self.pseudo),
            "components": [
                {
                    "force": c.force,
                    "moment": c.moment,
                    "axis_point": s.r,
                    "axis_direction": s.omega,
                    "pitch": None if s.is_pure_moment else s.pitch,  # None: λ = ∞
                    "pure_moment": s.is_pure_moment,
                }
                for c, s in zip(self.components, self.screws)
            ],
        }

    to_dict = as_dict  # the earlier name


# -- helpers ------------------------------------------------------------------------------
def _fail(message: str, condition: str, **values: Any) -> DecompositionError:
    err = DecompositionError(message, condition=condition, **values)
    err.values["condition"] = condition  # so that the app's 422 body names it too
    return err


def _in_frame(x: AxisLike, w: Wrench) -> AxisLike:
    return x if same_frame(x.frame, w.frame) else x.expressed_in(w.frame)


def _as_line(x: Any, w: Wrench, name: str, pitch: float | None) -> tuple[Line, Screw]:
    """An axis given as a Line or Screw → (line, screw with the required pitch)."""
    if isinstance(x, Screw):
        s = _in_frame(x, w)
        if pitch is not None and not (
            (math.isinf(pitch) and s.is_pure_moment) or (s.pitch == pitch)
        ):
            kind = "a pure moment (pitch = inf)" if math.isinf(pitch) else f"pitch {pitch}"
            raise _fail(f"{name} must be a screw of {kind}, not pitch {s.pitch}", "pitch", pitch=s.pitch)
        return s.axis, s
    if isinstance(x, Line):
        line = _in_frame(x, w)
        return line, Screw.on_axis(line, 0.0 if pitch is None else pitch)
    raise InvalidInputError(f"{name} must be a Line or a Screw")


def _as_direction_screw(x: Any, w: Wrench, name: str) -> Screw:
    """A pure-moment axis given as a Line, a Screw (pitch ∞) or a direction (3,)."""
    if isinstance(x, (Line, Screw)):
        _, s = _as_line(x, w, name, math.inf)
        return s
    d = unit(as_vec3(x, name), name)
    return Screw.pure_moment(d, frame=w.frame)


_KIND_WORDS = {
    "zero": "the zero wrench (no force, no moment)",
    "pure force": "a pure force (pitch 0)",
    "pure moment": "a pure moment (pitch ∞, no force)",
    "general": "a general wrench (a force with a moment along its axis, pitch λ ≠ 0)",
}


def _what(w: Wrench) -> str:
    """The wrench's kind in words, for error messages."""
    return _KIND_WORDS[w.kind]


def _scale(*pts: np.ndarray) -> float:
    return max([1.0] + [float(np.linalg.norm(p)) for p in pts])


def _build(rule, w, screws, v, unique, why, case) -> Decomposition:
    comps = tuple(Wrench.on_screw(s, vi) for s, vi in zip(screws, v))
    total = comps[0] + comps[1]
    if not total.isclose(w, rtol=1e-7, atol=1e-7):  # a wrong answer is never returned
        raise _fail(
            f"{rule}: the components do not sum back to the wrench (numerically degenerate input)",
            "numerical",
        )
    return Decomposition(
        rule=rule,
        wrench=w,
        screws=tuple(screws),  # type: ignore[arg-type]
        intensities=(float(v[0]), float(v[1])),
        components=comps,  # type: ignore[arg-type]
        pseudo=(screws[0].is_pure_moment, screws[1].is_pure_moment),
        unique=unique,
        why=why,
        case=case,
    )


def _solve(w: Wrench, screws) -> np.ndarray:
    A = np.column_stack([s.unit_plucker() for s in screws])
    v, *_ = np.linalg.lstsq(A, w.plucker(), rcond=None)
    return v


def _dec1_axes(axis: Line, l1: Line, l2: Line, tol: float) -> tuple[str, bool, str]:
    """Check DEC1's conditions on three lines; return (case, unique, why) or raise."""
    d, d1, d2 = axis.direction, l1.direction, l2.direction
    c12 = cross3(d1, d2)
    if np.linalg.norm(c12) <= tol:  # the two given axes are parallel
        if l1.same_axis(l2, tol):
            if not axis.same_axis(l1, tol):
                raise _fail(
                    "the two given axes coincide, but not with the force's axis, so no split "
                    "along them can reproduce the force",
                    "axes",
                )
            return ("coinciding", False, "the two given axes coincide with the force's axis: "
                    "any split v'_1 + v'_2 = v works; this one splits it equally")
        if np.linalg.norm(cross3(d, d1)) > tol:
            raise _fail(
                "the given axes are parallel to each other but not to the force's axis "
                "(DEC1 case 2 needs all three axes parallel)",
                "parallel",
            )
        normal = cross3(d1, l2.point - l1.point)
        normal /= np.linalg.norm(normal)
        off = float((axis.point - l1.point) @ normal)
        if abs(off) > tol * _scale(axis.point, l1.point, l2.point):
            raise _fail(
                "the three parallel axes do not lie in one plane (DEC1 case 2)",
                "coplanar",
                distance_from_plane=off,
            )
        return ("parallel", True, "three parallel coplanar axes, the two given ones distinct: "
                "the decomposition is unique (DEC1)")
    try:
        p = l1.intersection(l2, tol)
    except DegenerateGeometryError:
        raise _fail(
            "the two given axes do not meet (they are skew), so the three axes cannot meet in "
            "one point (DEC1 case 1)",
            "concurrent",
            distance=l1.distance(l2),
        ) from None
    if not axis.contains(p, tol):
        raise _fail(
            "the axes do not meet in one point: the force's axis misses the point where the "
            "two given axes cross (DEC1 case 1)",
            "concurrent",
            meeting_point=p.tolist(),
            distance=axis.distance_to_point(p),
        )
    if abs(float(d @ c12)) > tol * float(np.linalg.norm(c12)):
        raise _fail(
            "the force's direction is not in the plane spanned by the two given directions "
            "(DEC1 case 1)",
            "coplanar_directions",
        )
    return ("concurrent", True, "the axes meet in one point and the two given axes differ: "
            "the decomposition is unique (DEC1)")


# -- the rules -----------------------------------------------------------------------------
def dec1(wrench: Wrench, axis1: AxisLike, axis2: AxisLike, tol: float = TOL) -> Decomposition:
    """DEC1: a pure force along (Δ) into pure forces along (Δ)'_1, (Δ)'_2 (seed 001 §IV)."""
    w = wrench
    if w.kind != "pure force":
        raise _fail(f"DEC1 decomposes a pure force, but this wrench is {_what(w)}", "pure_force")
    l1, s1 = _as_line(axis1, w, "axis 1", 0.0)
    l2, s2 = _as_line(axis2, w, "axis 2", 0.0)
    case, unique, why = _dec1_axes(w.axis(), l1, l2, tol)
    if case == "coinciding":
        v = w.intensity * float(w.axis().direction @ l1.direction)
        vi = np.array([0.5 * v, 0.5 * v * float(l1.direction @ l2.direction)])
    else:
        vi = _solve(w, (s1, s2))
    return _build("DEC1", w, (s1, s2), vi, unique, why, case)


def dec2(wrench: Wrench, axis1: Any, axis2: Any, tol: float = TOL) -> Decomposition:
    """DEC2: a pure moment into pure moments along two axes (only directions matter)."""
    w = wrench
    if w.kind != "pure moment":
        raise _fail(f"DEC2 decomposes a pure moment, but this wrench is {_what(w)}", "pure_moment")
    s1 = _as_direction_screw(axis1, w, "axis 1")
    s2 = _as_direction_screw(axis2, w, "axis 2")
    m = w.moment
    d = m / np.linalg.norm(m)
    d1, d2 = s1.omega, s2.omega
    c12 = cross3(d1, d2)
    if np.linalg.norm(c12) <= tol:
        if np.linalg.norm(cross3(d, d1)) > tol:
            raise _fail(
                "the given axes are parallel to each other but not to the moment (DEC2 case 2)",
                "parallel",
            )
        v = float(m @ d1)
        vi = np.array([0.5 * v, 0.5 * v * float(d1 @ d2)])
        return _build("DEC2", w, (s1, s2), vi, False,
                      "all axes parallel: any split v*'_1 + v*'_2 = v* works (DEC2 case 2); "
                      "this one splits it equally", "parallel")
    if abs(float(d @ c12)) > tol * float(np.linalg.norm(c12)):
        raise _fail(
            "the moment's direction is not in the plane spanned by the two given directions "
            "(DEC2 case 1)",
            "coplanar_directions",
        )
    vi = _solve(w, (s1, s2))
    return _build("DEC2", w, (s1, s2), vi, True,
                  "distinct directions spanning a plane that contains the moment: unique (DEC2)",
                  "coplanar")


def dec3(wrench: Wrench, force_axis: AxisLike, moment_axis: Any, tol: float = TOL) -> Decomposition:
    """DEC3: a pure force F along (Δ) into F' along (Δ)'_f and a moment M' about (Δ)'_m.

    Possible iff (Δ) ∥ (Δ)'_f and (Δ)'_m ⊥ the plane of (Δ) and (Δ)'_f; then |F'| = |F| and
    ``M' = −r ∧ F`` with r from a point of (Δ) to a point of (Δ)'_f (seed 001 Fig. 5).
    """
    w = wrench
    if w.kind != "pure force":
        raise _fail(f"DEC3 decomposes a pure force, but this wrench is {_what(w)}", "pure_force")
    lf, sf = _as_line(force_axis, w, "force axis", 0.0)
    sm = _as_direction_screw(moment_axis, w, "moment axis")
    ax = w.axis()
    d = ax.direction
    if np.linalg.norm(cross3(d, lf.direction)) > tol:
        raise _fail("the new force axis is not parallel to the force's axis (DEC3)", "parallel")
    r = lf.point - ax.point
    r_perp = r - (r @ d) * d
    F = w.force
    Mp = -cross3(r, F)
    if np.linalg.norm(r_perp) <= tol * _scale(lf.point, ax.point):
        why = "the axes coincide: F' = F and M' = 0 (any moment axis)"
        case = "coinciding"
    else:
        plane_normal = cross3(d, r_perp)
        plane_normal /= np.linalg.norm(plane_normal)
        if np.linalg.norm(cross3(plane_normal, sm.omega)) > tol:
            raise _fail(
                "the moment axis is not perpendicular to the plane spanned by the two force "
                "axes (DEC3)",
                "perpendicular",
                required_direction=plane_normal.tolist(),
            )
        why = "DEC3 fixes F' = F and M' = −r ∧ F: unique"
        case = "translated"
    vi = np.array([float(F @ lf.direction), float(Mp @ sm.omega)])
    return _build("DEC3", w, (sf, sm), vi, True, why, case)


def theorem1(wrench: Wrench, force_axis: AxisLike, moment_axis: Any, tol: float = TOL) -> Decomposition:
    """Theorem 1: W into a pure force on (Δ)'_f = (Δ) and a pure moment with (Δ)'_m ∥ (Δ).

    ``v'_f = v``, ``v'_m = λ v`` (signs along the given directions).
    """
    w = wrench
    if w.intensity == 0.0:
        raise _fail("Theorem 1 needs a wrench with a force; this one is a pure moment or zero", "force")
    lf, sf = _as_line(force_axis, w, "force axis", 0.0)
    sm = _as_direction_screw(moment_axis, w, "moment axis")
    ax = w.axis()
    if not ax.same_axis(lf, tol):
        raise _fail(
            "the force axis does not coincide with the wrench's axis (Theorem 1); its "
            "conditions are sufficient only — try Theorem 3",
            "force_axis_coincides",
            distance=ax.distance(lf),
        )
    if np.linalg.norm(cross3(ax.direction, sm.omega)) > tol:
        raise _fail(
            "the moment axis is not parallel to the wrench's axis (Theorem 1); try Theorem 3",
            "moment_axis_parallel",
        )
    v, lam = w.intensity, w.pitch
    vi = np.array([v * float(ax.direction @ lf.direction), lam * v * float(ax.direction @ sm.omega)])
    return _build("Theorem 1", w, (sf, sm), vi, True,
                  "the force part is fixed by f, the moment part by what remains: unique",
                  "parallel")


def theorem2(wrench: Wrench, screw1: Screw, screw2: Screw, tol: float = TOL) -> Decomposition:
    """Theorem 2: W (pitch λ) onto two screws of pitch λ whose axes satisfy DEC1."""
    w = wrench
    if not (isinstance(screw1, Screw) and isinstance(screw2, Screw)):
        raise InvalidInputError("Theorem 2 takes two Screws (axes with pitches)")
    if w.is_zero or w.is_pure_moment:
        raise _fail(
            f"Theorem 2 needs a wrench of finite pitch; this one is {_what(w)} "
            "(for a pure moment use DEC2)",
            "finite_pitch",
        )
    s1, s2 = _in_frame(screw1, w), _in_frame(screw2, w)
    lam = w.pitch
    pt = 1e-12 + tol * abs(lam)
    if s1.is_pure_moment or s2.is_pure_moment or abs(s1.pitch - lam) > pt or abs(s2.pitch - lam) > pt:
        raise _fail(
            "the pitches differ: Theorem 2 needs λ'_1 = λ'_2 = λ "
            f"(here λ = {lam:.6g}, λ'_1 = {s1.pitch:.6g}, λ'_2 = {s2.pitch:.6g}); its conditions "
            "are sufficient only — see decompose()",
            "pitches",
            pitch=lam,
            pitch1=s1.pitch,
            pitch2=s2.pitch,
        )
    case, unique, why = _dec1_axes(w.axis(), s1.axis, s2.axis, tol)
    if case == "coinciding":
        v = w.intensity * float(w.axis().direction @ s1.omega)
        vi = np.array([0.5 * v, 0.5 * v * float(s1.omega @ s2.omega)])
    else:
        vi = _solve(w, (s1, s2))
    return _build("Theorem 2", w, (s1, s2), vi, unique, why.replace("DEC1", "Theorem 2 via DEC1"), case)


def theorem3_moment_direction(wrench: Wrench, force_axis: AxisLike, tol: float = TOL) -> np.ndarray:
    """The vector ``ω ∧ (r'_f − r) + λ ω`` of condition (7) (its direction is the only
    feasible ω'_m; zero when any moment axis works, i.e. the force axis is (Δ) and λ = 0)."""
    w = wrench
    lf, _ = _as_line(force_axis, w, "force axis", 0.0)
    ax = w.axis()
    if np.linalg.norm(cross3(ax.direction, lf.direction)) > tol:
        raise _fail("the force axis is not parallel to the wrench's axis (Theorem 3)", "parallel")
    return cross3(ax.direction, lf.point - ax.point) + w.pitch * ax.direction


def theorem3(wrench: Wrench, force_axis: AxisLike, moment_axis: Any, tol: float = TOL) -> Decomposition:
    """Theorem 3: W into a pure force on (Δ)'_f and a pure moment along ω'_m, iff
    (Δ) ∥ (Δ)'_f and condition (7): ``(ω ∧ (r'_f − r) + λ ω) ∥ ω'_m``. Then (eq. 9)
    ``v'_f = v`` and ``v'_m = v (ω ∧ (r'_f − r) + λ ω)·ω'_m``.
    """
    w = wrench
    sm = _as_direction_screw(moment_axis, w, "moment axis")
    if w.is_zero:
        raise _fail("the zero wrench has no axis to decompose", "force")
    if w.is_pure_moment:  # v = 0: the force part vanishes, the moment must lie along ω'_m
        lf, sf = _as_line(force_axis, w, "force axis", 0.0)
        m = w.moment
        if np.linalg.norm(cross3(m / np.linalg.norm(m), sm.omega)) > tol:
            raise _fail("the wrench is a pure moment not parallel to ω'_m (Theorem 3 with v = 0)",
                        "condition_7")
        return _build("Theorem 3", w, (sf, sm), np.array([0.0, float(m @ sm.omega)]), True,
                      "pure moment: v'_f = 0 and the whole moment lies along ω'_m", "pure_moment")
    lf, sf = _as_line(force_axis, w, "force axis", 0.0)
    c = theorem3_moment_direction(w, lf, tol)
    v = w.intensity
    nc = float(np.linalg.norm(c))
    if nc > tol * _scale(lf.point, w.axis().point) and np.linalg.norm(cross3(c / nc, sm.omega)) > tol:
        raise _fail(
            "condition (7) fails: ω ∧ (r'_f − r) + λω is not parallel to the moment axis ω'_m, "
            "so no pure moment along ω'_m can make up the difference (Theorem 3)",
            "condition_7",
            required_direction=(c / nc).tolist(),
            given_direction=sm.omega.tolist(),
        )
    d = w.axis().direction
    vi = np.array([v * float(d @ lf.direction), v * float(c @ sm.omega)])
    return _build("Theorem 3", w, (sf, sm), vi, True,
                  "the lower row of eq. 8 fixes v'_f = ±v, eq. 9 then fixes v'_m: unique",
                  "parallel")


def decompose(wrench: Wrench, screw1: Screw, screw2: Screw, tol: float = 1e-9) -> Decomposition:
    """General two-screw decomposition by solving eq. 5 in Plücker coordinates.

    Feasible iff ``(m; f)`` lies in the span of the two unit screws; unique iff they are
    linearly independent. Refuses (``condition="span"``) when no intensities reproduce W.
    """
    w = wrench
    if not (isinstance(screw1, Screw) and isinstance(screw2, Screw)):
        raise InvalidInputError("decompose takes two Screws (axes with pitches)")
    s1, s2 = _in_frame(screw1, w), _in_frame(screw2, w)
    A = np.column_stack([s1.unit_plucker(), s2.unit_plucker()])
    x = w.plucker()
    v, _, rank, _ = np.linalg.lstsq(A, x, rcond=None)
    resid = float(np.linalg.norm(A @ v - x))
    if resid > tol * max(1.0, float(np.linalg.norm(x))) * 10:
        raise _fail("no intensities on these two screws reproduce the wrench", "span", residual=resid)
    unique = rank == 2
    why = ("the two unit screws are linearly independent: unique" if unique else
           "the two unit screws are linearly dependent: infinitely many splits (least-norm shown)")
    return _build("general", w, (s1, s2), v, unique, why, "span")


RULES = {
    "DEC1": dec1,
    "DEC2": dec2,
    "DEC3": dec3,
    "theorem1": theorem1,
    "theorem2": theorem2,
    "theorem3": theorem3,
    "general": decompose,
}
