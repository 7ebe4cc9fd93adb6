"""Benchmark of the 3D scenes: what a slider move costs, and the push latency under load.

1. **Redraw size** (no server): for every lesson widget, the bytes the hub forwards when its
   first slider moves (the widget renders its whole scene; the hub sends the difference), over
   the bytes of the widget's full draw. Target: worst ratio <= 0.5.
2. **Push latency under load**: ``uvicorn app.main:app`` in its own process; ``clients`` pages
   (default 50), each with its own scene websocket ``/ws/scene/{page}`` open, and each moving a
   slider ``rate`` times a second (default 5): ``POST /api/scene/{page}/wrench`` with a new moment.
   Latency: from the *scheduled* time of the move to the arrival, on that page's websocket, of
   the last command it caused (no coordinated omission). Target: p95 < 50 ms, zero errors, and no
   page ever receiving another page's commands. Baseline in the same run: the p95 of the REST
   answer alone (the ratio says what pushing over the websocket adds).

3. **Control move -> scene drawn** in headless Chromium (software WebGL), every lesson: median
   over 30 slider moves of the time from the input event to the render that includes all the
   scene messages the move caused. Target: <= 50 ms per lesson.

Environment: ``SCREWZMP_BENCH_SECONDS`` (10), ``SCREWZMP_BENCH_RATE`` (5),
``SCREWZMP_BENCH_CLIENTS`` (50), ``SCREWZMP_BENCH_BROWSER`` (1; 0 skips part 3).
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


def _redraw_ratio() -> list[dict]:
    """Bytes the hub sends for one slider move (declarative render: the difference only), over
    the bytes of the full draw of the same widget, for every lesson widget with a slider; the
    worst widget is the figure. The move: the widget's first slider, 10 steps from its default
    (or towards the other end)."""
    from app.lessons import all_lessons
    from app.scene_hub import SceneHub
    from app.widgets import get_widget

    hub = SceneHub()
    rows = []
    for lesson in all_lessons():
        for inst, use in lesson.widgets.items():
            w = get_widget(use.type)
            ctrls = w.controls(use.params)
            sl = next((c for c in ctrls if c.kind == "slider"), None)
            if sl is None:
                continue
            values = w.validate({}, use.params)
            moved = dict(values)
            v = values[sl.id] + 10 * sl.step
            moved[sl.id] = v if v <= sl.max else values[sl.id] - 10 * sl.step

            def scene(vals):
                try:
                    return w.update(vals, use.params).scene
                except Exception as exc:  # a refused state: its partial scene
                    return getattr(exc, "scene", None) or []

            pid = f"{lesson.slug[:2]}-{inst}"
            hub.render(pid, scene(values))
            full = hub.stats(pid)["sent_bytes"]
            hub.render(pid, scene(moved))
            move = hub.stats(pid)["sent_bytes"] - full
            rows.append((move / full if full else 0.0, f"{pid}:{sl.id}", move, full))
    worst = max(rows)
    note = "; ".join(f"{name} {m} B / {f} B" for r, name, m, f in sorted(rows, reverse=True)[:5])
    return [{"name": "scene bytes of a slider move / full draw (declarative diff), worst lesson widget",
             "ratio": round(worst[0], 3), "target": "<= 0.5", "ok": worst[0] <= 0.5,
             "note": f"{len(rows)} widgets; largest: {note}"}]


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


MOVE_JS = """
async ([inst, id, value]) => {
  const el = document.querySelector(`section.widget[data-instance="${inst}"]`);
  const view = el._view;
  const inp = el.querySelector(`[data-control="${id}"] input[type=range]`);
  await new Promise((r) => setTimeout(r, 30));
  const a0 = view.applied;
  const before = Number(el.dataset.updated || 0);
  const t0 = performance.now();
  const answered = new Promise((res) => el.addEventListener("widget-updated", (ev) => res(ev.detail), {once: true}));
  inp.value = value;
  inp.dispatchEvent(new Event("input", {bubbles: true}));
  const r = await answered;
  const t1 = performance.now();
  const drawn = r.scene_forwarded ? await view.whenApplied(a0 + r.scene_forwarded) : t1;
  return {ms: drawn - t0, answer_ms: t1 - t0, server_ms: r.server_ms, forwarded: r.scene_forwarded};
}
"""


def _browser_moves(base: str, moves: int = 30) -> list[dict]:
    """Control move -> scene drawn in headless Chromium (software WebGL), per lesson: the first
    slider of the lesson's first widget with one is moved ``moves`` times (alternating by one
    step); the time from the input event to the render of the view that includes every scene
    message the move caused. Target: median <= 50 ms in every lesson."""
    from playwright.sync_api import sync_playwright

    from app.lessons import all_lessons
    from app.widgets import get_widget

    out = []
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path="/usr/bin/chromium", args=["--no-sandbox", "--disable-gpu"])
        try:
            for lesson in all_lessons():
                pick = None
                for inst, use in lesson.widgets.items():
                    sl = next((c for c in get_widget(use.type).controls(use.params) if c.kind == "slider"), None)
                    if sl is not None:
                        pick = (inst, sl)
                        break
                if pick is None:
                    continue
                inst, sl = pick
                pg = b.new_page(viewport={"width": 1280, "height": 900})
                pg.set_default_timeout(300000)
                pg.goto(f"{base}/lessons/{lesson.slug}")
                pg.wait_for_function(
                    f"() => Number(document.querySelector('section.widget[data-instance=\"{inst}\"]')"
                    f".dataset.updated || 0) >= 1")
                v0 = sl.value
                v1 = v0 + sl.step if v0 + sl.step <= sl.max else v0 - sl.step
                times, answers = [], []
                for k in range(moves + 1):
                    r = pg.evaluate(MOVE_JS, [inst, sl.id, v1 if k % 2 == 0 else v0])
                    if k:  # the first move warms the server's caches for both values
                        times.append(r["ms"])
                        answers.append(r["answer_ms"])
                pg.close()
                med = float(np.median(times))
                out.append({"name": f"control move -> scene drawn, {lesson.slug[:2]} ({inst}:{sl.id}), median (ms)",
                            "value": round(med, 1), "target": "<= 50 ms", "ok": med <= 50,
                            "note": f"{moves} moves; answer alone median {np.median(answers):.1f} ms; "
                                    f"p90 {np.percentile(times, 90):.1f} ms; load average {os.getloadavg()[0]:.1f}"})
        finally:
            b.close()
    return out


def main() -> list[dict]:
    """Measure the scene redraw ratio and the scene hub under paced clients; returns the rows."""
    out = _redraw_ratio()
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
        if os.environ.get("SCREWZMP_BENCH_BROWSER", "1") == "1" and os.path.exists("/usr/bin/chromium"):
            out += _browser_moves(f"http://127.0.0.1:{port}")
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
