"""Heavy work through Redis Queue (RQ), for more than one machine: ``SCREWZMP_QUEUE=rq``.

Why RQ
    The heavy work is plain, synchronous, CPU-bound Python (pinocchio, scipy, sympy), and what
    the app needs from a queue is: run a named function with a pickled argument somewhere, get
    its result, stream its progress, and cancel it for sure. RQ runs plain functions in
    synchronous workers (arq's asyncio workers would gain nothing on CPU-bound code and can only
    cancel at an ``await``), forks a fresh *work horse* per job from a worker that has already
    imported the library (cheap, isolated, and killable: ``send_stop_job_command`` ends a job
    stuck in one C call, where Dramatiq can only raise into Python code), has job timeouts built
    in, and needs nothing but Redis (Celery brings a broker/result-backend stack and its own
    process model; Ray is a cluster runtime). Workers run anywhere that reaches the Redis server:
    ``python -m app.rqueue worker --url redis://host:6379/0`` (one per core).
    Fast lane: quick tasks (CPU limit ≤ 2 s, the formula check) go to the queue
    ``screwzmp-quick``, which every worker empties before ``screwzmp``; a worker started with
    ``--quick-only`` takes nothing else (start one so that a check never waits for a synthesis).

Protocol (same task functions as :mod:`app.workers`: ``fn(payload, progress) -> result``)
    * the server enqueues :func:`run_task` ``(fn, payload, cpu_limit, key)`` on queue
      ``screwzmp`` with RQ job id ``key``;
    * the work horse pushes pickled messages to the Redis list ``screwzmp:ev:<key>`` —
      ``("progress", fraction, message)`` at most every 50 ms, then one of ``("ok", result)``,
      ``("error", status, body, kind, message)``, ``("cancelled",)``, ``("timelimit", s)``,
      ``("bug", text)`` — and the server reads them with ``BLPOP`` (redis.asyncio, no thread);
    * cancel: the server sets ``screwzmp:cancel:<key>``, which the task's progress callback
      reads (at most every 50 ms) and raises :class:`screwzmp.errors.Cancelled`; a queued job is
      cancelled in RQ; a running one that has not stopped within ``kill_after`` seconds gets
      RQ's stop-job command (its horse is killed).

Admission control is the same as the local pool's: per owner (counted in this server process)
and a bound on the queue's length (read from Redis).
"""

from __future__ import annotations

import asyncio
import pickle
import secrets
import time
from typing import Any, Callable, Optional

from screwzmp.errors import Cancelled, ScrewZmpError

__all__ = ["QUEUE_NAME", "RedisQueue", "run_task"]

QUEUE_NAME = "screwzmp"
#: the fast lane: tasks whose CPU limit is at most QUICK_LIMIT seconds
QUICK_QUEUE_NAME = "screwzmp-quick"
QUICK_LIMIT = 2.0
_EV = "screwzmp:ev:"
_CANCEL = "screwzmp:cancel:"
_TTL = 300  # s the event list and the cancel flag live


# -- the worker side (runs in an RQ work horse) ---------------------------------------------------
def run_task(fn_name: str, payload: Any, cpu_limit: Optional[float], key: str) -> None:
    """RQ job body: run ``fn_name(payload, progress)`` and push its messages to Redis."""
    from rq import get_current_job

    from .limits import TimeLimitExceeded, cpu_time_limit
    from .workers import TaskError, _import, error_body

    conn = get_current_job().connection
    ev = _EV + key
    last = [0.0, 0.0, 0.0]  # last progress sent, last cancel check, last fraction sent

    def push(msg) -> None:
        pipe = conn.pipeline()
        pipe.rpush(ev, pickle.dumps(msg, protocol=pickle.HIGHEST_PROTOCOL))
        pipe.expire(ev, _TTL)
        pipe.execute()

    def progress(fraction: float, message: str = "") -> None:
        now = time.monotonic()
        if now - last[1] >= 0.05:
            last[1] = now
            if conn.exists(_CANCEL + key):
                raise Cancelled("the computation was cancelled")
        if now - last[0] >= 0.05 or fraction >= 1.0 or (last[2] == 0 and fraction > 0):
            last[0], last[2] = now, float(fraction)
            push(("progress", float(fraction), str(message)[:200]))

    try:
        if conn.exists(_CANCEL + key):
            raise Cancelled("the computation was cancelled")
        with cpu_time_limit(cpu_limit):
            result = _import(fn_name)(payload, progress)
        msg = ("ok", result)
    except Cancelled:
        msg = ("cancelled",)
    except ScrewZmpError as exc:
        msg = ("error", 422, error_body(exc), exc.kind, exc.message)
    except TaskError as exc:
        msg = ("error", exc.status, exc.body, exc.kind, exc.message)
    except TimeLimitExceeded as exc:
        msg = ("timelimit", exc.seconds)
    except Exception as exc:  # a bug of the task
        msg = ("bug", f"{type(exc).__name__}: {exc}")
    push(msg)


