"""Geometry and ZMP routes (seed 001 screws/wrenches/decompositions; every ZMP formula).

Units SI. Every wrench in a request is ``force`` (N) and ``moment`` (N·m) about ``point``
(default the world origin), world axes. 6-vectors in answers state their order.
"""

from __future__ import annotations

import math
import pathlib

import numpy as np
from fastapi import APIRouter, File, Query, Request, UploadFile

from screwzmp.errors import InvalidInputError, RecordingFormatError
from screwzmp.geometry import RULES, Line, Screw, Wrench
from screwzmp.zmp import (
    SOLE,
    SensorLayout,
    bundled_recording,
    construct_zmp,
    double_support_zmp,
    explicit_zmp,
    load_recording,
    sensor_cop,
    three_sensor_zmp,
    zmp_from_contacts,
)

from ..heavy import json_body, run_heavy, validate_json
from ..jsonresp import NumpyJSONResponse
from ..schemas import (
    ContactsIn,
    ContactsZmpOut,
    DecomposeIn,
    DecomposeOut,
    DoubleSupportIn,
    PointZmpOut,
    ScrewOut,
    SensorBatchIn,
    SensorCopOut,
    SensorIn,
    ThreeSensorsIn,
    ThreeSensorsOut,
    WrenchIn,
    ZmpIn,
    ZmpOut,
)

router = APIRouter(tags=["geometry"])

MAX_UPLOAD = 20 * 1024 * 1024
#: body limits of the routes that take large bodies (bytes); the app's default is 256 KiB
MAX_BATCH_BODY = 16 * 1024 * 1024
MAX_UPLOAD_BODY = MAX_UPLOAD + 64 * 1024  # the file and its multipart envelope


# -- helpers ----------------------------------------------------------------------------------
def _finite(content):
    """The answer, refusing any non-finite number in it (inputs near 1e308 overflow)."""

    def walk(x):
        if isinstance(x, dict):
            return all(walk(v) for v in x.values())
        if isinstance(x, (list, tuple)):
            return all(walk(v) for v in x)
        if isinstance(x, np.ndarray):
            return x.dtype.kind not in "fc" or bool(np.isfinite(x).all())
        if isinstance(x, (float, np.floating)):
            return math.isfinite(x)
        return True

    if not walk(content):
        raise InvalidInputError(
            "the result is not a finite number: the input values are too large (they overflow); "
            "use SI values of a realistic size"
        )
    return NumpyJSONResponse(content)


def _screw_dict(w: Wrench):
    s = w.screw()
    return {
        "axis_point": s.r,
        "axis_direction": s.omega,
        "pitch": None if s.is_pure_moment else s.pitch,
        "pure_moment": s.is_pure_moment,
        "intensity": w.intensity,
        "pseudo_intensity": w.pseudo_intensity,
        "kind": w.kind,
        "plucker": w.plucker(),
        "plucker_order": "(m; f): moment about the world origin first, then force",
    }


# -- routes -----------------------------------------------------------------------------------
@router.post("/api/screw", responses={200: {"model": ScrewOut}})
def screw(body: WrenchIn):
    """The screw (axis point closest to the origin, unit direction along f, pitch λ; λ = ∞ is
    answered as ``pitch: null, pure_moment: true``), intensity v = |f|, pseudo-intensity v* of
    a pure moment, and the Plücker coordinates ``(m; f)`` about the world origin."""
    return _finite(_screw_dict(body.wrench()))


@router.post("/api/zmp", response_model=ZmpOut)
async def zmp(body: ZmpIn):
    # ``async def`` on purpose: the work is ~0.1 ms of numpy with no I/O, cheaper on the event
    # loop than a hop to the thread pool. bench/bench_app.py on a quiet machine: p95 3.1 ms
    # either way under the paced 50-client load, but 1215 req/s at saturation against 821 req/s
    # as a plain ``def`` route.
    """The ZMP of a ground reaction wrench on a ground plane of any orientation: seed 001's
    graphical construction (every step) and eq. 15, which must agree; ``moment_at_zmp`` is the
    wrench's moment about the ZMP (normal to the ground)."""
    w, g = body.wrench(), body.ground.plane()
    c = construct_zmp(w, g)
    return _finite({
        "zmp": c.zmp,
        "explicit_zmp": explicit_zmp(w, g),
        "construction": c.as_dict(),
        "moment_at_zmp": c.moment_at_zmp,
    })


