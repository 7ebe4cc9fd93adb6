"""``GET /api/health``: is the app up, and which versions does it run."""

from __future__ import annotations

import meshcat
import numpy as np
import pinocchio as pin
from fastapi import APIRouter

from screwzmp import __version__

router = APIRouter(tags=["health"])


@router.get("/api/health")
def health() -> dict:
    """Liveness and versions; ``server``: this server process's index (several with
    SCREWZMP_WORKERS) and its heavy-work queue (workers, running, queued)."""
    from ..clients import worker_index
    from ..workers import get_pool

    try:
        load = get_pool().load()
    except Exception:  # the task queue is unreachable: the app itself is up
        load = {"error": "the task queue does not answer"}
    return {
        "server": {"process": worker_index(), "heavy": load},
        "status": "ok",
        "screwzmp": __version__,
        "numpy": np.__version__,
        "pinocchio": pin.__version__,
        "meshcat": getattr(meshcat, "__version__", "0.3.2"),
    }
