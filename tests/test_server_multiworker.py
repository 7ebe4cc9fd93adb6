"""Several server processes (``SCREWZMP_WORKERS=2 python -m app``): a browser is kept on the
process whose cookie it holds, so its scene websocket receives what its widget updates draw and
its jobs can be followed from a new connection; cookie-less connections are spread."""

from __future__ import annotations

import asyncio
import http.cookiejar
import json
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.request

import pytest

from app.multiworker import pick_worker
from tests.helpers.asyncio_run import run as run_in_thread

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_pick_worker_reads_the_cookie():
    head = b"GET / HTTP/1.1\r\nHost: x\r\nCookie: a=1; screwzmp_client=w3-abcdefgh\r\n\r\n"
    assert pick_worker(head, 4, 0) == 3 and pick_worker(head, 2, 0) == 1
    assert pick_worker(b"GET / HTTP/1.1\r\nHost: x\r\n\r\n", 4, 6) == 2
    # only the head counts, not a body that happens to contain the text
    body = b"POST / HTTP/1.1\r\nHost: x\r\n\r\nCookie: screwzmp_client=w1-abcdefgh"
    assert pick_worker(body, 4, 0) == 0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def two_workers():
    port = _free_port()
    env = dict(os.environ, SCREWZMP_WORKERS="2", SCREWZMP_POOL="1", SCREWZMP_PORT=str(port),
               SCREWZMP_PRELOAD="0", PYTHONPATH=ROOT)
    proc = subprocess.Popen([sys.executable, "-m", "app"], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    base = f"http://127.0.0.1:{port}"
    deadline = time.time() + 120
    seen = set()
    while len(seen) < 2:  # both server processes answer
        assert proc.poll() is None and time.time() < deadline, "the server did not start"
        try:
            seen.add(json.loads(urllib.request.urlopen(base + "/api/health", timeout=5).read())["server"]["process"])
        except OSError:
            time.sleep(0.3)
    yield base
    proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(30)
    except subprocess.TimeoutExpired:
        proc.kill()


def _browser(base):
    jar = http.cookiejar.CookieJar()
    opener = urllib.request.build_opener(urllib.request.HTTPCookieProcessor(jar))
    opener.open(base + "/lessons/01-wrenches-and-screws").read()
    token = next(c.value for c in jar if c.name == "screwzmp_client")
    return opener, token


def test_a_page_stays_on_its_process(two_workers):
    import websockets

    base = two_workers
    opener, token = _browser(base)
    k = int(token[1:token.index("-")])
    for _ in range(6):  # new connections every time (urllib does not keep them alive)
        assert json.loads(opener.open(base + "/api/health").read())["server"]["process"] == k
    other, token2 = _browser(base)
    assert {token[:3], token2[:3]} == {"w0-", "w1-"}  # cookie-less page loads take turns

    async def scene_and_widget():
        host = base[len("http://"):]
        async with websockets.connect(f"ws://{host}/ws/scene/mw-page-1", open_timeout=20,
                                      additional_headers={"Cookie": f"screwzmp_client={token}",
                                                          "Origin": base}) as ws:
            await asyncio.wait_for(ws.recv(), 20)  # the (empty) scene's reset
            body = json.dumps({"lesson": "01-wrenches-and-screws", "instance": "explorer",
                               "page": "mw-page-1", "seq": 1}).encode()
            req = urllib.request.Request(base + "/api/widgets/wrench", data=body,
                                         headers={"content-type": "application/json"})
            answer = json.loads(await asyncio.to_thread(lambda: opener.open(req, timeout=60).read()))
            got = 0
            try:
                while True:
                    await asyncio.wait_for(ws.recv(), 2)
                    got += 1
            except asyncio.TimeoutError:
                pass
            return answer, got

    answer, got = run_in_thread(scene_and_widget())
    assert answer["scene_forwarded"] > 0 and got == answer["scene_forwarded"]

    # a job started on one connection is followed from another (a short simulation)
    req = urllib.request.Request(base + "/api/control/simulate?job=mw-job-1",
                                 data=json.dumps({"half_step": 0.2, "every": 10}).encode(),
                                 headers={"content-type": "application/json"})
    assert opener.open(req, timeout=120).status == 200
    assert json.loads(opener.open(base + "/api/jobs/mw-job-1").read())["state"] == "done"
    assert other.open(base + "/api/health").status == 200