@router.post("/api/zmp/contacts", max_body_size=MAX_BATCH_BODY, openapi_extra=json_body(ContactsIn),
             responses={200: {"model": ContactsZmpOut}})
async def zmp_contacts(request: Request):
    """Seed 002 (A), (B): the ZMP at height p_z from N forces and moments measured at points
    (up to 10,000 contacts; validated and computed in a worker process)."""
    return await run_heavy(request, f"{__name__}:zmp_contacts_task", await request.body())


def zmp_contacts_task(raw: bytes, progress=None) -> bytes:
    """Worker task of ``POST /api/zmp/contacts``: validate the JSON body ``raw``, return the
    JSON answer ``{zmp (3,), total_force (3,)}`` as bytes."""
    body = validate_json(ContactsIn, raw)
    P = np.array([c.point for c in body.contacts])
    F = np.array([c.force for c in body.contacts])
    T = np.array([c.moment for c in body.contacts])
    return _finite({"zmp": zmp_from_contacts(P, F, T, height=body.height), "total_force": F.sum(axis=0)}).body


@router.post("/api/zmp/double-support", responses={200: {"model": PointZmpOut}})
def zmp_double_support(body: DoubleSupportIn):
    """Seed 002's double-support formula (no contact moments, both feet at one height)."""
    return _finite({"zmp": double_support_zmp(body.right.point, body.right.force, body.left.point, body.left.force)})


@router.post("/api/zmp/sensor", responses={200: {"model": SensorCopOut}})
def zmp_sensor(body: SensorIn):
    """CoP of a 6-axis sensor / force plate in sensor axes: COPx = (−My − Fx·dz)/Fz,
    COPy = (Mx − Fy·dz)/Fz, COPz = −dz."""
    return _finite({"cop": sensor_cop(body.force, body.moment, dz=body.dz)})


@router.post("/api/zmp/sensor/batch", max_body_size=MAX_BATCH_BODY, openapi_extra=json_body(SensorBatchIn))
async def zmp_sensor_batch(request: Request):
    """Batch form of ``/api/zmp/sensor`` (up to 200,000 samples; validated and computed in a
    worker process); samples with |Fz| ≤ 1 N are ``null``."""
    return await run_heavy(request, f"{__name__}:zmp_sensor_batch_task", await request.body())


def zmp_sensor_batch_task(raw: bytes, progress=None) -> bytes:
    """Worker task of the batch sensor CoP: validate ``raw`` (forces and moments (N, 3)),
    return the JSON answer with the CoP of every row (NaN rows where F_z < 1 N) as bytes."""
    rows = (3, 200000, [[0.0, 0.0, 1.0]])
    body = validate_json(SensorBatchIn, raw, arrays={"forces": rows, "moments": rows})
    if len(body.forces) != len(body.moments):
        raise InvalidInputError("forces and moments must have the same number of rows")
    cop = sensor_cop(body.forces, body.moments, dz=body.dz, min_fz=1.0, invalid="nan")
    loaded = np.abs(np.asarray(body.forces)[:, 2]) > 1.0
    bad = loaded & ~np.all(np.isfinite(cop), axis=1)
    if bad.any():  # null must mean "nobody on the sensor", never an overflow
        i = int(np.argmax(bad))
        raise InvalidInputError(
            f"sample {i}: the centre of pressure overflows (the values are too large for "
            "floating-point numbers); use SI values of a realistic size", sample=i)
    return NumpyJSONResponse({"cop": cop}).body


