"""Heavy work in worker processes: the event loop only routes.

Why processes
    A synthesis, a simulation, a stability analysis, a recording upload, a symbolic formula
    check or a large batch holds the CPU for 0.1-100 s. In threads they share the GIL with the
    event loop, so every light request (a slider move, ``/api/health``) waits behind them. Here
    each runs in a separate process; the server process only validates small bodies, routes,
    and forwards bytes.

Tasks
    A task is a module-level function ``fn(payload, progress) -> result`` named
    ``"module:function"`` (so a worker imports it by name; nothing but the payload is pickled).
    ``progress(fraction, message)`` is the library's :data:`screwzmp.progress.ProgressCallback`:
    it forwards the report to the server process (at most every 50 ms, plus the last one) and
    raises :class:`screwzmp.errors.Cancelled` once a cancel has arrived. The result is pickled
    back; routes make their tasks return the answer already rendered as JSON bytes (see
    :func:`render_json`), so the server process does not spend CPU on serialising either.
    A :class:`screwzmp.errors.ScrewZmpError` raised by a task travels back as its JSON 422 body
    (:class:`TaskError`), never as a pickled exception.

Limits
    * **CPU time**: every task runs under :func:`app.limits.cpu_time_limit` (``cpu_limit``
      seconds, settings ``SCREWZMP_CPU_LIMIT``; the formula check asks for 1 s); beyond it the
      task ends with :class:`TaskTimeLimit`. A watchdog thread reads each busy worker's CPU time
      from ``/proc`` and kills a worker more than 2 s past its limit (stuck in one C call).
    * **Cancellation**: :meth:`Pool.cancel` removes a queued task at once; a running one is sent
      a cancel message, seen at its next progress call; a worker that has not stopped
      ``kill_after`` seconds (1 s) later is killed and replaced, so a cancel always takes.
    * **Fast lane**: a task whose CPU limit is at most ``quick_limit`` seconds (the formula
      check asks for 1 s) is *quick*. Quick tasks go ahead of the queue, and ``quick`` extra
      worker processes (1 by default) take nothing else, so a formula check never waits behind
      a running synthesis: its wait is bounded by other quick tasks (each ≤ ``quick_limit``).
      Quick tasks have their own admission limit (``queue_limit`` waiting quick tasks).
    * **Recycling**: a worker that ran tasks and has then been idle ``recycle_idle`` seconds
      (45, settings ``SCREWZMP_RECYCLE_IDLE``; 0: never) is replaced by a fresh process, so the
      memory a class's work left in the workers goes back when the class stops computing.
    * **Admission**: at most ``queue_limit`` tasks wait for a free worker in this server
      process, and one ``owner`` (a browser, see :mod:`app.clients`) may have at most
      ``per_owner`` tasks queued or running; beyond either, :class:`ServerBusy` (503 with
      ``Retry-After``).

Threads
    :meth:`Pool.run` is a coroutine usable from any event loop (the tests run two servers in one
    process); its state is guarded by one lock, and results come back through one reader thread
    per worker that resolves the caller's future with ``loop.call_soon_threadsafe``.
"""

from __future__ import annotations

import asyncio
import importlib
import itertools
import logging
import multiprocessing as mp
import os
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

from screwzmp.errors import Cancelled, ScrewZmpError

__all__ = [
    "Pool",
    "ServerBusy",
    "TaskError",
    "TaskTimeLimit",
    "WorkerLost",
    "error_body",
    "get_pool",
    "render_json",
    "set_pool",
]

log = logging.getLogger("screwzmp.app.workers")

_APP = __package__ or "app"  # ``app``, or ``screwzmp.app`` from a wheel

#: modules a worker imports before it says it is ready (so the first task does not pay for it)
PRELOAD = (
    "numpy",
    "scipy.integrate",
    "pinocchio",
    "sympy",
    f"{_APP}.formula",
    f"{_APP}.exercises",
    f"{_APP}.routes.synthesis",
    f"{_APP}.routes.control",
    f"{_APP}.routes.stability",
    f"{_APP}.routes.geometry",
    f"{_APP}.routes.models",
    f"{_APP}.routes.lessons",
    f"{_APP}.widgets",
    f"{_APP}.lessons:all_lessons",  # "module:function": called once (parses every lesson file)
)
_PROGRESS_EVERY = 0.05  # s between two progress messages of one task


