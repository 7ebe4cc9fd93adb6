"""Every exercise of the course in headless Chromium: first the new ones of issue 11 (the design
tasks, the derivations, the exercises of the new content: capture point, sole torsion, a real
walk), then all the others (``OTHERS``), which got their titles and hint ladders since.

For every one of them, as a learner sees it: a wrong answer gets the first rung of the hint
ladder, a second wrong answer the escalated rung (a different hint); the "Show the solution"
button stays hidden until the ladder is through and the solution appears only when it is
clicked; the right answer is accepted and the exercise marked done. Design tasks are also
answered the way a learner does it: set the lab's controls to a design, press "Take the values
from the lab", check — and "Set the lab up for this task" puts the task's fixed values into the
lab. Screenshots: ``test-artifacts/screenshots/exercises-<slug>.png``.
"""

from __future__ import annotations

import re

import pytest

from app.lessons import all_lessons
from app.mathtext import render_inline
from tests.helpers.browser import screenshot
from tests.helpers.lessons import right_answer as _right
from tests.helpers.lessons import wrong_answer as _wrong

pytestmark = pytest.mark.browser

NEW = {
    "01-wrenches-and-screws": ["derive_pitch", "design_screw"],
    "02-decomposing-wrenches": ["design_lever"],
    "03-zmp-by-construction": ["derive_plane", "twist", "design_tilt"],
    "04-zmp-cop-and-the-imaginary-zmp": ["ankle_limit", "warning", "design_edge"],
    "05-measuring-the-zmp": ["derive_depth", "design_cells"],
    "06-synthesising-a-gait": ["fig18", "lipm_derive", "capture", "design_gait"],
    "07-double-support-and-friction": ["sum_vertical", "corners", "gait_mu", "gait_twist", "design_transfer"],
    "08-keeping-the-zmp-where-it-belongs": ["design_feedback"],
    "09-is-it-stable": ["derive_row", "design_soft"],
    # the new content's exercises (capture point, sole torsion, a real walk), titled and laddered
    "10-a-real-walk": ["depth_term", "tilt", "why_tilted", "double_zmp", "where_in_double", "lean_limit",
                       "squat_force", "design_lean"],
}

#: the badge an exercise's title carries, by kind (the others have none)
BADGE = {"design": "design task", "formula": "derivation"}


def _lesson(slug):
    return next(l for l in all_lessons() if l.slug == slug)


def _plain(markdown: str) -> str:
    """The words of a hint before its first formula or markup (what inner_text shows as such)."""
    head = re.split(r"[$*`\[\\]", markdown, maxsplit=1)[0]
    return head.strip()


def _fill(page, ex, answer):
    box = page.locator(f"#exercise-{ex.id}")
    if ex.kind in ("formula", "numeric"):
        box.locator("input[name=answer]").fill(str(answer))
    elif ex.kind in ("vector", "point"):
        for i, v in enumerate(answer):
            box.locator(f"input[name=c{i}]").fill(repr(float(v)))
    elif ex.kind == "choice":
        box.locator(f'input[name=answer][value="{int(answer)}"]').check()
    elif ex.kind == "design":
        for fid, v in answer.items():
            field = box.locator(f'.design-field[data-field="{fid}"]')
            sel = field.locator("select")
            if sel.count():
                sel.select_option(str(v))
            else:
                field.locator("input").fill(repr(float(v)))
    else:  # pragma: no cover - every kind a lesson uses is handled above
        raise AssertionError(ex.kind)


def _submit(page, ex, cls=None, timeout=60000):
    box = page.locator(f"#exercise-{ex.id}")
    page.evaluate("(id) => { const f = document.querySelector('#exercise-' + id + ' .feedback');"
                  " f.innerHTML = ''; f.className = 'feedback'; }", ex.id)
    box.locator("button[type=submit]").click()
    page.wait_for_function(
        """(id) => { const f = document.querySelector('#exercise-' + id + ' .feedback');
             return !f.classList.contains('checking') && f.innerHTML !== ''; }""",
        arg=ex.id, timeout=timeout)
    fb = box.locator(".feedback")
    if cls:
        assert cls in fb.get_attribute("class"), fb.inner_text()
    return fb


