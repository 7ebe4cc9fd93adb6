"""Progress and cancellation of long computations, shared by every long route.

Protocol (used by the lesson pages, and open to any client):

1. The client picks a job id (any 1-64 characters of ``[A-Za-z0-9_-]``, e.g. a UUID) and may
   open ``GET /api/jobs/{id}/events`` (server-sent events: ``data: {"fraction", "message",
   "state"}``) before or after starting the computation; the stream waits up to 60 s for it.
2. It calls the long route with ``?job={id}`` (e.g. ``POST /api/synthesis?job=abc``). The route
   runs the computation in a worker process (:mod:`app.workers`); the worker's progress reports
   update the job here.
3. ``DELETE /api/jobs/{id}`` cancels: a queued computation is dropped, a running one stops at
   its next progress report (or its worker is killed a second later), and the route answers
   422 "cancelled". A cancel that arrives before the computation refuses it when it comes.
   Closing the connection of the long request cancels it too.

Ownership
    A job belongs to the client that started it (:func:`app.clients.client_id`: the browser's
    ``screwzmp_client`` cookie, or an API client's ``X-Screwzmp-Client`` header, else its
    address). Another client that knows the id gets 404 for it and cannot cancel it: the
    registry is keyed by ``(owner, id)``.

Bounds
    Only started jobs are kept (reading or streaming an unknown id creates nothing), each for 10
    minutes after its last update, at most ``max_jobs`` (LRU); a cancel of an id not yet started
    leaves a marker for 60 s (at most ``max_tombstones``). Lookups are dictionary lookups (no
    scan); expiry walks only the expired entries at the front of an ordered dict.
"""

from __future__ import annotations

import asyncio
import re
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Callable, Optional

from screwzmp.errors import Cancelled, InvalidInputError
from screwzmp.progress import ProgressCallback

__all__ = ["Job", "JobRegistry", "check_id", "progress_callback", "registry", "run_with_job"]

_ID = re.compile(r"^[A-Za-z0-9_-]{1,64}$")
_TTL = 600.0
_TOMBSTONE_TTL = 60.0
_FINISHED = ("done", "failed", "cancelled")
ANY_OWNER = "*"  # only for in-process callers (tests, library use): matches every owner


def check_id(job_id: str) -> str:
    """``job_id`` when it is a valid job id (1 to 64 letters, digits, '-' or '_'), else
    :class:`~screwzmp.errors.InvalidInputError`."""
    if not isinstance(job_id, str) or not _ID.match(job_id):
        raise InvalidInputError("a job id is 1 to 64 letters, digits, '-' or '_'", job=str(job_id)[:80])
    return job_id


@dataclass
class Job:
    """A long computation the client follows by id: its ``owner``, progress ``fraction``
    (0..1) and ``message``, and ``state`` (pending, running, done, failed or cancelled)."""

    id: str
    owner: str = ANY_OWNER
    fraction: float = 0.0
    message: str = "waiting"
    state: str = "pending"  # pending | running | done | failed | cancelled
    cancel_requested: bool = False
    updated: float = field(default_factory=time.monotonic)
    version: int = 0
    on_cancel: Optional[Callable[[], None]] = None

    def snapshot(self) -> dict:
        """The job's progress as JSON: ``{id, fraction, message, state}``."""
        return {"id": self.id, "fraction": self.fraction, "message": self.message, "state": self.state}


