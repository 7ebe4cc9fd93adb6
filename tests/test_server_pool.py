"""The heavy-work pool (app.workers): results from other processes, progress across the process
boundary, cancellation that always takes (cooperative, else a kill), CPU-time limits (soft by
SIGPROF, hard by the watchdog), and admission control."""

from __future__ import annotations

import asyncio
import os
import time

import pytest

from app.workers import Pool, ServerBusy, TaskError, TaskTimeLimit
from screwzmp.errors import Cancelled
from tests.helpers.asyncio_run import run as run_in_thread

T = "tests.pool_tasks:"


@pytest.fixture(scope="module")
def pool():
    p = Pool(2, cpu_limit=5.0, queue_limit=2, per_owner=3, kill_after=0.5, preload=("tests.pool_tasks",))
    p.start()
    assert p.wait_ready(60)
    yield p
    p.close()


def run(coro):
    return run_in_thread(coro)


def test_workers_run_at_a_lower_priority_than_the_server(pool):
    """Heavy work yields the cores to the event loop (settings.worker_nice, default 10)."""
    from app.settings import settings

    mine = os.nice(0)

    async def main():
        return await (await pool.run(T + "niceness", None, owner="nice")).result()

    theirs = run(main())
    assert theirs == min(19, mine + settings.worker_nice) and theirs > mine


def test_result_progress_and_errors_cross_the_process_boundary(pool):
    async def main():
        seen = []
        h = await pool.run(T + "steps", 5, owner="a", on_progress=lambda f, m: seen.append((f, m)))
        pid = await h.result()
        await asyncio.sleep(0.05)
        return pid, seen

    pid, seen = run(main())
    assert pid != os.getpid()
    assert seen and seen[-1] == (1.0, "step 5")
    assert [f for f, _ in seen] == sorted(f for f, _ in seen)

    async def bad():
        return await (await pool.run(T + "refuse", [1, 2], owner="a")).result()

    with pytest.raises(TaskError) as ei:
        run(bad())
    assert ei.value.status == 422 and b"the payload is wrong" in ei.value.body


def test_cancel_stops_a_running_task_at_its_next_report(pool):
    async def main():
        seen = []
        h = await pool.run(T + "steps", 10_000, owner="b", on_progress=lambda f, m: seen.append(f))
        while not seen:
            await asyncio.sleep(0.01)
        t0 = time.monotonic()
        h.cancel("cancelled")
        with pytest.raises(Cancelled):
            await h.result()
        return time.monotonic() - t0, pool.stats["killed"]

    dt, killed_before = run(main())
    assert dt < 0.5  # the next progress call raised: no kill needed
    assert pool.stats["killed"] == killed_before


def test_cancel_of_a_task_stuck_in_c_kills_its_worker_and_a_new_one_takes_over(pool):
    async def main():
        h = await pool.run(T + "spin_in_c", None, owner="c")
        await asyncio.sleep(0.3)
        t0 = time.monotonic()
        h.cancel("cancelled")
        with pytest.raises(Cancelled):
            await h.result()
        dt = time.monotonic() - t0
        pid = await (await pool.run(T + "echo", 1, owner="c")).result()
        return dt, pid

    killed = pool.stats["killed"]
    dt, res = run(main())
    assert dt < pool.kill_after + 1.0 and pool.stats["killed"] == killed + 1
    assert res["payload"] == 1
    assert pool.wait_ready(60) and pool.load()["workers"] == pool.size + pool.quick == 3


def test_cpu_limit_soft_and_hard(pool):
    async def main(fn, limit):
        t0 = time.monotonic()
        with pytest.raises(TaskTimeLimit) as ei:
            await (await pool.run(T + fn, None, owner="d", cpu_limit=limit)).result()
        return time.monotonic() - t0, ei.value.seconds

    killed = pool.stats["killed"]
    dt, secs = run(main("spin_python", 0.3))  # interrupted by SIGPROF: the worker lives on
    assert secs == 0.3 and pool.stats["killed"] == killed
    dt, secs = run(main("swallow_time_limit", 0.3))  # 'except Exception' does not swallow it
    assert pool.stats["killed"] == killed
    dt, secs = run(main("spin_in_c", 0.3))  # one C call: the watchdog kills it past limit + 2 s
    assert pool.stats["killed"] == killed + 1
    assert pool.wait_ready(60)


def test_admission_per_owner_and_per_server(pool):
    async def main():
        handles = [await pool.run(T + "steps", 10_000, owner="e") for _ in range(3)]
        with pytest.raises(ServerBusy):  # this page already has 3
            await pool.run(T + "steps", 1, owner="e")
        # 2 running + 1 queued of e; one more queued (limit 2) from f, then the queue is full
        handles.append(await pool.run(T + "steps", 1, owner="f"))
        with pytest.raises(ServerBusy) as ei:
            await pool.run(T + "steps", 1, owner="g")
        assert ei.value.retry_after >= 1
        for h in reversed(handles):  # the queued ones first: none of them may start
            h.cancel()
        for h in handles:
            with pytest.raises(Cancelled):
                await h.result()
        return await (await pool.run(T + "echo", 2, owner="g")).result()

    assert run(main())["payload"] == 2


def test_the_fast_lane_answers_a_quick_task_while_long_ones_fill_the_pool(pool):
    """A task with a CPU limit of at most ``quick_limit`` s (the formula check's 1 s) goes to the
    fast lane's own worker when every general worker is busy and long tasks wait: it does not
    wait for them; long tasks never run on the fast lane."""
    assert pool.quick == 1 and pool.load()["quick_workers"] == 1

    async def main():
        long_ = [await pool.run(T + "steps", 10_000, owner=f"long{i}") for i in range(3)]  # 2 run, 1 waits
        await asyncio.sleep(0.3)
        load = pool.load()
        t0 = time.monotonic()
        quick = await (await pool.run(T + "echo", "now", owner="learner", cpu_limit=1.0)).result()
        waited = time.monotonic() - t0
        quick_pids = {w.pid for w in pool._workers if w.quick}
        long_pids = {h._task.worker.pid for h in long_ if h._task.worker is not None}
        for h in long_:
            h.cancel()
        for h in long_:
            with pytest.raises(Cancelled):
                await h.result()
        return load, quick, waited, quick_pids, long_pids

    load, quick, waited, quick_pids, long_pids = run(main())
    assert load["running"] == 2 and load["queued"] == 1  # the fast lane took no long task
    assert quick["pid"] in quick_pids and not (long_pids & quick_pids)
    assert waited < 2.0  # the long tasks run for minutes
    assert pool.wait_ready(60)


def test_an_idle_worker_that_ran_tasks_is_replaced_by_a_fresh_process():
    """What a task leaves in a worker (caches, heap) goes with the process: after
    ``recycle_idle`` seconds without work a worker that ran tasks is replaced; one that never
    ran a task is kept."""
    p = Pool(1, quick=1, recycle_idle=0.5, preload=("tests.pool_tasks",)).start()
    try:
        assert p.wait_ready(60)
        quick_pid = next(w.pid for w in p._workers if w.quick)

        async def pid():
            return (await (await p.run(T + "echo", 0, owner="r")).result())["pid"]

        first = run(pid())
        time.sleep(1.5)
        assert p.wait_ready(60) and p.stats["recycled"] >= 1
        second = run(pid())
        assert second != first
        assert quick_pid in {w.pid for w in p._workers}  # never used: not replaced
        assert p.load()["workers"] == 2
    finally:
        p.close()