@pytest.mark.parametrize("slug", list(NEW))
def test_new_exercises_escalate_and_accept(page, slug):
    lesson = _lesson(slug)
    page.goto(f"/lessons/{slug}")
    page.wait_for_load_state("networkidle", timeout=180000)  # long widgets compute first
    for eid in NEW[slug]:
        _escalate_and_accept(page, lesson, lesson.exercises[eid])
    screenshot(page, f"exercises-{slug}")
    assert page.console_errors == [], page.console_errors


def _others(slug):
    """The exercises of a lesson that NEW does not list, in the order the page shows them."""
    lesson = _lesson(slug)
    order = sorted(lesson.exercises.values(), key=lambda e: int(e.number.split(".")[1]))
    return [e.id for e in order if e.id not in NEW.get(slug, [])]


OTHERS = {l.slug: _others(l.slug) for l in all_lessons() if _others(l.slug)}


@pytest.mark.parametrize("slug", list(OTHERS))
def test_every_other_exercise_escalates_and_accepts(page, slug):
    """The exercises that were there before issue 11 got their titles and hint ladders since: the
    same walk as the new ones (wrong → nudge, wrong → stronger hint, the solution only when asked,
    right accepted), so that every exercise of the course is driven through a browser."""
    lesson = _lesson(slug)
    page.goto(f"/lessons/{slug}")
    page.wait_for_load_state("networkidle", timeout=180000)  # long widgets compute first
    for eid in OTHERS[slug]:
        _escalate_and_accept(page, lesson, lesson.exercises[eid])
    assert page.console_errors == [], page.console_errors


def test_every_exercise_is_walked_in_a_browser():
    """NEW and OTHERS together are every exercise of every lesson."""
    for lesson in all_lessons():
        walked = NEW.get(lesson.slug, []) + OTHERS.get(lesson.slug, [])
        assert sorted(walked) == sorted(lesson.exercises), lesson.slug


def _escalate_and_accept(page, lesson, ex):
    """Wrong twice (the first rung, then a different, stronger one; the solution button hidden until
    the ladder is through), show the solution, then the right answer (a design task from the lab)."""
    eid = ex.id
    box = page.locator(f"#exercise-{eid}")
    box.scroll_into_view_if_needed()
    title = box.locator(".exercise-title").inner_text()
    assert title.startswith(f"Exercise {ex.number} — "), title
    badge = BADGE.get(ex.kind)
    assert (badge in title) if badge else not any(b in title for b in BADGE.values()), title
    show = box.locator(".show-solution")
    solution = box.locator(".solution")
    assert show.is_hidden() and solution.is_hidden()

    wrong = _wrong(ex, lesson)
    rungs = ex.ladder
    hints = []
    for attempt in range(1, ex.solution_after + 1):
        _fill(page, ex, wrong)
        fb = _submit(page, ex, "wrong")
        hint = box.locator(".feedback .hint")
        assert hint.count() == 1, fb.inner_text()
        level = int(hint.get_attribute("data-level"))
        assert level == min(attempt, len(rungs)), (eid, attempt, level)
        head = _plain(rungs[level - 1])
        if len(head) >= 8:
            assert head in hint.inner_text(), (eid, head, hint.inner_text())
        hints.append(hint.inner_html())
        if ex.kind == "design":  # the outcome of the design, criterion by criterion
            marks = box.locator(".feedback ul.criteria li")
            assert marks.count() == len(ex.run_check(ex.design_values(wrong)).criteria)
            assert box.locator(".feedback ul.criteria li.unmet").count() >= 1
        # the solution is offered only once the ladder is through, and shown only on request
        assert show.is_visible() == (attempt >= ex.solution_after), (eid, attempt)
        assert solution.is_hidden()
    assert hints[0] != hints[1], f"{eid}: the second hint did not escalate"
    show.click()
    page.wait_for_selector(f"#exercise-{eid} .solution:not([hidden])", timeout=15000)
    text = solution.inner_text()
    assert text.startswith("Solution") and ("The answer" in text or "One design" in text), text
    if ex.explanation:
        assert _plain(ex.explanation)[:20] in text or "<math" in solution.inner_html()
    assert show.is_hidden()

    if ex.kind == "design":
        _answer_from_the_lab(page, lesson, ex)
    else:
        _fill(page, ex, _right(ex))
        _submit(page, ex, "right")
    assert "done" in box.get_attribute("class")
    assert "Right." in box.locator(".feedback").inner_text()