class JobRegistry:
    """Thread-safe: updates come from the pool's reader threads and from the event loops;
    event streams wait with :meth:`wait_change` (woken by ``call_soon_threadsafe``)."""

    def __init__(self, max_jobs: int = 20000, max_tombstones: int = 5000) -> None:
        self._jobs: "OrderedDict[tuple[str, str], Job]" = OrderedDict()
        self._tombstones: "OrderedDict[tuple[str, str], float]" = OrderedDict()
        self._waiters: dict[tuple[str, str], list] = {}
        self._lock = threading.RLock()
        self.max_jobs = max_jobs
        self.max_tombstones = max_tombstones

    check_id = staticmethod(check_id)

    # -- lookups --------------------------------------------------------------------------------
    def find(self, job_id: str, owner: str = ANY_OWNER) -> Optional[Job]:
        """The started job ``job_id`` of ``owner`` (None if there is none; never creates one)."""
        check_id(job_id)
        with self._lock:
            self._expire_locked()
            job = self._jobs.get((owner, job_id))
            if job is None and owner == ANY_OWNER:
                job = next((j for (o, i), j in self._jobs.items() if i == job_id), None)
            return job

    def get(self, job_id: str, owner: str = ANY_OWNER) -> Job:
        """The job ``job_id`` of ``owner``; :class:`~screwzmp.errors.InvalidInputError` when
        there is none (never started, or ended more than 10 minutes ago)."""
        job = self.find(job_id, owner)
        if job is None:
            raise InvalidInputError(f"there is no job {job_id!r} of yours (it was never started, "
                                    "or it ended more than 10 minutes ago)", job=job_id)
        return job

    def __len__(self) -> int:
        with self._lock:
            return len(self._jobs)

    # -- life cycle -----------------------------------------------------------------------------
    def start(self, job_id: str, owner: str = ANY_OWNER, on_cancel: Optional[Callable[[], None]] = None) -> Job:
        """Register a computation starting under ``job_id``; a finished job of the same id is
        replaced. Raises Cancelled if a cancel for this id arrived first, InvalidInputError if
        a job of that id is still running."""
        check_id(job_id)
        key = (owner, job_id)
        with self._lock:
            self._expire_locked()
            if self._tombstones.pop(key, None) is not None or self._tombstones.pop((ANY_OWNER, job_id),
                                                                                   None) is not None:
                raise Cancelled("the computation was cancelled before it started", job=job_id)
            old = self._jobs.get(key)
            if old is not None and old.state not in _FINISHED:
                raise InvalidInputError(f"job {job_id!r} is still running: pick a new id", job=job_id)
            job = Job(job_id, owner, state="running", message="queued", on_cancel=on_cancel)
            self._jobs[key] = job
            self._jobs.move_to_end(key)
            while len(self._jobs) > self.max_jobs:
                self._jobs.popitem(last=False)
            self._notify_locked(key)
            return job

    def discard(self, job_id: str, owner: str = ANY_OWNER) -> None:
        """Forget a job that could not start (the server was busy)."""
        with self._lock:
            self._jobs.pop((owner, job_id), None)

    def update(self, job_id: str, owner: str = ANY_OWNER, **changes) -> None:
        """Set fields of a running job (``fraction``, ``message``, ``state``) and wake its
        waiters; an unknown (expired) job is ignored."""
        with self._lock:
            key = (owner, job_id)
            job = self._jobs.get(key)
            if job is None:
                return  # expired or never started: progress of an unknown job is dropped
            for k, v in changes.items():
                setattr(job, k, v)
            job.updated = time.monotonic()
            job.version += 1
            self._jobs.move_to_end(key)
            self._notify_locked(key)

    def cancel(self, job_id: str, owner: str = ANY_OWNER) -> dict:
        """Ask the job to stop; returns its snapshot. A job not started yet is refused when it
        starts (within 60 s)."""
        check_id(job_id)
        with self._lock:
            self._expire_locked()
            job = self._jobs.get((owner, job_id))
            if job is None and owner == ANY_OWNER:
                job = next((j for (o, i), j in self._jobs.items() if i == job_id), None)
            if job is None or job.state in _FINISHED:
                if job is None:
                    self._tombstones[(owner, job_id)] = time.monotonic()
                    self._tombstones.move_to_end((owner, job_id))
                    while len(self._tombstones) > self.max_tombstones:
                        self._tombstones.popitem(last=False)
                    return {"id": job_id, "fraction": 0.0, "message": "cancelling", "state": "pending"}
                return job.snapshot()
            job.cancel_requested = True
            job.message = "cancelling"
            job.version += 1
            self._notify_locked((job.owner, job_id))
            hook = job.on_cancel
            snap = job.snapshot()
        if hook is not None:
            hook()
        return snap

    # -- waiting (event streams) ------------------------------------------------------------------
    async def wait_change(self, job_id: str, owner: str, version: int, timeout: float) -> None:
        """Return when job ``(owner, job_id)`` exists with a version other than ``version``, or
        after ``timeout`` seconds."""
        loop = asyncio.get_running_loop()
        ev = asyncio.Event()
        key = (owner, job_id)
        with self._lock:
            job = self._jobs.get(key)
            if job is not None and job.version != version:
                return
            self._waiters.setdefault(key, []).append((loop, ev))
        try:
            await asyncio.wait_for(ev.wait(), timeout)
        except asyncio.TimeoutError:
            pass
        finally:
            with self._lock:
                lst = self._waiters.get(key)
                if lst is not None:
                    try:
                        lst.remove((loop, ev))
                    except ValueError:
                        pass
                    if not lst:
                        del self._waiters[key]

    def waiting(self) -> int:
        """How many clients are waiting for a job's progress right now."""
        with self._lock:
            return sum(len(v) for v in self._waiters.values())

    def _notify_locked(self, key) -> None:
        for loop, ev in self._waiters.get(key, ()):
            try:
                loop.call_soon_threadsafe(ev.set)
            except RuntimeError:
                pass

    def _expire_locked(self) -> None:
        now = time.monotonic()
        while self._jobs:
            key, job = next(iter(self._jobs.items()))
            if now - job.updated <= _TTL:
                break
            del self._jobs[key]
        while self._tombstones:
            key, t = next(iter(self._tombstones.items()))
            if now - t <= _TOMBSTONE_TTL:
                break
            del self._tombstones[key]


registry = JobRegistry()


# -- in-process use (library callers, tests): the same registry without a worker pool -----------
def progress_callback(job_id: Optional[str], owner: str = ANY_OWNER) -> Optional[ProgressCallback]:
    """A progress callback for an in-process run that updates job ``job_id`` and raises
    Cancelled once the job is cancelled."""
    if job_id is None:
        return None
    job = registry.start(job_id, owner)
    registry.update(job_id, owner, message="started")

    def _cb(fraction: float, message: str) -> None:
        if job.cancel_requested:
            raise Cancelled("the computation was cancelled", job=job_id)
        registry.update(job_id, owner, fraction=float(fraction), message=message, state="running")

    return _cb


def run_with_job(job_id: Optional[str], fn, *args, owner: str = ANY_OWNER, **kwargs):
    """Run ``fn(*args, progress=cb, **kwargs)`` in this thread and record the job's end state."""
    cb = progress_callback(job_id, owner)
    try:
        result = fn(*args, progress=cb, **kwargs)
    except Cancelled:
        if job_id:
            registry.update(job_id, owner, state="cancelled", message="cancelled")
        raise
    except Exception as exc:
        if job_id:
            registry.update(job_id, owner, state="failed", message=str(exc))
        raise
    if job_id:
        registry.update(job_id, owner, state="done", fraction=1.0, message="done")
    return result
