"""Per-page 3D scenes, pushed to the browser over the app's own websocket.

How it works
    Every browser page that shows a 3D view makes up a *page id* (``[A-Za-z0-9_-]{1,64}``, e.g.
    a random hex string) and opens ``GET /ws/scene/{page_id}`` (done by
    ``ScrewzmpScene.attach(element, pageId)`` in ``/static/js/scene.js``). Server code draws
    into that page's scene in one of two ways::

        from .scene_hub import hub
        from screwzmp import scenes
        hub.render(page_id, scenes.wrench_glyph("wrench", w, scale))   # declarative (widgets)
        hub.send(page_id, scenes.camera_frame(points))                  # incremental

    The commands are meshcat's own command objects (:mod:`meshcat.commands`, as built by
    :mod:`screwzmp.scenes`); each is sent as one binary websocket message holding
    ``umsgpack.packb(cmd.lower())``, exactly what meshcat's own server sends, and the served
    meshcat viewer applies it.

Declarative scenes (:meth:`SceneHub.render`)
    ``render(page, commands)`` says: *the scene under* ``/meshcat`` *is exactly what these
    commands draw in an empty view*. The hub folds the commands into the wanted state (one
    ``set_object``, ``set_transform`` per path, one value per ``(path, property)``, one
    ``set_animation``; a ``delete`` inside the list drops what came before it at and under its
    path) and sends the page only the difference from what it has:

    * an object the page has and the wanted state lacks: ``delete <path>/<object>`` (meshcat
      puts a path's object on its ``<object>`` child, so the node's transform, visibility and
      children stay);
    * a transform it lacks: ``set_transform`` to the identity (the default);
    * a ``visible`` it lacks: ``visible = true``; a ``label`` / ``label_color``: ``""`` (the
      label disappears, see scene.js); any other property: the node is deleted and everything
      wanted at and under it is sent again (so the page ends exactly as a fresh view);
    * an animation it lacks: an empty ``set_animation`` (stops the player);
    * a new or changed command: that command.

    So the same values give the same scene whatever came before (a group hidden by one state is
    visible again in the next state unless that state hides it too), a page that reconnects
    replays exactly the wanted state, and a slider move costs only the commands that changed
    (usually a few ``set_transform``; the scene functions use deterministic UUIDs, so a redrawn
    object is equal to the one the page has). A widget's ``update`` returns the whole scene for
    its values (:class:`app.widgets.Output`): it never needs to hide what an earlier state drew.

    Paths outside ``/meshcat`` (``/Cameras``, ``/Grid``, ``/Axes``, ``/Background``: the
    viewer's settings) are never part of a declarative scene: commands for them, in ``render``
    or ``send``, are applied incrementally (the camera is always forwarded: the user may have
    orbited since).

Incremental commands (:meth:`SceneHub.send`)
    ``send(page, commands)`` applies the commands on top of the page's state (last command per
    key, ``delete`` drops everything at and under its path); a command equal to the stored one
    for its key is neither stored again nor forwarded. The drawing routes (``/api/scene/...``)
    and the camera use this.

State and replay
    A page that reloads or reconnects gets ``delete /meshcat`` and then its state: the viewer
    settings in the order they were sent, then the scene (for a declarative scene, in the order
    of the last ``render``'s commands, i.e. a fresh render of it).

Isolation and freeing
    Pages never see each other's scenes: commands go only to the connections of their page id.
    When the last connection of a page closes, its scene is kept for ``grace`` seconds (30; a
    reload or a dropped connection reconnects in that time) and then freed; a view that comes
    back later gets an empty scene, and ``scene.js`` tells its page with the DOM event
    ``screwzmp-scene-connected`` (``detail.reconnect``) so that it can redraw. A scene that was
    drawn into but never connected is freed ``idle`` seconds after its last command. At most
    ``max_pages`` scenes are kept (the least recently used unconnected one goes first).

Slow readers: a byte budget per connection
    Each connection queues the messages for its browser. When the queued bytes would exceed
    ``max_bytes`` (4 MiB), the queue is dropped and replaced by one *resync* marker: when the
    sender gets to it, it sends ``delete /meshcat`` and the page's state *at that moment*
    (the latest wanted scene; every superseded intermediate state is skipped). A websocket that
    never reads thus holds at most the budget plus one marker in this process, however much is
    drawn into its page (the transport's own buffer aside); ``dropped_bytes`` counts what was
    skipped.

Origin
    A browser connection whose ``Origin`` is not this app's own host is refused (code 1008), so
    another site open in the same browser cannot read a page's scene.

Threads
    :meth:`SceneHub.send`, :meth:`SceneHub.render` and :meth:`SceneHub.reset` are thread-safe
    and may be called from plain ``def`` routes (which run in worker threads) as well as from
    the event loop; they never block on the network (queues are written with
    ``loop.call_soon_threadsafe``).
"""

