"""Per-page 3D scenes, pushed to the browser over the app's own websocket.

How it works
    Every browser page that shows a 3D view makes up a *page id* (``[A-Za-z0-9_-]{1,64}``, e.g.
    a random hex string) and opens ``GET /ws/scene/{page_id}`` (done by
    ``ScrewzmpScene.attach(element, pageId)`` in ``/static/js/scene.js``). Server code (a route,
    a widget) draws into that page's scene with::

        from app.scene_hub import hub
        from screwzmp import scenes
        hub.send(page_id, scenes.wrench_glyph("wrench", w, scale))

    The commands are meshcat's own command objects (:mod:`meshcat.commands`, as built by
    :mod:`screwzmp.scenes`); each is sent as one binary websocket message holding
    ``umsgpack.packb(cmd.lower())``, exactly what meshcat's own server sends, and the served
    meshcat viewer applies it.

State and replay
    The hub keeps, per page, the current scene: the last ``set_object`` and ``set_transform`` of
    each path, the last value of each ``(path, property)``, the last ``set_animation``, with
    ``delete`` applied (it drops everything at and under the path). A page that reloads or
    reconnects gets ``delete /meshcat`` and then that state replayed, in the order the surviving
    commands were sent. A command byte-identical to the stored one for its key (the scene
    functions use deterministic UUIDs) is neither stored again nor forwarded, so redrawing a glyph
    after a slider move costs only its new placements (camera commands are always forwarded:
    the user may have orbited since).

Isolation and freeing
    Pages never see each other's scenes: commands go only to the connections of their page id.
    When the last connection of a page closes, its scene is kept for ``grace`` seconds (30; a
    reload or a dropped connection reconnects in that time) and then freed; a view that comes
    back later gets an empty scene, and ``scene.js`` tells its page with the DOM event
    ``screwzmp-scene-connected`` (``detail.reconnect``) so that it can redraw. A scene that was drawn into but never connected is
    freed ``idle`` seconds after its last command. At most ``max_pages`` scenes are kept (the
    least recently used unconnected one goes first).

Origin
    A browser connection whose ``Origin`` is not this app's own host is refused (code 1008), so
    another site open in the same browser cannot read a page's scene.

Threads
    :meth:`SceneHub.send` and :meth:`SceneHub.reset` are thread-safe and may be called from plain
    ``def`` routes (which run in worker threads) as well as from the event loop; they never
    block on the network. Each connection has its own queue, written with
    ``loop.call_soon_threadsafe``; a connection that falls more than ``max_queue`` messages behind
    is closed (code 1013) and, when the browser reconnects, gets the compacted state instead.
"""

from __future__ import annotations

import asyncio
import logging
import re
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any, Iterable
from urllib.parse import urlsplit

import umsgpack
from meshcat.commands import Delete
from meshcat.path import Path
from starlette.websockets import WebSocket, WebSocketDisconnect

from screwzmp.errors import InvalidInputError

__all__ = ["SceneHub", "hub", "PAGE_ID_PATTERN", "check_page_id"]

log = logging.getLogger("screwzmp.app.scenes")

PAGE_ID_PATTERN = re.compile(r"^[A-Za-z0-9_-]{1,64}$")

_STORED = ("set_object", "set_transform", "set_property", "set_animation")


def check_page_id(page_id: str) -> str:
    """``page_id`` if it is 1-64 characters of ``A-Z a-z 0-9 _ -``, else InvalidInputError."""
    if not isinstance(page_id, str) or not PAGE_ID_PATTERN.match(page_id):
        raise InvalidInputError(
            "a page id is 1 to 64 letters, digits, '_' or '-'", page_id=str(page_id)[:80]
        )
    return page_id


def _lower(cmd: Any) -> dict:
    data = cmd.lower() if hasattr(cmd, "lower") and not isinstance(cmd, dict) else cmd
    if not isinstance(data, dict) or "type" not in data:
        raise InvalidInputError("a scene command must be a meshcat command object",
                                command=repr(cmd)[:200])
    return data


def _key(data: dict) -> tuple | None:
    kind = data["type"]
    if kind == "set_object":
        return ("o", data["path"])
    if kind == "set_transform":
        return ("t", data["path"])
    if kind == "set_property":
        return ("p", data["path"], data["property"])
    if kind == "set_animation":
        return ("a", "")
    return None


def _under(path: str, prefix: str) -> bool:
    prefix = prefix.rstrip("/")
    return prefix == "" or path == prefix or path.startswith(prefix + "/")


