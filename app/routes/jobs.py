"""``/api/jobs``: progress (JSON or server-sent events) and cancellation of long computations.

See :mod:`app.jobs` for the protocol.
"""

from __future__ import annotations

import asyncio
import json

from fastapi import APIRouter
from fastapi.responses import StreamingResponse

from ..jobs import registry

router = APIRouter(tags=["jobs"])

_PENDING_TICKS = 600  # 60 s: a job that has not started by then ends its event stream


@router.get("/api/jobs/{job_id}")
def job_status(job_id: str) -> dict:
    """The job's progress: ``{"id", "fraction" (0-1), "message", "state"}``."""
    return registry.get(job_id).snapshot()


@router.delete("/api/jobs/{job_id}")
def job_cancel(job_id: str) -> dict:
    """Ask the job to stop; the long route then answers 422 "cancelled"."""
    return registry.cancel(job_id).snapshot()


@router.get("/api/jobs/{job_id}/events")
async def job_events(job_id: str) -> StreamingResponse:
    """Server-sent events with the job's progress until it ends (or 10 minutes pass; a job
    that has not started within 60 s ends its stream)."""
    registry.check_id(job_id)

    async def stream():
        last = None
        for tick in range(6000):
            snap = registry.get(job_id).snapshot()
            if snap != last:
                yield f"data: {json.dumps(snap)}\n\n"
                last = snap
            if snap["state"] in ("done", "failed", "cancelled"):
                return
            if snap["state"] == "pending" and tick >= _PENDING_TICKS:
                # no computation ever started under this id: do not hold the stream open
                yield f"data: {json.dumps({**snap, 'message': 'no computation started'})}\n\n"
                return
            await asyncio.sleep(0.1)

    return StreamingResponse(stream(), media_type="text/event-stream")
