"""Exercises of the lessons and their checking (on the server: the page never sees answers).

Kinds (declared in a lesson's front matter, see ``lessons/README.md``):

* ``numeric`` — one number; right when ``|given - answer| <= tolerance`` (absolute) or
  ``<= rel_tolerance * |answer|``.
* ``vector`` — a few numbers (e.g. a force); right when every component is within tolerance.
* ``point`` — a point (2 or 3 coordinates, entered or clicked); right when its Euclidean
  distance to the answer is within ``tolerance`` (metres).
* ``formula`` — an expression in the declared ``variables``, parsed safely
  (:mod:`app.formula`, never ``eval``) and compared by symbolic/numeric equivalence (a
  *derivation*).
* ``choice`` — one of ``choices`` (by index).
* ``design`` — a *design task*: the learner sets some controls of a widget of the lesson (the
  ``fields``) to reach a goal; the server validates them with the widget's own controls and
  runs ``check``, a plain module-level function ``check(values, **goal) -> Verdict`` of
  :mod:`app.design_checks` that computes the outcome with the library (a synthesis, a
  simulation, a ZMP) and says which criteria of the goal are met. There is no single answer;
  ``solution_values`` is one design that works (the lesson test checks that it does).

Hints escalate. ``hints`` is a ladder, from a nudge to nearly the answer (``hint`` alone is a
ladder of one). A wrong answer on the learner's attempt ``n`` (1, 2, …; the page counts them,
see ``course.js``) gets:

1. first the mistake-specific hint, when the answer matches one of the lesson's ``mistakes``
   or an automatic diagnosis (wrong sign, a factor of 10 from a unit, swapped coordinates, the
   reciprocal, a missing variable; for a design, the check's own diagnosis of that design) —
   these stay, at every attempt;
2. then the ladder's rung for this attempt, ``hints[min(n, len) - 1]``: a nudge first, more
   with every attempt;
3. from attempt ``solution_after = len(hints) + 1`` (at least 2) on, the answer says that the
   solution may be shown; :meth:`Exercise.solution_html` gives it (``solution`` text, or the
   answer itself) with the ``explanation``.

A wrong answer never tells the distance to the right one: a point gets "close" (within five
tolerances) or which coordinates are off; a vector which components are off.

Answers may be computed by the lesson from the library: ``compute`` holds Python (trusted
lesson content, run once on the server at load) that assigns ``answer`` and any other names;
``answer_var`` / a mistake's ``answer_var`` then name a variable of that namespace.
"""

from __future__ import annotations

import importlib
import math
import re
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from .formula import FormulaError, diagnose, equivalent, parse_formula
from .mathtext import escape, render_inline, render_markdown, tex

__all__ = ["KINDS", "CheckResult", "Exercise", "ExerciseSpecError", "exercise_from_spec"]

KINDS = ("numeric", "vector", "point", "formula", "choice", "design")
NEAR = 5.0  # a point within NEAR tolerances of the answer is "close"


class ExerciseSpecError(ValueError):
    """A lesson file declares an exercise wrongly (a bug in the lesson, caught by its test)."""


@dataclass
class CheckResult:
    """The verdict on one answer: ``correct``, the ``message`` shown (HTML), an optional
    ``hint`` (HTML), the ``distance`` of a right point answer to the exact one, and the
    ``echo`` of what was understood (a parsed formula, HTML)."""

    correct: bool
    message: str  # HTML
    hint: str | None = None  # HTML
    distance: float | None = None  # only for a right answer (a wrong one must not guide a search)
    echo: str | None = None  # HTML: what we understood (the parsed formula)
    level: int = 0  # which rung of the hint ladder was shown (0: none)
    solution_available: bool = False
    counts: bool = True  # an attempt (False: the input could not be read at all)
    criteria: list | None = None  # design: [{"text": HTML, "met": bool}]

    def as_dict(self) -> dict:
        """The verdict as the JSON body of ``POST /api/lessons/{slug}/exercises/{id}/check``."""
        return {
            "correct": self.correct,
            "message": self.message,
            "hint": self.hint,
            "distance": self.distance,
            "echo": self.echo,
            "level": self.level,
            "solution_available": self.solution_available,
            "counts": self.counts,
            "criteria": self.criteria,
        }


