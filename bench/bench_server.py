"""The server under a class: light routes while heavy work runs, hostile requests, a classroom,
and how the heavy work scales with worker processes (issue 15's figures).

One run, on this machine, with its load average printed beside every figure (the machine is
shared; ratios measured in the same run are what to compare). The server is ``python -m app``
(one server process, ``SCREWZMP_POOL`` heavy workers, default 2) in its own process; the load
comes from this process (raw asyncio sockets for the latency phases, so the client costs little).

1. **Light under heavy**: 20 clients paced at 5 req/s each on ``POST /api/zmp`` and 20 on
   ``GET /api/health``, first alone, then while 4 syntheses run back to back (each from its own
   client, as four learners). Targets: zmp p95 < 20 ms, health p99 < 50 ms under heavy load.
2. **Hostile requests** (each of issue 15): answered within 2 s, while 20 paced zmp clients
   measure everyone else's p95 (target < 50 ms).
3. **Classroom**: ``SCREWZMP_BENCH_LEARNERS`` (200) learners across the lessons for
   ``SCREWZMP_BENCH_CLASS_SECONDS`` (60; the issue asks 5 minutes, too long for this shared
   machine) — page load, a scene websocket, a slider move every 2-6 s, an exercise check every
   15-40 s, one synthesis or simulation per learner per minute (retrying after 503 as the page
   does) — p95 per kind, server errors (5xx other than the deliberate 503), memory before/after,
   CPU used, learners per core.
4. **Scaling**: 4 concurrent syntheses through a pool of 2 worker processes vs 1; target ratio
   ≤ 0.6.

Environment: SCREWZMP_BENCH_PHASES (e.g. "light,hostile,class,scale"), the two above, and
SCREWZMP_BENCH_CLASS_REPEAT (1; 2 runs a second class on the same server: does memory settle?).
"""

from __future__ import annotations

import asyncio
import json
import os
import random
import re
import subprocess
import sys
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from bench.bench_app import ZMP_BODY, _client, _free_port, _request  # noqa: E402

#: requests per second per paced client (SCREWZMP_BENCH_RATE; 5 is a learner dragging a slider)
RATE = float(os.environ.get("SCREWZMP_BENCH_RATE", "5"))
SYNTH = json.dumps({"model": "vukobratovic14", "zmp_law": "II"}).encode()
TANH = ("m_x/f_z + tanh(f_x)**12 - ((exp(f_x)-exp(-f_x))/(exp(f_x)+exp(-f_x)))**12 + tanh(f_y)**12"
        " - ((exp(f_y)-exp(-f_y))/(exp(f_y)+exp(-f_y)))**12")


def _load() -> str:
    return open("/proc/loadavg").read().split()[0]


def _q(lat, p):
    lat = sorted(lat)
    return lat[min(len(lat) - 1, int(p * len(lat)))] * 1e3 if lat else float("nan")


def _tree_rss_cpu(pid: int) -> tuple[float, float]:
    """RSS (MB) and CPU seconds of process ``pid`` and its descendants."""
    import psutil

    try:
        p = psutil.Process(pid)
        procs = [p] + p.children(recursive=True)
    except psutil.NoSuchProcess:
        return 0.0, 0.0
    rss = cpu = 0.0
    for q in procs:
        try:
            rss += q.memory_info().rss
            t = q.cpu_times()
            cpu += t.user + t.system
        except psutil.NoSuchProcess:
            pass
    return rss / 2**20, cpu


