"""Biped model routes: the seed's two mechanisms, their dynamics and the ZMP of their motion.

* ``GET  /api/models`` — the models (name, title, joints, mass, sole).
* ``GET  /api/models/{name}`` — joints (name, role, parent link, axis, position in the upright
  reference posture), links (mass, inertia), total mass, sole size, topology MS.
* ``GET  /api/models/{name}/urdf`` — the URDF text.
* ``POST /api/models/{name}/zmp`` — ``{"q", "v", "a"}`` (seed numbering q1..qn, radians, rad/s,
  rad/s²) with optional external wrenches and support → the ZMP, the ground wrench, the CoP or
  the imaginary ZMP, the balance margin and the unbalanced moment.
* ``POST /api/models/{name}/zmp/trajectory`` — the same along N samples (arrays (N, n)).
* ``POST /api/models/{name}/dynamics`` — ``P = H q̈ + h`` (seed eq. 27.27), ``H``, ``h``.
* ``POST /api/models/{name}/static`` — static balance of a posture (CoM projection in the polygon).

Real humanoids (Talos, Unitree G1 from example-robot-data) are listed beside the seed's bipeds;
``GET /api/models/{name}``, ``.../urdf`` and ``POST .../zmp`` take them too, with the state by
joint name (see :mod:`app.routes.humanoid_state`).

Units SI; world frame: origin on the ground under the stance (right) ankle, x forward, y left,
z up. Wrong lengths, NaN, unknown models or links answer 422 with a sentence.
"""

from __future__ import annotations

from typing import Union

import numpy as np
from fastapi import APIRouter, Request
from fastapi.responses import Response

from screwzmp.geometry import Plane
from screwzmp.humanoids import HUMANOIDS, load_humanoid
from screwzmp.models import BIPED_NAMES, load_biped
from screwzmp.models.support import static_equilibrium

from ..heavy import json_body, run_heavy, validate_json
from ..jsonresp import NumpyJSONResponse
from ..routes.humanoid_state import humanoid_summary, humanoid_zmp_answer
from ..schemas import (
    DynamicsOut,
    HumanoidStateIn,
    ModelOut,
    ModelsOut,
    ModelZmpOut,
    PostureIn,
    StateIn,
    StaticOut,
    TrajectoryIn,
    ZmpStateIn,
)

router = APIRouter(tags=["models"])


def _array(x, b, what):
    """A ragged list of lists becomes a clear 422 instead of a numpy error."""
    if x is None:
        return None
    lengths = {len(r) for r in x}
    if len(lengths) != 1:
        from screwzmp.errors import InvalidInputError

        raise InvalidInputError(f"every row of {what} must have {b.n} numbers (one per joint)",
                                row_lengths=sorted(lengths))
    return np.asarray(x, dtype=float)


@router.get("/api/models", responses={200: {"model": ModelsOut}})
def list_models():
    """The seed's biped models (kind "biped") and the real humanoids (kind "humanoid")."""
    out = []
    for name in BIPED_NAMES:
        b = load_biped(name)
        out.append({"name": name, "kind": "biped", "title": b.table.title, "n": b.n,
                    "joint_names": list(b.joint_names),
                    "total_mass": b.total_mass, "sole": b.sole, "roles": b.roles,
                    "url": f"/api/models/{name}"})
    out += [humanoid_summary(name) for name in HUMANOIDS]
    return NumpyJSONResponse({"models": out})


def describe_biped(b) -> dict:
    """Everything a client needs to know of the seed biped ``b``, as plain data (the
    ``GET /api/models/{name}`` answer; was ``Biped.describe()``): joints, links, mass (kg), sole
    (m), the seed's link masses ``ms``, roles, powered joints, gravity (m/s²), its URDF and frames."""
    return {
        "name": b.name,
        "title": b.table.title,
        "source": b.table.source,
        "n": b.n,
        "joint_names": list(b.joint_names),
        "joints": b.joints,
        "links": b.links,
        "total_mass": b.total_mass,
        "sole": b.sole,
        "ms": [list(r) for r in b.table.ms],
        "roles": dict(b.roles),
        "powered": b.powered.tolist(),
        "gravity": b.gravity.tolist(),
        "urdf": f"urdf/{b.name}.urdf",
        "frames": "world: origin under the stance (right) ankle, x forward, y left, z up; "
                  "link frames: world turned by pi about x in the upright posture",
    }


def describe_humanoid(h) -> dict:
    """The humanoid ``h`` as plain data (the ``GET /api/models/{name}`` answer for a robot; was
    ``Humanoid.describe()``): name, title, source, nq, nv, total mass (kg), joints and their
    limits, the reference posture, the soles' contact patches (m, in each sole's frame)."""
    ref = h.reference
    return {
        "name": h.name, "title": h.spec.title, "kind": "humanoid",
        "source": h.spec.source, "nq": h.nq, "nv": h.nv,
        "total_mass": h.total_mass,
        "joint_names": list(h.joint_names),
        "limits": {k: list(v) for k, v in h.limits.items()},
        "reference": {"name": h.spec.posture or "neutral",
                      "joints": h.joint_values(ref),
                      "base_position": ref[:3].tolist(),
                      "base_quaternion": ref[3:7].tolist()},
        "soles": {s: {"frame": h.spec.soles[s][0],
                      "patch": h.sole_patches[s][:, :2].tolist()} for s in ("left", "right")},
        "state": "q = (base position, base quaternion x y z w, joints in joint_names order)",
    }


