"""Lesson files (``lessons/NN-slug.md``): loading, validation and rendering to HTML.

A lesson is a Markdown file whose TOML front matter (between two ``+++`` lines) declares its
title, goals, widgets, exercises and code snippets; its body is prose with ``$math$`` and
directive lines that place the declared blocks::

    ::: widget explorer
    ::: exercise pitch
    ::: snippets

The format is documented for authors in ``lessons/README.md``. Lessons are re-read when their
file changes (mtime), so an author sees edits on reload.
"""

from __future__ import annotations

import dataclasses
import json
import pathlib
import re
import threading
import tomllib
from dataclasses import dataclass, field
from typing import Any

from screwzmp.errors import InvalidInputError

from .exercises import Exercise, ExerciseSpecError, exercise_from_spec
from .mathtext import MathError, escape, render_inline, render_markdown
from .settings import settings
from .widgets import get_widget

__all__ = ["Lesson", "LessonError", "all_lessons", "get_lesson", "lessons_dir", "render_body"]

_DIRECTIVE = re.compile(r"^:::\s*(widget|exercise|snippets)\b\s*([A-Za-z0-9_-]*)\s*$", re.M)
_SLUG = re.compile(r"^(\d+)-([a-z0-9-]+)$")


class LessonError(ValueError):
    """A lesson file is malformed; the message names the file and the problem."""


def lessons_dir() -> pathlib.Path:
    """The folder of the lesson Markdown files: ``$SCREWZMP_LESSONS_DIR`` when set, else
    the wheel's ``lessons_data``, else the repository's ``lessons/``."""
    if settings.lessons_dir:
        return pathlib.Path(settings.lessons_dir)
    packaged = pathlib.Path(__file__).resolve().parent / "lessons_data"  # in a wheel (setup.py)
    if packaged.is_dir():
        return packaged
    return pathlib.Path(__file__).resolve().parents[1] / "lessons"


@dataclass
class RestSnippet:
    method: str
    path: str
    json: Any = None
    note: str = ""

    def curl(self, base: str = "http://127.0.0.1:8000") -> str:
        cmd = f"curl -s -X {self.method} {base}{self.path}"
        if self.json is not None:
            body = json.dumps(self.json)
            cmd += f" \\\n  -H 'content-type: application/json' \\\n  -d '{body}'"
        return cmd


@dataclass
class WidgetUse:
    id: str
    type: str
    params: dict = field(default_factory=dict)
    caption: str = ""


@dataclass
class Lesson:
    """One parsed lesson file ``NN-slug.md``: its front matter (title, summary, goals), the
    rendered body and its widgets, exercises, Python snippets and REST examples."""

    slug: str
    number: int
    path: pathlib.Path
    title: str
    summary: str
    goals: list[str]
    body: str
    widgets: dict[str, WidgetUse]
    exercises: dict[str, Exercise]
    python: str
    rest: list[RestSnippet]
    seed: str = ""
    minutes: int = 0  # the time a learner needs, about (front matter ``minutes``)
    prerequisites: list[str] = field(default_factory=list)  # lesson slugs or plain Markdown

    def prerequisite_lessons(self) -> list[str]:
        """The prerequisites that name a lesson (by slug)."""
        return [p for p in self.prerequisites if _SLUG.match(p)]

    def index_entry(self) -> dict:
        """The lesson's line in ``GET /api/lessons``: slug, number, title, summary, goals, the
        ids of its exercises, its widget types and its URL."""
        return {
            "slug": self.slug,
            "number": self.number,
            "title": self.title,
            "summary": self.summary,
            "goals": self.goals,
            "exercises": list(self.exercises),
            "widgets": [w.type for w in self.widgets.values()],
            "url": f"/lessons/{self.slug}",
            "minutes": self.minutes,
            "prerequisites": self.prerequisites,
        }

    def public(self) -> dict:
        """The lesson as ``GET /api/lessons/{slug}`` returns it: the index entry plus its public
        exercises, widgets (type and params), Python snippets and REST examples."""
        d = self.index_entry()
        d["exercises"] = [e.public() for e in self.exercises.values()]
        d["widgets"] = [{"id": w.id, "type": w.type, "params": w.params} for w in self.widgets.values()]
        d["python"] = self.python
        d["rest"] = [{"method": r.method, "path": r.path, "json": r.json} for r in self.rest]
        return d