class ServerBusy(Exception):
    """Too much heavy work is queued (for the server or for this client): answer 503."""

    def __init__(self, message: str, retry_after: int = 2) -> None:
        super().__init__(message)
        self.message = message
        self.retry_after = int(retry_after)


class TaskError(Exception):
    """A task ended with a :class:`ScrewZmpError`: ``status`` and the rendered JSON ``body``."""

    def __init__(self, status: int, body: bytes, kind: str, message: str) -> None:
        super().__init__(message)
        self.status, self.body, self.kind, self.message = status, body, kind, message


class TaskTimeLimit(Exception):
    """A task used more CPU time than allowed."""

    def __init__(self, seconds: float) -> None:
        super().__init__(f"the computation used more than {seconds:g} s of CPU time")
        self.seconds = seconds


class WorkerLost(Exception):
    """The worker process died while running the task (a bug or the machine ran out of memory)."""


# -- rendering helpers (used inside the workers) ------------------------------------------------
def render_json(content: Any) -> bytes:
    """The app's JSON rendering (numpy-aware, NaN → null), done in the worker."""
    from .jsonresp import NumpyJSONResponse

    return NumpyJSONResponse.render(None, content)  # type: ignore[arg-type]


def error_body(exc: ScrewZmpError) -> bytes:
    """The JSON 422 body of a library error: ``{"detail", "error", "values"}`` (see app.main)."""
    from .jsonresp import to_jsonable

    values = exc.values
    try:
        render_json(values)
    except (TypeError, ValueError):  # a value JSON cannot hold: its repr
        values = {k: repr(v)[:200] for k, v in values.items()}
    return render_json({"detail": exc.message, "error": exc.kind, "values": to_jsonable(values)})


# -- the worker process -------------------------------------------------------------------------
#: the app's own package: ``app`` in the repository, ``screwzmp.app`` installed from a wheel
APP_PACKAGE = __package__ or "app"


def qualify(name: str) -> str:
    """A task or module name written ``app.…`` (as in the repository) under the app's real package."""
    if name == "app" or name.startswith(("app.", "app:")):
        return APP_PACKAGE + name[3:]
    return name


def _import(name: str) -> Callable:
    """The function ``"module:function"`` names (``app.…`` meaning the app's own package)."""
    mod, _, fn = qualify(name).partition(":")
    return getattr(importlib.import_module(mod), fn)


def _lower_priority() -> None:
    """Give this worker process a lower CPU priority than the server (``SCREWZMP_WORKER_NICE``,
    default 10): when the cores are busy with heavy work, the event loop that answers every
    learner's light requests is scheduled first."""
    from .settings import settings

    try:
        os.nice(max(0, int(settings.worker_nice)))
    except (OSError, AttributeError):  # not allowed, or not a POSIX system: same priority
        pass