@router.get("/api/models/{name}", responses={200: {"model": ModelOut}})
def get_model(name: str):
    """Joints, links, mass, sole and topology of one model (a humanoid: joint names and
    limits, reference posture, sole contact patches)."""
    if name in HUMANOIDS:
        return NumpyJSONResponse(describe_humanoid(load_humanoid(name)))
    return NumpyJSONResponse(describe_biped(load_biped(name)))


@router.get("/api/models/{name}/urdf", response_class=Response)
def get_urdf(name: str) -> Response:
    """The model's URDF (generated from the seed table; a humanoid's as example-robot-data
    ships it)."""
    from screwzmp.models.urdf import urdf_text

    if name in HUMANOIDS:
        return Response(load_humanoid(name).source_urdf.read_text(), media_type="application/xml")
    b = load_biped(name)
    return Response(urdf_text(b.table), media_type="application/xml")


@router.post("/api/models/{name}/zmp", response_model=ModelZmpOut)
def model_zmp(name: str, body: Union[ZmpStateIn, HumanoidStateIn]):
    """The ZMP of the mechanism in the state (q, v, a) (seed eqs. 27.2-27.7) and its support
    analysis: inside → CoP = ZMP; outside → imaginary ZMP, CoP on the nearest edge,
    unbalanced moment R_z·d. A seed biped takes ``{"q", "v", "a"}`` in seed numbering; a
    humanoid (Talos, G1) takes ``{"joints": {name: rad}, "base": {...}, ...}``."""
    from screwzmp.errors import InvalidInputError

    if name in HUMANOIDS:
        if not isinstance(body, HumanoidStateIn):
            raise InvalidInputError(f"{name} is a humanoid: give its state by joint name, "
                                    '{"joints": {"leg_left_4_joint": 0.9}, "base": {...}}')
        return NumpyJSONResponse(humanoid_zmp_answer(name, body))
    if not isinstance(body, ZmpStateIn):
        raise InvalidInputError(f"{name} is a seed biped: give its state as "
                                '{"q": [q1, ..., qn]} in seed numbering (radians)')
    b = load_biped(name)
    ground = None if body.ground is None else Plane(body.ground.point, body.ground.normal)
    r = b.zmp(body.q, body.v, body.a, ground=ground,
              external=[e.external() for e in body.external] or None,
              support=body.support.mode, swing_sole=body.support.swing_sole)
    out = r.as_dict()
    out["model"] = name
    return NumpyJSONResponse(out)


@router.post("/api/models/{name}/zmp/trajectory", max_body_size=32 * 1024 * 1024,
             openapi_extra=json_body(TrajectoryIn))
async def model_zmp_trajectory(name: str, request: Request):
    """ZMPs along a trajectory ((N, n) arrays, N ≤ 20,000) judged against one support polygon;
    samples without a ZMP (the ground would pull) are null with valid = false. Validated and
    computed in a worker process."""
    return await run_heavy(request, f"{__name__}:zmp_trajectory_task", (name, await request.body()))


def zmp_trajectory_task(args, progress=None) -> bytes:
    """Worker task of the trajectory ZMP: ``args = (model name, raw JSON body)``; returns the
    JSON answer (the ZMP (N, 3) and its assessment per sample) as bytes."""
    name, raw = args
    rows = (None, 20000, [[0.0]])
    body = validate_json(TrajectoryIn, raw, arrays={"q": rows, "v": rows, "a": rows})
    b = load_biped(name)
    Q = _array(body.q, b, "q")
    r = b.zmp_many(Q, _array(body.v, b, "v"), _array(body.a, b, "a"), support=body.support.mode,
                   swing_sole=body.support.swing_sole)
    return NumpyJSONResponse({"model": name, "zmp": r.zmp, "valid": r.valid, "normal_force": r.normal_force,
            "forces": r.forces, "moments": r.moments, "margin": r.margin, "inside": r.inside,
            "cop": r.cop, "unbalanced_moment": r.unbalanced_moment,
            "support": r.support.as_dict() if r.support is not None else None}).body


@router.post("/api/models/{name}/dynamics", responses={200: {"model": DynamicsOut}})
def model_dynamics(name: str, body: StateIn):
    """Seed eq. 27.27: P = H(q) q̈ + h(q, q̇) in the seed numbering (P[0:2]: unpowered joints)."""
    b = load_biped(name)
    ext = [e.external() for e in body.external] or None
    P = b.inverse_dynamics(body.q, body.v, body.a, external=ext)
    v = np.zeros(b.n) if body.v is None else body.v
    w = b.ground_wrench(body.q, body.v, body.a, external=ext)
    return NumpyJSONResponse({"model": name, "P": P, "H": b.mass_matrix(body.q), "h": b.bias(body.q, v),
            "powered": b.powered, "unpowered_torques": P[~b.powered],
            "ground_wrench": {"force": w.force, "moment": w.moment}})


@router.post("/api/models/{name}/static", responses={200: {"model": StaticOut}})
def model_static(name: str, body: PostureIn):
    """Static balance of a frozen posture: the CoM's vertical projection in the support polygon."""
    b = load_biped(name)
    s = static_equilibrium(b, body.q, mode=body.support.mode, swing_sole=body.support.swing_sole)
    out = s.as_dict()
    out["model"] = name
    return NumpyJSONResponse(out)