def _split_front_matter(text: str, where: str) -> tuple[dict, str]:
    lines = text.splitlines(keepends=True)
    if not lines or lines[0].strip() != "+++":
        raise LessonError(f"{where}: a lesson starts with a '+++' line (TOML front matter)")
    for i in range(1, len(lines)):
        if lines[i].strip() == "+++":
            try:
                meta = tomllib.loads("".join(lines[1:i]))
            except tomllib.TOMLDecodeError as exc:
                raise LessonError(f"{where}: front matter is not valid TOML: {exc}") from None
            return meta, "".join(lines[i + 1 :])
    raise LessonError(f"{where}: the front matter has no closing '+++' line")


_TOP_KEYS = {"title", "summary", "goals", "widgets", "exercises", "python", "rest", "seed",
             "minutes", "prerequisites"}


def parse_lesson(path: pathlib.Path) -> Lesson:
    where = path.name
    m = _SLUG.match(path.stem)
    if not m:
        raise LessonError(f"{where}: lesson files are named NN-some-slug.md")
    meta, body = _split_front_matter(path.read_text(encoding="utf-8"), where)
    unknown = sorted(set(meta) - _TOP_KEYS)
    if unknown:
        raise LessonError(f"{where}: unknown front-matter keys {unknown}")
    for key in ("title", "goals"):
        if key not in meta:
            raise LessonError(f"{where}: the front matter needs {key!r}")
    widgets = {}
    for wid, spec in meta.get("widgets", {}).items():
        if "type" not in spec:
            raise LessonError(f"{where}: widget {wid!r} needs a type (a module of app/widgets)")
        try:
            widget = get_widget(spec["type"])
        except InvalidInputError as exc:
            raise LessonError(f"{where}: widget {wid!r}: {exc.message}") from None
        params = dict(spec.get("params", {}))
        widget.controls(params)  # fails early on bad params
        initial = spec.get("values", {})
        if initial:
            try:
                widget.validate(initial, params)
            except InvalidInputError as exc:
                raise LessonError(f"{where}: widget {wid!r} values: {exc.message}") from None
            params["values"] = initial
        widgets[wid] = WidgetUse(wid, spec["type"], params, spec.get("caption", ""))
    exercises = {}
    types = {wid: w.type for wid, w in widgets.items()}
    for eid, spec in meta.get("exercises", {}).items():
        try:
            exercises[eid] = exercise_from_spec(eid, spec, where, types)
        except ExerciseSpecError as exc:
            raise LessonError(str(exc)) from None
    minutes = meta.get("minutes", 0)
    if isinstance(minutes, bool) or not isinstance(minutes, int) or not 0 <= minutes <= 600:
        raise LessonError(f"{where}: minutes is a whole number of minutes (about how long the lesson takes)")
    prereq = meta.get("prerequisites", [])
    if not isinstance(prereq, list) or not all(isinstance(p, str) and p for p in prereq):
        raise LessonError(f"{where}: prerequisites is a list of lesson slugs or short texts")
    rest = []
    for r in meta.get("rest", []):
        body_json = r.get("json")
        if isinstance(body_json, str):
            try:
                body_json = json.loads(body_json)
            except json.JSONDecodeError as exc:
                raise LessonError(f"{where}: a rest snippet's json is not JSON: {exc}") from None
        rest.append(RestSnippet(r.get("method", "GET").upper(), r["path"], body_json, r.get("note", "")))
    placed = {(k, n) for k, n in _DIRECTIVE.findall(body)}
    for wid in widgets:
        if ("widget", wid) not in placed:
            raise LessonError(f"{where}: widget {wid!r} is declared but never placed (::: widget {wid})")
    for eid in exercises:
        if ("exercise", eid) not in placed:
            raise LessonError(f"{where}: exercise {eid!r} is declared but never placed (::: exercise {eid})")
    for kind, name in placed:
        table = {"widget": widgets, "exercise": exercises}.get(kind)
        if table is not None and name not in table:
            raise LessonError(f"{where}: '::: {kind} {name}' refers to nothing declared")
    # exercises are numbered in the order the body places them: "3.2" = lesson 3, the second
    order = [n for k, n in _DIRECTIVE.findall(body) if k == "exercise"]
    for k, eid in enumerate(dict.fromkeys(order), start=1):
        exercises[eid].number = f"{int(m.group(1))}.{k}"
    lesson = Lesson(
        slug=path.stem,
        number=int(m.group(1)),
        path=path,
        title=meta["title"],
        summary=meta.get("summary", ""),
        goals=list(meta["goals"]),
        body=body,
        widgets=widgets,
        exercises=exercises,
        python=meta.get("python", {}).get("code", "").strip("\n"),
        rest=rest,
        seed=meta.get("seed", ""),
        minutes=minutes,
        prerequisites=list(prereq),
    )
    try:
        render_body(lesson)  # math errors surface at load time
    except MathError as exc:
        raise LessonError(f"{where}: {exc}") from None
    return lesson