@dataclass
class _Judgement:
    """What a kind's checker found; :meth:`Exercise.check` turns it into the answer."""

    correct: bool
    specific: str | None = None  # a mistake-specific hint (Markdown)
    detail: str = ""  # appended to "Not yet." (Markdown): which coordinate is off, ...
    echo: str | None = None
    distance: float | None = None
    counts: bool = True
    criteria: list | None = None


@dataclass
class Exercise:
    """One exercise of a lesson, as its TOML block declares it (lessons/README.md): ``kind``
    (numeric, vector, point, choice, formula, design), the ``prompt``, the ``answer`` and
    its tolerance, hints and the solution shown after ``solution_after`` wrong attempts."""

    id: str
    kind: str
    prompt: str
    answer: Any = None
    title: str = ""
    number: str = ""  # "3.2": lesson 3, the second exercise placed in its body (set by the lesson)
    tolerance: float = 1e-3
    rel_tolerance: float = 0.0
    unit: str = ""
    hint: str = ""
    hints: list[str] = field(default_factory=list)
    mistakes: list[dict] = field(default_factory=list)
    variables: list[str] = field(default_factory=list)
    domain: dict = field(default_factory=dict)
    choices: list[str] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)  # component labels for vector/point
    explanation: str = ""  # shown once the answer is right, and with the solution
    solution: str = ""  # Markdown shown on request after the ladder; default: the answer itself
    pick: str = ""  # point: "ground" adds a clickable ground-plane plot
    # design tasks
    widget: str = ""  # the widget instance of the lesson whose controls are the fields
    widget_type: str = ""
    fields: list[str] = field(default_factory=list)
    fixed: dict = field(default_factory=dict)  # the other controls, fixed for this task
    checker: str = ""  # "module:function" (the TOML key is ``check``)
    goal: dict = field(default_factory=dict)  # keyword arguments of the check
    solution_values: dict = field(default_factory=dict)
    heavy: bool = False  # the check runs a synthesis/simulation (seconds): a worker's job

    # -- the ladder ------------------------------------------------------------------------
    @property
    def ladder(self) -> list[str]:
        """The hints in the order they are revealed: ``hints`` when given, else the single
        ``hint`` (or none)."""
        if self.hints:
            return list(self.hints)
        return [self.hint] if self.hint else []

    @property
    def solution_after(self) -> int:
        """The attempt from which the solution may be shown."""
        return max(2, len(self.ladder) + 1)

    @property
    def heading(self) -> str:
        """"Exercise <number> — <title>" (the parts that exist)."""
        num = f"Exercise {self.number}" if self.number else "Exercise"
        return f"{num} — {self.title}" if self.title else num

    # -- public description (no answer!) -------------------------------------------------
    def public(self) -> dict:
        """What a learner may see of the exercise (no answer, no solution): its id, kind, number,
        title, prompt, unit and the kind's own fields (variables, choices, design fields)."""
        d = {"id": self.id, "kind": self.kind, "number": self.number, "title": self.title,
             "prompt": self.prompt, "unit": self.unit, "solution_after": self.solution_after}
        if self.kind == "formula":
            d["variables"] = self.variables
        if self.kind == "choice":
            d["choices"] = self.choices
        if self.kind in ("vector", "point"):
            d["labels"] = self.labels
            d["size"] = len(self.answer)
        if self.kind == "design":
            d.update(widget=self.widget, fields=self.fields, fixed=self.fixed, goal=self.goal)
        return d

    # -- checking ---------------------------------------------------------------------------
    def check(self, given: Any, attempt: int | None = None) -> CheckResult:
        """Judge ``given`` on the learner's ``attempt`` (1-based; None = 1)."""
        n = max(1, int(attempt or 1))
        j: _Judgement = getattr(self, f"_judge_{self.kind}")(given)
        if j.correct:
            msg = "<strong>Right.</strong>"
            if self.explanation:
                msg += " " + render_inline(self.explanation)
            return CheckResult(True, msg, distance=j.distance, echo=j.echo, criteria=j.criteria)
        if not j.counts:  # unreadable input: say why, no hint, no attempt
            return CheckResult(False, render_inline(j.detail), None, echo=j.echo, counts=False)
        msg = "<strong>Not yet.</strong>" + (" " + render_inline(j.detail) if j.detail else "")
        ladder = self.ladder
        parts, level = [], 0
        if j.specific:
            parts.append(j.specific)
        if ladder:
            level = min(n, len(ladder))
            rung = ladder[level - 1]
            if rung not in parts:
                parts.append(rung)
        hint = " ".join(render_inline(p) for p in parts) if parts else None
        return CheckResult(False, msg, hint, echo=j.echo, level=level,
                           solution_available=n >= self.solution_after, criteria=j.criteria)

    def solution_html(self) -> str:
        """The worked solution: the lesson's ``solution`` text or the answer, and the explanation."""
        if self.solution:
            body = render_markdown(self.solution)
        else:
            body = f"<p>{self._answer_text()}</p>"
        if self.explanation:
            body += f"<p>{render_inline(self.explanation)}</p>"
        return body

    def _answer_text(self) -> str:
        unit = f" {escape(self.unit)}" if self.unit else ""
        if self.kind == "numeric":
            return f"The answer: <strong>{float(self.answer):.4g}</strong>{unit}."
        if self.kind in ("vector", "point"):
            n = len(self.answer)
            labels = self.labels or ["x", "y", "z"][:n]
            comps = ", ".join(
                f"{render_inline(labels[i]) if i < len(labels) else i + 1} = {float(v):.4g}"
                for i, v in enumerate(self.answer))
            return f"The answer: {comps}{unit}."
        if self.kind == "formula":
            import sympy as sp

            return "The answer: " + tex(sp.latex(self._parse(self.answer))) + "."
        if self.kind == "choice":
            return "The answer: " + render_inline(self.choices[int(self.answer)])
        if self.kind == "design":
            from .widgets import get_widget

            ctrls = get_widget(self.widget_type).control_map({})
            def shown(k, v):
                c = ctrls[k]
                if c.options:  # a menu: its label ("IV: the ZMP moves forward …")
                    return render_inline(dict(c.options).get(v, str(v)))
                unit = f" {escape(c.unit)}" if getattr(c, "unit", "") else ""
                return escape(_fmt_value(v)) + unit

            vals = ", ".join(f"{render_inline(ctrls[k].label)} = {shown(k, v)}"
                             for k, v in self.solution_values.items())
            return f"One design that reaches the goal: {vals}."
        return ""  # pragma: no cover

    # -- the kinds --------------------------------------------------------------------------
    def _close(self, a: float, b: float) -> bool:
        return abs(a - b) <= max(self.tolerance, self.rel_tolerance * abs(b))

    def _number(self, given: Any) -> float:
        if isinstance(given, bool) or not isinstance(given, (int, float)) or not math.isfinite(given):
            raise FormulaError("please enter a finite number")
        return float(given)

    def _vec(self, given: Any) -> np.ndarray:
        n = len(self.answer)
        if not isinstance(given, (list, tuple)) or len(given) != n:
            raise FormulaError(f"please enter {n} numbers")
        return np.array([self._number(g) for g in given])

    def _mistake_hint(self, match) -> str | None:
        for m in self.mistakes:
            if "answer" in m and match(m["answer"]):
                return m["hint"]
        return None

    def _label(self, i: int, fallback: str) -> str:
        return self.labels[i] if i < len(self.labels) else fallback

    def _judge_numeric(self, given: Any) -> _Judgement:
        try:
            x = self._number(given)
        except FormulaError as exc:
            return _Judgement(False, detail=exc.message, counts=False)
        a = float(self.answer)
        if self._close(x, a):
            return _Judgement(True)
        hint = self._mistake_hint(lambda v: self._close(x, float(v)))
        if hint is None and a != 0 and self._close(-x, a):
            hint = "The size is right but the sign is not: check the direction (right-hand rule)."
        if hint is None and a != 0 and x != 0:
            for k in (10.0, 100.0, 1000.0):
                if self._close(x / k, a) or self._close(x * k, a):
                    hint = f"Off by a factor {k:g}: check the units (m vs cm or mm, N vs kN)."
                    break
            else:
                if self._close(1.0 / x, a):
                    hint = "You have the reciprocal of the answer: which quantity is divided by which?"
        return _Judgement(False, hint)

    def _judge_vector(self, given: Any) -> _Judgement:
        try:
            x = self._vec(given)
        except FormulaError as exc:
            return _Judgement(False, detail=exc.message, counts=False)
        a = np.asarray(self.answer, dtype=float)
        if all(self._close(xi, ai) for xi, ai in zip(x, a)):
            return _Judgement(True)
        hint = self._mistake_hint(lambda v: all(self._close(xi, float(vi)) for xi, vi in zip(x, v)))
        if hint is None and np.any(a != 0) and all(self._close(-xi, ai) for xi, ai in zip(x, a)):
            hint = "Every component has the wrong sign: check the direction of the cross product."
        bad = [self._label(i, f"component {i + 1}") for i, (xi, ai) in enumerate(zip(x, a))
               if not self._close(xi, ai)]
        detail = ("Still wrong: " + ", ".join(bad) + ".") if hint is None and len(bad) < len(a) else ""
        return _Judgement(False, hint, detail)

    def _judge_point(self, given: Any) -> _Judgement:
        try:
            x = self._vec(given)
        except FormulaError as exc:
            return _Judgement(False, detail=exc.message, counts=False)
        a = np.asarray(self.answer, dtype=float)
        d = float(np.linalg.norm(x - a))
        tol = self.tolerance
        if d <= tol:
            return _Judgement(True, distance=d)
        hint = self._mistake_hint(lambda v: float(np.linalg.norm(x - np.asarray(v, float))) <= tol)
        if hint is None and np.linalg.norm(x + a) <= tol and np.linalg.norm(a) > tol:
            hint = "You have the mirror image through the origin: the signs of the coordinates are flipped."
        if hint is None and len(a) >= 2:
            sw = a.copy()
            sw[0], sw[1] = a[1], a[0]
            if np.linalg.norm(x - sw) <= tol and abs(a[0] - a[1]) > tol:
                hint = "You swapped the first two coordinates."
            else:
                for i in range(len(a)):
                    fl = a.copy()
                    fl[i] = -fl[i]
                    if abs(a[i]) > tol and np.linalg.norm(x - fl) <= tol:
                        hint = f"Almost: {self._label(i, f'coordinate {i + 1}')} has the wrong sign."
                        break
        if hint is not None:
            detail = ""
        elif d <= NEAR * tol:
            detail = "Close, but not within the tolerance: look for a small term you left out, or round less."
        else:
            # per coordinate, with the tolerance shared out: no distance, no direction
            ctol = tol / math.sqrt(len(a))
            off = [self._label(i, f"coordinate {i + 1}") for i in range(len(a)) if abs(x[i] - a[i]) > ctol]
            if len(off) < len(a):
                detail = ("The point is off in " + " and ".join(off) + "; "
                          + ("the other coordinate is" if len(a) - len(off) == 1 else "the others are")
                          + " right.")
            else:
                detail = "The point is far off in every coordinate."
        return _Judgement(False, hint, detail)

    def _parse(self, text: str):
        return parse_formula(text, self.variables)

    def _judge_formula(self, given: Any) -> _Judgement:
        if not isinstance(given, str):
            return _Judgement(False, detail="Please type a formula.", counts=False)
        try:
            expr = self._parse(given)
        except FormulaError as exc:
            # the parser says "could not read the formula near …": say it once
            detail = re.sub(r"^could not read the formula[:\s]*", "", exc.message).strip()
            detail = (detail[:1].upper() + detail[1:]).rstrip(".") + "." if detail else ""
            # plain text, not Markdown: "2*x" and "m_x" must come through as written
            return _Judgement(False, detail="I could not read that formula. " + _md_escape(detail),
                              counts=False)
        import sympy as sp

        echo = tex(sp.latex(expr))
        expected = self._parse(self.answer)
        dom = {k: tuple(v) for k, v in self.domain.items()}
        if equivalent(expr, expected, self.variables, dom).equal:
            return _Judgement(True, echo=echo)
        hint = None
        for m in self.mistakes:
            if "answer" in m and equivalent(expr, self._parse(m["answer"]), self.variables, dom).equal:
                hint = m["hint"]
                break
        if hint is None:
            hint = diagnose(expr, expected, dom)
        return _Judgement(False, hint, echo=echo)

    def _judge_choice(self, given: Any) -> _Judgement:
        if isinstance(given, bool) or not isinstance(given, (int, float)) or given != int(given) \
                or not 0 <= int(given) < len(self.choices):
            return _Judgement(False, detail="Please pick one of the choices.", counts=False)
        i = int(given)
        if i == int(self.answer):
            return _Judgement(True)
        return _Judgement(False, self._mistake_hint(lambda v: int(v) == i))

    # -- design tasks -----------------------------------------------------------------------
    def design_values(self, given: Any) -> dict:
        """The widget's full control values for a submitted design: the widget's defaults, the
        task's ``fixed`` values, the learner's ``fields`` — validated by the widget's controls
        (a value out of range raises :class:`InvalidInputError` with the control's name)."""
        from screwzmp.errors import InvalidInputError

        from .widgets import get_widget

        if not isinstance(given, dict):
            raise InvalidInputError("a design is a set of values: {" + ", ".join(
                f'"{f}": ...' for f in self.fields) + "}")
        unknown = sorted(set(given) - set(self.fields))
        missing = [f for f in self.fields if f not in given]
        if unknown or missing:
            raise InvalidInputError(
                "this design task takes exactly the values " + ", ".join(self.fields),
                unknown=unknown, missing=missing)
        values = dict(self.fixed)
        values.update(given)
        return get_widget(self.widget_type).validate(values, {})

    def run_check(self, values: dict):
        """Run a design task's checker on the learner's field ``values`` with the exercise's goal
        as keyword arguments; returns the checker's verdict."""
        return _resolve(self.checker)(values, **self.goal)

    def _judge_design(self, given: Any) -> _Judgement:
        from screwzmp.errors import ScrewZmpError

        try:
            values = self.design_values(given)
        except ScrewZmpError as exc:
            return _Judgement(False, detail=_md_escape(exc.message), counts=False)
        try:
            verdict = self.run_check(values)
        except ScrewZmpError as exc:  # the library refuses this design: that is the outcome
            return _Judgement(False, specific="The library refuses this design: " + _md_escape(exc.message))
        crit = [{"text": render_inline(t), "met": bool(m)} for t, m in verdict.criteria]
        return _Judgement(bool(verdict.met), verdict.hint, echo=None, criteria=crit)


