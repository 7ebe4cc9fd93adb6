"""Exercises of the lessons and their checking (on the server: the page never sees answers).

Kinds (declared in a lesson's front matter, see ``lessons/README.md``):

* ``numeric`` — one number; right when ``|given - answer| <= tolerance`` (absolute) or
  ``<= rel_tolerance * |answer|``.
* ``vector`` — a few numbers (e.g. a force); right when every component is within tolerance.
* ``point`` — a point (2 or 3 coordinates, entered or clicked); right when its Euclidean
  distance to the answer is within ``tolerance`` (metres).
* ``formula`` — an expression in the declared ``variables``, parsed safely
  (:mod:`app.formula`, never ``eval``) and compared by symbolic/numeric equivalence.
* ``choice`` — one of ``choices`` (by index).

A wrong answer gets a hint, in this order: the lesson's own ``mistakes`` (answers a learner
typically gives, each with its specific hint: the moment about the wrong point, a sign error
of a cross product, ...); then an automatic diagnosis (wrong sign, a factor of 10 from a unit,
swapped coordinates, the reciprocal, a missing variable); then the exercise's general
``hint``. The answer itself is never sent.

Answers may be computed by the lesson from the library: ``compute`` holds Python (trusted
lesson content, run once on the server at load) that assigns ``answer`` and any other names;
``answer_var`` / a mistake's ``answer_var`` then name a variable of that namespace.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .formula import FormulaError, diagnose, equivalent, parse_formula
from .mathtext import escape, render_inline, tex

__all__ = ["Exercise", "CheckResult", "KINDS", "exercise_from_spec"]

KINDS = ("numeric", "vector", "point", "formula", "choice")


class ExerciseSpecError(ValueError):
    """A lesson file declares an exercise wrongly (a bug in the lesson, caught by its test)."""


@dataclass
class CheckResult:
    correct: bool
    message: str  # HTML
    hint: str | None = None  # HTML
    distance: float | None = None
    echo: str | None = None  # HTML: what we understood (the parsed formula)

    def as_dict(self) -> dict:
        return {
            "correct": self.correct,
            "message": self.message,
            "hint": self.hint,
            "distance": self.distance,
            "echo": self.echo,
        }


@dataclass
class Exercise:
    id: str
    kind: str
    prompt: str
    answer: Any
    tolerance: float = 1e-3
    rel_tolerance: float = 0.0
    unit: str = ""
    hint: str = ""
    mistakes: list[dict] = field(default_factory=list)
    variables: list[str] = field(default_factory=list)
    domain: dict = field(default_factory=dict)
    choices: list[str] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)  # component labels for vector/point
    explanation: str = ""  # shown once the answer is right
    pick: str = ""  # point: "ground" adds a clickable ground-plane plot

    # -- public description (no answer!) -------------------------------------------------
    def public(self) -> dict:
        d = {"id": self.id, "kind": self.kind, "prompt": self.prompt, "unit": self.unit}
        if self.kind == "formula":
            d["variables"] = self.variables
        if self.kind == "choice":
            d["choices"] = self.choices
        if self.kind in ("vector", "point"):
            d["labels"] = self.labels
            d["size"] = len(self.answer)
        return d

    # -- checking ---------------------------------------------------------------------------
    def check(self, given: Any) -> CheckResult:
        fn = getattr(self, f"_check_{self.kind}")
        return fn(given)

    def _right(self, extra: str = "", **kw) -> CheckResult:
        msg = "Right."
        if self.explanation:
            msg += " " + render_inline(self.explanation)
        if extra:
            msg = extra + " " + msg
        return CheckResult(True, msg, **kw)

    def _wrong(self, hint: str | None, **kw) -> CheckResult:
        h = hint or self.hint or None
        return CheckResult(False, "Not yet.", render_inline(h) if h else None, **kw)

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

    def _check_numeric(self, given: Any) -> CheckResult:
        try:
            x = self._number(given)
        except FormulaError as exc:
            return self._wrong(exc.message)
        a = float(self.answer)
        if self._close(x, a):
            return self._right()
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
        return self._wrong(hint)

    def _check_vector(self, given: Any) -> CheckResult:
        try:
            x = self._vec(given)
        except FormulaError as exc:
            return self._wrong(exc.message)
        a = np.asarray(self.answer, dtype=float)
        if all(self._close(xi, ai) for xi, ai in zip(x, a)):
            return self._right()
        hint = self._mistake_hint(
            lambda v: all(self._close(xi, float(vi)) for xi, vi in zip(x, v))
        )
        if hint is None and np.any(a != 0) and all(self._close(-xi, ai) for xi, ai in zip(x, a)):
            hint = "Every component has the wrong sign: check the direction of the cross product."
        if hint is None:
            bad = [
                (self.labels[i] if i < len(self.labels) else f"component {i + 1}")
                for i, (xi, ai) in enumerate(zip(x, a))
                if not self._close(xi, ai)
            ]
            if len(bad) < len(a):
                hint_extra = "Still wrong: " + ", ".join(bad) + "."
                h = self.hint
                return self._wrong(hint_extra + (" " + h if h else ""))
        return self._wrong(hint)

    def _check_point(self, given: Any) -> CheckResult:
        try:
            x = self._vec(given)
        except FormulaError as exc:
            return self._wrong(exc.message)
        a = np.asarray(self.answer, dtype=float)
        d = float(np.linalg.norm(x - a))
        if d <= self.tolerance:
            return self._right(distance=d)
        tol = self.tolerance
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
                        name = self.labels[i] if i < len(self.labels) else f"coordinate {i + 1}"
                        hint = f"Almost: {name} has the wrong sign."
                        break
        unit = self.unit or "m"
        parts = [hint] if hint else ([self.hint] if self.hint else [])
        parts.append(f"(You are {d:.3g} {unit} away.)")
        return self._wrong(" ".join(parts), distance=d)

    def _parse(self, text: str):
        return parse_formula(text, self.variables)

    def _check_formula(self, given: Any) -> CheckResult:
        if not isinstance(given, str):
            return self._wrong("please type a formula")
        try:
            expr = self._parse(given)
        except FormulaError as exc:
            # the parser says "could not read the formula near …": say it once
            detail = re.sub(r"^could not read the formula[:\s]*", "", exc.message).strip()
            detail = (detail[:1].upper() + detail[1:]).rstrip(".") + "." if detail else ""
            # plain text, not Markdown: "2*x" and "m_x" must come through as written
            return CheckResult(False, "I could not read that formula.", escape(detail) if detail else None)
        import sympy as sp

        echo = tex(sp.latex(expr))
        expected = self._parse(self.answer)
        dom = {k: tuple(v) for k, v in self.domain.items()}
        eq = equivalent(expr, expected, self.variables, dom)
        if eq.equal:
            return self._right(echo=echo)
        hint = None
        for m in self.mistakes:
            if "answer" in m and equivalent(expr, self._parse(m["answer"]), self.variables, dom).equal:
                hint = m["hint"]
                break
        if hint is None:
            hint = diagnose(expr, expected, dom)
        res = self._wrong(hint)
        res.echo = echo
        return res

    def _check_choice(self, given: Any) -> CheckResult:
        if isinstance(given, bool) or not isinstance(given, (int, float)) or given != int(given):
            return self._wrong("please pick one of the choices")
        i = int(given)
        if not 0 <= i < len(self.choices):
            return self._wrong("please pick one of the choices")
        if i == int(self.answer):
            return self._right()
        return self._wrong(self._mistake_hint(lambda v: int(v) == i))


def _run_compute(code: str, where: str) -> dict:
    ns: dict[str, Any] = {}
    try:
        exec(compile(code, f"<{where} compute>", "exec"), ns)  # trusted lesson content
    except Exception as exc:
        raise ExerciseSpecError(f"{where}: its compute block fails: {exc!r}") from exc
    return ns


def _plain(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    return v


def exercise_from_spec(ex_id: str, spec: dict, where: str) -> Exercise:
    """Build and validate an :class:`Exercise` from its TOML table."""
    spec = dict(spec)
    kind = spec.pop("kind", None)
    if kind not in KINDS:
        raise ExerciseSpecError(f"{where}: exercise {ex_id!r} needs kind = one of {KINDS}")
    ns = _run_compute(spec.pop("compute"), f"{where} exercise {ex_id}") if "compute" in spec else {}
    if "answer_var" in spec:
        spec["answer"] = ns[spec.pop("answer_var")]
    elif "answer" not in spec and "answer" in ns:
        spec["answer"] = ns["answer"]
    if "answer" not in spec:
        raise ExerciseSpecError(f"{where}: exercise {ex_id!r} has no answer")
    spec["answer"] = _plain(spec["answer"])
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
    known = set(Exercise.__dataclass_fields__) - {"id", "kind", "mistakes"}
    unknown = sorted(set(spec) - known)
    if unknown:
        raise ExerciseSpecError(f"{where}: exercise {ex_id!r} has unknown keys {unknown}")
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
    return ex