_cache: dict[pathlib.Path, tuple[float, Lesson]] = {}
_lock = threading.Lock()


def all_lessons() -> list[Lesson]:
    """Every lesson of the lessons directory, in order of its number."""
    d = lessons_dir()
    out = []
    for path in sorted(d.glob("[0-9]*-*.md")):
        mtime = path.stat().st_mtime
        with _lock:
            hit = _cache.get(path)
        if hit and hit[0] == mtime:
            out.append(hit[1])
            continue
        lesson = parse_lesson(path)
        with _lock:
            _cache[path] = (mtime, lesson)
        out.append(lesson)
    return sorted(out, key=lambda l: (l.number, l.slug))


def get_lesson(slug: str) -> Lesson:
    """The lesson ``slug`` (``NN-name``), parsed; :class:`~screwzmp.errors.InvalidInputError`
    when there is no such file."""
    if not _SLUG.match(slug or ""):
        raise InvalidInputError(f"there is no lesson called {slug!r}", slug=slug)
    path = lessons_dir() / f"{slug}.md"
    if not path.exists():
        raise InvalidInputError(f"there is no lesson called {slug!r}", slug=slug)
    for lesson in all_lessons():
        if lesson.slug == slug:
            return lesson
    raise InvalidInputError(f"there is no lesson called {slug!r}", slug=slug)  # pragma: no cover


# --------------------------------------------------------------------------------------------
# rendering


def _slider_text(value: float, step: float | None) -> str:
    import math

    step = step or 0.01
    dec = max(0, min(4, math.ceil(-math.log10(step) - 1e-9)
                     + (1 if step < 1 and abs(math.log10(step) % 1) > 1e-6 else 0)))
    return f"{round(value, dec):g}"


_LONG_LABEL = 12  # characters of label text (math counted as written) beyond which it gets its own line
_LONG_OPTION = 26  # characters of a menu's longest option beyond which the menu gets its own line


def _range_max(lo: float, hi: float, step: float) -> str:
    """The ``max`` attribute of a range input. Chromium snaps a value to ``min + k·step`` in
    decimal arithmetic on the attribute strings and steps *down* when that lands above ``max``:
    with ``min = -π/2``, ``step = π/200`` the top grid point ``min + 200·step`` is a few 1e-16
    above the float ``π/2``, so a preset of exactly π/2 became ``π/2 − step``. Emit the top grid
    point itself when it is that close above ``max``."""
    from decimal import Decimal

    if not step or step <= 0:
        return repr(hi)
    d_lo, d_hi, d_step = Decimal(repr(lo)), Decimal(repr(hi)), Decimal(repr(step))
    k = ((d_hi - d_lo) / d_step).to_integral_value()
    top = d_lo + k * d_step
    if d_hi < top <= d_hi + d_step * Decimal("1e-9"):
        return str(top)
    return repr(hi)


