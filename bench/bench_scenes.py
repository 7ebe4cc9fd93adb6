"""Benchmark of the 3D scenes: what a slider move costs, and the push latency under load.

1. **Redraw size** (no server): the bytes the hub forwards when a wrench glyph is redrawn after a
   slider move, divided by the bytes of its first full draw. The glyphs use deterministic
   UUIDs and the hub forwards only changed commands, so a move should cost a small fraction of a
   full draw. Target: ratio <= 0.5.
2. **Push latency under load**: ``uvicorn app.main:app`` in its own process; ``clients`` pages
   (default 50), each with its own scene websocket ``/ws/scene/{page}`` open, and each moving a
   slider ``rate`` times a second (default 5): ``POST /api/scene/{page}/wrench`` with a new moment.
   Latency: from the *scheduled* time of the move to the arrival, on that page's websocket, of
   the last command it caused (no coordinated omission). Target: p95 < 50 ms, zero errors, and no
   page ever receiving another page's commands. Baseline in the same run: the p95 of the REST
   answer alone (the ratio says what pushing over the websocket adds).

Environment: ``SCREWZMP_BENCH_SECONDS`` (10), ``SCREWZMP_BENCH_RATE`` (5),
``SCREWZMP_BENCH_CLIENTS`` (50).
"""

from __future__ import annotations

import asyncio
import json
import os
import socket
import subprocess
import sys
import time
import urllib.request

import numpy as np
import umsgpack

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _redraw_ratio() -> dict:
    from app.scene_hub import SceneHub
    from screwzmp import scenes
    from screwzmp.geometry import Wrench

    hub = SceneHub()
    s = scenes.Scale(newton=0.02, newton_metre=0.25)
    first = scenes.wrench_glyph("w", Wrench([0, 0, 35.0], [0.1, 0.0, -2.4]), s)
    full = sum(len(umsgpack.packb(c.lower())) for c in first)
    hub.send("bench", first)
    before = sum(len(m) for m in (umsgpack.packb(c) for c in hub.commands("bench")))
    moved = scenes.wrench_glyph("w", Wrench([0, 0, 35.0], [0.1, 0.0, -3.0]), s)
    n = hub.send("bench", moved)
    # bytes forwarded = the commands whose stored form changed
    after = hub.commands("bench")
    changed = [umsgpack.packb(c) for c in after[-n:]] if n else []
    sent = sum(len(m) for m in changed)
    ratio = sent / full
    return {"name": "scene redraw bytes / full draw (wrench glyph, slider move)", "ratio": round(ratio, 3),
            "target": "<= 0.5", "ok": ratio <= 0.5,
            "note": f"full draw {full} B in {len(first)} commands; move {sent} B in {n} commands "
                    f"(state {before} B)"}


def _free_port() -> int:
    with socket.socket() as sck:
        sck.bind(("127.0.0.1", 0))
        return sck.getsockname()[1]


async def _page(port, pid, t_end, period, start_offset, lat, rest, errors, foreign):
    from websockets.asyncio.client import connect

    got = {"n": 0, "t": 0.0}
    event = asyncio.Event()
    loop = asyncio.get_running_loop()
    async with connect(f"ws://127.0.0.1:{port}/ws/scene/{pid}", max_size=None) as ws:

        async def read():
            async for msg in ws:
                cmd = umsgpack.unpackb(msg)
                path = cmd.get("path", "")
                if path.startswith("/meshcat/") and not path.startswith(f"/meshcat/{pid}/"):
                    foreign.append(path)
                got["n"] += 1
                got["t"] = loop.time()
                event.set()

        reader_task = asyncio.ensure_future(read())
        await asyncio.sleep(0.2)
        r, w = await asyncio.open_connection("127.0.0.1", port)
        next_t = loop.time() + start_offset
        k = 0
        try:
            while loop.time() < t_end:
                now = loop.time()
                if next_t > now:
                    await asyncio.sleep(next_t - now)
                scheduled = next_t
                next_t += period
                k += 1
                body = json.dumps({"force": [0, 0, 35.0], "moment": [0.1, 0.0, -2.0 - 0.01 * (k % 50)],
                                   "path": f"{pid}/w"}).encode()
                base = got["n"]
                w.write((f"POST /api/scene/{pid}/wrench HTTP/1.1\r\nHost: x\r\n"
                         f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n\r\n"
                         ).encode() + body)
                head = await r.readuntil(b"\r\n\r\n")
                length = next(int(x[15:]) for x in head.split(b"\r\n") if x[:15].lower() == b"content-length:")
                answer = json.loads(await r.readexactly(length))
                rest.append(loop.time() - scheduled)
                if int(head[9:12]) != 200:
                    errors.append(int(head[9:12]))
                    continue
                want = base + answer["messages"]
                while got["n"] < want:
                    event.clear()
                    try:
                        await asyncio.wait_for(event.wait(), 5.0)
                    except asyncio.TimeoutError:
                        errors.append("timeout")
                        break
                lat.append(got["t"] - scheduled if answer["messages"] else loop.time() - scheduled)
        finally:
            w.close()
            reader_task.cancel()


async def _load(port, clients, seconds, rate):
    lat, rest, errors, foreign = [], [], [], []
    loop = asyncio.get_running_loop()
    t_end = loop.time() + 0.5 + seconds
    period = 1.0 / rate
    await asyncio.gather(*[
        _page(port, f"bench{i:03d}", t_end, period, 0.3 + period * i / clients, lat, rest, errors, foreign)
        for i in range(clients)
    ], return_exceptions=False)
    return np.array(lat) * 1e3, np.array(rest) * 1e3, errors, foreign


def main() -> list[dict]:
    out = [_redraw_ratio()]
    seconds = float(os.environ.get("SCREWZMP_BENCH_SECONDS", "10"))
    rate = float(os.environ.get("SCREWZMP_BENCH_RATE", "5"))
    clients = int(os.environ.get("SCREWZMP_BENCH_CLIENTS", "50"))
    port = _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "app.main:app", "--host", "127.0.0.1",
                             "--port", str(port), "--log-level", "warning"], cwd=ROOT)
    try:
        deadline = time.time() + 60
        while True:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/api/health", timeout=1)
                break
            except OSError:
                if time.time() > deadline:
                    raise RuntimeError("the server did not start")
                time.sleep(0.2)
        load0 = os.getloadavg()[0]
        lat, rest, errors, foreign = asyncio.run(_load(port, clients, seconds, rate))
        load1 = os.getloadavg()[0]
    finally:
        proc.terminate()
        proc.wait(10)
    p95, p50 = float(np.percentile(lat, 95)), float(np.percentile(lat, 50))
    r95 = float(np.percentile(rest, 95))
    ok = p95 < 50 and not errors and not foreign
    out.append({"name": f"scene push latency, {clients} pages x {rate:g} moves/s, p95 (ms)",
                "value": round(p95, 1), "target": "< 50 ms, 0 errors, 0 foreign commands", "ok": ok,
                "note": f"median {p50:.1f} ms over {len(lat)} moves in {seconds:g} s; errors {len(errors)}; "
                        f"foreign commands {len(foreign)}; load average {load0:.1f} -> {load1:.1f}"})
    out.append({"name": "scene push p95 / REST answer p95 (same run)", "ratio": round(p95 / r95, 2),
                "target": "informative", "ok": True,
                "note": f"REST answer alone: p95 {r95:.1f} ms"})
    return out


if __name__ == "__main__":
    for r in main():
        print(json.dumps(r))
