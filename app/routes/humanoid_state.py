"""Request bodies and answers of the real humanoids (Talos, G1) for the model routes.

The routes themselves are those of :mod:`app.routes.models` (``GET /api/models``,
``GET /api/models/{name}``, ``GET /api/models/{name}/urdf``, ``POST /api/models/{name}/zmp``):
they dispatch here when ``name`` is a humanoid of :data:`screwzmp.humanoids.HUMANOIDS`. The
state is given **by joint name** (radians; joints left out keep the reference posture, Talos'
``half_sitting``), with the base pose (default: as in the reference, lowered onto the floor) and
optionally joint rates, base velocity and acceleration in world axes, pushes, and the contact.
"""

from __future__ import annotations

import numpy as np

from screwzmp.humanoids import load_humanoid

from ..schemas import HumanoidStateIn

__all__ = ["HumanoidStateIn", "humanoid_summary", "humanoid_zmp_answer"]


def humanoid_summary(name: str) -> dict:
    """The line of humanoid ``name`` in ``GET /api/models``: title, joint count and names,
    ``nq``, ``nv``, total mass (kg) and its URL."""
    h = load_humanoid(name)
    return {"name": name, "kind": "humanoid", "title": h.spec.title, "n": len(h.joint_names),
            "nq": h.nq, "nv": h.nv, "joint_names": list(h.joint_names), "total_mass": h.total_mass,
            "url": f"/api/models/{name}"}


def humanoid_zmp_answer(name: str, body: HumanoidStateIn) -> dict:
    """The ZMP of the humanoid in the state of ``body``: both routes' ground wrench, the ZMP,
    the CoP or imaginary ZMP against the support polygon, margin, unbalanced moment, joint
    torques by name, and the configuration q that was used."""
    from screwzmp.models import push

    h = load_humanoid(name)
    b = body.base
    q = h.configuration(body.joints, b.position, b.rpy, b.quaternion)
    v = h.velocity(body.velocities, body.base_velocity.linear, body.base_velocity.angular, q=q)
    a = h.acceleration(body.accelerations, body.base_acceleration.linear,
                       body.base_acceleration.angular, q=q, v=v)
    ext = [push(p.link, p.force, p.point) for p in body.pushes] or None
    r = h.zmp(q, v, a, contact=body.contact, external=ext)
    w2 = h.ground_wrench_centroidal(q, v, a, external=ext)
    tau = r.torques
    asm = r.assessment
    poly = r.support
    return {
        "model": name,
        "zmp": r.zmp, "inside": asm.inside, "izmp": asm.izmp, "cop": asm.cop,
        "margin": asm.margin, "distance_outside": asm.distance_outside,
        "unbalanced_moment": asm.unbalanced_moment,
        "unbalanced_moment_vector": asm.unbalanced_moment_vector,
        "ground_wrench": {"force": r.ground_wrench.force, "moment": r.ground_wrench.moment,
                          "about": [0.0, 0.0, 0.0], "route": "pin.rnea, base wrench"},
        "ground_wrench_centroidal": {"force": w2.force, "moment": w2.moment, "about": [0.0, 0.0, 0.0],
                                     "route": "rate of centroidal momentum − gravity"},
        "normal_force": r.normal_force, "com": r.com,
        "support": poly.as_dict(), "soles_on_ground": h.soles_on_ground(q),
        "joint_torques": {n: float(tau[h._jv[n]]) for n in h.joint_names},
        "q": q, "state": "q = (base position, base quaternion x y z w, joints in joint_names order)",
        "joint_names": list(h.joint_names),
    }


def as_arrays(d: dict) -> dict:
    return {k: (np.asarray(v).tolist() if isinstance(v, np.ndarray) else v) for k, v in d.items()}