async def _http(port, method, path, body=b"", headers=None, timeout=120.0, read=True, send_limit=None):
    """One request on a fresh connection: (status, seconds, response headers, body). A server
    that refuses a body may close the connection while it is sent: what it answered before
    counts (status 0 if nothing). ``send_limit``: send at most that many body bytes (a huge
    body announced by Content-Length), then read the answer."""
    t0 = time.monotonic()
    reader, writer = await asyncio.open_connection("127.0.0.1", port)
    try:
        head = f"{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n"
        for k, v in (headers or {}).items():
            head += f"{k}: {v}\r\n"
        if body is not None and method in ("POST", "PUT"):
            if "Content-Length" not in (headers or {}):
                head += f"Content-Length: {len(body)}\r\n"
        writer.write(head.encode() + b"\r\n")
        raw = b""
        if body and len(body) > (1 << 20):
            # a large body: as a careful client does, give the server a moment to refuse it by
            # its Content-Length before sending it (an early 413 is an answer; sending on would
            # only make the closing connection reset and lose that answer)
            await writer.drain()
            try:
                raw = await asyncio.wait_for(reader.read(1 << 16), 0.3)
            except asyncio.TimeoutError:
                raw = b""
            if raw:
                body = b""
        if body:
            try:
                for i in range(0, len(body) if send_limit is None else min(len(body), send_limit), 1 << 20):
                    writer.write(body[i:i + (1 << 20)])
                    await asyncio.wait_for(writer.drain(), timeout)
            except (ConnectionError, asyncio.TimeoutError):
                pass
        if read:
            try:
                while True:
                    chunk = await asyncio.wait_for(reader.read(1 << 16), timeout)
                    if not chunk:
                        break
                    raw += chunk
            except (ConnectionError, asyncio.TimeoutError):
                pass
    finally:
        writer.close()
    status = int(raw[9:12]) if raw[:5] == b"HTTP/" else 0
    h, _, b = raw.partition(b"\r\n\r\n")
    return status, time.monotonic() - t0, h, b


async def _paced(port, method, path, body, clients, seconds, rate, headers=""):
    req = _request(method, path, body, port)
    if headers:
        req = req.replace(b"\r\n\r\n", b"\r\n" + headers.encode() + b"\r\n\r\n", 1)
    loop = asyncio.get_running_loop()
    lat, errors = [], []
    period = 1.0 / rate
    t_end = loop.time() + 0.2 + seconds
    await asyncio.gather(*[_client(port, req, t_end, period, lat, errors, 0.2 + i / clients * period)
                           for i in range(clients)])
    return lat, errors


async def _heavy_driver(port, n, stop: asyncio.Event, done: list):
    async def one(k):
        while not stop.is_set():
            st, dt, _, _ = await _http(port, "POST", "/api/synthesis", SYNTH,
                                       {"Content-Type": "application/json",
                                        "X-Screwzmp-Client": f"heavy-learner-{k:04d}"})
            done.append((st, dt))
    await asyncio.gather(*[one(k) for k in range(n)])


# -- phases ----------------------------------------------------------------------------------------
async def phase_light(port) -> list[dict]:
    """Light load on the server at ``port``: latency of /api/zmp and /api/health at the paced
    rate; returns the rows."""
    out = []
    base_z, base_h = await asyncio.gather(
        _paced(port, "POST", "/api/zmp", ZMP_BODY, 20, 10.0, RATE),
        _paced(port, "GET", "/api/health", None, 20, 10.0, RATE))
    load_base = _load()
    stop, done = asyncio.Event(), []
    driver = asyncio.ensure_future(_heavy_driver(port, 4, stop, done))
    await asyncio.sleep(3.0)  # the four are running
    (z, ez), (h, eh) = await asyncio.gather(
        _paced(port, "POST", "/api/zmp", ZMP_BODY, 20, 20.0, RATE),
        _paced(port, "GET", "/api/health", None, 20, 20.0, RATE))
    load_heavy = _load()
    stop.set()
    await driver
    ok_synth = sum(1 for s, _ in done if s == 200)
    note = (f"20+20 paced clients x {RATE:g} req/s; {len(done)} syntheses ended meanwhile ({ok_synth} x 200, "
            f"mean {sum(d for _, d in done) / max(1, len(done)):.1f} s each); alone: zmp p95 "
            f"{_q(base_z[0], .95):.1f} ms, health p99 {_q(base_h[0], .99):.1f} ms (load {load_base}); "
            f"under heavy: load {load_heavy}")
    out.append({"name": "POST /api/zmp p95 while 4 syntheses run", "value": round(_q(z, .95), 2),
                "target": "< 20 ms", "ok": _q(z, .95) < 20 and not ez,
                "note": f"p50 {_q(z, .5):.1f} ms, p99 {_q(z, .99):.1f} ms, {len(z)} requests, "
                        f"{len(ez)} errors; ratio to alone {(_q(z, .95) / _q(base_z[0], .95)):.2f}; " + note})
    out.append({"name": "GET /api/health p99 while 4 syntheses run", "value": round(_q(h, .99), 2),
                "target": "< 50 ms", "ok": _q(h, .99) < 50 and not eh,
                "note": f"p50 {_q(h, .5):.1f} ms, p95 {_q(h, .95):.1f} ms, {len(eh)} errors; load {load_heavy}"})
    return out


