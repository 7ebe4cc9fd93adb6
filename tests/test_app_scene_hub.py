"""The scene hub: per-page state, replay on (re)connect, isolation, freeing, threads."""

from __future__ import annotations

import asyncio
import concurrent.futures
import threading
import time
import uuid

import numpy as np
import pytest
import umsgpack
from starlette.websockets import WebSocketDisconnect

from app.scene_hub import _RESYNC, SceneHub, _Connection, hub
from screwzmp import scenes
from screwzmp.errors import InvalidInputError
from screwzmp.geometry import Wrench


def pid(prefix="p") -> str:
    return prefix + uuid.uuid4().hex[:12]


def recv(ws, n):
    return [umsgpack.unpackb(ws.receive_bytes()) for _ in range(n)]


W = Wrench([0, 0, 35.0], [0.2, 0.1, -2.4])


def test_state_keeps_last_command_per_key_and_applies_deletes():
    h = SceneHub()
    p = pid()
    n1 = h.send(p, scenes.wrench_glyph("w", W) + scenes.arrow_glyph("a", [0, 0, 0], [1, 0, 0]))
    state = h.commands(p)
    assert len(state) == n1
    # the same glyph again: nothing changes, nothing is forwarded
    assert h.send(p, scenes.wrench_glyph("w", W)) == 0
    # a moved glyph: only placements change (the objects are byte-identical)
    moved = h.send(p, scenes.wrench_glyph("w", Wrench([0, 0, 40.0], [0.2, 0.1, -2.4])))
    assert 0 < moved < n1
    assert len(h.commands(p)) == n1
    # delete drops everything at and under the path, and nothing else
    h.send(p, scenes.delete("w"))
    paths = {c["path"] for c in h.commands(p)}
    assert not any(x.startswith("/meshcat/w/") for x in paths)
    assert any(x.startswith("/meshcat/a/") for x in paths)
    # the camera is always forwarded (the user may have orbited)
    cam = scenes.camera_look_at([1, 1, 1], [0, 0, 0])
    assert h.send(p, cam) == 2 and h.send(p, cam) == 2


def test_bad_input():
    with pytest.raises(InvalidInputError):
        hub.send("bad id!", [])
    with pytest.raises(InvalidInputError):
        hub.send(pid(), ["not a command"])


def test_replay_on_connect_then_live(client):
    p = pid()
    hub.send(p, scenes.wrench_glyph("w", W))
    stored = hub.commands(p)
    with client.websocket_connect(f"/ws/scene/{p}") as ws:
        got = recv(ws, 1 + len(stored))
        assert got[0] == {"type": "delete", "path": "/meshcat"}
        assert got[1:] == stored
        assert hub.connections(p) == 1
        n = hub.send(p, scenes.zmp_marker("z", [0.1, 0, 0]))
        live = recv(ws, n)
        assert {c["path"] for c in live} >= {"/meshcat/z/sphere"}


def test_reconnect_replays_current_scene(client):
    p = pid()
    with client.websocket_connect(f"/ws/scene/{p}") as ws:
        recv(ws, 1)
        n = hub.send(p, scenes.wrench_glyph("w", W) + scenes.point_marker("pt", [0, 0, 1]))
        recv(ws, n)
        d = hub.send(p, scenes.delete("pt"))
        assert recv(ws, d)[0]["type"] == "delete"
    # a reload: the scene is there (within the grace period), without the deleted point
    with client.websocket_connect(f"/ws/scene/{p}") as ws:
        stored = hub.commands(p)
        got = recv(ws, 1 + len(stored))
        paths = {c["path"] for c in got[1:]}
        assert "/meshcat/w/shaft" in paths and not any(x.startswith("/meshcat/pt") for x in paths)


def test_pages_do_not_see_each_other(client):
    a, b = pid("a"), pid("b")
    with client.websocket_connect(f"/ws/scene/{a}") as wa, client.websocket_connect(f"/ws/scene/{b}") as wb:
        recv(wa, 1)
        recv(wb, 1)
        hub.send(a, scenes.wrench_glyph("w", W))
        hub.send(b, scenes.point_marker("marker", [0, 0, 0]))
        # b's next messages are its own marker, never a's wrench
        got_b = recv(wb, len(scenes.point_marker("marker", [0, 0, 0])))
        assert all(c["path"].startswith("/meshcat/marker") for c in got_b)
        got_a = recv(wa, len(hub.commands(a)))
        assert all(c["path"].startswith("/meshcat/w") for c in got_a)
    assert not any(c["path"].startswith("/meshcat/w") for c in hub.commands(b))


def test_reset(client):
    p = pid()
    with client.websocket_connect(f"/ws/scene/{p}") as ws:
        recv(ws, 1)
        n = hub.send(p, scenes.wrench_glyph("w", W))
        recv(ws, n)
        assert client.delete(f"/api/scene/{p}").status_code == 200
        assert recv(ws, 1)[0] == {"type": "delete", "path": "/meshcat"}
        assert hub.commands(p) == []


