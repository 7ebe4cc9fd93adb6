"""``/api/jobs``: progress (JSON or server-sent events) and cancellation of long computations.

See :mod:`app.jobs` for the protocol. A job is visible only to the client that started it:
another client gets 404 for the same id.
"""

from __future__ import annotations

import json

from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse, StreamingResponse

from ..clients import client_id
from ..jobs import check_id, registry
from ..schemas import JobOut

router = APIRouter(tags=["jobs"])

_WAIT_FOR_START = 60.0  # s an event stream waits for a job that has not started
_STREAM_FOR = 600.0  # s an event stream lasts at most
_MAX_STREAMS = 4000  # event streams waiting at once (per server process)


def _not_found(job_id: str) -> JSONResponse:
    return JSONResponse(status_code=404, content={
        "detail": f"there is no job {job_id!r} of yours (it was never started, or it ended more "
                  "than 10 minutes ago)", "error": "not_found"})


@router.get("/api/jobs/{job_id}",
            responses={200: {"model": JobOut}, 404: {"description": "no such job of this client"}})
def job_status(job_id: str, request: Request):
    """The job's progress: ``{"id", "fraction" (0-1), "message", "state"}``."""
    job = registry.find(job_id, client_id(request))
    return _not_found(job_id) if job is None else job.snapshot()


@router.delete("/api/jobs/{job_id}")
def job_cancel(job_id: str, request: Request) -> dict:
    """Ask the job to stop; the long route then answers 422 "cancelled". A job that has not
    started yet is refused when it starts (within 60 s)."""
    return registry.cancel(job_id, client_id(request))


@router.get("/api/jobs/{job_id}/events")
async def job_events(job_id: str, request: Request):
    """Server-sent events with the job's progress until it ends (or 10 minutes pass); the
    stream waits up to 60 s for a job that has not started yet."""
    check_id(job_id)
    owner = client_id(request)
    if registry.waiting() >= _MAX_STREAMS:
        from ..workers import ServerBusy

        raise ServerBusy("too many progress streams are open; try again", retry_after=5)

    async def stream():
        import asyncio

        loop = asyncio.get_running_loop()
        t0 = loop.time()
        last, version = None, -1
        while True:
            job = registry.find(job_id, owner)
            if job is None:
                if loop.time() - t0 > _WAIT_FOR_START:
                    msg = {"id": job_id, "fraction": 0.0, "message": "no computation started",
                           "state": "pending"}
                    yield f"data: {json.dumps(msg)}\n\n"
                    return
                # woken by the job's start (the registry notifies its waiters), else at the end
                # of the wait: no polling, so hundreds of waiting streams cost nothing meanwhile
                await registry.wait_change(job_id, owner, -1, max(0.05, _WAIT_FOR_START - (loop.time() - t0) + 0.01))
                continue
            snap = job.snapshot()
            if snap != last:
                yield f"data: {json.dumps(snap)}\n\n"
                last = snap
            if snap["state"] in ("done", "failed", "cancelled"):
                return
            if loop.time() - t0 > _STREAM_FOR:
                return
            version = job.version
            await registry.wait_change(job_id, owner, version, 5.0)

    return StreamingResponse(stream(), media_type="text/event-stream",
                             headers={"cache-control": "no-store"})