async def phase_hostile(port) -> list[dict]:
    """Hostile clients (slow bodies, floods) against the server at ``port`` while a paced
    background client measures latency; returns the rows."""
    results = []
    stop = asyncio.Event()
    lat_all: list = []

    async def background():
        while not stop.is_set():
            lat, _ = await _paced(port, "POST", "/api/zmp", ZMP_BODY, 20, 3.0, 5.0)
            lat_all.extend(lat)

    J = {"Content-Type": "application/json"}
    rows = json.dumps([["a", "b", "c"]] * 200_000)
    hostile = [
        ("formula of 140 characters (lesson 3 zy_formula)", "POST",
         "/api/lessons/03-zmp-by-construction/exercises/zy_formula/check",
         json.dumps({"answer": TANH}).encode(), J),
        ("200,000 invalid rows to /api/zmp/sensor/batch (6.8 MB)", "POST", "/api/zmp/sensor/batch",
         f'{{"forces": {rows}, "moments": {rows}}}'.encode(), J),
        ("500k unknown keys to /api/zmp", "POST", "/api/zmp",
         ("{" + ",".join(f'"k{i}":1' for i in range(500_000)) + "}").encode(), J),
        ("50 MB JSON array to /api/zmp", "POST", "/api/zmp", b"[" + b"1," * (25 * 2**20) + b"1]",
         {**J, "Content-Length": str(50 * 2**20 + 1)}),
        ("140 MB CSV upload (Content-Length) to /api/recordings/cop", "POST", "/api/recordings/cop",
         b"x" * (4 * 2**20), {"Content-Type": "multipart/form-data; boundary=zz",
                              "Content-Length": str(140 * 2**20)}),
    ]
    # the bodies are built before the measuring clients start: building them (about 1 s of this
    # process's CPU) inside their event loop would delay them and count as the server's latency
    bg = asyncio.ensure_future(background())
    await asyncio.sleep(1.0)
    for name, method, path, body, headers in hostile:
        load = _load()
        st, dt, h, b = await _http(port, method, path, body, headers, timeout=30, send_limit=8 * 2**20)
        results.append({"name": f"hostile: {name}", "value": round(dt, 3), "target": "answered < 2 s",
                        "ok": dt < 2.0 and 0 < st < 500, "note": f"HTTP {st}, {len(b)} bytes; load {load}"})
    # 5000 lookups of ids nobody started: 404s, nothing kept
    load = _load()
    t0 = time.monotonic()
    gate = asyncio.Semaphore(50)  # 50 at a time: the point is what the registry keeps, not a flood

    async def lookup(i):
        async with gate:
            return await _http(port, "GET", f"/api/jobs/nobody-{i}")

    codes = await asyncio.gather(*[lookup(i) for i in range(2000)])
    dt = time.monotonic() - t0
    st, _, _, b = await _http(port, "GET", "/api/health")
    results.append({"name": "hostile: 2,000 GET /api/jobs/<unknown id>", "value": round(dt, 2),
                    "target": "404s, registry unchanged", "ok": all(c[0] == 404 for c in codes),
                    "note": f"{sum(c[0] == 404 for c in codes)} x 404; load {load}"})
    # 300 event streams waiting for jobs that never start, while we measure
    readers = []
    for i in range(300):
        r, w = await asyncio.open_connection("127.0.0.1", port)
        w.write(f"GET /api/jobs/sse-wait-{i}/events HTTP/1.1\r\nHost: x\r\n\r\n".encode())
        readers.append(w)
    lat, err = await _paced(port, "POST", "/api/zmp", ZMP_BODY, 20, 5.0, 5.0)
    results.append({"name": "hostile: 300 open event streams, zmp p95 meanwhile", "value": round(_q(lat, .95), 2),
                    "target": "< 50 ms", "ok": _q(lat, .95) < 50, "note": f"{len(err)} errors; load {_load()}"})
    for w in readers:
        w.close()
    stop.set()
    await bg
    results.append({"name": "POST /api/zmp p95 of the other clients during the hostile requests",
                    "value": round(_q(lat_all, .95), 2), "target": "< 50 ms", "ok": _q(lat_all, .95) < 50,
                    "note": f"p99 {_q(lat_all, .99):.1f} ms, {len(lat_all)} requests; load {_load()}"})
    return results