from __future__ import annotations

import asyncio
import logging
import re
import threading
import time
from collections import OrderedDict, deque
from dataclasses import dataclass, field
from typing import Any, Iterable
from urllib.parse import urlsplit

import msgpack
import umsgpack
from meshcat.animation import Animation
from meshcat.commands import Delete, SetAnimation
from meshcat.path import Path
from starlette.websockets import WebSocket, WebSocketDisconnect

from screwzmp.errors import InvalidInputError

__all__ = [
    "PAGE_ID_PATTERN",
    "SCENE_ROOT",
    "SceneHub",
    "check_page_id",
    "hub",
    "scene_diff",
    "wanted_state",
]

log = logging.getLogger("screwzmp.app.scenes")

PAGE_ID_PATTERN = re.compile(r"^[A-Za-z0-9_-]{1,64}$")

#: The subtree a declarative scene owns (meshcat's own root; ``reset`` clears it).
SCENE_ROOT = "/meshcat"

#: Default values a property returns to when a declarative scene stops setting it.
PROPERTY_DEFAULTS = {"visible": True, "label": "", "label_color": ""}

_IDENTITY = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]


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


def _lower_all(commands) -> list[dict]:
    if hasattr(commands, "lower") or isinstance(commands, dict):
        commands = [commands]
    return [_lower(c) for c in commands]


def _key(data: dict) -> tuple | None:
    kind = data["type"]
    if kind == "set_object":
        return ("o", data["path"])
    if kind == "set_transform":
        return ("t", data["path"])
    if kind == "set_property":
        return ("p", data["path"], data["property"])
    if kind == "set_animation":
        return ("a", SCENE_ROOT)
    return None


def _under(path: str, prefix: str) -> bool:
    prefix = prefix.rstrip("/")
    return prefix == "" or path == prefix or path.startswith(prefix + "/")


def _in_scene(path: str) -> bool:
    return _under(path, SCENE_ROOT)


def _same(a: dict, b: dict) -> bool:
    if a is b:
        return True
    try:
        return bool(a == b)
    except ValueError:  # an array compared: treat as changed
        return False


def _ext(obj: Any) -> msgpack.ExtType:
    # meshcat's typed arrays (umsgpack.Ext: float32 positions, uint32 faces) as msgpack's
    if isinstance(obj, umsgpack.Ext):
        return msgpack.ExtType(obj.type, obj.data)
    raise TypeError(f"cannot serialise {type(obj).__name__}")


_PACKER_OPTIONS = {"default": _ext, "use_bin_type": True}


#: first byte of a batched frame (0xC1 is the one byte msgpack never uses, so no plain message
#: starts with it); then, for each message, its length (4 bytes, big-endian) and its bytes
BATCH_MARK = b"\xc1"
_BATCH_LIMIT = 1 << 20  # bytes of messages per batched frame


def batch_frame(messages: list[bytes]) -> bytes:
    """One websocket frame holding ``messages`` (see :data:`BATCH_MARK`); a single message is
    sent as it is."""
    if len(messages) == 1:
        return messages[0]
    return BATCH_MARK + b"".join(len(m).to_bytes(4, "big") + m for m in messages)


