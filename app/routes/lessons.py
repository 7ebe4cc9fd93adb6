"""Lesson pages, exercise checking and widget updates.

* ``GET /lessons/{slug}`` — a lesson page (HTML).
* ``GET /api/lessons`` — the lessons with their goals; ``GET /api/lessons/{slug}`` — one
  lesson's public description (exercises without their answers, widgets, snippets).
* ``POST /api/lessons/{slug}/exercises/{exercise}/check`` — ``{"answer": ..., "attempt": n}``
  → ``{"correct", "message", "hint", "level", "solution_available", "counts", "criteria",
  "distance", "echo"}`` (HTML strings). A wrong answer is a normal 200 answer with a hint
  that escalates with ``attempt`` (the learner's n-th try, counted by the page); only a
  malformed request is 422. A design task's answer is ``{control id: value}``.
* ``POST /api/lessons/{slug}/exercises/{exercise}/solution`` — ``{"attempts": n}`` → the
  worked solution (HTML), once ``n`` wrong attempts reach the exercise's ``solution_after``.
* ``GET /api/widgets`` — the widgets and their controls; ``POST /api/widgets/{name}`` —
  ``{"values", "params", "page"}`` → numbers, plots, legend, message; the scene commands go
  to the page's scene over its websocket (``page`` is the scene id the page attached).
"""

from __future__ import annotations

import time
from typing import Optional

from fastapi import APIRouter, Query, Request
from fastapi.responses import HTMLResponse, Response
from starlette.concurrency import run_in_threadpool

from screwzmp.errors import Cancelled, InvalidInputError, ScrewZmpError

from ..exercises import CheckResult
from ..heavy import run_heavy
from ..jsonresp import NumpyJSONResponse
from ..lessons import all_lessons, get_lesson, goals_html, meta_html, render_body
from ..mathtext import escape, render_inline
from ..pagekit import page
from ..schemas import AnswerIn, CheckOut, SolutionIn, SolutionOut, WidgetIn, WidgetOut
from ..settings import settings
from ..widgets import Output, get_widget, registry
from ..workers import TaskTimeLimit, render_json

router = APIRouter(tags=["lessons"])


def _hub():
    try:
        from ..scene_hub import hub
    except ImportError:  # the scene hub is not there: the page still gets numbers and plots
        return None
    return hub


@router.get("/lessons/{slug}", response_class=HTMLResponse, include_in_schema=False)
def lesson_page(slug: str) -> HTMLResponse:
    """The HTML page of lesson ``slug`` (404 page when there is none)."""
    try:
        lesson = get_lesson(slug)
    except InvalidInputError as exc:
        body = f'<h1>Not found</h1><p>{escape(exc.message)}. <a href="/">All lessons</a>.</p>'
        return HTMLResponse(page("Not found", body), status_code=404)
    lessons = all_lessons()
    i = [l.slug for l in lessons].index(lesson.slug)
    prev_l = lessons[i - 1] if i > 0 else None
    next_l = lessons[i + 1] if i + 1 < len(lessons) else None
    nav = '<nav class="lesson-nav">'
    nav += f'<a rel="prev" href="/lessons/{prev_l.slug}">← {escape(prev_l.title)}</a>' if prev_l else "<span></span>"
    nav += '<a href="/">All lessons</a>'
    nav += f'<a rel="next" href="/lessons/{next_l.slug}">{escape(next_l.title)} →</a>' if next_l else "<span></span>"
    nav += "</nav>"
    summary = f'<p class="summary">{render_inline(lesson.summary)}</p>' if lesson.summary else ""
    body = f"""
<article class="lesson" data-lesson="{escape(lesson.slug)}" data-exercises="{len(lesson.exercises)}">
{nav}
<h1><span class="num">Lesson {lesson.number}</span> {escape(lesson.title)}</h1>
{summary}
{meta_html(lesson)}
<div class="goals-box"><h2>Goals</h2>{goals_html(lesson)}
<p class="lesson-progress" data-total="{len(lesson.exercises)}"></p></div>
{render_body(lesson)}
{nav}
</article>"""
    scripts = ("/vendor/plotly.min.js", "/vendor/meshcat/main.min.js", "/static/js/scene.js",
               "/static/js/course.js")
    return HTMLResponse(page(lesson.title, body, scripts=scripts, body_class="lesson-page"))


@router.get("/api/lessons")
def list_lessons() -> list[dict]:
    """The lessons in order: slug, number, title, summary, goals, exercise ids, widget types."""
    return [l.index_entry() for l in all_lessons()]


@router.get("/api/lessons/{slug}")
def lesson_detail(slug: str) -> dict:
    """One lesson: its exercises (prompts, not answers), widgets, Python and REST snippets."""
    return get_lesson(slug).public()