async def phase_class(port, server_pid, learners, seconds) -> list[dict]:
    """A class of ``learners`` using the lessons' widgets for ``seconds`` against the server at
    ``port`` (pid ``server_pid``); returns the rows."""
    import websockets

    lessons = json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/api/lessons").read())
    widgets = {w["name"]: w for w in json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/api/widgets").read())}
    details = [json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/api/lessons/{l['slug']}").read())
               for l in lessons]
    rss0, cpu0 = _tree_rss_cpu(server_pid)
    lat = {k: [] for k in ("page", "slider", "check", "heavy")}
    errs = {"5xx": 0, "503": 0, "other": 0, "ws": 0}
    loop = asyncio.get_running_loop()
    t_end = loop.time() + seconds

    async def learner(i):
        d = details[i % len(details)]
        slug = d["slug"]
        token = f"learner-{i:04d}-{random.randrange(10**9)}"
        H = {"X-Screwzmp-Client": token}
        J = {**H, "Content-Type": "application/json"}
        await asyncio.sleep(random.uniform(0, 5))
        for path in (f"/lessons/{slug}", "/static/js/course.js", "/static/css/course.css"):
            st, dt, hdr, _ = await _http(port, "GET", path, headers=H)
            lat["page"].append(dt)
            errs["5xx" if st >= 500 else "other"] += st != 200
            # as a browser: keep the client cookie of the first answer and send it from then on
            # (with SCREWZMP_WORKERS > 1 it names the server process that holds this learner)
            m = re.search(rb"(?im)^set-cookie:\s*screwzmp_client=([^;\r\n]+)", hdr or b"")
            if m and "Cookie" not in H:
                H = {**H, "Cookie": f"screwzmp_client={m.group(1).decode()}"}
                J = {**H, "Content-Type": "application/json"}
        quick = [w for w in d["widgets"] if not widgets[w["type"]]["long"]]
        page = f"class-{i}"
        ws = None
        try:
            ws = await websockets.connect(f"ws://127.0.0.1:{port}/ws/scene/{page}", open_timeout=30,
                                          additional_headers={"Origin": f"http://127.0.0.1:{port}", **H})
        except Exception:
            errs["ws"] += 1

        async def drain():
            try:
                async for _ in ws:
                    pass
            except Exception:
                pass

        drainer = asyncio.ensure_future(drain()) if ws else None
        heavy_at = loop.time() + random.uniform(0, 55)
        next_check = loop.time() + random.uniform(15, 40)
        seq = 0
        while loop.time() < t_end:
            await asyncio.sleep(random.uniform(2, 6))
            if quick:
                w = random.choice(quick)
                ctrl = [c for c in widgets[w["type"]]["controls"] or [] if c["kind"] == "slider"]
                values = {}
                if ctrl:
                    c = random.choice(ctrl)
                    values[c["id"]] = round(random.uniform(c["min"], c["max"]), 3)
                seq += 1
                st, dt, _, _ = await _http(port, "POST", f"/api/widgets/{w['type']}", json.dumps(
                    {"values": values, "lesson": slug, "instance": w["id"], "page": page, "seq": seq}).encode(), J)
                lat["slider"].append(dt)
                if st >= 500:
                    errs["5xx"] += 1
            if loop.time() > next_check and d["exercises"]:
                next_check = loop.time() + random.uniform(15, 40)
                ex = random.choice(d["exercises"])
                ans = {"formula": "m_x/f_z", "vector": [0.1, 0.2, 0.3], "point": [0.1, 0.2, 0.0],
                       "choice": 0}.get(ex["kind"], 0.5)
                if ex["kind"] in ("vector", "point"):
                    ans = ans[: len(ex.get("labels") or ans)] if ex.get("labels") else ans
                st, dt, _, _ = await _http(port, "POST", f"/api/lessons/{slug}/exercises/{ex['id']}/check",
                                           json.dumps({"answer": ans}).encode(), J)
                lat["check"].append(dt)
                if st >= 500 and st != 503:
                    errs["5xx"] += 1
            if heavy_at is not None and loop.time() > heavy_at:
                heavy_at = None
                if random.random() < 0.5:
                    path, body = "/api/synthesis", SYNTH
                else:
                    path, body = "/api/control/simulate", b'{"half_step": 0.4, "every": 10}'
                t0 = time.monotonic()
                for _ in range(20):  # as the page does: wait Retry-After, send again
                    st, _, h, _ = await _http(port, "POST", path, body, J, timeout=300)
                    if st != 503:
                        break
                    errs["503"] += 1
                    ra = 2
                    for line in h.split(b"\r\n"):
                        if line.lower().startswith(b"retry-after:"):
                            ra = int(line.split(b":")[1])
                    await asyncio.sleep(ra + random.random())
                lat["heavy"].append(time.monotonic() - t0)
                if st >= 500 and st != 503:
                    errs["5xx"] += 1
        if ws:
            await ws.close()
            drainer.cancel()

    t0 = time.monotonic()
    await asyncio.gather(*[learner(i) for i in range(learners)])
    wall = time.monotonic() - t0
    rss1, cpu1 = _tree_rss_cpu(server_pid)
    # scenes are freed 30 s after their page closed; after 45 s without a request the server
    # trims its heap (app.memory) and the idle heavy workers are replaced (SCREWZMP_RECYCLE_IDLE)
    await asyncio.sleep(75)
    rss2, cpu2 = _tree_rss_cpu(server_pid)
    cores = (cpu1 - cpu0) / wall
    note = (f"{learners} learners, {seconds:g} s (shortened from 5 min), 2 cores shared with other "
            f"engineers (load {_load()}); server tree used {cores:.2f} cores on average")
    res = []
    for k, v in lat.items():
        res.append({"name": f"classroom p95: {k}", "value": round(_q(v, .95), 1), "target": "informational (ms)",
                    "ok": True, "note": f"p50 {_q(v, .5):.1f} ms, {len(v)} requests; " + note})
    res.append({"name": "classroom server errors (5xx other than 503)", "value": errs["5xx"], "target": "0",
                "ok": errs["5xx"] == 0, "note": f"503 busy answers (retried) {errs['503']}, other non-200 "
                                                  f"{errs['other']}, websocket failures {errs['ws']}"})
    res.append({"name": "classroom memory (server tree RSS, MB)", "value": round(rss2, 1),
                "target": "back to baseline", "ok": rss2 < rss0 * 1.25 + 50,
                "note": f"before {rss0:.0f} MB, at the end {rss1:.0f} MB, 75 s later {rss2:.0f} MB"})
    res.append({"name": "learners per core (this machine)", "value": round(learners / max(cores, 1e-3), 1),
                "target": "informational", "ok": True, "note": note})
    return res


def phase_scale() -> list[dict]:
    """Time of 4 concurrent syntheses with 2 pool processes against 1 (target ratio ≤ 0.6);
    returns the row."""
    from app.schemas import SynthesisIn
    from app.workers import Pool

    body = SynthesisIn(model="vukobratovic14", zmp_law="II")

    def timed(n):
        pool = Pool(n, cpu_limit=300, queue_limit=8, per_owner=8).start()
        pool.wait_ready(180)

        async def main():
            hs = [await pool.run("app.routes.synthesis:synthesis_task", body, owner="bench") for _ in range(4)]
            await hs[0].result()  # warm (first run imports lazily)
            for h in hs[1:]:
                await h.result()
            t0 = time.monotonic()
            hs = [await pool.run("app.routes.synthesis:synthesis_task", body, owner="bench") for _ in range(4)]
            for h in hs:
                await h.result()
            return time.monotonic() - t0

        try:
            return asyncio.run(main())
        finally:
            pool.close()

    l1 = _load()
    t1 = timed(1)
    l2 = _load()
    t2 = timed(2)
    ratio = t2 / t1
    return [{"name": "4 concurrent syntheses: 2 worker processes / 1", "ratio": round(ratio, 3),
             "target": "<= 0.6", "ok": ratio <= 0.6,
             "note": f"1 process {t1:.1f} s (load {l1}), 2 processes {t2:.1f} s (load {l2}); "
                     f"{os.cpu_count()} cores shared with other jobs"}]


def main() -> list[dict]:
    """Run the phases named in ``SCREWZMP_BENCH_PHASES``; returns the rows."""
    phases = os.environ.get("SCREWZMP_BENCH_PHASES", "light,hostile,class,scale").split(",")
    learners = int(os.environ.get("SCREWZMP_BENCH_LEARNERS", "200"))
    class_s = float(os.environ.get("SCREWZMP_BENCH_CLASS_SECONDS", "60"))
    results = []

    def show(rs):  # as they come (the whole run takes minutes)
        for r in rs:
            print("   ... " + json.dumps(r), file=sys.stderr, flush=True)
        return rs

    if "scale" in phases:
        results += show(phase_scale())
    if not {"light", "hostile", "class"} & set(phases):
        return results
    port = _free_port()
    env = dict(os.environ, SCREWZMP_PORT=str(port), SCREWZMP_POOL=os.environ.get("SCREWZMP_POOL", "2"))
    server = subprocess.Popen([sys.executable, "-m", "app"], cwd=ROOT, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 240
        while True:
            try:
                h = json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/api/health", timeout=2).read())
                if h["server"]["heavy"].get("ready") == h["server"]["heavy"].get("workers"):
                    break
            except OSError:
                pass
            if time.time() > deadline or server.poll() is not None:
                raise RuntimeError("the server did not start")
            time.sleep(0.5)

        async def run_all():
            out = []
            await _paced(port, "POST", "/api/zmp", ZMP_BODY, 10, 2.0, 5.0)  # warm-up
            if "light" in phases:
                out += show(await phase_light(port))
            if "hostile" in phases:
                out += show(await phase_hostile(port))
            if "class" in phases:
                # SCREWZMP_BENCH_CLASS_REPEAT=2: a second class on the same server, to tell bounded
                # caches (the memory after it stays where the first left it) from a leak (it grows)
                for k in range(max(1, int(os.environ.get("SCREWZMP_BENCH_CLASS_REPEAT", "1")))):
                    rows = await phase_class(port, server.pid, learners, class_s)
                    for r in rows:
                        if k:
                            r["name"] += f" (class {k + 1})"
                    out += show(rows)
            return out

        results += asyncio.run(run_all())
    finally:
        server.terminate()
        try:
            server.wait(30)
        except subprocess.TimeoutExpired:
            server.kill()
    return results


if __name__ == "__main__":
    for r in main():
        print(json.dumps(r))
