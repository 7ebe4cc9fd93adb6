"""Load benchmark of the app: ``POST /api/zmp`` on a real uvicorn on loopback.

Setup (honest on a 2-core machine): the server is ``uvicorn app.main:app`` in its own process
(as ``make serve`` runs it: one worker); the load comes from a *separate* client process with 50
concurrent keep-alive HTTP/1.1 connections (raw asyncio sockets, so the client costs little CPU).

Two phases, both reported:

1. **Paced load** (the target): 50 clients, each sending one request every ``1/rate`` seconds
   (default 5 req/s per client — a learner dragging a slider sends about that — so 250 req/s
   offered) for 30 s. Latency is measured from the
   *scheduled* send time, so a stalled server cannot hide its backlog (no coordinated
   omission). Target: p95 < 20 ms and zero errors (non-200 answers or failed connections).
2. **Saturation** (for information): the same 50 clients closed-loop (next request as soon as
   the answer arrives) for 5 s: the maximum requests/s; its latency is ~ 50 / throughput by
   Little's law, so it is not compared with the target.

Baseline in the same run: ``GET /api/health`` under the same paced load; the ratio
p95(zmp)/p95(health) says what the ZMP route costs beyond the framework.

Environment: ``SCREWZMP_BENCH_SECONDS`` (30), ``SCREWZMP_BENCH_RATE`` (10 per client),
``SCREWZMP_BENCH_CLIENTS`` (50), ``SCREWZMP_BENCH_HTTP=h11`` (force uvicorn's pure-Python
HTTP parser and asyncio loop, for comparison). The notes record the machine's load average before and after,
and which HTTP parser / event loop uvicorn used (httptools and uvloop when installed).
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

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ZMP_BODY = json.dumps(
    {"force": [150.0, 80.0, 500.0], "moment": [30.0, -40.0, 80.0],
     "ground": {"point": [0.0, 0.0, 0.0], "normal": [0.0, -0.29552, 0.95534]}}
).encode()


def _request(method: str, path: str, body: bytes | None, port: int) -> bytes:
    head = f"{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: keep-alive\r\n"
    if body is not None:
        head += f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n"
    return head.encode() + b"\r\n" + (body or b"")


async def _read_response(reader: asyncio.StreamReader) -> int:
    head = await reader.readuntil(b"\r\n\r\n")
    status = int(head[9:12])
    length = 0
    for line in head.split(b"\r\n"):
        if line[:15].lower() == b"content-length:":
            length = int(line[15:])
    if length:
        await reader.readexactly(length)
    return status


async def _client(port, req, t_end, period, lat, errors, start_offset):
    try:
        reader, writer = await asyncio.open_connection("127.0.0.1", port)
    except OSError:
        errors.append("connect")
        return
    loop = asyncio.get_running_loop()
    next_t = loop.time() + start_offset
    try:
        while True:
            if period > 0:
                now = loop.time()
                if next_t > now:
                    await asyncio.sleep(next_t - now)
                scheduled = next_t
                next_t += period
            else:
                scheduled = loop.time()
            if scheduled >= t_end:
                break
            writer.write(req)
            try:
                status = await _read_response(reader)
            except (asyncio.IncompleteReadError, ConnectionError, ValueError) as exc:
                errors.append(type(exc).__name__)
                writer.close()
                reader, writer = await asyncio.open_connection("127.0.0.1", port)
                continue
            lat.append(loop.time() - scheduled)
            if status != 200:
                errors.append(status)
    finally:
        writer.close()


async def _load(port, method, path, body, clients, seconds, rate):
    req = _request(method, path, body, port)
    loop = asyncio.get_running_loop()
    lat: list[float] = []
    errors: list = []
    period = 1.0 / rate if rate > 0 else 0.0
    t0 = loop.time()
    t_end = t0 + 0.2 + seconds
    tasks = [
        _client(port, req, t_end, period, lat, errors, 0.2 + (i / clients) * period)
        for i in range(clients)
    ]
    await asyncio.gather(*tasks)
    elapsed = loop.time() - t0 - 0.2
    return {"latencies": lat, "errors": [str(e) for e in errors[:20]], "n_errors": len(errors),
            "elapsed": elapsed}


def client_main(argv: list[str]) -> None:
    """The client process: ``python bench/bench_app.py --client PORT METHOD PATH CLIENTS SECONDS RATE``."""
    port, method, path, clients, seconds, rate = argv
    body = ZMP_BODY if method == "POST" else None
    res = asyncio.run(_load(int(port), method, path, body, int(clients), float(seconds), float(rate)))
    lat = sorted(res.pop("latencies"))
    n = len(lat)

    def q(p):
        return lat[min(n - 1, int(p * n))] * 1e3 if n else float("nan")

    res.update(n=n, p50_ms=q(0.50), p95_ms=q(0.95), p99_ms=q(0.99), max_ms=lat[-1] * 1e3 if n else None,
               rps=n / res["elapsed"] if res["elapsed"] > 0 else 0.0)
    print(json.dumps(res))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _run_client(port, method, path, clients, seconds, rate) -> dict:
    out = subprocess.run(
        [sys.executable, os.path.abspath(__file__), "--client", str(port), method, path,
         str(clients), str(seconds), str(rate)],
        capture_output=True, text=True, timeout=seconds + 120, cwd=ROOT,
    )
    if out.returncode != 0:
        raise RuntimeError(f"the load client failed: {out.stderr[-2000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> list[dict]:
    """Measure the REST app under ``SCREWZMP_BENCH_CLIENTS`` paced clients; returns the rows."""
    seconds = float(os.environ.get("SCREWZMP_BENCH_SECONDS", "30"))
    rate = float(os.environ.get("SCREWZMP_BENCH_RATE", "5"))
    clients = int(os.environ.get("SCREWZMP_BENCH_CLIENTS", "50"))
    port = _free_port()
    load_before = os.getloadavg()[0]
    extra = []
    if os.environ.get("SCREWZMP_BENCH_HTTP") == "h11":  # compare with the pure-Python stack
        extra = ["--http", "h11", "--loop", "asyncio"]
        stack = "uvicorn with h11 + asyncio (forced)"
    else:
        try:
            import httptools  # noqa: F401
            import uvloop  # noqa: F401
            stack = "uvicorn with httptools + uvloop"
        except ImportError:
            stack = "uvicorn with h11 + asyncio"
    server = subprocess.Popen(
        [sys.executable, "-m", "uvicorn", "app.main:app", "--host", "127.0.0.1", "--port", str(port),
         "--log-level", "warning", "--no-access-log", *extra],
        cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
    )
    try:
        deadline = time.time() + 60
        while True:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/api/health", timeout=1).read()
                break
            except OSError:
                if time.time() > deadline or server.poll() is not None:
                    raise RuntimeError("the app server did not start")
                time.sleep(0.2)
        # the route must answer right before we load it
        req = urllib.request.Request(f"http://127.0.0.1:{port}/api/zmp", data=ZMP_BODY,
                                     headers={"content-type": "application/json"})
        check = json.loads(urllib.request.urlopen(req, timeout=5).read())
        assert "zmp" in check, check
        _run_client(port, "POST", "/api/zmp", 10, 2.0, 0)  # warm-up

        paced = _run_client(port, "POST", "/api/zmp", clients, seconds, rate)
        base = _run_client(port, "GET", "/api/health", clients, min(seconds, 10.0), rate)
        sat = _run_client(port, "POST", "/api/zmp", clients, 5.0, 0)
    finally:
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()

    offered = clients * rate
    env = (f"{stack}, one worker; load average {load_before:.1f} before, "
           f"{os.getloadavg()[0]:.1f} after, on {os.cpu_count()} cores shared with other jobs")
    ok_p95 = paced["p95_ms"] < 20.0
    return [
        {"name": "POST /api/zmp p95 latency, paced load", "value": round(paced["p95_ms"], 2),
         "target": "< 20 ms", "ok": ok_p95 and paced["n_errors"] == 0,
         "note": (f"{clients} concurrent keep-alive clients x {rate:g} req/s each ({offered:g} req/s "
                  f"offered) for {seconds:g} s from a separate process; p50 {paced['p50_ms']:.2f} ms, "
                  f"p99 {paced['p99_ms']:.2f} ms, max {paced['max_ms']:.1f} ms; {paced['n']} requests, "
                  f"{paced['rps']:.0f} req/s served, {paced['n_errors']} errors {paced['errors'][:3]}; {env}")},
        {"name": "POST /api/zmp errors under load", "value": paced["n_errors"], "target": "0",
         "ok": paced["n_errors"] == 0, "note": "non-200 answers or broken connections"},
        {"name": "POST /api/zmp p95 / GET /api/health p95 (same paced load)",
         "ratio": round(paced["p95_ms"] / base["p95_ms"], 2) if base["p95_ms"] else None,
         "target": "informational", "ok": True,
         "note": f"health p95 {base['p95_ms']:.2f} ms, p50 {base['p50_ms']:.2f} ms: the framework's own cost"},
        {"name": "POST /api/zmp saturation throughput", "value": round(sat["rps"], 1),
         "target": "informational (req/s)", "ok": sat["n_errors"] == 0,
         "note": (f"{clients} closed-loop clients for 5 s: p50 {sat['p50_ms']:.1f} ms, p95 "
                  f"{sat['p95_ms']:.1f} ms (≈ clients / throughput), {sat['n_errors']} errors; {env}")},
    ]


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--client":
        client_main(sys.argv[2:])
    else:
        for r in main():
            print(json.dumps(r))