def test_closed_page_is_freed_after_the_grace_period(client, monkeypatch):
    monkeypatch.setattr(hub, "grace", 0.2)
    p = pid()
    with client.websocket_connect(f"/ws/scene/{p}") as ws:
        recv(ws, 1)
        hub.send(p, scenes.point_marker("m", [0, 0, 0]))
    deadline = time.time() + 5
    while hub.connections(p) and time.time() < deadline:
        time.sleep(0.02)
    assert p in hub.pages()  # still there right after the close (a reload may come)
    time.sleep(0.3)
    assert p not in hub.pages()


def test_never_connected_scene_is_freed_when_idle():
    h = SceneHub(idle=0.1)
    p = pid()
    h.send(p, scenes.point_marker("m", [0, 0, 0]))
    assert p in h.pages()
    time.sleep(0.15)
    assert p not in h.pages()


def test_page_count_is_bounded():
    h = SceneHub(max_pages=5)
    ids = [pid() for _ in range(8)]
    for p in ids:
        h.send(p, scenes.point_marker("m", [0, 0, 0]))
    assert h.pages() == ids[-5:]


def test_send_from_many_threads(client):
    p = pid()
    threads, per = 8, 25
    with client.websocket_connect(f"/ws/scene/{p}") as ws:
        recv(ws, 1)

        def work(k):
            for i in range(per):
                hub.send(p, scenes.point_marker(f"t{k}/m{i}", [k, i, 0]))

        ts = [threading.Thread(target=work, args=(k,)) for k in range(threads)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        n_each = len(scenes.point_marker("x", [0, 0, 0]))
        got = recv(ws, threads * per * n_each)
    order = {}
    for c in got:
        k, i = c["path"].split("/")[2:4]
        order.setdefault(k, [])
        if not order[k] or order[k][-1] != i:
            order[k].append(i)
    for k in range(threads):  # each thread's commands arrive in the order it sent them
        assert order[f"t{k}"] == [f"m{i}" for i in range(per)]
    assert len(hub.commands(p)) == threads * per * n_each


def test_invalid_page_id_is_refused(client):
    with pytest.raises(WebSocketDisconnect) as exc:
        with client.websocket_connect("/ws/scene/not%20valid") as ws:
            ws.receive_bytes()
    assert exc.value.code == 1008
    r = client.post("/api/scene/no%20spaces/wrench", json={"force": [0, 0, 1], "moment": [0, 0, 0]})
    assert r.status_code == 422 and "page id" in r.json()["detail"]


def test_cross_origin_connection_is_refused(client):
    with pytest.raises(WebSocketDisconnect) as exc:
        with client.websocket_connect(f"/ws/scene/{pid()}", headers={"origin": "http://evil.example"}) as ws:
            ws.receive_bytes()
    assert exc.value.code == 1008
    with client.websocket_connect(f"/ws/scene/{pid()}", headers={"origin": "http://testserver"}) as ws:
        assert umsgpack.unpackb(ws.receive_bytes())["type"] == "delete"


def test_slow_connection_keeps_only_the_latest_state_within_its_byte_budget():
    """A reader that falls behind by more than its budget holds one resync marker, not the
    backlog: when it reads again it gets the page's latest state (scene_hub "Slow readers")."""
    async def run():
        conn = _Connection(asyncio.get_running_loop(), max_bytes=10)
        conn.push([b"aaaa", b"bbbb"])
        first = (list(conn.items), conn.nbytes)
        conn.push([b"cccc"])  # 12 bytes > 10: the backlog is superseded
        second = (list(conn.items), conn.nbytes, conn.dropped_bytes)
        conn.push([b"dd"])
        got = [await conn.get() for _ in range(2)]
        return first, second, got

    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        first, second, got = pool.submit(asyncio.run, run()).result(timeout=30)
    assert first == ([b"aaaa", b"bbbb"], 8)
    assert second[0] == [_RESYNC] and second[1] == 0 and second[2] == 12
    assert got == [_RESYNC, b"dd"]


def test_a_connection_that_never_reads_stays_within_its_budget():
    """Hundreds of redraws (20 kB each) into a page whose sender is stuck (a browser that reads
    nothing): the connection holds at most the budget; what it sends when it reads again is
    the page's latest scene."""
    h = SceneHub(max_bytes=64 << 10)
    p = pid()

    async def run():
        conn = _Connection(asyncio.get_running_loop(), h.max_bytes)
        with h._lock:
            h._page_locked(p).connections.append(conn)
        peak = 0
        for i in range(300):
            pts = np.column_stack([np.linspace(0, 1, 2000), np.full(2000, float(i)), np.zeros(2000)])
            h.render(p, scenes.polyline("trace", pts))
            peak = max(peak, conn.nbytes)
        return conn, peak

    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        conn, peak = pool.submit(asyncio.run, run()).result(timeout=30)
    assert peak <= h.max_bytes
    assert conn.dropped_bytes > 250 * 20000, conn.dropped_bytes
    assert list(conn.items)[0] is _RESYNC
    last = scenes.polyline("trace", np.column_stack([np.linspace(0, 1, 2000), np.full(2000, 299.0),
                                                     np.zeros(2000)]))
    assert h.commands(p) == [c.lower() for c in last]


def test_rest_routes(client):
    p = pid()
    r = client.post(f"/api/scene/{p}/wrench", json={"force": [0, 0, 35], "moment": [0, 0, -2.4],
                                                    "scale": {"newton": 0.02, "newton_metre": 0.25}})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["kind"] == "general" and body["pitch"] == pytest.approx(-2.4 / 35)
    assert np.linalg.norm(np.subtract(body["disc_small"], body["disc_large"])) == pytest.approx(0.6)
    st = client.get(f"/api/scene/{p}").json()
    assert "/meshcat/wrench/shaft" in st["objects"] and st["connections"] == 0
    bad = client.post(f"/api/scene/{p}/wrench", json={"force": [0, 0, "nan"], "moment": [0, 0, 0]})
    assert bad.status_code == 422
    for name in scenes.FIGURES:
        r = client.post(f"/api/scene/{p}/figure/{name}")
        assert r.status_code == 200 and r.json()["messages"] > 10
    assert client.post(f"/api/scene/{p}/figure/fig9").status_code == 422
    r = client.post(f"/api/scene/{p}/biped", json={"model": "vukobratovic14"})
    assert r.status_code == 200, r.text
    assert client.post(f"/api/scene/{p}/biped", json={"model": "nope"}).status_code == 422
    assert client.post(f"/api/scene/{p}/biped", json={"q": [0.0, 1.0]}).status_code == 422
    ragged = {"trajectory": {"times": [0, 1], "q": [[0.0] * 14, [0.0]]}}
    r = client.post(f"/api/scene/{p}/biped", json=ragged)
    assert r.status_code == 422 and "14 joint angles" in r.json()["detail"]
    import os

    import meshcat

    viewer = client.get("/vendor/meshcat/main.min.js")
    installed = os.path.join(os.path.dirname(meshcat.__file__), "viewer", "dist", "main.min.js")
    with open(installed, "rb") as fh:
        assert viewer.status_code == 200 and viewer.content == fh.read()  # the installed viewer
    page = client.get(f"/scene-test?page={p}").text
    assert "http://" not in page and "https://" not in page  # no CDN
    assert client.get("/static/js/scene.js").status_code == 200
    assert client.get(f"/scene-test?page={p}").status_code == 200


def test_the_hub_packs_exactly_what_meshcat_would_send():
    """The hub packs with the C msgpack; the bytes must be meshcat's own ``umsgpack.packb`` of
    every command of every lesson widget's scene (typed arrays as the same ext types)."""
    import umsgpack

    from app.lessons import all_lessons
    from app.scene_hub import _lower_all, _pack
    from app.widgets import get_widget

    n = 0
    for lesson in all_lessons():
        for use in lesson.widgets.values():
            w = get_widget(use.type)
            if w.long:
                continue
            out = w.update(w.validate({}, use.params), use.params)
            for d in _lower_all(out.camera + out.scene):
                assert _pack(d) == umsgpack.packb(d), d.get("path")
                n += 1
    assert n > 1000


def test_a_value_that_cannot_be_sent_is_refused_with_a_sentence():
    from app.scene_hub import _pack
    from screwzmp.errors import InvalidInputError

    with pytest.raises(InvalidInputError, match="cannot be sent"):
        _pack({"type": "set_property", "path": "/meshcat/x", "property": "p", "value": object()})


def test_a_batched_socket_gets_a_move_in_one_frame_and_the_same_messages(client):
    """``/ws/scene/{page}?batch=1`` (the course page's): the commands one draw pushes arrive in
    one frame (0xC1, then length-prefixed messages), byte for byte the messages an unbatched
    socket gets one per frame."""
    from app.scene_hub import BATCH_MARK, batch_frame, split_frame

    assert split_frame(batch_frame([b"a"])) == [b"a"] and batch_frame([b"a"]) == b"a"
    assert split_frame(batch_frame([b"ab", b"", b"c" * 300])) == [b"ab", b"", b"c" * 300]
    p = pid()
    with client.websocket_connect(f"/ws/scene/{p}?batch=1") as wb, client.websocket_connect(f"/ws/scene/{p}") as wu:
        assert umsgpack.unpackb(wb.receive_bytes())["type"] == "delete"  # the replay of an empty scene
        assert umsgpack.unpackb(wu.receive_bytes())["type"] == "delete"
        n = hub.send(p, scenes.wrench_glyph("w", W, scenes.Scale()))
        assert n > 3
        frame = wb.receive_bytes()
        assert frame[:1] == BATCH_MARK
        got = split_frame(frame)
        assert got == [wu.receive_bytes() for _ in range(n)]
        assert all(umsgpack.unpackb(m)["path"].startswith("/meshcat/w") for m in got)