@router.post("/api/zmp/three-sensors", responses={200: {"model": ThreeSensorsOut}})
def zmp_three_sensors(body: ThreeSensorsIn):
    """Seed 000 eq. 27.39: the ZMP (sole frame, origin at the nominal point 0) from the vertical
    forces of sensors A (heel, x = −d2), B and C (front, x = d1, y = ±s)."""
    L = SensorLayout(body.layout.d1, body.layout.d2, body.layout.s)
    return _finite({
        "zmp": three_sensor_zmp(body.R_A, body.R_B, body.R_C, L),
        "sensors": {"A": L.positions()[0], "B": L.positions()[1], "C": L.positions()[2]},
        "sole": SOLE,
    })


@router.post("/api/decompose", response_model=DecomposeOut)
def decompose(body: DecomposeIn):
    """Decompose the wrench onto two axes/screws with a rule of seed 001 §IV (``rule``): DEC1,
    DEC2, DEC3, theorem1, theorem2, theorem3 or the general linear solve. Infeasible → 422 with
    ``values.condition`` naming the failed condition."""
    w = body.wrench()
    a1, a2 = (a.axis() for a in body.axes)
    if body.rule in ("theorem2", "general"):
        a1, a2 = (a if isinstance(a, Screw) else Screw.on_axis(a, 0.0) for a in (a1, a2))
    if body.rule in ("DEC2", "DEC3", "theorem1", "theorem3") and isinstance(a2, Line):
        a2 = Screw.on_axis(a2, math.inf)
    return _finite(RULES[body.rule](w, a1, a2).as_dict())


def _cop_answer(rec, dz: float, step: int):
    series = rec.cop_series(dz=dz, step=step)  # one sample in step (Recording.cop_series)
    out = {
        "n": len(rec),
        "rate_hz": rec.rate_hz,
        # a file name, never a path on the server
        "source": rec.source if rec.source in ("upload", "text") else pathlib.PurePath(rec.source).name,
        "time": series["time"],
        "cop": series["cop"],
        "dz": dz,
    }
    if "cop_lab" in series:
        out["cop_lab"] = series["cop_lab"]
        out["max_difference"] = series["max_difference"]
    return out


@router.post("/api/recordings/cop", max_body_size=MAX_UPLOAD_BODY)
async def recording_cop(
    request: Request,
    file: UploadFile = File(..., description="tab-separated (BDS) or CSV with Fx..Mz columns"),
    dz: float = Query(0.0, description="sensor origin above the surface along its z (m)"),
    step: int = Query(1, ge=1, le=1000, description="return every step-th sample"),
):
    """Upload a recording (at most 20 MB: a larger body is refused before it is stored); answer
    the library's CoP series (m, plate axes) and, if the file has COPx/COPy columns, the lab's
    and the largest difference. Parsed and computed in a worker process."""
    if not math.isfinite(dz):
        raise InvalidInputError("dz must be a finite number")
    data = await file.read(MAX_UPLOAD + 1)
    if len(data) > MAX_UPLOAD:
        raise RecordingFormatError("the file is larger than 20 MB; upload a shorter recording")
    return await run_heavy(request, f"{__name__}:recording_cop_task", (data, dz, step))


def recording_cop_task(args, progress=None) -> bytes:
    """Worker task of the recording CoP: ``args = (data, dz, step)``, the uploaded recording,
    the sensor height (m) and the subsampling step; returns the JSON answer as bytes."""
    data, dz, step = args
    return NumpyJSONResponse(_cop_answer(load_recording(data, dz=dz), dz, step)).body


@router.get("/api/recordings/bundled/{name}")
def bundled_cop(
    name: str,
    step: int = Query(1, ge=1, le=1000, description="return every step-th sample"),
) -> NumpyJSONResponse:
    """The CoP series of a recording shipped with the library (``BDS00001``: quiet standing,
    Santos & Duarte 2016), next to the lab's own CoP."""
    return NumpyJSONResponse(_cop_answer(bundled_recording(name), 0.0, step))