def split_frame(frame: bytes) -> list[bytes]:
    """The messages of a websocket frame (the inverse of :func:`batch_frame`)."""
    if frame[:1] != BATCH_MARK:
        return [frame]
    out, i = [], 1
    while i < len(frame):
        n = int.from_bytes(frame[i:i + 4], "big")
        out.append(frame[i + 4:i + 4 + n])
        i += 4 + n
    return out


def _pack(data: dict) -> bytes:
    """The msgpack bytes of one lowered meshcat command: byte for byte what meshcat's own
    ``umsgpack.packb`` gives (tests/test_app_scene_hub.py checks every lesson scene), from the C
    packer, ~17 times faster (measured on every widget's default scene: 3145 commands)."""
    try:
        return msgpack.packb(data, **_PACKER_OPTIONS)
    except (TypeError, ValueError, OverflowError) as exc:
        raise InvalidInputError(
            "a scene command holds a value that cannot be sent (use plain numbers, lists, strings)",
            error=str(exc)[:200],
        ) from None


_RESET = umsgpack.packb(Delete(Path(("meshcat",))).lower())
_STOP_ANIMATION = SetAnimation(Animation(), play=False).lower()


def wanted_state(commands) -> "OrderedDict[tuple, dict]":
    """The declarative scene that ``commands`` draw under ``/meshcat`` in an empty view: key ->
    lowered command, in drawing order (commands outside ``/meshcat`` and transient ones, such
    as ``capture_image``, are left out; see :func:`split_viewer`)."""
    wanted: "OrderedDict[tuple, dict]" = OrderedDict()
    for d in _lower_all(commands):
        _fold(wanted, d)
    return wanted


def _fold(wanted: "OrderedDict[tuple, dict]", d: dict) -> bool:
    """Fold one lowered command into a declarative state; False if it does not belong to one."""
    kind = d["type"]
    if kind == "delete":
        prefix = d.get("path", "")
        if not _in_scene(prefix) and not _under(SCENE_ROOT, prefix):
            return False
        for k in [k for k in wanted if _under(k[1], prefix)]:
            del wanted[k]
        return True
    key = _key(d)
    if key is None or not _in_scene(key[1]):
        return False
    wanted.pop(key, None)  # re-inserted last: the order of a fresh render
    wanted[key] = d
    return True


def scene_diff(have: "dict[tuple, dict]", want: "OrderedDict[tuple, dict]") -> list[dict]:
    """The lowered commands that take a view showing the declarative state ``have`` to one
    showing ``want`` (see the module docstring): removals first, then new or changed commands in
    ``want``'s order."""
    removed = [k for k in have if k not in want]
    # nodes that need a rebuild: a property without a known default was dropped
    rebuild = sorted({k[1] for k in removed if k[0] == "p" and k[2] not in PROPERTY_DEFAULTS})
    roots: list[str] = []
    for p in rebuild:
        if not any(_under(p, r) for r in roots):
            roots.append(p)
    out: list[dict] = [Delete(Path(tuple(x for x in r.split("/") if x))).lower() for r in roots]
    gone = (lambda path: any(_under(path, r) for r in roots)) if roots else (lambda path: False)
    for k in removed:
        if gone(k[1]):
            continue
        if k[0] == "o":
            out.append({"type": "delete", "path": k[1].rstrip("/") + "/<object>"})
        elif k[0] == "t":
            out.append({"type": "set_transform", "path": k[1], "matrix": list(_IDENTITY)})
        elif k[0] == "p":
            out.append({"type": "set_property", "path": k[1], "property": k[2],
                        "value": PROPERTY_DEFAULTS[k[2]]})
        elif k[0] == "a":
            out.append(_STOP_ANIMATION)
    for k, d in want.items():
        old = None if gone(k[1]) else have.get(k)
        if old is None or not _same(old, d):
            out.append(d)
    return out