def _md_escape(text: str) -> str:
    """A library or parser message as Markdown that renders as written (``m_x``, ``2*x``)."""
    return re.sub(r"([\\`*_\[\]<>$])", r"\\\1", str(text))


def _fmt_value(v: Any) -> str:
    if isinstance(v, bool):
        return "on" if v else "off"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


#: the app's own package: ``app`` in the repository, ``screwzmp.app`` installed from a wheel
_APP = __package__ or "app"


def _in_app(text: str) -> str:
    """Lesson files name the app ``app`` (``app.design_checks:…``, ``from app.widgets …``):
    under the app's real package when installed from a wheel."""
    if _APP == "app":
        return text
    return re.sub(r"(?<![\w.])app(?=[.:])", _APP, text)


def _resolve(path: str) -> Callable:
    mod, _, name = _in_app(path).partition(":")
    try:
        fn = getattr(importlib.import_module(mod), name)
    except (ImportError, AttributeError) as exc:
        raise ExerciseSpecError(f"the design check {path!r} does not exist: {exc}") from None
    if not callable(fn):
        raise ExerciseSpecError(f"the design check {path!r} is not a function")
    return fn


def _run_compute(code: str, where: str) -> dict:
    ns: dict[str, Any] = {}
    try:
        exec(compile(_in_app(code), f"<{where} compute>", "exec"), ns)  # trusted lesson content
    except Exception as exc:
        raise ExerciseSpecError(f"{where}: its compute block fails: {exc!r}") from exc
    return ns