def _worker_main(conn, preload: tuple[str, ...]) -> None:  # pragma: no cover - runs in a child
    import signal

    from .limits import TimeLimitExceeded, cpu_time_limit

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C goes to the server, which stops us
    _lower_priority()
    for name in preload:
        try:
            if ":" in name:
                _import(name)()
            else:
                importlib.import_module(qualify(name))
        except Exception:  # a missing optional module must not stop the worker
            log.debug("preload of %s failed", name, exc_info=True)
    conn.send(("ready", os.getpid()))
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):
            return
        if msg[0] == "stop":
            return
        if msg[0] != "task":
            continue  # a cancel for a task that already ended
        _, tid, fn_name, payload, limit = msg
        cancelled = False
        last = [0.0, 0.0]  # time and fraction of the last report sent

        def progress(fraction: float, message: str = "") -> None:
            nonlocal cancelled
            while conn.poll():
                m = conn.recv()
                if m[0] == "cancel" and m[1] == tid:
                    cancelled = True
                elif m[0] == "stop":
                    raise SystemExit(0)
            if cancelled:
                raise Cancelled("the computation was cancelled")
            now = time.monotonic()
            # throttled, except the first report past 0 and the last one
            if now - last[0] >= _PROGRESS_EVERY or fraction >= 1.0 or (last[1] == 0 and fraction > 0):
                last[0], last[1] = now, float(fraction)
                conn.send(("progress", tid, float(fraction), str(message)[:200]))

        try:
            fn = _import(fn_name)
            with cpu_time_limit(limit):
                result = fn(payload, progress)
            reply = ("ok", tid, result)
        except Cancelled as exc:
            reply = ("cancelled", tid, exc.message)
        except ScrewZmpError as exc:
            reply = ("error", tid, 422, error_body(exc), exc.kind, exc.message)
        except TaskError as exc:
            reply = ("error", tid, exc.status, exc.body, exc.kind, exc.message)
        except TimeLimitExceeded as exc:
            reply = ("timelimit", tid, exc.seconds)
        except Exception as exc:  # a bug in the task: the server answers 500 and logs it
            import traceback

            reply = ("bug", tid, f"{type(exc).__name__}: {exc}", traceback.format_exc()[-4000:])
        try:
            conn.send(reply)
        except Exception as exc:  # the result does not pickle: a bug
            conn.send(("bug", tid, f"unpicklable result: {exc}", ""))


# -- the server side ----------------------------------------------------------------------------
@dataclass
class _Task:
    id: int
    fn: str
    payload: Any
    owner: str
    limit: Optional[float]
    loop: asyncio.AbstractEventLoop
    future: asyncio.Future
    on_progress: Optional[Callable[[float, str], None]] = None
    worker: Optional["_Worker"] = None
    started: Optional[float] = None
    cpu_at_start: float = 0.0
    cancel_at: Optional[float] = None
    cancel_reason: str = ""
    done: bool = False
    quick: bool = False


@dataclass
class _Worker:
    process: Any
    conn: Any
    ready: threading.Event = field(default_factory=threading.Event)
    task: Optional[_Task] = None
    pid: int = 0
    killed: bool = False
    over_limit: bool = False
    quick: bool = False  # the fast lane's: takes quick tasks only
    tasks: int = 0  # tasks started since the process started
    idle_since: float = field(default_factory=time.monotonic)
    retiring: bool = False