def _render_control(c) -> str:
    label = render_inline(c.label)
    cid = escape(c.id)
    long = " long" if len(re.sub(r"[$\\{}_^]", "", c.label)) > _LONG_LABEL else ""
    help_html = f'<span class="control-help">{render_inline(c.help)}</span>' if c.help else ""
    if c.kind == "slider":
        unit = f'<span class="unit">{escape(c.unit)}</span>' if c.unit else ""
        # a time axis: course.js adds a play / pause button (app.widgets.Control.play)
        play = f' data-play="{float(getattr(c, "play", 0.0) or 0.0)}"' if getattr(c, "play", 0.0) else ""
        return (
            f'<label class="control slider{long}" data-control="{cid}"{play}><span class="control-label">{label}</span>'
            f'<input type="range" name="{cid}" min="{c.min}" max="{_range_max(c.min, c.max, c.step)}"'
            f' step="{c.step}" value="{c.value}">'
            f'<output>{_slider_text(c.value, c.step)}</output>{unit}{help_html}</label>'
        )
    if c.kind == "select":
        if max((len(l) for _, l in c.options), default=0) > _LONG_OPTION:
            long = " long"  # the menu gets the column's whole width, under its label
        opts = "".join(
            f'<option value="{escape(v)}"{" selected" if v == c.value else ""}>{escape(l)}</option>'
            for v, l in c.options
        )
        return (
            f'<label class="control select{long}" data-control="{cid}"><span class="control-label">{label}</span>'
            f'<select name="{cid}">{opts}</select>{help_html}</label>'
        )
    if c.kind == "steps":
        opts = "".join(
            f'<label class="step"><input type="radio" name="{cid}" value="{escape(v)}"'
            f'{" checked" if v == c.value else ""}><span>{render_inline(l)}</span></label>'
            for v, l in c.options
        )
        return (
            f'<fieldset class="control steps" data-control="{cid}"><legend>{label}</legend>{opts}{help_html}</fieldset>'
        )
    if c.kind == "checkbox":
        return (
            f'<label class="control checkbox" data-control="{cid}"><input type="checkbox" name="{cid}"'
            f'{" checked" if c.value else ""}><span class="control-label">{label}</span>{help_html}</label>'
        )
    raise LessonError(f"unknown control kind {c.kind!r}")


def render_widget(lesson: Lesson, use: WidgetUse) -> str:
    widget = get_widget(use.type)
    params = use.params
    ctrls = widget.controls(params)
    initial = params.get("values", {})
    groups: dict[str, list[str]] = {}
    for c in ctrls:
        if c.id in initial:
            c = dataclasses.replace(c, value=initial[c.id])
        groups.setdefault(c.group, []).append(_render_control(c))
    controls_html = "".join(
        (f'<div class="control-group"><h4>{render_inline(g)}</h4>' if g else '<div class="control-group">')
        + "".join(items)
        + "</div>"
        for g, items in groups.items()
    )
    caption = f'<p class="widget-caption">{render_inline(use.caption)}</p>' if use.caption else ""
    presets = widget.preset_list(params)
    if presets:
        opts = '<option value="">choose an example…</option>' + "".join(
            f'<option value="{escape(p["id"])}" data-values="{escape(json.dumps(p["values"]))}">'
            f'{escape(p["label"])}</option>'
            for p in presets
        )
        controls_html = (
            f'<label class="control preset"><span class="control-label">Example</span>'
            f'<select name="_preset" class="preset-select">{opts}</select></label>' + controls_html
        )
    client = f' data-client="/static/js/widgets/{escape(use.type)}.js"' if widget.has_client else ""
    return f"""
<section class="widget" id="widget-{escape(use.id)}" data-widget="{escape(use.type)}" data-instance="{escape(use.id)}"
  data-long="{str(widget.long).lower()}" data-params="{escape(json.dumps(params))}"{client}>
  <h3 class="widget-title">{escape(widget.title)}</h3>
  {caption}
  <div class="widget-body">
    <form class="widget-controls" autocomplete="off">{controls_html}</form>
    <div class="widget-view">
      <div class="scene" data-scene="{escape(use.id)}"></div>
      <ul class="legend" aria-label="legend"></ul>
    </div>
  </div>
  <div class="widget-status" role="status" aria-live="polite"></div>
  <div class="widget-progress" hidden><progress max="1" value="0"></progress><span></span></div>
  <dl class="widget-numbers"></dl>
  <div class="widget-plots"></div>
</section>"""