def _plain(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    return v


def exercise_from_spec(ex_id: str, spec: dict, where: str, widgets: dict | None = None) -> Exercise:
    """Build and validate an :class:`Exercise` from its TOML table. ``widgets``: the lesson's
    widget instances, id → type (a design task names one)."""
    spec = dict(spec)
    kind = spec.pop("kind", None)
    if kind not in KINDS:
        raise ExerciseSpecError(f"{where}: exercise {ex_id!r} needs kind = one of {KINDS}")
    ns = _run_compute(spec.pop("compute"), f"{where} exercise {ex_id}") if "compute" in spec else {}
    if "answer_var" in spec:
        spec["answer"] = ns[spec.pop("answer_var")]
    elif "answer" not in spec and "answer" in ns:
        spec["answer"] = ns["answer"]
    if "answer" not in spec and kind != "design":
        raise ExerciseSpecError(f"{where}: exercise {ex_id!r} has no answer")
    spec["answer"] = _plain(spec.get("answer"))
    mistakes = []
    for m in spec.pop("mistakes", []):
        m = dict(m)
        if "answer_var" in m:
            m["answer"] = _plain(ns[m.pop("answer_var")])
        if "hint" not in m:
            raise ExerciseSpecError(f"{where}: a mistake of exercise {ex_id!r} has no hint")
        mistakes.append(m)
    if "prompt" not in spec:
        raise ExerciseSpecError(f"{where}: exercise {ex_id!r} has no prompt")
    if "check" in spec:
        spec["checker"] = spec.pop("check")
    known = set(Exercise.__dataclass_fields__) - {"id", "kind", "mistakes", "number", "widget_type"}
    unknown = sorted(set(spec) - known)
    if unknown:
        raise ExerciseSpecError(f"{where}: exercise {ex_id!r} has unknown keys {unknown}")
    if "hints" in spec and (not isinstance(spec["hints"], list)
                            or not all(isinstance(h, str) and h for h in spec["hints"])):
        raise ExerciseSpecError(f"{where}: exercise {ex_id!r}: hints is a list of texts, nudge first")
    ex = Exercise(id=ex_id, kind=kind, mistakes=mistakes, **spec)
    if kind == "formula":
        try:
            ex._parse(ex.answer)
            for m in mistakes:
                ex._parse(m["answer"])
        except FormulaError as exc:
            raise ExerciseSpecError(f"{where}: exercise {ex_id!r}: {exc.message}") from None
    if kind in ("vector", "point") and not isinstance(ex.answer, list):
        raise ExerciseSpecError(f"{where}: exercise {ex_id!r} needs a list answer")
    if kind == "choice" and not (0 <= int(ex.answer) < len(ex.choices)):
        raise ExerciseSpecError(f"{where}: exercise {ex_id!r}: answer is not a choice index")
    if kind == "design":
        _validate_design(ex, widgets or {}, where)
    return ex


def _validate_design(ex: Exercise, widgets: dict, where: str) -> None:
    from screwzmp.errors import ScrewZmpError

    from .widgets import get_widget

    name = f"{where}: design task {ex.id!r}"
    if ex.widget not in widgets:
        raise ExerciseSpecError(f"{name} names widget {ex.widget!r}, which the lesson does not declare")
    ex.widget_type = widgets[ex.widget]
    ctrls = get_widget(ex.widget_type).control_map({})
    if not ex.fields:
        raise ExerciseSpecError(f"{name} needs fields (the controls the learner sets)")
    for f in list(ex.fields) + list(ex.fixed):
        if f not in ctrls:
            raise ExerciseSpecError(f"{name}: widget {ex.widget_type!r} has no control {f!r}")
    if set(ex.fields) & set(ex.fixed):
        raise ExerciseSpecError(f"{name}: a control cannot be both a field and fixed")
    if not ex.checker:
        raise ExerciseSpecError(f"{name} needs check = \"module:function\"")
    _resolve(ex.checker)
    if sorted(ex.solution_values) != sorted(ex.fields):
        raise ExerciseSpecError(f"{name}: solution_values must give every field")
    try:
        ex.design_values(ex.solution_values)
    except ScrewZmpError as exc:
        raise ExerciseSpecError(f"{name}: solution_values: {exc.message}") from None