def _cpu_seconds(pid: int) -> Optional[float]:
    """User + system CPU time of process ``pid`` from /proc (None where there is no /proc)."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            fields = f.read().rsplit(b")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None


class Pool:
    """``size`` worker processes running tasks (see the module docstring).

    ``cpu_limit``: default CPU seconds per task; ``queue_limit``: tasks that may wait for a
    worker; ``per_owner``: tasks one owner may have queued or running; ``kill_after``: seconds a
    cancelled task may take to stop before its worker is killed; ``quick``: worker processes
    reserved for quick tasks (CPU limit ≤ ``quick_limit`` s), the fast lane.
    """

    def __init__(self, size: int = 1, *, cpu_limit: float = 60.0, queue_limit: int = 8,
                 per_owner: int = 3, kill_after: float = 1.0, preload: tuple[str, ...] = PRELOAD,
                 start_method: str = "spawn", quick: int = 1, quick_limit: float = 2.0,
                 recycle_idle: float = 45.0) -> None:
        self.size = max(1, int(size))
        self.quick = max(0, int(quick))
        self.quick_limit = float(quick_limit)
        self.recycle_idle = float(recycle_idle)
        self.cpu_limit = float(cpu_limit)
        self.queue_limit = int(queue_limit)
        self.per_owner = int(per_owner)
        self.kill_after = float(kill_after)
        self.preload = tuple(preload)
        self._ctx = mp.get_context(start_method)
        self._lock = threading.RLock()
        self._workers: list[_Worker] = []
        self._queue: deque[_Task] = deque()
        self._owners: dict[str, int] = {}
        self._ids = itertools.count(1)
        self._closing = False
        self._started = False
        self._watchdog: Optional[threading.Thread] = None
        self.stats = {"done": 0, "cancelled": 0, "killed": 0, "timelimit": 0, "refused": 0, "recycled": 0}

    # -- life cycle ---------------------------------------------------------------------------
    def start(self) -> "Pool":
        """Start the worker processes (once; a second call does nothing) and return ``self``."""
        with self._lock:
            if self._started:
                return self
            self._started = True
            self._closing = False
            for _ in range(self.size):
                self._spawn_locked()
            for _ in range(self.quick):
                self._spawn_locked(quick=True)
        self._watchdog = threading.Thread(target=self._watch, name="screwzmp-pool-watchdog",
                                          daemon=True)
        self._watchdog.start()
        return self

    def wait_ready(self, timeout: float = 60.0) -> bool:
        """Block until every worker has imported its modules (True) or ``timeout`` passes."""
        deadline = time.monotonic() + timeout
        for w in list(self._workers):
            if not w.ready.wait(max(0.0, deadline - time.monotonic())):
                return False
        return True

    def close(self) -> None:
        """Stop the workers (running tasks end with WorkerLost / cancelled)."""
        with self._lock:
            self._closing = True
            self._started = False
            workers, self._workers = self._workers, []
            queued, self._queue = list(self._queue), deque()
        for t in queued:
            self._finish(t, exc=Cancelled("the server is shutting down"))
        for w in workers:
            try:
                w.conn.send(("stop",))
            except (OSError, ValueError):
                pass
        for w in workers:
            w.process.join(2.0)
            if w.process.is_alive():
                w.process.kill()
                w.process.join(2.0)

    def _spawn_locked(self, quick: bool = False) -> _Worker:
        parent, child = self._ctx.Pipe(duplex=True)
        proc = self._ctx.Process(target=_worker_main, args=(child, self.preload),
                                 name="screwzmp-worker", daemon=True)
        proc.start()
        child.close()
        w = _Worker(proc, parent, pid=proc.pid, quick=quick)
        self._workers.append(w)
        threading.Thread(target=self._reader, args=(w,), name=f"screwzmp-pool-{proc.pid}",
                         daemon=True).start()
        return w

    # -- submitting ---------------------------------------------------------------------------
    async def run(self, fn: str, payload: Any, *, owner: str = "", cpu_limit: Optional[float] = None,
                  on_progress: Optional[Callable[[float, str], None]] = None) -> "TaskHandle":
        """Queue ``fn(payload, progress)``; returns a :class:`TaskHandle` (await ``.result()``).

        Raises :class:`ServerBusy` when the queue or the owner's share is full."""
        if not self._started:
            self.start()
        loop = asyncio.get_running_loop()
        limit = cpu_limit or self.cpu_limit
        task = _Task(next(self._ids), fn, payload, owner, limit, loop,
                     loop.create_future(), on_progress, quick=limit <= self.quick_limit)
        with self._lock:
            if self._owners.get(owner, 0) >= self.per_owner:
                self.stats["refused"] += 1
                raise ServerBusy("you already have the most computations running that one page "
                                 "may have; wait for one to finish", retry_after=2)
            idle = [w for w in self._workers if w.task is None and w.ready.is_set()
                    and (task.quick or not w.quick)]
            waiting = sum(t.quick == task.quick for t in self._queue)
            if not idle and waiting >= self.queue_limit:
                self.stats["refused"] += 1
                raise ServerBusy("the server is busy with other learners' computations; "
                                 "try again in a few seconds", retry_after=self._retry_after_locked())
            self._owners[owner] = self._owners.get(owner, 0) + 1
            if task.quick:  # the fast lane: ahead of every waiting long task, after quick ones
                at = next((i for i, t in enumerate(self._queue) if not t.quick), len(self._queue))
                self._queue.insert(at, task)
            else:
                self._queue.append(task)
            self._dispatch_locked()
        return TaskHandle(self, task)

    def _retry_after_locked(self) -> int:
        return max(1, min(30, 1 + len(self._queue) // max(1, self.size)))

    def load(self) -> dict:
        """Queued and running task counts (for /api/health)."""
        with self._lock:
            return {"workers": len(self._workers), "ready": sum(w.ready.is_set() for w in self._workers),
                    "quick_workers": sum(w.quick for w in self._workers),
                    "running": sum(w.task is not None for w in self._workers),
                    "queued": len(self._queue), "queued_quick": sum(t.quick for t in self._queue),
                    "queue_limit": self.queue_limit}

    def _dispatch_locked(self) -> None:
        # general workers first (a quick task at the head goes to one if it is free, leaving the
        # fast lane open), then the fast lane's workers, which take quick tasks only
        for w in sorted(self._workers, key=lambda w: w.quick):
            if not self._queue:
                return
            if w.task is None and w.ready.is_set() and not w.killed:
                if w.quick and not self._queue[0].quick:  # quick tasks are at the head, if any
                    continue
                task = self._queue.popleft()
                try:
                    w.conn.send(("task", task.id, task.fn, task.payload, task.limit))
                except (OSError, ValueError, TypeError, AttributeError) as exc:
                    # a payload that does not pickle is a bug of the route
                    self._finish_locked(task, exc=WorkerLost(f"the task could not be sent: {exc}"))
                    continue
                w.task = task
                w.tasks += 1
                task.worker = w
                task.started = time.monotonic()
                task.cpu_at_start = _cpu_seconds(w.pid) or 0.0

    def cancel(self, task: _Task, reason: str = "cancelled") -> None:
        """Cancel a queued or running task (idempotent)."""
        with self._lock:
            if task.done:
                return
            if task.worker is None:
                try:
                    self._queue.remove(task)
                except ValueError:
                    pass
                self._finish_locked(task, exc=Cancelled(f"the computation was {reason}"))
                return
            if task.cancel_at is None:
                task.cancel_at = time.monotonic()
                task.cancel_reason = reason
                try:
                    task.worker.conn.send(("cancel", task.id))
                except (OSError, ValueError):
                    pass

    # -- results ------------------------------------------------------------------------------
    def _finish_locked(self, task: _Task, result: Any = None, exc: Optional[BaseException] = None) -> None:
        if task.done:
            return
        task.done = True
        n = self._owners.get(task.owner, 1) - 1
        if n > 0:
            self._owners[task.owner] = n
        else:
            self._owners.pop(task.owner, None)
        if task.worker is not None and task.worker.task is task:
            task.worker.task = None
            task.worker.idle_since = time.monotonic()
        fut = task.future

        def deliver() -> None:
            if fut.done():
                return
            if exc is not None:
                fut.set_exception(exc)
            else:
                fut.set_result(result)

        try:
            task.loop.call_soon_threadsafe(deliver)
        except RuntimeError:  # the caller's loop is closed
            pass

    def _finish(self, task: _Task, result: Any = None, exc: Optional[BaseException] = None) -> None:
        with self._lock:
            self._finish_locked(task, result, exc)

    def _reader(self, w: _Worker) -> None:
        while True:
            try:
                msg = w.conn.recv()
            except (EOFError, OSError):
                break
            except Exception:  # pragma: no cover - a result that does not unpickle
                log.exception("a worker's message could not be read")
                continue
            kind = msg[0]
            if kind == "ready":
                w.ready.set()
                with self._lock:
                    self._dispatch_locked()
                continue
            with self._lock:
                task = w.task
                if task is None or task.id != msg[1]:
                    continue
                if kind == "progress":
                    cb = task.on_progress
                    if cb is not None and task.cancel_at is None:
                        try:
                            task.loop.call_soon_threadsafe(cb, msg[2], msg[3])
                        except RuntimeError:
                            pass
                    continue
                if kind == "ok":
                    self.stats["done"] += 1
                    self._finish_locked(task, result=msg[2])
                elif kind == "cancelled":
                    self.stats["cancelled"] += 1
                    self._finish_locked(task, exc=Cancelled(f"the computation was {task.cancel_reason or 'cancelled'}"))
                elif kind == "error":
                    self._finish_locked(task, exc=TaskError(msg[2], msg[3], msg[4], msg[5]))
                elif kind == "timelimit":
                    self.stats["timelimit"] += 1
                    self._finish_locked(task, exc=TaskTimeLimit(msg[2]))
                else:  # bug
                    log.error("a heavy task failed: %s\n%s", msg[2], msg[3] if len(msg) > 3 else "")
                    self._finish_locked(task, exc=WorkerLost(msg[2]))
                self._dispatch_locked()
        # the worker is gone (killed by the watchdog or a cancel, or it crashed)
        with self._lock:
            task = w.task
            if w in self._workers:
                self._workers.remove(w)
                if not self._closing:
                    self._spawn_locked(quick=w.quick)
            if task is not None:
                if task.cancel_at is not None:
                    self.stats["cancelled"] += 1
                    self._finish_locked(task, exc=Cancelled(f"the computation was {task.cancel_reason or 'cancelled'}"))
                elif w.over_limit:
                    self.stats["timelimit"] += 1
                    self._finish_locked(task, exc=TaskTimeLimit(task.limit or self.cpu_limit))
                else:
                    self._finish_locked(task, exc=WorkerLost("the worker process ended unexpectedly"))
            self._dispatch_locked()
        try:
            w.process.join(1.0)
        except Exception:  # pragma: no cover
            pass

    def _recycle_locked(self, now: float) -> None:
        """Replace the workers that ran tasks and have been idle ``recycle_idle`` seconds by fresh
        ones: what a task left in a worker (its caches, a heap that Python does not give back)
        goes with the process, so the pool's memory returns to its start-up size once a class
        has stopped computing. One at a time, never while work waits."""
        if self.recycle_idle <= 0 or self._queue or self._closing:
            return
        for w in self._workers:
            if (w.task is None and w.tasks and not w.killed and not w.retiring and w.ready.is_set()
                    and now - w.idle_since >= self.recycle_idle):
                w.retiring = True
                self._workers.remove(w)
                self._spawn_locked(quick=w.quick)
                self.stats["recycled"] = self.stats.get("recycled", 0) + 1
                try:
                    w.conn.send(("stop",))
                except (OSError, ValueError):
                    pass
                return

    def _watch(self) -> None:
        while self._started:
            time.sleep(0.1)
            now = time.monotonic()
            with self._lock:
                self._recycle_locked(now)
            with self._lock:
                busy = [(w, w.task) for w in self._workers if w.task is not None and not w.killed]
            for w, task in busy:
                kill = task.cancel_at is not None and now - task.cancel_at > self.kill_after
                if not kill and task.limit:
                    cpu = _cpu_seconds(w.pid)
                    if cpu is not None and cpu - task.cpu_at_start > task.limit + 2.0:
                        w.over_limit = True
                        kill = True
                    elif cpu is None and task.started and now - task.started > 4 * task.limit + 5:
                        w.over_limit = True
                        kill = True
                if kill:
                    w.killed = True
                    self.stats["killed"] += 1
                    try:
                        w.process.kill()
                    except Exception:  # pragma: no cover
                        pass


class TaskHandle:
    """A queued task: ``await handle.result()``; ``handle.cancel(reason)``."""

    def __init__(self, pool: Pool, task: _Task) -> None:
        self._pool, self._task = pool, task

    async def result(self) -> Any:
        return await asyncio.shield(self._task.future)

    def cancel(self, reason: str = "cancelled") -> None:
        self._pool.cancel(self._task, reason)

    @property
    def done(self) -> bool:
        return self._task.done


# -- the app's executor -------------------------------------------------------------------------
_pool: Any = None
_pool_lock = threading.Lock()


def get_pool():
    """The process's executor: the local :class:`Pool` or, with ``SCREWZMP_QUEUE=rq``, the
    Redis queue (:class:`app.rqueue.RedisQueue`); created (not yet started) on first use."""
    global _pool
    with _pool_lock:
        if _pool is None:
            from .settings import settings

            if settings.queue == "rq":
                from .rqueue import RedisQueue

                _pool = RedisQueue(settings.redis_url, cpu_limit=settings.cpu_limit,
                                   queue_limit=settings.queue_limit, per_owner=settings.per_client)
            else:
                _pool = Pool(settings.pool, cpu_limit=settings.cpu_limit,
                             queue_limit=settings.queue_limit, per_owner=settings.per_client,
                             preload=PRELOAD if settings.preload else (), quick=settings.quick_workers,
                             recycle_idle=settings.recycle_idle)
        return _pool


def set_pool(pool) -> Any:
    """Replace the process's executor (tests); returns the previous one."""
    global _pool
    with _pool_lock:
        old, _pool = _pool, pool
    return old
