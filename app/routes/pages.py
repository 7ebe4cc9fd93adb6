"""The course index page, static files and vendored plotly.js.

* ``GET /`` — the lessons, in order, with their goals; the learner's progress (from the
  browser's localStorage) is filled in by ``/static/js/course.js``.
* ``/static`` — ``app/static`` (course CSS/JS, widget client parts, scene.js).
* ``GET /vendor/plotly.min.js`` — plotly.js from the INSTALLED plotly package
  (``plotly/package_data/plotly.min.js``), never a CDN.
* ``GET /docs`` (Swagger UI) and ``GET /redoc`` (ReDoc) — the REST API's interactive
  documentation, with their scripts and styles from the INSTALLED ``fastapi-offline`` package
  (``fastapi_offline/static``, mounted at ``/vendor/docs``): no CDN, no web fonts, no online
  validator, so they work on a machine without internet (ReDoc's script is served from
  ``/vendor/redoc.standalone.js`` with its hard-wired remote logo pointed at a local image).
"""

from __future__ import annotations

import pathlib
from functools import lru_cache

import plotly
from fastapi import APIRouter, FastAPI, Request
from fastapi.openapi.docs import get_redoc_html, get_swagger_ui_oauth2_redirect_html
from fastapi.responses import FileResponse, HTMLResponse, Response
from fastapi.staticfiles import StaticFiles

from ..lessons import all_lessons, meta_html
from ..mathtext import escape, render_inline
from ..pagekit import page

router = APIRouter(tags=["pages"])

STATIC = pathlib.Path(__file__).resolve().parents[1] / "static"
PLOTLY_JS = pathlib.Path(plotly.__file__).parent / "package_data" / "plotly.min.js"


def _docs_assets() -> pathlib.Path:
    import fastapi_offline

    return pathlib.Path(fastapi_offline.__file__).resolve().parent / "static"


DOCS_URL = "/vendor/docs"
REDOC_JS_URL = "/vendor/redoc.standalone.js"
_REDOC_LOGO = "https://cdn.redoc.ly/redoc/logo-mini.svg"


@lru_cache(maxsize=1)
def _redoc_js() -> bytes:
    """ReDoc's standalone script with its one hard-wired remote asset (the sidebar's small
    Redocly logo) pointed at the package's own favicon instead."""
    text = (_docs_assets() / "redoc.standalone.js").read_bytes()
    return text.replace(_REDOC_LOGO.encode(), f"{DOCS_URL}/favicon.png".encode())


@router.get(REDOC_JS_URL, include_in_schema=False)
def redoc_js() -> Response:
    """The bundled ReDoc script (served locally, no CDN)."""
    return Response(_redoc_js(), media_type="application/javascript",
                    headers={"cache-control": "public, max-age=86400"})


@router.get("/", response_class=HTMLResponse, include_in_schema=False)
def index() -> str:
    """The course's home page: one card per lesson with its goals and exercise count."""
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
    """The plotly.js bundle shipped with the ``plotly`` package (no CDN)."""
    return FileResponse(PLOTLY_JS, media_type="application/javascript",
                        headers={"cache-control": "public, max-age=86400"})


def _openapi_url(request: Request) -> str:
    return request.scope.get("root_path", "") + request.app.openapi_url


@router.get("/docs", response_class=HTMLResponse, include_in_schema=False)
def swagger_ui(request: Request) -> HTMLResponse:
    """Swagger UI for the REST API, every asset from this app, no inline script (its start-up
    is ``/static/js/docs.js``)."""
    spec = escape(_openapi_url(request))
    return HTMLResponse(f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>screwzmp — REST API</title>
<link rel="stylesheet" href="{DOCS_URL}/swagger-ui.css">
<link rel="icon" href="{DOCS_URL}/favicon.png">
</head><body>
<p style="font:14px system-ui,sans-serif;margin:8px 16px"><a href="/">← the lessons</a> ·
<a href="/redoc">the same as ReDoc</a></p>
<div id="swagger-ui" data-openapi="{spec}"></div>
<script src="{DOCS_URL}/swagger-ui-bundle.js"></script>
<script src="/static/js/docs.js"></script>
</body></html>""")


@router.get("/docs/oauth2-redirect", response_class=HTMLResponse, include_in_schema=False)
def swagger_ui_redirect() -> HTMLResponse:
    """Swagger UI's OAuth2 redirect page."""
    return get_swagger_ui_oauth2_redirect_html()


@router.get("/redoc", response_class=HTMLResponse, include_in_schema=False)
def redoc(request: Request) -> HTMLResponse:
    """ReDoc for the REST API, every asset from this app (no web fonts)."""
    return get_redoc_html(openapi_url=_openapi_url(request), title="screwzmp — REST API",
                          redoc_js_url=REDOC_JS_URL,
                          redoc_favicon_url=f"{DOCS_URL}/favicon.png", with_google_fonts=False)


def setup(application: FastAPI) -> None:
    """Mount the static files and the docs assets on ``application`` and add the page routes."""
    STATIC.mkdir(exist_ok=True)
    application.mount("/static", StaticFiles(directory=STATIC), name="static")
    application.mount(DOCS_URL, StaticFiles(directory=_docs_assets()), name="docs-assets")
