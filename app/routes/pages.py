"""The index page. (The lessons app replaces this with the course index.)"""

from __future__ import annotations

from fastapi import APIRouter
from fastapi.responses import HTMLResponse

router = APIRouter(tags=["pages"])


@router.get("/", response_class=HTMLResponse, include_in_schema=False)
def index() -> str:
    return """<!doctype html><html lang="en"><head><meta charset="utf-8">
<title>screwzmp</title></head><body>
<h1>screwzmp</h1>
<p>The Zero-Moment Point of biped robots, done geometrically with screws and wrenches.</p>
<p>The lessons are not built yet. The REST API is documented at <a href="/docs">/docs</a>.</p>
</body></html>"""