_KIND_BADGE = {"design": "design task", "formula": "derivation"}


def _design_inputs(lesson: Lesson, ex: Exercise) -> str:
    widget = get_widget(ex.widget_type)
    use = lesson.widgets[ex.widget]
    ctrls = widget.control_map(use.params)
    initial = use.params.get("values", {})
    out = []
    for fid in ex.fields:
        c = ctrls[fid]
        label = render_inline(c.label)
        value = initial.get(fid, c.value)
        if c.kind == "slider":
            unit = f'<span class="unit">{escape(c.unit)}</span>' if c.unit else ""
            out.append(
                f'<label class="design-field" data-field="{escape(fid)}"><span>{label}</span>'
                f'<input type="number" name="{escape(fid)}" min="{c.min}" max="{c.max}" step="any" '
                f'value="{_slider_text(value, c.step)}">{unit}</label>')
        elif c.kind in ("select", "steps"):
            opts = "".join(
                f'<option value="{escape(v)}"{" selected" if v == value else ""}>{escape(lab)}</option>'
                for v, lab in c.options)
            out.append(f'<label class="design-field" data-field="{escape(fid)}"><span>{label}</span>'
                       f'<select name="{escape(fid)}">{opts}</select></label>')
        else:  # checkbox
            out.append(f'<label class="design-field" data-field="{escape(fid)}"><input type="checkbox" '
                       f'name="{escape(fid)}"{" checked" if value else ""}><span>{label}</span></label>')
    fixed = ""
    if ex.fixed:
        items = []
        for k, v in ex.fixed.items():
            c = ctrls[k]
            if v == c.value:  # the lab starts there anyway: applied by the button, not listed
                continue
            shown = dict(c.options).get(v, v) if c.options else v
            if isinstance(shown, bool):
                shown = "on" if shown else "off"
            unit = f" {c.unit}" if getattr(c, "unit", "") and not c.options else ""
            items.append(f"{render_inline(c.label)} = {render_inline(str(shown))}{escape(unit)}")
        listed = f'For this task the lab needs: {"; ".join(items)}. ' if items else ""
        fixed = (f'<p class="design-fixed">{listed}'
                 f'<button type="button" class="design-setup">Set the lab up for this task</button></p>')
    return (f'<div class="design-fields" data-widget="{escape(ex.widget)}" '
            f'data-fixed="{escape(json.dumps(ex.fixed))}">' + "".join(out) +
            '<button type="button" class="design-take">Take the values from the lab</button></div>' + fixed)


def render_exercise(lesson: Lesson, ex: Exercise) -> str:
    eid = escape(ex.id)
    unit = f'<span class="unit">{render_inline(ex.unit)}</span>' if ex.unit else ""
    if ex.kind == "numeric":
        inputs = f'<input type="text" inputmode="decimal" name="answer" aria-label="your answer" size="12">{unit}'
    elif ex.kind in ("vector", "point"):
        n = len(ex.answer)
        labels = ex.labels or (["x", "y", "z"][:n] if n <= 3 else [f"{i + 1}" for i in range(n)])
        inputs = "".join(
            f'<label class="component"><span>{render_inline(labels[i])}</span>'
            f'<input type="text" inputmode="decimal" name="c{i}" size="8"></label>'
            for i in range(n)
        ) + unit
        if ex.kind == "point" and ex.pick:
            inputs += f'<div class="point-pick" data-pick="{escape(ex.pick)}" title="click to pick a point"></div>'
    elif ex.kind == "formula":
        vars_html = ", ".join(f"<code>{escape(v)}</code>" for v in ex.variables)
        inputs = (
            f'<input type="text" name="answer" class="formula" size="36" spellcheck="false" '
            f'aria-label="your formula" placeholder="e.g. -m_y/f_z">'
            f'<p class="formula-help">Symbols: {vars_html}. Use * for products, / and ^ (or **), '
            f"sqrt(), sin(), cos() …</p>"
        )
    elif ex.kind == "choice":
        inputs = "".join(
            f'<label class="choice"><input type="radio" name="answer" value="{i}">'
            f'<span>{render_inline(c)}</span></label>'
            for i, c in enumerate(ex.choices)
        )
    elif ex.kind == "design":
        inputs = _design_inputs(lesson, ex)
    else:  # pragma: no cover - validated at load
        raise LessonError(f"unknown exercise kind {ex.kind}")
    badge = _KIND_BADGE.get(ex.kind)
    badge_html = f' <span class="exercise-kind">{badge}</span>' if badge else ""
    title = f" — {render_inline(ex.title)}" if ex.title else ""
    number = f"Exercise {escape(ex.number)}" if ex.number else "Exercise"
    data = f'data-lesson="{escape(lesson.slug)}" data-exercise="{eid}" data-kind="{ex.kind}"'
    done = '<span class="done-mark" aria-label="done">✓</span>'
    return f"""
<section class="exercise" id="exercise-{eid}" {data}
  data-solution-after="{ex.solution_after}">
  <h3 class="exercise-title"><span class="exercise-number">{number}</span>{title}{badge_html} {done}</h3>
  <div class="prompt">{render_markdown(ex.prompt)}</div>
  <form class="answer" autocomplete="off">
    <div class="inputs">{inputs}</div>
    <button type="submit">Check</button>
  </form>
  <div class="feedback" role="status" aria-live="polite"></div>
  <div class="solution-box"><button type="button" class="show-solution" hidden>Show the solution</button>
  <div class="solution" hidden></div></div>
</section>"""


