"""``/api/jobs``: progress (JSON or server-sent events) and cancellation of long computations.

See :mod:`app.jobs` for the protocol.
"""

from __future__ import annotations

import asyncio
import json

from fastapi import APIRouter
from fastapi.responses import StreamingResponse

from app.jobs import registry

router = APIRouter(tags=["jobs"])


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
    """Server-sent events with the job's progress until it ends (or 10 minutes pass)."""
    registry.check_id(job_id)

    async def stream():
        last = None
        for _ in range(6000):
            snap = registry.get(job_id).snapshot()
            if snap != last:
                yield f"data: {json.dumps(snap)}\n\n"
                last = snap
            if snap["state"] in ("done", "failed", "cancelled"):
                return
            await asyncio.sleep(0.1)

    return StreamingResponse(stream(), media_type="text/event-stream")
