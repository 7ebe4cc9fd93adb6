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
    """Liveness and versions."""
    return {
        "status": "ok",
        "screwzmp": __version__,
        "numpy": np.__version__,
        "pinocchio": pin.__version__,
        "meshcat": getattr(meshcat, "__version__", "0.3.2"),
    }