_RESYNC = object()  # queue marker: send the page's whole current state


class _Connection:
    """One websocket's outgoing queue, bounded in bytes (see "Slow readers")."""

    def __init__(self, loop: asyncio.AbstractEventLoop, max_bytes: int = 4 << 20) -> None:
        self.loop = loop
        self.items: deque = deque()
        self.nbytes = 0
        self.max_bytes = int(max_bytes)
        self.event = asyncio.Event()
        self.closed = False
        self.dropped_bytes = 0
        self.resyncs = 0

    def put(self, messages: list) -> None:
        """On the connection's loop: queue ``messages`` (bytes or the resync marker)."""
        if self.closed:
            return
        size = sum(len(m) for m in messages if m is not _RESYNC)
        if any(m is _RESYNC for m in messages) or self.nbytes + size > self.max_bytes:
            # superseded: whatever is queued is replaced by the latest state, sent when read
            self.dropped_bytes += self.nbytes + (size if self.nbytes + size > self.max_bytes else 0)
            self.items.clear()
            self.items.append(_RESYNC)
            self.nbytes = 0
            self.resyncs += 1
        else:
            self.items.extend(messages)
            self.nbytes += size
        self.event.set()

    def push(self, messages: list, max_queue: int | None = None) -> None:
        """Called with the hub lock held, from any thread."""
        if self.closed:
            return
        try:
            if _running_loop() is self.loop:
                self.put(messages)
            else:
                self.loop.call_soon_threadsafe(self.put, messages)
        except RuntimeError:  # the loop is closed: the connection is gone
            self.closed = True

    async def get(self):
        while not self.items:
            self.event.clear()
            await self.event.wait()
        m = self.items.popleft()
        if m is not _RESYNC:
            self.nbytes -= len(m)
        return m

    async def get_many(self, limit: int) -> list:
        """Every queued message up to ``limit`` bytes (at least one), or ``[_RESYNC]``."""
        first = await self.get()
        if first is _RESYNC:
            return [first]
        out, size = [first], len(first)
        while self.items and self.items[0] is not _RESYNC and size + len(self.items[0]) <= limit:
            m = self.items.popleft()
            self.nbytes -= len(m)
            out.append(m)
            size += len(m)
        return out


def _running_loop():
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


class _Entry:
    """One stored command: its lowered form and, once needed, its packed bytes."""

    __slots__ = ("data", "packed")

    def __init__(self, data: dict, packed: bytes | None = None) -> None:
        self.data = data
        self.packed = packed

    def bytes(self) -> bytes:
        if self.packed is None:
            self.packed = _pack(self.data)
        return self.packed


@dataclass
class _Page:
    viewer: "OrderedDict[tuple, _Entry]" = field(default_factory=OrderedDict)  # outside /meshcat
    scene: "OrderedDict[tuple, _Entry]" = field(default_factory=OrderedDict)   # under /meshcat
    connections: list = field(default_factory=list)
    touched: float = field(default_factory=time.monotonic)
    disconnected: float | None = None
    frame: Any = None  # the framing key of the camera last sent by a widget update
    sent: int = 0  # messages forwarded (replays not counted)
    sent_bytes: int = 0

    def replay(self) -> list[bytes]:
        return [_RESET] + [e.bytes() for e in self.viewer.values()] + \
            [e.bytes() for e in self.scene.values()]


