"""Gait-lab trials in C3D format: upload one, get each force plate's CoP, ground reaction force
and free moment and the whole-body ZMP, lab frame, SI units (see :mod:`screwzmp.gaitlab`).

The computation is :func:`screwzmp.gaitlab.analyse_c3d`, a plain function of the file's bytes
(so it can run in a worker process); this module only reads the upload and bounds it.
"""

from __future__ import annotations

from fastapi import APIRouter, File, Query, Request, UploadFile

from screwzmp.errors import RecordingFormatError
from screwzmp.gaitlab import BUNDLED_C3D, MAX_ANALOG_SAMPLES, MAX_C3D_BYTES, analyse_c3d

from ..heavy import run_heavy
from ..jsonresp import NumpyJSONResponse

router = APIRouter(tags=["recordings"])

_STEP = Query(1, ge=1, le=1000, description="keep one analog sample in `step` (rate = analog rate / step)")
_MIN_FZ = Query(50.0, ge=0.0, le=1e5, description="a plate counts as loaded above this normal force (N)")


def c3d_task(args, progress=None) -> bytes:
    """The worker's part (app.heavy): the analysis as JSON bytes."""
    data, kw = args
    return NumpyJSONResponse(analyse_c3d(data, **kw)).body


@router.post("/api/recordings/c3d", max_body_size=MAX_C3D_BYTES + 64 * 1024)
async def recording_c3d(
    request: Request,
    file: UploadFile = File(..., description="a C3D file with force platforms of type 2 or 4"),
    step: int = _STEP,
    min_fz: float = _MIN_FZ,
    markers: bool = Query(False, description="also answer the marker positions (m, lab frame)"),
) -> NumpyJSONResponse:
    """Upload a C3D trial (multipart, at most 32 MB and 200 000 analog samples). Answer:
    ``{"rate", "time", "plates": [{"corners", "cop", "force", "free_moment", ...}], "zmp",
    "double_support", "markers": {"labels", "rate"}}`` — lab frame, m, N, N·m; ``null`` where
    no plate is loaded (normal force ≤ ``min_fz``). 422 with a sentence for a file that is not
    C3D, has no force platform or has inconsistent FORCE_PLATFORM parameters."""
    data = await file.read(MAX_C3D_BYTES + 1)
    if len(data) > MAX_C3D_BYTES:
        raise RecordingFormatError(
            f"the file is larger than {MAX_C3D_BYTES // (1024 * 1024)} MB; upload a shorter trial",
            limit=MAX_C3D_BYTES)
    return await run_heavy(request, f"{__name__}:c3d_task", (data, dict(
        step=step, min_fz=min_fz, markers=markers, max_samples=MAX_ANALOG_SAMPLES)))


@router.get("/api/recordings/c3d/{name}")
async def bundled_c3d(name: str, request: Request, step: int = _STEP, min_fz: float = _MIN_FZ,
                      markers: bool = Query(False)):
    """The same analysis of a trial shipped with the library (``Gait``: a walk over two AMTI
    plates, BMClab, CC BY 4.0)."""
    if name not in BUNDLED_C3D:
        raise RecordingFormatError(f"no bundled C3D trial {name!r}; available: {sorted(BUNDLED_C3D)}",
                                   name=name)
    return await run_heavy(request, f"{__name__}:c3d_task", (BUNDLED_C3D[name], dict(
        step=step, min_fz=min_fz, markers=markers)))