def _exercise(slug: str, exercise: str):
    lesson = get_lesson(slug)
    ex = lesson.exercises.get(exercise)
    if ex is None:
        raise InvalidInputError(
            f"lesson {slug!r} has no exercise {exercise!r}", known=sorted(lesson.exercises)
        )
    return ex


def check_task(args, progress=None) -> bytes:
    """The worker's part of a formula check (sympy): the CheckOut answer as JSON bytes."""
    slug, exercise, answer, attempt = args
    result: CheckResult = _exercise(slug, exercise).check(answer, attempt)
    return render_json(result.as_dict())


#: the answer when a formula check runs out of its CPU time (settings.formula_limit)
UNDECIDED = {
    "correct": False,
    "message": "I could not decide whether this formula is right in the time a check may take.",
    "hint": "Try a simpler form of it: expand fewer powers, or cancel what cancels.",
    "distance": None,
    "echo": None,
    "level": 0,
    "solution_available": False,
    "counts": False,  # not the learner's mistake: the attempt is not counted
    "criteria": None,
}


@router.post("/api/lessons/{slug}/exercises/{exercise}/check", response_model=CheckOut)
async def check_exercise(slug: str, exercise: str, body: AnswerIn, request: Request):
    """Check an answer on the server. Wrong answers are answered 200 with a hint. A formula is
    checked in a worker process within ~1 s of CPU time; beyond it the answer says the check
    could not decide (``correct: false``) and asks for a simpler form."""
    ex = _exercise(slug, exercise)
    if isinstance(body.answer, str) and len(body.answer) > 2000:
        raise InvalidInputError("the answer is too long")
    if isinstance(body.answer, dict) and (len(body.answer) > 50 or any(
            isinstance(v, str) and len(v) > 200 for v in body.answer.values())):
        raise InvalidInputError("the answer is too long")
    if ex.kind == "formula" and isinstance(body.answer, str):
        limit = settings.formula_limit  # sympy: bounded to ~1 s, then "could not decide"
    elif ex.kind == "design" and ex.heavy:
        limit = None  # a synthesis or a simulation: the pool's own CPU limit
    else:
        return ex.check(body.answer, body.attempt).as_dict()  # numbers, choices: microseconds
    try:
        raw = await run_heavy(request, f"{__name__}:check_task",
                              (slug, exercise, body.answer, body.attempt), cpu_limit=limit, raw=True)
    except TaskTimeLimit:
        return UNDECIDED
    return Response(raw, media_type="application/json")


@router.post("/api/lessons/{slug}/exercises/{exercise}/solution", response_model=SolutionOut)
def exercise_solution(slug: str, exercise: str, body: SolutionIn) -> dict:
    """The worked solution, once the learner has tried as often as the hint ladder is long.

    The count comes from the page (the learner's browser keeps it): the rule is a teaching
    rule, not a lock — a learner who wants the answer can have it after ``solution_after``
    attempts, and not before by accident."""
    lesson = get_lesson(slug)
    ex = lesson.exercises.get(exercise)
    if ex is None:
        raise InvalidInputError(
            f"lesson {slug!r} has no exercise {exercise!r}", known=sorted(lesson.exercises)
        )
    need = ex.solution_after
    if body.attempts < need:
        raise InvalidInputError(
            f"try this exercise {need - body.attempts} more time(s) first: the hints get more "
            "specific with every attempt", attempts=body.attempts, needed=need)
    return {"solution": ex.solution_html()}


@router.get("/api/widgets")
def list_widgets() -> list[dict]:
    """Every widget with its default controls (``params`` may change them per lesson)."""
    return [w.describe({}) for w in registry().values()]


def _refusal(exc: ScrewZmpError):
    """A ScrewZmpError that ``update`` did not catch: the same "no answer" as
    :meth:`Output.no_answer` with an empty scene."""
    out = Output.no_answer(exc)
    return out, out.error, out.error_kind


def _number_json(n) -> dict:
    return {"id": n.id, "label": render_inline(n.label), "value": n.value, "unit": n.unit,
            "digits": n.digits}


def widget_task(args, progress=None):
    """The worker's part of a long widget's update: ``("ok", Output)`` or ``("refusal",
    Output, message, kind)`` when the library says this state has no answer."""
    name, module, values, params = args
    widget = _widget_by_module(name, module)
    try:
        out = widget.update(values, params, progress=progress)
        return ("ok", out, widget.export_cache(values, params))
    except Cancelled:
        raise
    except ScrewZmpError as exc:
        out, error, kind = _refusal(exc)
        return ("refusal", out, error, kind)


def _widget_by_module(name: str, module: str):
    """The widget ``name`` (a widget whose module is not in the registry, e.g. a test's, is
    loaded from its module)."""
    w = registry().get(name)
    if w is not None and w.module.__name__ == module:
        return w
    import importlib
    import inspect

    from ..widgets import Widget

    mod = importlib.import_module(module)
    return Widget(name, getattr(mod, "TITLE", name), mod, mod.controls, mod.update,
                  long="progress" in inspect.signature(mod.update).parameters, has_client=False)