def _answer_from_the_lab(page, lesson, ex):
    """Set up the lab for the task, put the known design into the lab's controls, take the
    values from the lab into the answer, check: accepted, every criterion met."""
    box = page.locator(f"#exercise-{ex.id}")
    widget = f"#widget-{ex.widget}"
    if ex.fixed:
        box.locator(".design-setup").click()
        for k, v in ex.fixed.items():
            got = page.evaluate(
                """([w, k]) => { const c = document.querySelector(w + ' [data-control="' + k + '"]');
                   const i = c.querySelector(
                     'input[type=range], select, input[type=checkbox], input[type=radio]:checked');
                   return i.type === 'checkbox' ? i.checked : i.value; }""", [widget, k])
            if isinstance(v, bool):
                assert got is v, (k, got, v)
            elif isinstance(v, float):
                assert abs(float(got) - v) < 1e-9, (k, got, v)
            else:
                assert str(got) == str(v), (k, got, v)
    # the learner moves the lab's controls to the design ...
    for fid, v in ex.solution_values.items():
        page.evaluate("([w, k, v]) => document.querySelector(w)._setControl(k, v)", [widget, fid, v])
    # ... garbles the answer fields, then takes the lab's values over
    _fill(page, ex, _wrong(ex, lesson))
    box.locator(".design-take").click()
    for fid, v in ex.solution_values.items():
        field = box.locator(f'.design-field[data-field="{fid}"]').locator("input, select")
        got = field.input_value()
        assert (float(got) == pytest.approx(float(v))) if not isinstance(v, str) else got == v, (fid, got)
    _submit(page, ex, "right", timeout=120000)
    assert box.locator(".feedback ul.criteria li.unmet").count() == 0
    assert box.locator(".feedback ul.criteria li.met").count() >= 1


def test_design_answers_are_validated_by_the_lab(page, client):
    """A value outside the lab control's range is refused: by the page (the field is invalid,
    nothing is sent, no attempt counted) and, for a client that sends it anyway, by the server
    with the control's name (not an attempt either)."""
    slug = "04-zmp-cop-and-the-imaginary-zmp"
    lesson = _lesson(slug)
    ex = lesson.exercises["design_edge"]
    page.goto(f"/lessons/{slug}")
    page.wait_for_load_state("networkidle", timeout=180000)  # long widgets compute first
    _fill(page, ex, {"push_x": 9999.0, "push_y": 0.0})
    page.locator("#exercise-design_edge button[type=submit]").click()
    page.wait_for_timeout(500)
    assert page.locator("#exercise-design_edge .design-field input:invalid").count() == 1
    assert page.locator("#exercise-design_edge .feedback").inner_text() == ""
    attempts = ("() => (JSON.parse(localStorage.getItem('screwzmp.attempts.v1') || '{}')"
                f"['{slug}'] || {{}})['design_edge'] || 0")
    assert page.evaluate(attempts) == 0
    _fill(page, ex, {"push_x": 12.5, "push_y": 0.0})      # off the lab's 5 N grid: allowed
    _submit(page, ex, "wrong")
    assert page.locator("#exercise-design_edge .feedback .hint").get_attribute("data-level") == "1"
    assert page.evaluate(attempts) == 1
    r = client.post(f"/api/lessons/{slug}/exercises/design_edge/check",
                    json={"answer": {"push_x": 9999.0, "push_y": 0.0}, "attempt": 2}).json()
    assert not r["correct"] and not r["counts"] and "push_x" in r["message"] and r["hint"] is None
    assert render_inline(ex.ladder[0])