def worker_main(argv: list[str]) -> None:  # pragma: no cover - a separate process
    """``python -m app.rqueue worker [--url URL] [--burst]``: an RQ worker that has imported the
    library (so each forked work horse starts at once)."""
    import argparse
    import importlib

    from redis import Redis
    from rq import Queue, Worker

    from .workers import PRELOAD, _import, qualify

    ap = argparse.ArgumentParser(prog="python -m app.rqueue worker")
    ap.add_argument("--url", default=None)
    ap.add_argument("--burst", action="store_true")
    ap.add_argument("--name", default=None)
    ap.add_argument("--quick-only", action="store_true",
                    help="take quick tasks only (formula checks): the fast lane")
    args = ap.parse_args(argv)
    from .settings import settings

    for name in PRELOAD:
        try:
            _import(name)() if ":" in name else importlib.import_module(qualify(name))
        except Exception:
            pass
    conn = Redis.from_url(args.url or settings.redis_url)
    names = [QUICK_QUEUE_NAME] if args.quick_only else [QUICK_QUEUE_NAME, QUEUE_NAME]
    worker = Worker([Queue(n, connection=conn) for n in names], connection=conn, name=args.name)
    worker.work(burst=args.burst, with_scheduler=False, logging_level="WARNING")


# -- the server side ------------------------------------------------------------------------------
class _Handle:
    def __init__(self, q: "RedisQueue", key: str, owner: str, fut: asyncio.Future) -> None:
        self._q, self.key, self.owner, self._fut = q, key, owner, fut
        self._loop = fut.get_loop()
        self.cancelled_at: Optional[float] = None
        self.done = False

    async def result(self) -> Any:
        return await asyncio.shield(self._fut)

    def cancel(self, reason: str = "cancelled") -> None:
        if self.done or self.cancelled_at is not None:
            return
        self.cancelled_at = time.monotonic()
        self.reason = reason
        # from any thread (a DELETE route runs in the thread pool)
        self._loop.call_soon_threadsafe(lambda: self._loop.create_task(self._q._cancel(self)))


