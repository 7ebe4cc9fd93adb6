"""Heavy work through a real Redis and two RQ worker processes (SCREWZMP_QUEUE=rq): a synthesis
with progress over the HTTP API, a DELETE that cancels one while it runs, and a task stuck in one
C call stopped by RQ's stop-job command.

The fixture starts Debian's ``redis-server`` on a free loopback port (no persistence) and stops
it afterwards; the test is skipped when the binary is missing, unless SCREWZMP_REQUIRE_REDIS=1
(set by ``.ci/run``).
"""

from __future__ import annotations

import asyncio
import os
import shutil
import socket
import subprocess
import sys
import time

import pytest

from tests.helpers.asyncio_run import run as run_in_thread

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def redis_url():
    exe = shutil.which("redis-server")
    if exe is None:
        if os.environ.get("SCREWZMP_REQUIRE_REDIS") == "1":
            pytest.fail("redis-server is missing but SCREWZMP_REQUIRE_REDIS=1")
        pytest.skip("redis-server is not installed (apt-get install redis-server)")
    port = _free_port()
    proc = subprocess.Popen([exe, "--port", str(port), "--bind", "127.0.0.1", "--save", "",
                             "--appendonly", "no"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"redis://127.0.0.1:{port}/0"
    from redis import Redis

    r = Redis.from_url(url)
    deadline = time.time() + 20
    while True:
        try:
            r.ping()
            break
        except Exception:
            if time.time() > deadline:
                proc.kill()
                raise
            time.sleep(0.05)
    yield url
    proc.terminate()
    proc.wait(10)


@pytest.fixture(scope="module")
def rq_workers(redis_url):
    """Two RQ worker processes (``python -m app.rqueue worker``)."""
    env = dict(os.environ, PYTHONPATH=ROOT)
    procs = [subprocess.Popen([sys.executable, "-m", "app.rqueue", "worker", "--url", redis_url,
                               "--name", f"test-worker-{i}-{os.getpid()}"], cwd=ROOT, env=env)
             for i in range(2)]
    from redis import Redis
    from rq import Worker

    r = Redis.from_url(redis_url)
    deadline = time.time() + 120
    while len(Worker.all(connection=r)) < 2:
        assert time.time() < deadline, "the RQ workers did not start"
        assert all(p.poll() is None for p in procs), "an RQ worker died"
        time.sleep(0.2)
    yield procs
    for p in procs:
        p.terminate()
    for p in procs:
        try:
            p.wait(10)
        except subprocess.TimeoutExpired:
            p.kill()


@pytest.fixture
def rq_client(client, redis_url, rq_workers):
    from app.rqueue import RedisQueue
    from app.workers import set_pool

    old = set_pool(RedisQueue(redis_url, cpu_limit=30.0, queue_limit=8, per_owner=4, kill_after=0.5))
    try:
        yield client
    finally:
        set_pool(old)


def test_synthesis_with_progress_and_cancel_through_redis(rq_client, monkeypatch):
    import json
    import threading

    from app.workers import get_pool

    client = rq_client
    assert type(get_pool()).__name__ == "RedisQueue"
    out = {}
    t = threading.Thread(target=lambda: out.setdefault("ev", client.get("/api/jobs/rq-1/events").text))
    t.start()
    time.sleep(0.2)
    r = client.post("/api/synthesis?job=rq-1", json={"model": "vukobratovic14", "zmp_law": "I", "rate": 50})
    assert r.status_code == 200, r.text
    assert len(r.json()["t"]) == 39
    t.join(30)
    events = [json.loads(line[6:]) for line in out["ev"].splitlines() if line.startswith("data: ")]
    assert events[-1]["state"] == "done" and any(0 < e["fraction"] < 1 for e in events)

    from tests.job_helpers import cancel_while_running

    r, after, first = cancel_while_running(client, monkeypatch, "/api/synthesis",
                                           {"model": "vukobratovic14", "zmp_law": "II"}, "rq-del-1")
    assert r.status_code == 422 and r.json()["error"] == "cancelled", r.text
    assert after == [] and first < 1.0


def test_two_workers_share_the_work_and_a_stuck_task_is_stopped(redis_url, rq_workers):
    from app.rqueue import RedisQueue
    from screwzmp.errors import Cancelled

    q = RedisQueue(redis_url, cpu_limit=30.0, queue_limit=8, per_owner=4, kill_after=0.5)

    async def main():
        hs = [await q.run("tests.pool_tasks:steps", 25, owner="x") for _ in range(2)]
        pids = [await h.result() for h in hs]
        stuck = await q.run("tests.pool_tasks:spin_in_c", None, owner="x")
        await asyncio.sleep(1.0)
        t0 = time.monotonic()
        stuck.cancel()
        with pytest.raises(Cancelled):
            await stuck.result()
        dt = time.monotonic() - t0
        again = await (await q.run("tests.pool_tasks:echo", 3, owner="x")).result()
        return pids, dt, again

    pids, dt, again = run_in_thread(main())
    assert len(set(pids)) == 2 and os.getpid() not in pids
    assert dt < 5 and q.stats["killed"] == 1
    assert again["payload"] == 3


def test_a_quick_task_goes_ahead_of_waiting_long_ones(redis_url, rq_workers):
    """The fast lane through Redis: with both workers busy and long tasks waiting, a task with a
    1-s CPU limit (a formula check) is on the quick queue, which every worker empties first."""
    from rq import Queue

    from app.rqueue import QUEUE_NAME, QUICK_QUEUE_NAME, RedisQueue
    from screwzmp.errors import Cancelled

    q = RedisQueue(redis_url, cpu_limit=30.0, queue_limit=8, per_owner=8, kill_after=0.5)
    from redis import Redis

    r = Redis.from_url(redis_url)

    async def main():
        busy = [await q.run("tests.pool_tasks:steps", 60, owner="x") for _ in range(2)]  # ~1.2 s each
        waiting = [await q.run("tests.pool_tasks:steps", 60, owner="x") for _ in range(2)]
        quick = await q.run("tests.pool_tasks:echo", "now", owner="y", cpu_limit=1.0)
        on_quick = Queue(QUICK_QUEUE_NAME, connection=r).count
        t0 = time.monotonic()
        await quick.result()
        quick_done = time.monotonic() - t0
        t1 = time.monotonic()
        for h in busy + waiting:
            try:
                await h.result()
            except Cancelled:
                pass
        return on_quick, quick_done, time.monotonic() - t1 + quick_done

    on_quick, quick_done, all_done = run_in_thread(main())
    assert Queue(QUEUE_NAME, connection=r).count == 0
    assert on_quick == 1
    # the quick task ran when the first worker was free, before the two waiting long tasks
    assert quick_done < all_done - 1.0
