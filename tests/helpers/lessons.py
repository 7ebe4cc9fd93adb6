"""Right and wrong answers to a lesson's exercises, for the API and browser tests."""

from __future__ import annotations


def right_answer(ex):
    """A right answer: the answer, or for a design task its known solution."""
    return ex.solution_values if ex.kind == "design" else ex.answer


def wrong_answer(ex, lesson=None):
    """A wrong answer of the exercise's kind (for a design task: the lab's starting state, which
    the linter checks misses the goal)."""
    if ex.kind == "design":
        from app.widgets import get_widget

        ctrls = get_widget(ex.widget_type).control_map({})
        start = lesson.widgets[ex.widget].params.get("values", {}) if lesson else {}
        return {f: start.get(f, ctrls[f].value) for f in ex.fields}
    if ex.kind == "numeric":
        a = float(ex.answer)
        return a + 10 * max(ex.tolerance, abs(a) * ex.rel_tolerance, 1e-3) + 1.234
    if ex.kind in ("vector", "point"):
        return [float(v) + 1.234 + 10 * ex.tolerance for v in ex.answer]
    if ex.kind == "formula":
        return f"({ex.answer}) + 1.234"
    if ex.kind == "choice":
        return (int(ex.answer) + 1) % len(ex.choices)
    raise AssertionError(ex.kind)
