"""Geometry and ZMP routes (seed 001 screws/wrenches/decompositions; every ZMP formula).

Units SI. Every wrench in a request is ``force`` (N) and ``moment`` (N·m) about ``point``
(default the world origin), world axes. 6-vectors in answers state their order.
"""

from __future__ import annotations

import math
import pathlib
from typing import Literal, Union

import numpy as np
from fastapi import APIRouter, File, Query, Request, UploadFile
from pydantic import Field

from screwzmp.errors import InvalidInputError, RecordingFormatError
from screwzmp.geometry import RULES, Line, Plane, Screw, Wrench
from screwzmp.zmp import (
    HUMAN_LAYOUT,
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
from ..schemas import Finite, Strict, Vec3

router = APIRouter(tags=["geometry"])

_ORIGIN = [0.0, 0.0, 0.0]
MAX_UPLOAD = 20 * 1024 * 1024
#: body limits of the routes that take large bodies (bytes); the app's default is 256 KiB
MAX_BATCH_BODY = 16 * 1024 * 1024
MAX_UPLOAD_BODY = MAX_UPLOAD + 64 * 1024  # the file and its multipart envelope


# -- request bodies ---------------------------------------------------------------------------
class WrenchIn(Strict):
    """A wrench given by its force and its moment about ``point`` (world axes)."""

    force: Vec3 = Field(description="force f (N), world axes")
    moment: Vec3 = Field(description="moment m (N·m) about `point`, world axes")
    point: Vec3 = Field(default=_ORIGIN, description="the point the moment is about (m)")

    def wrench(self) -> Wrench:
        """The wrench in world coordinates (moment about the world origin)."""
        return Wrench.from_moment_about(self.force, self.moment, self.point)


class GroundIn(Strict):
    """A ground plane: a point of it and its outward normal (world coordinates, m)."""

    point: Vec3 = Field(default=_ORIGIN, description="a point of the ground plane (m)")
    normal: Vec3 = Field(default=[0.0, 0.0, 1.0], description="normal pointing out of the ground")

    def plane(self) -> Plane:
        """The ground as a :class:`~screwzmp.geometry.Plane`."""
        return Plane(self.point, self.normal)


class ZmpIn(WrenchIn):
    """Body of ``POST /api/zmp``: a wrench and the ground it acts on."""

    ground: GroundIn = Field(default_factory=GroundIn)


class ContactIn(Strict):
    """One contact: its point, its force and the moment measured at the point."""

    point: Vec3
    force: Vec3
    moment: Vec3 = Field(default=_ORIGIN, description="moment measured at the contact point")


class ContactsIn(Strict):
    """Body of ``POST /api/zmp/contacts``: the contacts and the ZMP height p_z."""

    contacts: list[ContactIn] = Field(min_length=1, max_length=10000)
    height: Finite = Field(default=0.0, description="the ZMP height p_z (m)")


class AxisIn(Strict):
    """A target axis of a decomposition: a line, or a screw when ``pitch`` is given."""

    point: Vec3 = Field(default=_ORIGIN, description="a point on the axis (m)")
    direction: Vec3 = Field(description="axis direction (its sign is the intensity's reference)")
    pitch: Union[Finite, Literal["inf"], None] = Field(
        default=None,
        description='pitch λ (m); "inf" for a pure moment; omitted: the rule\'s own (0 for a '
        "force axis, inf for a moment axis)",
    )

    def axis(self) -> Union[Line, Screw]:
        """The axis as a :class:`~screwzmp.geometry.Line` (no pitch) or a
        :class:`~screwzmp.geometry.Screw` (``pitch`` in m, "inf" for a pure moment)."""
        if self.pitch is None:
            return Line(self.point, self.direction)
        lam = math.inf if self.pitch == "inf" else float(self.pitch)
        return Screw(self.direction, self.point, lam)


class DecomposeIn(WrenchIn):
    """Body of ``POST /api/decompose``: a wrench, the rule (seed 001 DEC1-3, Theorems 1-3,
    general) and the two target axes."""

    rule: Literal["DEC1", "DEC2", "DEC3", "theorem1", "theorem2", "theorem3", "general"]
    axes: list[AxisIn] = Field(min_length=2, max_length=2, description="the two target screws/axes")


class SensorIn(Strict):
    """One force sensor's reading (F, M in sensor axes) and its height ``dz`` above the sole."""

    force: Vec3 = Field(description="F (N) in sensor axes")
    moment: Vec3 = Field(description="M (N·m) about the sensor origin, sensor axes")
    dz: Finite = Field(default=0.0, description="sensor origin above the surface along its z (m)")


class SensorBatchIn(Strict):
    """Many readings of one force sensor: forces and moments (N, 3) and its height ``dz``."""

    forces: list[Vec3] = Field(min_length=1, max_length=200000)
    moments: list[Vec3] = Field(min_length=1, max_length=200000)
    dz: Finite = 0.0


class LayoutIn(Strict):
    """The three-sensor sole layout of seed 27: ``d1``, ``d2``, ``s`` (m, positive)."""

    d1: Finite = Field(default=HUMAN_LAYOUT.d1, gt=0)
    d2: Finite = Field(default=HUMAN_LAYOUT.d2, gt=0)
    s: Finite = Field(default=HUMAN_LAYOUT.s, gt=0)


class ThreeSensorsIn(Strict):
    """Body of the three-sensor ZMP: the vertical reactions R_A, R_B, R_C (N) and the layout."""

    R_A: Finite = Field(ge=0)
    R_B: Finite = Field(ge=0)
    R_C: Finite = Field(ge=0)
    layout: LayoutIn = Field(default_factory=LayoutIn)


class FootIn(Strict):
    """One foot in double support: its contact point and force (world, m and N)."""

    point: Vec3
    force: Vec3


class DoubleSupportIn(Strict):
    """Body of the double-support ZMP: the right and the left foot."""

    right: FootIn
    left: FootIn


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
@router.post("/api/screw")
def screw(body: WrenchIn):
    """The screw (axis point closest to the origin, unit direction along f, pitch λ; λ = ∞ is
    answered as ``pitch: null, pure_moment: true``), intensity v = |f|, pseudo-intensity v* of
    a pure moment, and the Plücker coordinates ``(m; f)`` about the world origin."""
    return _finite(_screw_dict(body.wrench()))


@router.post("/api/zmp")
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


@router.post("/api/zmp/contacts", max_body_size=MAX_BATCH_BODY, openapi_extra=json_body(ContactsIn))
async def zmp_contacts(request: Request):
    """Seed 002 (A), (B): the ZMP at height p_z from N forces and moments measured at points
    (up to 10,000 contacts; validated and computed in a worker process)."""
    return await run_heavy(request, "app.routes.geometry:zmp_contacts_task", await request.body())


def zmp_contacts_task(raw: bytes, progress=None) -> bytes:
    """Worker task of ``POST /api/zmp/contacts``: validate the JSON body ``raw``, return the
    JSON answer ``{zmp (3,), total_force (3,)}`` as bytes."""
    body = validate_json(ContactsIn, raw)
    P = np.array([c.point for c in body.contacts])
    F = np.array([c.force for c in body.contacts])
    T = np.array([c.moment for c in body.contacts])
    return _finite({"zmp": zmp_from_contacts(P, F, T, height=body.height), "total_force": F.sum(axis=0)}).body


@router.post("/api/zmp/double-support")
def zmp_double_support(body: DoubleSupportIn):
    """Seed 002's double-support formula (no contact moments, both feet at one height)."""
    return _finite({"zmp": double_support_zmp(body.right.point, body.right.force, body.left.point, body.left.force)})


@router.post("/api/zmp/sensor")
def zmp_sensor(body: SensorIn):
    """CoP of a 6-axis sensor / force plate in sensor axes: COPx = (−My − Fx·dz)/Fz,
    COPy = (Mx − Fy·dz)/Fz, COPz = −dz."""
    return _finite({"cop": sensor_cop(body.force, body.moment, dz=body.dz)})


@router.post("/api/zmp/sensor/batch", max_body_size=MAX_BATCH_BODY, openapi_extra=json_body(SensorBatchIn))
async def zmp_sensor_batch(request: Request):
    """Batch form of ``/api/zmp/sensor`` (up to 200,000 samples; validated and computed in a
    worker process); samples with |Fz| ≤ 1 N are ``null``."""
    return await run_heavy(request, "app.routes.geometry:zmp_sensor_batch_task", await request.body())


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


@router.post("/api/zmp/three-sensors")
def zmp_three_sensors(body: ThreeSensorsIn):
    """Seed 000 eq. 27.39: the ZMP (sole frame, origin at the nominal point 0) from the vertical
    forces of sensors A (heel, x = −d2), B and C (front, x = d1, y = ±s)."""
    L = SensorLayout(body.layout.d1, body.layout.d2, body.layout.s)
    return _finite({
        "zmp": three_sensor_zmp(body.R_A, body.R_B, body.R_C, L),
        "sensors": {"A": L.positions()[0], "B": L.positions()[1], "C": L.positions()[2]},
        "sole": SOLE,
    })


@router.post("/api/decompose")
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
    cop = rec.cop(dz=dz)
    out = {
        "n": len(rec),
        "rate_hz": rec.rate_hz,
        # a file name, never a path on the server
        "source": rec.source if rec.source in ("upload", "text") else pathlib.PurePath(rec.source).name,
        "time": None if rec.time is None else rec.time[::step],
        "cop": cop[::step, :2],
        "dz": dz,
    }
    if rec.cop_lab is not None:
        d = cop[:, :2] - rec.cop_lab
        out["cop_lab"] = rec.cop_lab[::step]
        out["max_difference"] = float(np.nanmax(np.abs(d))) if np.isfinite(d).any() else None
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
    return await run_heavy(request, "app.routes.geometry:recording_cop_task", (data, dz, step))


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