class SceneHub:
    """The scenes of all open pages (see the module docstring).

    ``grace``: seconds a closed page's scene is kept for a reload; ``idle``: seconds a scene
    that no page ever connected to is kept after its last command; ``max_pages``: bound on the
    number of scenes; ``max_bytes``: bytes a slow connection may have queued before its queue
    is replaced by the latest state (``max_queue`` is accepted for compatibility and ignored).
    """

    def __init__(self, grace: float = 30.0, idle: float = 120.0, max_pages: int = 2000,
                 max_queue: int | None = None, max_bytes: int = 4 << 20) -> None:
        self.grace = float(grace)
        self.idle = float(idle)
        self.max_pages = int(max_pages)
        self.max_bytes = int(max_bytes)
        self._pages: "OrderedDict[str, _Page]" = OrderedDict()
        self._lock = threading.RLock()
        self._swept = -1e9

    # -- drawing (thread-safe) ----------------------------------------------------------------
    def render(self, page_id: str, commands: Iterable[Any] | Any) -> int:
        """Make the scene under ``/meshcat`` of ``page_id`` exactly what ``commands`` draw in an
        empty view, sending its views only the difference (see the module docstring); commands
        for paths outside ``/meshcat`` are applied as :meth:`send` does. Returns the number of
        messages forwarded."""
        check_page_id(page_id)
        want: "OrderedDict[tuple, dict]" = OrderedDict()
        other: list[dict] = []
        for d in _lower_all(commands):
            if not _fold(want, d):
                other.append(d)
        with self._lock:
            self._sweep_locked(force=False)
            page = self._page_locked(page_id)
            have = {k: e.data for k, e in page.scene.items()}
            out = [self._apply_viewer_locked(page, d) for d in other]
            out = [m for m in out if m is not None]
            diff = scene_diff(have, want)
            sent = {id(d): _pack(d) for d in diff}
            out += [sent[id(d)] for d in diff]
            old = page.scene
            page.scene = OrderedDict()
            for k, d in want.items():
                e = old.get(k)
                if e is not None and e.data is d:
                    page.scene[k] = e
                elif e is not None and id(d) not in sent and e.packed is not None:
                    page.scene[k] = _Entry(d, e.packed)  # unchanged: keep its packed bytes
                else:
                    page.scene[k] = _Entry(d, sent.get(id(d)))
            return self._forward_locked(page, out)

    def send(self, page_id: str, commands: Iterable[Any] | Any) -> int:
        """Apply ``commands`` (meshcat command objects, or one) on top of the scene of
        ``page_id`` and push them to its open connections. Returns the number of messages
        forwarded (commands that change nothing are skipped)."""
        check_page_id(page_id)
        lowered = _lower_all(commands)
        with self._lock:
            self._sweep_locked(force=False)
            page = self._page_locked(page_id)
            out = []
            for data in lowered:
                msg = self._apply_locked(page, data)
                if msg is not None:
                    out.append(msg)
            return self._forward_locked(page, out)

    def reset(self, page_id: str) -> None:
        """Empty the scene of ``page_id``: everything under ``/meshcat`` is deleted in the open
        views, and the stored state (camera and viewer settings included) is forgotten."""
        check_page_id(page_id)
        with self._lock:
            page = self._pages.get(page_id)
            if page is None:
                return
            page.scene.clear()
            page.viewer.clear()
            for conn in page.connections:
                conn.push([_RESET])

    def frame_changed(self, page_id: str, key: Any) -> bool:
        """Record ``key`` as the page's camera framing; True if it differs from the last one
        (a widget's ``Output.frame``: the camera is sent again when the framing changes)."""
        check_page_id(page_id)
        with self._lock:
            page = self._page_locked(page_id)
            changed = page.frame != key
            page.frame = key
            return changed

    # -- inspection -----------------------------------------------------------------------------
    def commands(self, page_id: str) -> list[dict]:
        """The stored scene of ``page_id`` as lowered commands, in replay order (empty if none):
        the viewer settings, then the scene under ``/meshcat``."""
        with self._lock:
            page = self._pages.get(page_id)
            if page is None:
                return []
            return [e.data for e in page.viewer.values()] + [e.data for e in page.scene.values()]

    def scene_state(self, page_id: str) -> "OrderedDict[tuple, dict]":
        """The page's scene under ``/meshcat``: key -> lowered command (a copy)."""
        with self._lock:
            page = self._pages.get(page_id)
            return OrderedDict((k, e.data) for k, e in page.scene.items()) if page else OrderedDict()

    def stats(self, page_id: str) -> dict:
        """``{"sent", "sent_bytes", "connections", "dropped_bytes", "resyncs"}`` of a page."""
        with self._lock:
            page = self._pages.get(page_id)
            if page is None:
                return {"sent": 0, "sent_bytes": 0, "connections": 0, "dropped_bytes": 0, "resyncs": 0}
            return {"sent": page.sent, "sent_bytes": page.sent_bytes,
                    "connections": len(page.connections),
                    "dropped_bytes": sum(c.dropped_bytes for c in page.connections),
                    "resyncs": sum(c.resyncs for c in page.connections)}

    def pages(self) -> list[str]:
        """Page ids that currently have a scene."""
        with self._lock:
            self._sweep_locked()
            return list(self._pages)

    def connections(self, page_id: str) -> int:
        """How many WebSocket viewers the scene page ``page_id`` has."""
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
        conn = _Connection(asyncio.get_running_loop(), self.max_bytes)
        with self._lock:
            self._sweep_locked()
            page = self._page_locked(page_id)
            page.connections.append(conn)
            page.disconnected = None
            conn.put([_RESYNC])  # the replay: the state as it is when the sender gets to it

        batched = websocket.query_params.get("batch") == "1"

        async def pump() -> None:
            while True:
                if batched:  # all that is queued in one frame: a move's commands land together
                    msgs = await conn.get_many(_BATCH_LIMIT)
                else:
                    msgs = [await conn.get()]
                if msgs[0] is _RESYNC:
                    with self._lock:
                        p = self._pages.get(page_id)
                        msgs = p.replay() if p is not None else [_RESET]
                if not batched:
                    for m in msgs:
                        await websocket.send_bytes(m)
                    continue
                chunk, size = [], 0
                for m in msgs:
                    if chunk and size + len(m) > _BATCH_LIMIT:
                        await websocket.send_bytes(batch_frame(chunk))
                        chunk, size = [], 0
                    chunk.append(m)
                    size += len(m)
                if chunk:
                    await websocket.send_bytes(batch_frame(chunk))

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

    def _sweep_locked(self, force: bool = True) -> None:
        now = time.monotonic()
        if not force and now - self._swept < 1.0:  # a draw sweeps at most once a second: it visits every page
            return
        self._swept = now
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

    def _forward_locked(self, page: _Page, out: list[bytes]) -> int:
        page.touched = time.monotonic()
        if out:
            page.sent += len(out)
            page.sent_bytes += sum(len(m) for m in out)
            for conn in page.connections:
                conn.push(out)
        return len(out)

    @staticmethod
    def _apply_viewer_locked(page: _Page, data: dict) -> bytes | None:
        """A command outside ``/meshcat`` inside a declarative render: applied incrementally."""
        return SceneHub._apply_locked(page, data)

    @staticmethod
    def _apply_locked(page: _Page, data: dict) -> bytes | None:
        """Apply one lowered command to the page's state; the message to forward, or None when
        it changes nothing. Unchanged commands are recognised on the lowered form (a C-level
        comparison of nested dicts), so only what changed is packed."""
        kind = data["type"]
        if kind == "delete":
            prefix = data.get("path", "")
            for store in (page.viewer, page.scene):
                for k in [k for k in store if _under(k[1], prefix)]:
                    del store[k]
            return _pack(data)
        key = _key(data)
        if key is None:  # capture_image, controls: forwarded, not part of the state
            return _pack(data)
        store = page.scene if _in_scene(key[1]) else page.viewer
        old = store.get(key)
        if old is not None and not key[1].startswith("/Cameras") and _same(old.data, data):
            return None  # no change (the camera is always re-sent: the user may orbit)
        msg = _pack(data)
        store.pop(key, None)  # re-inserted last: replay keeps the order of sending
        store[key] = _Entry(data, msg)
        return msg


#: The app's hub (one per process).
hub = SceneHub()
