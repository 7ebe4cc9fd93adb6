"""After the tip: the 20-link biped rotating about an edge of its stance sole (seed 000,
Figs. 27.3b, 27.4; ``stop_on_tip=False`` of the half-step simulation).

When the ZMP reaches an edge, the flat-foot contact can no longer supply the moment the motion
needs, and the whole mechanism starts to turn about that edge. The model here is the plant of
:mod:`~screwzmp.control.plant` with one more, unpowered, joint: a hinge along the edge line on
the ground (heel or toe: the sagittal foot-edge joint q2, axis −y, moved from O to the edge;
the outer or inner edge: the frontal one, q1, axis +x). Its angle φ (rad, the foot's rotation
about the edge, seed sign of q2 / q1) starts at 0 with φ̇ = 0 at the tip instant; the eight
actuated joints, their motors and the controller go on unchanged (the controller does not
know that the foot turns; it reads the sensors as before).

The hinge is unilateral: the ground can only push. The edge phase ends when

* φ comes back to 0 — the foot lands flat again (the simulation applies a plastic impact
  through the hinge, :func:`screwzmp.control.simulation._plastic_landing`, and goes on with the
  flat-foot model);
* the centre of pressure reaches an end of the edge — the foot would turn about a corner;
* |φ| exceeds :data:`FALL_ANGLE` — the biped is falling;
* the normal force is no longer positive — the foot leaves the ground;
* or the half-step ends.

The ground wrench is the force that pinocchio's RNEA transmits through the hinge (the same route
as the flat-foot model's ground wrench through q1, :meth:`screwzmp.models.biped.Biped.
ground_wrench_pin`); its ZMP lies on the edge line (the hinge transmits no moment about its
axis), i.e. the centre of pressure sits on the edge, as it must.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pinocchio as pin

from screwzmp.control.plant import ACTUATED, HalfStepPlant
from screwzmp.errors import ModelError

__all__ = ["EDGE_JOINT", "FALL_ANGLE", "EdgePlant", "edge_plant"]

#: |φ| (rad) beyond which the biped is taken to be falling (20°)
FALL_ANGLE = 0.35
#: the foot-edge joint of each edge, and the sign of φ that lifts the rest of the sole
EDGE_JOINT = {"heel": ("q2", +1), "toe": ("q2", -1),
              "outer (right) edge": ("q1", +1), "inner (left) edge": ("q1", -1)}


@dataclass(frozen=True, eq=False)
class EdgePlant:
    """The plant rotating about ``edge``: ``rmodel`` (9 joints: the hinge first, then the eight
    actuated ones in the order of ``base.joints``), ``point`` (3,) a point of the edge line
    (world, on the ground), ``lift_sign`` the sign of φ that lifts the sole off the ground.
    State ``y = (φ, q (8), φ̇, q̇ (8), i (8))`` (26,)."""

    base: HalfStepPlant
    rmodel: pin.Model
    edge: str
    joint: str
    lift_sign: int
    point: np.ndarray
    placement: pin.SE3          # the hinge's frame at φ = 0 (world)
    axis_local: np.ndarray

    def new_data(self) -> pin.Data:
        """A fresh pinocchio ``Data`` for the tipping model (one per thread)."""
        return self.rmodel.createData()

    def derivative_bu(self, data: pin.Data, y: np.ndarray, bu: np.ndarray) -> np.ndarray:
        """ẏ (26,) with ``b3 u`` (8,) held (the hinge is unpowered: zero torque)."""
        w = self.base.W @ y[10:]
        tau = np.concatenate(((0.0,), w[:8]))
        a = pin.aba(self.rmodel, data, y[:9], y[9:18], tau)
        return np.concatenate((y[9:18], a, w[8:] + bu))

    def measure(self, data: pin.Data, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(accelerations (9,), motor torques P (8,)) at state ``y``."""
        w = self.base.W @ y[10:]
        a = pin.aba(self.rmodel, data, y[:9], y[9:18],
                    np.concatenate(((0.0,), w[:8]))).copy()
        return a, w[:8] - self.base.Jm * a[1:]

    def ground_wrench(self, data: pin.Data, y: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(force (3,), moment about O (3,)) world: the wrench the ground exerts through the hinge."""
        pin.rnea(self.rmodel, data, y[:9], y[9:18], a)
        f6 = data.f[1].vector
        R = self.placement.rotation @ pin.exp3(self.axis_local * float(y[0]))
        force = R @ f6[:3]
        moment = R @ f6[3:] + np.cross(self.placement.translation, force)
        return force, moment

    def flat_state(self, x: np.ndarray) -> np.ndarray:
        """The edge state at the tip instant from the flat-foot state ``x`` (24,): φ = φ̇ = 0."""
        n = self.base.n
        return np.concatenate(((0.0,), x[:n], (0.0,), x[n:]))


@lru_cache(maxsize=16)
def _edge_plant(base: HalfStepPlant, edge: str) -> EdgePlant:
    if edge not in EDGE_JOINT:
        raise ModelError(f"no rotation model for the {edge}", edge=edge)
    joint, sign = EDGE_JOINT[edge]
    b = base.biped
    m = b.model
    keep = set(ACTUATED) | {joint}
    lock_ids = [m.getJointId(f"q{k + 1}") for k in range(b.n) if f"q{k + 1}" not in keep]
    rm = pin.buildReducedModel(m, lock_ids, base.q_locked)
    rm.gravity = m.gravity
    je = rm.getJointId(joint)
    if je != 1 or rm.parents[je] != 0 or rm.joints[je].idx_v != 0:  # pragma: no cover
        raise ModelError("the hinge must be the root joint of the edge model")
    order = [rm.names[j] for j in range(2, rm.njoints)]
    if sorted(order, key=lambda j: rm.joints[rm.getJointId(j)].idx_v) != list(base.joints):
        raise ModelError("unexpected edge-model layout")  # pragma: no cover
    sole = b.sole
    point = {"heel": (-sole["heel"], 0.0, 0.0), "toe": (sole["toe"], 0.0, 0.0),
             "outer (right) edge": (0.0, -0.5 * sole["width"], 0.0),
             "inner (left) edge": (0.0, 0.5 * sole["width"], 0.0)}[edge]
    e = np.array(point)
    P = rm.jointPlacements[je].copy()
    if np.linalg.norm(P.translation) > 1e-3:  # pragma: no cover - q1, q2 sit at O (q2 0.2 mm up)
        raise ModelError("the foot-edge joints must sit at O")
    # move the hinge's frame onto the edge line on the ground, keep what it carries in place
    new = pin.SE3(P.rotation, e)
    old_in_new = new.inverse() * P
    rm.jointPlacements[je] = new
    rm.inertias[je] = old_in_new.act(rm.inertias[je])
    for j in range(1, rm.njoints):
        if rm.parents[j] == je:
            rm.jointPlacements[j] = old_in_new * rm.jointPlacements[j]
    for f in rm.frames:
        if f.parentJoint == je:
            f.placement = old_in_new * f.placement
    rm.armature = np.concatenate(((0.0,), base.Jm))
    axis_local = np.asarray(b.table.link(int(joint[1:])).axis, float)
    return EdgePlant(base, rm, edge, joint, sign, e, new, axis_local)


def edge_plant(base: HalfStepPlant, edge: str) -> EdgePlant:
    """The plant ``base`` rotating about ``edge`` (a key of :data:`EDGE_JOINT`), cached."""
    return _edge_plant(base, edge)