_RESET = umsgpack.packb(Delete(Path(("meshcat",))).lower())


@dataclass
class _Connection:
    loop: asyncio.AbstractEventLoop
    queue: asyncio.Queue
    closed: bool = False

    def push(self, messages: list[bytes], max_queue: int) -> None:
        """Called with the hub lock held, from any thread."""
        if self.closed:
            return

        def put() -> None:
            if self.closed:
                return
            if self.queue.qsize() + len(messages) > max_queue:
                self.closed = True
                self.queue.put_nowait(None)  # the sender closes; the browser reconnects
                return
            for m in messages:
                self.queue.put_nowait(m)

        try:
            if _running_loop() is self.loop:
                put()
            else:
                self.loop.call_soon_threadsafe(put)
        except RuntimeError:  # the loop is closed: the connection is gone
            self.closed = True


def _running_loop():
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


@dataclass
class _Page:
    state: "OrderedDict[tuple, bytes]" = field(default_factory=OrderedDict)  # key -> packed
    lowered: dict = field(default_factory=dict)  # key -> lowered command (to spot no-ops)
    connections: list = field(default_factory=list)
    touched: float = field(default_factory=time.monotonic)
    disconnected: float | None = None
    sent: int = 0  # messages forwarded (counts replays too)


class SceneHub:
    """The scenes of all open pages (see the module docstring).

    ``grace``: seconds a closed page's scene is kept for a reload; ``idle``: seconds a scene
    that no page ever connected to is kept after its last command; ``max_pages``: bound on the
    number of scenes; ``max_queue``: messages a slow connection may fall behind.
    """

    def __init__(self, grace: float = 30.0, idle: float = 120.0, max_pages: int = 2000,
                 max_queue: int = 20000) -> None:
        self.grace = float(grace)
        self.idle = float(idle)
        self.max_pages = int(max_pages)
        self.max_queue = int(max_queue)
        self._pages: "OrderedDict[str, _Page]" = OrderedDict()
        self._lock = threading.RLock()

    # -- drawing (thread-safe) ----------------------------------------------------------------
    def send(self, page_id: str, commands: Iterable[Any] | Any) -> int:
        """Apply ``commands`` (meshcat command objects, or one) to the scene of ``page_id`` and
        push them to its open connections. Returns the number of messages forwarded (commands
        that change nothing are skipped)."""
        check_page_id(page_id)
        if hasattr(commands, "lower") and not isinstance(commands, (list, tuple)):
            commands = [commands]
        lowered = [_lower(c) for c in commands]
        with self._lock:
            self._sweep_locked()
            page = self._page_locked(page_id)
            out = []
            for data in lowered:
                msg = self._apply_locked(page, data)
                if msg is not None:
                    out.append(msg)
            page.touched = time.monotonic()
            if out:
                page.sent += len(out)
                for conn in page.connections:
                    conn.push(out, self.max_queue)
            return len(out)

    def reset(self, page_id: str) -> None:
        """Empty the scene of ``page_id``: everything under ``/meshcat`` is deleted in the open
        views, and the stored state (camera and viewer settings included) is forgotten."""
        check_page_id(page_id)
        with self._lock:
            page = self._pages.get(page_id)
            if page is None:
                return
            page.state.clear()
            page.lowered.clear()
            for conn in page.connections:
                conn.push([_RESET], self.max_queue)

    # -- inspection -----------------------------------------------------------------------------
    def commands(self, page_id: str) -> list[dict]:
        """The stored scene of ``page_id`` as lowered commands, in replay order (empty if none)."""
        with self._lock:
            page = self._pages.get(page_id)
            msgs = list(page.state.values()) if page else []
        return [umsgpack.unpackb(m) for m in msgs]

    def pages(self) -> list[str]:
        """Page ids that currently have a scene."""
        with self._lock:
            self._sweep_locked()
            return list(self._pages)

    def connections(self, page_id: str) -> int:
        with self._lock:
            page = self._pages.get(page_id)
            return len(page.connections) if page else 0

    # -- websocket ------------------------------------------------------------------------------
    async def serve(self, websocket: WebSocket, page_id: str) -> None:
        """Run one websocket connection of ``page_id``: replay the scene, then forward every new
        command until the browser goes away."""
        if not isinstance(page_id, str) or not PAGE_ID_PATTERN.match(page_id):
            await websocket.close(code=1008, reason="invalid page id")
            return
        origin = websocket.headers.get("origin")
        if origin is not None and urlsplit(origin).netloc != websocket.headers.get("host", ""):
            # a page of another site may not read this app's scenes (browsers always send Origin)
            await websocket.close(code=1008, reason="cross-origin scene connections are refused")
            return
        await websocket.accept()
        conn = _Connection(asyncio.get_running_loop(), asyncio.Queue())
        with self._lock:
            self._sweep_locked()
            page = self._page_locked(page_id)
            page.connections.append(conn)
            page.disconnected = None
            # replay under the lock: nothing sent meanwhile is lost or doubled
            conn.queue.put_nowait(_RESET)
            for msg in page.state.values():
                conn.queue.put_nowait(msg)
            page.sent += 1 + len(page.state)

        async def pump() -> None:
            while True:
                msg = await conn.queue.get()
                if msg is None:
                    await websocket.close(code=1013, reason="fell behind; reconnect for the scene")
                    return
                await websocket.send_bytes(msg)

        async def drain() -> None:  # the client sends nothing we need; this sees the close
            while True:
                m = await websocket.receive()
                if m["type"] == "websocket.disconnect":
                    return

        tasks = [asyncio.ensure_future(pump()), asyncio.ensure_future(drain())]
        try:
            await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
        except (WebSocketDisconnect, RuntimeError):  # pragma: no cover - racing close
            pass
        finally:
            conn.closed = True
            for t in tasks:
                t.cancel()
            for t in tasks:
                try:
                    await t
                except (asyncio.CancelledError, WebSocketDisconnect, RuntimeError, OSError):
                    pass
                except Exception:  # pragma: no cover - a send racing a close
                    log.debug("scene websocket task ended with an error", exc_info=True)
            with self._lock:
                page = self._pages.get(page_id)
                if page is not None and conn in page.connections:
                    page.connections.remove(conn)
                    if not page.connections:
                        page.disconnected = time.monotonic()
            try:
                asyncio.get_running_loop().call_later(self.grace + 0.05, self.sweep)
            except RuntimeError:  # pragma: no cover
                pass

    # -- freeing --------------------------------------------------------------------------------
    def sweep(self) -> None:
        """Free the scenes whose grace (closed pages) or idle time (never connected) is over."""
        with self._lock:
            self._sweep_locked()

    def _sweep_locked(self) -> None:
        now = time.monotonic()
        for pid in list(self._pages):
            p = self._pages[pid]
            if p.connections:
                continue
            if p.disconnected is not None:
                if now - p.disconnected >= self.grace:
                    del self._pages[pid]
            elif now - p.touched >= self.idle:
                del self._pages[pid]

    def _page_locked(self, page_id: str) -> _Page:
        page = self._pages.get(page_id)
        if page is None:
            page = _Page()
            self._pages[page_id] = page
            while len(self._pages) > self.max_pages:
                victim = next((k for k, p in self._pages.items() if not p.connections and k != page_id),
                              None)
                if victim is None:
                    break
                del self._pages[victim]
        self._pages.move_to_end(page_id)
        return page

    @staticmethod
    def _apply_locked(page: _Page, data: dict) -> bytes | None:
        """Apply one lowered command to the page's state; the message to forward, or None when
        it changes nothing. Unchanged commands are recognised on the lowered form (a C-level
        comparison of nested dicts), so only what changed is packed."""
        kind = data["type"]
        if kind == "delete":
            prefix = data.get("path", "")
            for k in [k for k, d in page.lowered.items() if _under(d.get("path", ""), prefix)]:
                page.state.pop(k, None)
                page.lowered.pop(k, None)
            return _pack(data)
        key = _key(data)
        if key is None:  # capture_image, controls: forwarded, not part of the state
            return _pack(data)
        old = page.lowered.get(key)
        if old is not None and not data.get("path", "").startswith("/Cameras"):
            try:
                if old == data:
                    return None  # no change (the camera is always re-sent: the user may orbit)
            except ValueError:  # an array compared: treat as changed
                pass
        msg = _pack(data)
        page.state.pop(key, None)  # re-inserted last: replay keeps the order of sending
        page.state[key] = msg
        page.lowered[key] = data
        return msg


def _pack(data: dict) -> bytes:
    try:
        return umsgpack.packb(data)
    except umsgpack.UnsupportedTypeException as exc:
        raise InvalidInputError(
            "a scene command holds a value that cannot be sent (use plain numbers, lists, strings)",
            error=str(exc)[:200],
        ) from None


#: The app's hub (one per process).
hub = SceneHub()