def meta_html(lesson: Lesson, link: bool = True) -> str:
    """"About 40 min · Before this: lesson 1 (…)": the time estimate and the prerequisites."""
    parts = []
    if lesson.minutes:
        parts.append(f'<span class="minutes">About {lesson.minutes} min</span>')
    if lesson.prerequisites:
        titles = {l.slug: l for l in all_lessons()} if lesson.prerequisite_lessons() else {}
        items = []
        for p in lesson.prerequisites:
            other = titles.get(p)
            if other is not None:
                text = f"lesson {other.number} ({escape(other.title)})"
                items.append(f'<a href="/lessons/{escape(p)}">{text}</a>' if link else text)
            else:
                items.append(render_inline(p))
        head = "before this" if parts else "Before this"
        parts.append(f'<span class="prerequisites">{head}: ' + ", ".join(items) + "</span>")
    if not parts:
        return ""
    return '<p class="lesson-meta">' + " · ".join(parts) + "</p>"


def render_snippets(lesson: Lesson) -> str:
    if not lesson.python and not lesson.rest:
        return ""
    parts = ['<section class="snippets"><h3>The same from Python and from the REST API</h3>']
    if lesson.python:
        parts.append(
            '<div class="snippet"><h4>Python</h4><pre><code class="language-python">'
            + escape(lesson.python)
            + "</code></pre></div>"
        )
    for r in lesson.rest:
        note = f"<p>{render_inline(r.note)}</p>" if r.note else ""
        parts.append(
            f'<div class="snippet"><h4>REST: <code>{escape(r.method)} {escape(r.path)}</code></h4>{note}'
            f'<pre><code class="language-shell">{escape(r.curl())}</code></pre></div>'
        )
    parts.append("</section>")
    return "".join(parts)


def render_body(lesson: Lesson) -> str:
    """The lesson's body as HTML: prose chunks and the placed widgets/exercises/snippets."""
    out = []
    pos = 0
    for m in _DIRECTIVE.finditer(lesson.body):
        out.append(render_markdown(lesson.body[pos : m.start()]))
        kind, name = m.group(1), m.group(2)
        if kind == "widget":
            out.append(render_widget(lesson, lesson.widgets[name]))
        elif kind == "exercise":
            out.append(render_exercise(lesson, lesson.exercises[name]))
        else:
            out.append(render_snippets(lesson))
        pos = m.end()
    out.append(render_markdown(lesson.body[pos:]))
    return "".join(out)


def goals_html(lesson: Lesson) -> str:
    return "<ul class=\"goals\">" + "".join(f"<li>{render_inline(g)}</li>" for g in lesson.goals) + "</ul>"