@router.post("/api/widgets/{name}", response_model=None, responses={200: {"model": WidgetOut}})
async def widget_update(name: str, body: WidgetIn, request: Request, job: Optional[str] = Query(default=None)):
    """Recompute a widget for the given control values.

    Returns ``numbers``, ``plots`` (plotly figures), ``legend``, ``message`` and ``error`` (a
    sentence when the library says the situation has no answer, e.g. the ZMP does not exist);
    the scene commands are pushed to ``page``'s scene. A long widget (gait synthesis, ...)
    computes in a worker process — unless its heavy part for these values is already cached in
    this process (:class:`app.widgets.ResultCache`: a time slider) — and a quick one in a thread
    of the server.
    """
    widget = get_widget(name)
    if not widget.long:
        return await run_in_threadpool(_widget_update, name, body, job)
    t0 = time.perf_counter()
    values, params = await run_in_threadpool(_widget_values, widget, name, body)
    if widget.is_cached(values, params):
        return await run_in_threadpool(_widget_update, name, body, job)
    res = await run_heavy(request, f"{__name__}:widget_task",
                          (name, widget.module.__name__, values, params), job=job, raw=True)
    if res[0] == "ok":
        out, error, kind = res[1], None, None
        widget.import_cache(res[2] if len(res) > 2 else None)
    else:
        _, out, error, kind = res
    return await run_in_threadpool(_widget_answer, name, body, values, out, error, kind, t0)


def _widget_values(widget, name: str, body: WidgetIn):
    """The validated control values and the params (the lesson's, or the body's)."""
    params, trusted = body.params, not body.params
    if body.lesson is not None or body.instance is not None:
        lesson = get_lesson(body.lesson or "")
        use = lesson.widgets.get(body.instance or "")
        if use is None or use.type != name:
            raise InvalidInputError(
                f"lesson {lesson.slug!r} has no {name!r} widget called {body.instance!r}",
                known=sorted(lesson.widgets),
            )
        params, trusted = use.params, True
    try:
        return widget.validate(body.values, params), params
    except ScrewZmpError:
        raise
    except (TypeError, ValueError, KeyError, AttributeError, IndexError) as exc:
        if trusted:
            raise
        raise InvalidInputError(
            f"the params given do not suit widget {name!r} ({type(exc).__name__}: {exc})",
            params=sorted(params),
        ) from None


def _widget_answer(name, body, values, out, error, kind, t0):
    """The JSON answer of a widget update, after pushing its scene to the page."""
    if out.error and error is None:
        error, kind = out.error, out.error_kind or "no_answer"
    first = body.seq is None or body.seq <= 1
    pushed = 0
    camera = out.camera if first else []
    hub = _hub() if body.page else None
    if hub is not None and out.camera and hub.frame_changed(body.page, out.frame) and not first:
        camera = out.camera  # the widget frames another part of the scene now (Output.frame)
    commands = camera + out.scene
    if hub is not None:
        # the camera incrementally (first update, or a new framing: a learner who orbits keeps
        # the view); the scene declaratively: it is the whole scene for these values, and the
        # hub sends the page only the difference from what it shows (app/scene_hub.py)
        if camera:
            pushed += hub.send(body.page, camera)
        pushed += hub.render(body.page, out.scene)
    return NumpyJSONResponse({
        "widget": name,
        "seq": body.seq,
        "values": values,
        "numbers": [_number_json(n) for n in out.numbers],
        "plots": [{"id": p.id, "data": p.data, "layout": p.layout} for p in out.plots],
        "legend": [{"color": li.color, "label": render_inline(li.label)} for li in out.legend],
        "message": render_inline(out.message) if out.message else "",
        "error": render_inline(error) if error else None,
        "error_kind": kind,
        "scene_commands": len(commands),
        "scene_forwarded": pushed,
        "server_ms": (time.perf_counter() - t0) * 1e3,
    })


def _widget_update(name: str, body: WidgetIn, job: Optional[str] = None) -> dict:
    """A quick widget's update, in a thread of the server (see :func:`widget_update`)."""
    t0 = time.perf_counter()
    widget = get_widget(name)
    values, params = _widget_values(widget, name, body)
    trusted = not body.params or body.lesson is not None or body.instance is not None
    error = kind = None
    try:
        out = widget.update(values, params)
    except Cancelled:
        raise
    except ScrewZmpError as exc:  # "no answer here" (the ZMP does not exist, ...): not a failure
        out, error, kind = _refusal(exc)
    except (TypeError, ValueError, KeyError, AttributeError, IndexError) as exc:
        if trusted:
            raise  # the lesson's own settings fail: a bug (500, logged)
        raise InvalidInputError(
            f"the params given do not suit widget {name!r} ({type(exc).__name__}: {exc})",
            params=sorted(params),
        ) from None
    return _widget_answer(name, body, values, out, error, kind, t0)
