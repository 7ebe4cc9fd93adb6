"""Progress and cancellation of long computations, shared by every long route.

Protocol (used by the lesson pages, and open to any client):

1. The client picks a job id (any 1-64 characters of ``[A-Za-z0-9_-]``, e.g. a UUID) and opens
   ``GET /api/jobs/{id}/events`` (server-sent events: ``data: {"fraction", "message", "state"}``)
   or polls ``GET /api/jobs/{id}``.
2. It calls the long route with ``?job={id}`` (e.g. ``POST /api/synthesis?job=abc``). The route
   passes :func:`progress_callback` to the library, whose progress calls update the job.
3. ``DELETE /api/jobs/{id}`` cancels: the next progress call raises
   :class:`screwzmp.errors.Cancelled`, and the route answers 422 "cancelled".

Jobs are kept in memory for 10 minutes after their last update.
"""

from __future__ import annotations

import re
import threading
import time
from dataclasses import dataclass, field
from typing import Optional

from screwzmp.errors import Cancelled, InvalidInputError
from screwzmp.progress import ProgressCallback

__all__ = ["Job", "JobRegistry", "registry", "progress_callback", "run_with_job"]

_ID = re.compile(r"^[A-Za-z0-9_-]{1,64}$")
_TTL = 600.0


@dataclass
class Job:
    id: str
    fraction: float = 0.0
    message: str = "waiting"
    state: str = "pending"  # pending | running | done | failed | cancelled
    cancel_requested: bool = False
    updated: float = field(default_factory=time.monotonic)

    def snapshot(self) -> dict:
        return {"id": self.id, "fraction": self.fraction, "message": self.message, "state": self.state}


class JobRegistry:
    """Thread-safe registry: routes run in worker threads, event streams in the event loop."""

    def __init__(self) -> None:
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()

    @staticmethod
    def check_id(job_id: str) -> str:
        if not isinstance(job_id, str) or not _ID.match(job_id):
            raise InvalidInputError(
                "a job id is 1 to 64 letters, digits, '-' or '_'", job=str(job_id)[:80]
            )
        return job_id

    def get(self, job_id: str) -> Job:
        self.check_id(job_id)
        with self._lock:
            self._expire()
            job = self._jobs.get(job_id)
            if job is None:
                job = self._jobs[job_id] = Job(job_id)
            return job

    def update(self, job_id: str, **changes) -> None:
        with self._lock:
            job = self._jobs.setdefault(job_id, Job(job_id))
            for k, v in changes.items():
                setattr(job, k, v)
            job.updated = time.monotonic()

    def restart(self, job_id: str) -> Job:
        """A fresh job under a finished job's id (state pending, no cancel request)."""
        self.check_id(job_id)
        with self._lock:
            job = self._jobs[job_id] = Job(job_id)
            return job

    def cancel(self, job_id: str) -> Job:
        job = self.get(job_id)
        with self._lock:
            job.cancel_requested = True
            if job.state in ("pending", "running"):
                job.message = "cancelling"
        return job

    def _expire(self) -> None:
        now = time.monotonic()
        for k in [k for k, j in self._jobs.items() if now - j.updated > _TTL]:
            del self._jobs[k]


registry = JobRegistry()


def progress_callback(job_id: Optional[str]) -> Optional[ProgressCallback]:
    """A library progress callback that updates job ``job_id`` and raises Cancelled on request."""
    if job_id is None:
        return None
    job = registry.get(job_id)
    if job.state in ("done", "failed", "cancelled"):
        job = registry.restart(job_id)  # a finished id may be reused: its old cancel is spent
    if job.cancel_requested:
        raise Cancelled("the computation was cancelled before it started", job=job_id)
    registry.update(job_id, state="running", message="started")

    def _cb(fraction: float, message: str) -> None:
        if job.cancel_requested:
            raise Cancelled("the computation was cancelled", job=job_id)
        registry.update(job_id, fraction=float(fraction), message=message, state="running")

    return _cb


def run_with_job(job_id: Optional[str], fn, *args, **kwargs):
    """Run ``fn(*args, progress=cb, **kwargs)`` and record the job's end state."""
    cb = progress_callback(job_id)
    try:
        result = fn(*args, progress=cb, **kwargs)
    except Cancelled:
        if job_id:
            registry.update(job_id, state="cancelled", message="cancelled")
        raise
    except Exception as exc:
        if job_id:
            registry.update(job_id, state="failed", message=str(exc))
        raise
    if job_id:
        registry.update(job_id, state="done", fraction=1.0, message="done")
    return result
