"""The course index page, static files and vendored plotly.js.

* ``GET /`` — the lessons, in order, with their goals; the learner's progress (from the
  browser's localStorage) is filled in by ``/static/js/course.js``.
* ``/static`` — ``app/static`` (course CSS/JS, widget client parts, scene.js).
* ``GET /vendor/plotly.min.js`` — plotly.js from the INSTALLED plotly package
  (``plotly/package_data/plotly.min.js``), never a CDN.
"""

from __future__ import annotations

import pathlib

import plotly
from fastapi import APIRouter, FastAPI
from fastapi.responses import FileResponse, HTMLResponse
from fastapi.staticfiles import StaticFiles

from app.lessons import all_lessons, meta_html
from app.mathtext import escape, render_inline
from app.pagekit import page

router = APIRouter(tags=["pages"])

STATIC = pathlib.Path(__file__).resolve().parents[1] / "static"
PLOTLY_JS = pathlib.Path(plotly.__file__).parent / "package_data" / "plotly.min.js"


@router.get("/", response_class=HTMLResponse, include_in_schema=False)
def index() -> str:
    items = []
    for lesson in all_lessons():
        goals = "".join(f"<li>{render_inline(g)}</li>" for g in lesson.goals)
        n_ex = len(lesson.exercises)
        summary = f'<p class="summary">{render_inline(lesson.summary)}</p>' if lesson.summary else ""
        items.append(
            f'<li class="lesson-card" data-lesson="{escape(lesson.slug)}" data-exercises="{n_ex}">'
            f'<a href="/lessons/{escape(lesson.slug)}"><span class="num">{lesson.number}</span>'
            f'<span class="title">{escape(lesson.title)}</span></a>{summary}{meta_html(lesson, link=False)}'
            f'<p class="goals-head">You will:</p><ul class="goals">{goals}</ul>'
            f'<p class="progress" data-total="{n_ex}">{n_ex} exercise{"s" if n_ex != 1 else ""}</p></li>'
        )
    body = f"""
<section class="intro">
<h1>The Zero-Moment Point, geometrically</h1>
<p>A course on the balance of walking robots. A wrench — a force with a moment — lives on a
<em>screw</em>, an axis in space with a pitch. With that picture the Zero-Moment Point is not a
formula to memorise but a point you can <em>construct</em>. Every lesson has 3D views you can
move, plots, exercises that check your answers, and the same computation in Python and over the
REST API.</p>
<p class="progress-note">Your progress is kept in this browser only.<button type="button"
id="reset-progress" hidden>forget my progress</button></p>
</section>
<ol class="lesson-list">{''.join(items)}</ol>"""
    return page("Lessons", body, scripts=("/static/js/course.js",), body_class="index")


@router.get("/vendor/plotly.min.js", include_in_schema=False)
def plotly_js() -> FileResponse:
    return FileResponse(PLOTLY_JS, media_type="application/javascript",
                        headers={"cache-control": "public, max-age=86400"})


def setup(application: FastAPI) -> None:
    STATIC.mkdir(exist_ok=True)
    application.mount("/static", StaticFiles(directory=STATIC), name="static")
