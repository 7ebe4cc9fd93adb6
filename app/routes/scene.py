"""3D scenes: the meshcat viewer, the per-page scene websocket, a few drawing routes.

* ``GET /vendor/meshcat/main.min.js`` — the viewer of the *installed* meshcat package
  (``meshcat/viewer/dist``), mounted as static files: no CDN, no meshcat-server, no zmq, no
  other port.
* ``/static/js/scene.js`` — the client (``ScrewzmpScene.attach(element, pageId)``), served with
  the rest of ``app/static`` by :mod:`app.routes.pages`.
* ``WS /ws/scene/{page_id}`` — the page's scene (:mod:`app.scene_hub`).
* ``DELETE /api/scene/{page_id}`` — empty a page's scene; ``GET /api/scene/{page_id}`` — what it
  holds; ``POST /api/scene/{page_id}/wrench`` — draw one wrench glyph (seed 001 Fig. 1b).
* ``GET /scene-test?page=...`` — a bare page with one 3D view, for the browser tests.
"""

from __future__ import annotations

import html
import os
import pathlib

import meshcat
from fastapi import APIRouter, Query, WebSocket
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles
from pydantic import Field

from app.scene_hub import check_page_id, hub
from app.schemas import Finite, Strict, Vec3
from screwzmp import scenes
from screwzmp.geometry.wrench import Wrench

router = APIRouter(tags=["scenes"])

VIEWER_DIST = pathlib.Path(os.path.dirname(meshcat.__file__)) / "viewer" / "dist"
VIEWER_URL = "/vendor/meshcat/main.min.js"
SCENE_JS_URL = "/static/js/scene.js"


def setup(app) -> None:
    """Mount the installed meshcat viewer's ``dist`` directory at ``/vendor/meshcat``."""
    if not (VIEWER_DIST / "main.min.js").is_file():  # pragma: no cover - broken install
        raise RuntimeError(f"the meshcat viewer is missing: {VIEWER_DIST / 'main.min.js'}")
    app.mount("/vendor/meshcat", StaticFiles(directory=str(VIEWER_DIST)), name="meshcat-viewer")


@router.websocket("/ws/scene/{page_id}")
async def scene_socket(websocket: WebSocket, page_id: str) -> None:
    """The scene of one page: meshcat commands (msgpack, one per binary message), the current
    scene replayed first."""
    await hub.serve(websocket, page_id)


class ScaleIn(Strict):
    newton: Finite = Field(0.01, gt=0, description="metres of arrow per newton")
    newton_metre: Finite = Field(0.1, gt=0, description="metres between the discs per newton-metre")
    width: Finite = Field(0.02, gt=0, description="glyph thickness in metres")


class WrenchGlyphIn(Strict):
    force: Vec3 = Field(description="force f (N), world coordinates")
    moment: Vec3 = Field(description="moment m (Nm) about the world origin")
    path: str = Field("wrench", max_length=200, pattern=r"^[A-Za-z0-9_/-]+$",
                      description="scene path (under /meshcat)")
    scale: ScaleIn = ScaleIn()
    near: Vec3 = Field([0.0, 0.0, 0.0], description="the glyph sits at the axis point nearest to this")


@router.post("/api/scene/{page_id}/wrench")
def draw_wrench(page_id: str, body: WrenchGlyphIn) -> dict:
    """Draw a wrench into a page's scene as in seed 001 Fig. 1b (arrow = force, discs = moment
    along the axis) and return where its parts are (metres, world)."""
    check_page_id(page_id)
    w = Wrench(body.force, body.moment)
    scale = scenes.Scale(**body.scale.model_dump())
    lay = scenes.wrench_layout(w, scale, body.near)
    sent = hub.send(page_id, scenes.wrench_glyph(body.path, w, scale, near=body.near))
    return {
        "kind": lay.kind,
        "pitch": lay.pitch if lay.kind in ("general", "pure force") else None,
        "direction": lay.direction.tolist(),
        "anchor": lay.anchor.tolist(),
        "tip": lay.tip.tolist(),
        "disc_large": lay.disc_large.tolist(),
        "disc_small": lay.disc_small.tolist(),
        "messages": sent,
    }


@router.delete("/api/scene/{page_id}")
def reset_scene(page_id: str) -> dict:
    """Empty a page's scene."""
    hub.reset(check_page_id(page_id))
    return {"page": page_id, "reset": True}


@router.get("/api/scene/{page_id}")
def scene_state(page_id: str) -> dict:
    """What a page's scene holds: the paths with an object, and the open connections."""
    check_page_id(page_id)
    cmds = hub.commands(page_id)
    return {
        "page": page_id,
        "connections": hub.connections(page_id),
        "objects": sorted({c["path"] for c in cmds if c["type"] == "set_object"}),
        "commands": len(cmds),
    }


@router.get("/scene-test", response_class=HTMLResponse, include_in_schema=False)
def scene_test_page(page: str = Query("scene-test", max_length=64)) -> str:
    """One full-window 3D view attached to the scene ``page`` (for the browser tests)."""
    check_page_id(page)
    pid = html.escape(page, quote=True)
    return f"""<!doctype html><html lang="en"><head><meta charset="utf-8">
<title>scene test {pid}</title><link rel="icon" href="data:,">
<style>html,body{{margin:0;height:100%}} #view{{width:100vw;height:100vh}}</style>
</head><body>
<div id="view" data-page="{pid}"></div>
<script src="{VIEWER_URL}"></script>
<script src="{SCENE_JS_URL}"></script>
<script>window.scene = ScrewzmpScene.attach(document.getElementById("view"), "{pid}");</script>
</body></html>"""