class RedisQueue:
    """The executor for ``SCREWZMP_QUEUE=rq`` (same interface as :class:`app.workers.Pool`)."""

    def __init__(self, url: str, *, cpu_limit: float = 60.0, queue_limit: int = 8, per_owner: int = 3,
                 kill_after: float = 1.0) -> None:
        self.url = url
        self.cpu_limit = float(cpu_limit)
        self.queue_limit = int(queue_limit)
        self.per_owner = int(per_owner)
        self.kill_after = float(kill_after)
        self._owners: dict[str, int] = {}
        self._sync = None
        self.stats = {"done": 0, "cancelled": 0, "killed": 0, "timelimit": 0, "refused": 0}

    # life cycle: nothing to start here (the workers are separate processes)
    def start(self) -> "RedisQueue":
        """Nothing to start (the RQ workers are separate processes); returns ``self``."""
        return self

    def wait_ready(self, timeout: float = 60.0) -> bool:
        """Always ready (the queue is Redis); returns True."""
        return True

    def close(self) -> None:
        """Nothing to close (each call opens its own Redis connection)."""
        pass

    def _redis(self):
        if self._sync is None:
            from redis import Redis

            self._sync = Redis.from_url(self.url)
        return self._sync

    def load(self) -> dict:
        """The queue's load: ``{backend: "rq", queued, queue_limit}``."""
        from rq import Queue

        return {"backend": "rq", "queued": Queue(QUEUE_NAME, connection=self._redis()).count,
                "queued_quick": Queue(QUICK_QUEUE_NAME, connection=self._redis()).count,
                "queue_limit": self.queue_limit}

    async def run(self, fn: str, payload: Any, *, owner: str = "", cpu_limit: Optional[float] = None,
                  on_progress: Optional[Callable[[float, str], None]] = None) -> _Handle:
        """Enqueue ``fn(payload)`` for an RQ worker and return a handle to await its answer;
        :class:`~app.workers.ServerBusy` when ``owner`` or the queue is at its limit."""
        from .workers import ServerBusy

        if self._owners.get(owner, 0) >= self.per_owner:
            self.stats["refused"] += 1
            raise ServerBusy("you already have the most computations running that one page may "
                             "have; wait for one to finish", retry_after=2)
        limit = cpu_limit or self.cpu_limit
        key = secrets.token_hex(12)
        queued = await asyncio.to_thread(self._enqueue, fn, payload, limit, key)
        if queued is None:
            self.stats["refused"] += 1
            raise ServerBusy("the server is busy with other learners' computations; try again in "
                             "a few seconds", retry_after=3)
        self._owners[owner] = self._owners.get(owner, 0) + 1
        fut = asyncio.get_running_loop().create_future()
        h = _Handle(self, key, owner, fut)
        asyncio.get_running_loop().create_task(self._follow(h, limit, on_progress))
        return h

    def _enqueue(self, fn, payload, limit, key):
        from rq import Queue

        q = Queue(QUICK_QUEUE_NAME if limit <= QUICK_LIMIT else QUEUE_NAME, connection=self._redis())
        if q.count >= self.queue_limit:
            return None
        return q.enqueue(run_task, fn, payload, limit, key, job_id=key,
                         job_timeout=int(4 * limit + 30), result_ttl=0, failure_ttl=60)

    async def _follow(self, h: _Handle, limit: float, on_progress) -> None:
        import redis.asyncio as aioredis

        from .workers import TaskError, TaskTimeLimit, WorkerLost

        conn = aioredis.Redis.from_url(self.url)
        result: Any = None
        exc: Optional[BaseException] = None
        try:
            while True:
                if h.cancelled_at is not None and time.monotonic() - h.cancelled_at > self.kill_after + 0.5:
                    exc = Cancelled(f"the computation was {h.reason}")
                    break
                item = await conn.blpop([_EV + h.key], timeout=0.25)
                if item is None:
                    continue
                msg = pickle.loads(item[1])
                kind = msg[0]
                if kind == "progress":
                    if on_progress is not None and h.cancelled_at is None:
                        on_progress(msg[1], msg[2])
                    continue
                if kind == "ok":
                    self.stats["done"] += 1
                    result = msg[1]
                elif kind == "cancelled":
                    self.stats["cancelled"] += 1
                    exc = Cancelled(f"the computation was {getattr(h, 'reason', 'cancelled')}")
                elif kind == "error":
                    exc = TaskError(msg[1], msg[2], msg[3], msg[4])
                elif kind == "timelimit":
                    self.stats["timelimit"] += 1
                    exc = TaskTimeLimit(msg[1])
                else:
                    exc = WorkerLost(msg[1])
                break
        except Exception as e:  # Redis went away
            exc = WorkerLost(f"the task queue failed: {e}")
        finally:
            h.done = True
            n = self._owners.get(h.owner, 1) - 1
            if n > 0:
                self._owners[h.owner] = n
            else:
                self._owners.pop(h.owner, None)
            try:
                await conn.delete(_EV + h.key)
                await conn.aclose()
            except Exception:
                pass
        if not h._fut.done():
            if exc is not None:
                h._fut.set_exception(exc)
            else:
                h._fut.set_result(result)

    async def _cancel(self, h: _Handle) -> None:
        await asyncio.to_thread(self._cancel_sync, h.key)
        await asyncio.sleep(self.kill_after)
        if not h.done:
            killed = await asyncio.to_thread(self._stop_sync, h.key)
            if killed:
                self.stats["killed"] += 1

    def _cancel_sync(self, key: str) -> None:
        from rq.job import Job, JobStatus

        r = self._redis()
        r.set(_CANCEL + key, 1, ex=_TTL)
        try:
            job = Job.fetch(key, connection=r)
            if job.get_status() in (JobStatus.QUEUED, JobStatus.DEFERRED, JobStatus.SCHEDULED):
                job.cancel()
                r.rpush(_EV + key, pickle.dumps(("cancelled",)))
                r.expire(_EV + key, _TTL)
        except Exception:
            pass

    def _stop_sync(self, key: str) -> bool:
        from rq.command import send_stop_job_command

        try:
            send_stop_job_command(self._redis(), key)
            return True
        except Exception:
            return False


if __name__ == "__main__":  # pragma: no cover
    import sys

    if sys.argv[1:2] == ["worker"]:
        worker_main(sys.argv[2:])
    else:
        sys.exit("usage: python -m app.rqueue worker [--url redis://host:6379/0] [--burst]")
