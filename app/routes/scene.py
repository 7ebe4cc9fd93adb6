"""3D scenes: the meshcat viewer, the per-page scene websocket, a few drawing routes.

* ``GET /vendor/meshcat/main.min.js`` — the viewer of the *installed* meshcat package
  (``meshcat/viewer/dist``), mounted as static files: no CDN, no meshcat-server, no zmq, no
  other port.
* ``/static/js/scene.js`` — the client (``ScrewzmpScene.attach(element, pageId)``), served with
  the rest of ``app/static`` by :mod:`app.routes.pages`.
* ``WS /ws/scene/{page_id}`` — the page's scene (:mod:`app.scene_hub`).
* ``DELETE /api/scene/{page_id}`` — empty a page's scene; ``GET /api/scene/{page_id}`` — what it
  holds; ``POST /api/scene/{page_id}/wrench`` — draw one wrench glyph (seed 001 Fig. 1b);
  ``POST /api/scene/{page_id}/figure/{name}`` — one of seed 001's figures;
  ``POST /api/scene/{page_id}/biped`` — a seed 000 biped in a posture or along a trajectory.
* ``GET /scene-test?page=...`` — a bare page with one 3D view, for the browser tests.
"""

from __future__ import annotations

import html
import os
import pathlib

import meshcat
import numpy as np
from fastapi import APIRouter, Query, WebSocket
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles

from screwzmp import scenes
from screwzmp.errors import InvalidInputError
from screwzmp.geometry.wrench import Wrench

from ..scene_hub import check_page_id, hub
from ..schemas import BipedSceneIn, Finite, WrenchGlyphIn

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


@router.post("/api/scene/{page_id}/wrench")
async def draw_wrench(page_id: str, body: WrenchGlyphIn) -> dict:
    """Draw a wrench into a page's scene as in seed 001 Fig. 1b (arrow = force, discs = moment
    along the axis) and return where its parts are (metres, world)."""
    # ``async def`` on purpose, as /api/zmp: under 1 ms of work with no I/O, cheaper on the event
    # loop than a hop to the thread pool, and the page's websocket is fed without a thread switch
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


@router.post("/api/scene/{page_id}/figure/{name}")
def draw_figure(page_id: str, name: str, step: int = Query(4, ge=0, le=4),
                tilt: Finite = Query(0.15, ge=-1.2, le=1.2, description="ground tilt for fig6 [rad]")
                ) -> dict:
    """Replace a page's scene by one of seed 001's figures: fig1a (screw), fig1b/fig2 (wrench
    with its reference scale), fig3a (pure force), fig3b (pure moment), fig6 (ZMP construction
    up to ``step`` on a ground tilted by ``tilt``)."""
    check_page_id(page_id)
    cmds = scenes.seed_figure(name, step=step, tilt=tilt)
    hub.reset(page_id)
    return {"page": page_id, "figure": name, "messages": hub.send(page_id, cmds)}


@router.post("/api/scene/{page_id}/biped", max_body_size=4 * 1024 * 1024)  # trajectories: 2000 x n
def draw_biped(page_id: str, body: BipedSceneIn) -> dict:
    """Replace a page's scene by a biped of seed 000 from its URDF, in posture ``q``, optionally
    animated along ``trajectory``, with the ground, support polygon and centre of mass."""
    from screwzmp.models import load_biped

    check_page_id(page_id)
    b = load_biped(body.model)
    q = b.neutral() if body.q is None else np.asarray(body.q, float)
    if q.shape != (b.n,):
        raise InvalidInputError(f"{body.model} has {b.n} joint angles q1..q{b.n}", got=len(q))
    cmds = scenes.viewer_style(grid=False) + scenes.biped("biped", b, q)
    if body.support:
        cmds += scenes.ground_plane("ground", None, size=1.6, center=[0.1, 0.0, 0.0], grid=0.1)
        cmds += scenes.support_polygon("support", b.support_polygon(q))
        cmds += scenes.com_marker("com", b.com(q))
    if body.trajectory is not None:
        if any(len(row) != b.n for row in body.trajectory.q):
            raise InvalidInputError(f"each trajectory row needs the {b.n} joint angles of {b.name}",
                                    lengths=sorted({len(row) for row in body.trajectory.q}))
        cmds += scenes.biped_animation("biped", b, body.trajectory.times, body.trajectory.q,
                                       loop=body.trajectory.loop)
    pts = scenes.biped_points(b, q)
    cmds += scenes.camera_frame(np.vstack([pts, pts.max(axis=0) + [0, 0, 0.25]]),
                                direction=(1.0, -1.2, 0.45), margin=1.05)
    hub.reset(page_id)
    return {"page": page_id, "model": b.name, "messages": hub.send(page_id, cmds)}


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
<script src="/static/js/scene-test.js"></script>
</body></html>"""
