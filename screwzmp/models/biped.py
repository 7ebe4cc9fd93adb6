"""The seed's bipeds as pinocchio models in the seed's joint numbering: :func:`load_biped`.

>>> b = load_biped("vukobratovic14")
>>> b.n, b.joint_names[:3], round(b.total_mass, 2)
(14, ('q1', 'q2', 'q3'), 70.53)

Every ``q``, ``v`` (= q̇), ``a`` (= q̈) and ``P`` vector of this API is in the seed's order
``q1 … qn`` (radians, rad/s, rad/s², N m); pinocchio's internal order differs for the 20-link
model (depth-first: 1-8, 15-20, 9-14) — use :meth:`Biped.to_pin_order` / :meth:`Biped.from_pin_order`.

The world, the reference posture and the signs of the angles
------------------------------------------------------------
World frame: origin O = joint q1, on the ground (z = 0) under the stance (right) ankle, x forward,
y to the left, z up; gravity ``(0, 0, −9.81)`` m/s². With all angles zero the mechanism stands
upright with both soles flat on the ground, the swing (left) foot 0.27 m to the left. Every link
frame is then the world turned by π about x (see :mod:`screwzmp.models.tables`), so a joint axis
``e~`` of the table points along ``R0 e~`` in the world: ``e~ = (0, 1, 0)`` is the world's −y,
``(0, −1, 0)`` is +y, ``(1, 0, 0)`` is +x, ``(0, 0, 1)`` is −z. A positive angle turns the child
link about that world axis (right-hand rule). Consequences, for the 14-link model:

====== ============================== ========= =======================================================
joint  role (``b.roles`` key)          world axis positive angle means
====== ============================== ========= =======================================================
q1     ``edge_frontal`` (unpowered)    +x        the whole body tips to its right (away from the swing leg)
q2     ``edge_sagittal`` (unpowered)   −y        the whole body tips backwards
q3     ``stance_ankle``                −y        shank leans back on the foot (plantar flexion)
q4     ``stance_knee``                 −y        knee flexion (thigh turns back on the shank)
q5     ``stance_hip``                  −y        pelvis turns back on the thigh (hip extension)
q6     ``swing_hip``                   +y        swing thigh swings backwards (hip extension)
q7     ``swing_knee``                  +y        knee flexion (shank swings back)
q8     ``swing_ankle``                 +y        toe down (plantar flexion)
q9     ``trunk_sagittal``              −y        trunk leans backwards
q10    ``trunk_frontal``               +x        trunk leans to its right
q11    ``right_shoulder``              +x        hanging right arm swings towards the midline (adduction)
q12    ``right_elbow``                 +x        right forearm swings towards the midline
q13    ``left_shoulder``               −x        hanging left arm swings towards the midline (mirror of q11)
q14    ``left_elbow``                  −x        left forearm swings towards the midline
====== ============================== ========= =======================================================

The 20-link model (Table 27.2, Fig. 27.22) splits the ankles, hips and trunk into single-DOF
joints joined by massless fictitious links:

====== ============================== ========= =====================================================
joint  role                            world axis positive angle means
====== ============================== ========= =====================================================
q1     ``edge_frontal`` (unpowered)    +x        whole body tips to its right
q2     ``edge_sagittal`` (unpowered)   −y        whole body tips backwards
q3     ``stance_ankle_frontal``        +x        shank tilts to its right (outwards) on the foot
q4     ``stance_ankle_sagittal``       −y        shank leans back (the ankle joint of the ZMP feedback)
q5     ``stance_knee``                 −y        knee flexion
q6     ``stance_hip_sagittal``         −y        hip extension (pelvis back on the thigh; q6 of Fig. 27.23)
q7     ``stance_hip_transverse``       −z        pelvis turns clockwise seen from above (axis
                                                 corrected from the printed (1,0,0), see the table)
q8     ``stance_hip_frontal``          +x        pelvis tilts on the stance thigh, swing side up
q9     ``swing_hip_frontal``           +x        swing leg swings out to the left (abduction)
q10    ``swing_hip_transverse``        −z        swing leg turns toe-in (clockwise seen from above)
q11    ``swing_hip_sagittal``          +y        swing thigh swings backwards (extension)
q12    ``swing_knee``                  +y        knee flexion
q13    ``swing_ankle_sagittal``        +y        toe down
q14    ``swing_ankle_frontal``         +x        swing foot rolls, outer (left) edge up
q15    ``trunk_sagittal``              −y        trunk leans backwards (disturbed by 0.2 rad in 27.3.3)
q16    ``trunk_frontal``               +x        trunk leans to its right
q17-20 arms                            ±x        as q11-q14 of the 14-link model
====== ============================== ========= =====================================================

``b.roles`` maps each role key to its seed joint number; ``b.joints`` has, per joint, the
words, the axis and whether it is powered. (These signs are checked by
``tests/test_models_biped.py``.)

Dynamics (seed eq. 27.27, ``P = H(q) q̈ + h(q, q̇)``)
---------------------------------------------------
The root is the ground: a fixed-base model whose first joint q1 hangs on the "universe" at O.
``P`` includes the unpowered joints q1, q2: their ``P`` is the moment that the rest of the
mechanism demands of the ground about the foot-edge axes (zero in a balanced gait with the ZMP
at O). ``H`` comes from ``pin.crba``, ``h`` from ``pin.nle``, ``P`` from ``pin.rnea``; the ground
wrench from the spatial force pinocchio's RNEA transmits through joint q1. External wrenches
(:class:`~screwzmp.models.external.ExternalWrench`) enter RNEA as ``fext``.

A :class:`Biped` is shared (``load_biped`` caches it); its pinocchio ``data`` is per thread, so the
app's threaded routes may use one model at once.
"""

from __future__ import annotations

import threading
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np
import pinocchio as pin

from screwzmp.constants import GRAVITY
from screwzmp.errors import InvalidInputError, ModelError
from screwzmp.geometry import Plane, Wrench
from screwzmp.geometry.frames import axis_rotation
from screwzmp.models.external import ExternalWrench, total_external
from screwzmp.models.multibody_zmp import multibody_zmp, multibody_zmp_many
from screwzmp.models.support import static_equilibrium, support_polygon
from screwzmp.models.tables import R0, BipedTable, read_table
from screwzmp.models.urdf import BIPED_NAMES, URDF_DIR, urdf_text

__all__ = ["BIPED_NAMES", "GRAVITY", "Biped", "load_biped"]



def _overflow(what: str, sample: int | None = None) -> InvalidInputError:
    where = "" if sample is None else f"sample {sample}: "
    return InvalidInputError(
        f"{where}the {what} overflows the range of floating-point numbers: the joint velocities, "
        "accelerations or external wrenches are far too large; use SI values of a realistic size "
        "(rad/s, rad/s², N)", **({} if sample is None else {"sample": sample}))


def _axis_words(v: np.ndarray) -> str:
    names = ["x", "y", "z"]
    k = int(np.argmax(np.abs(v)))
    return ("+" if v[k] > 0 else "−") + names[k]


class Biped:
    """One seed biped: table, URDF, pinocchio model, dynamics and ZMP in seed numbering.

    Build it with :func:`load_biped`. Attributes:

    * ``name``, ``table`` (:class:`~screwzmp.models.tables.BipedTable`), ``n`` (number of joints),
      ``joint_names`` (``("q1", …, "qn")``), ``link_names`` (``("link1", …)``),
    * ``model`` (``pin.Model``, fixed base) and ``data`` (a ``pin.Data`` of the calling thread),
    * ``urdf_path`` (``Path`` of the committed URDF), ``total_mass`` [kg],
    * ``sole`` (dict: ``length``, ``width``, ``heel``, ``toe``, ``thickness`` in m),
    * ``powered`` (bool (n,), False for the unpowered foot-edge joints q1, q2),
    * ``roles`` (dict role key → seed joint number), ``joints`` (list of dicts per joint),
    * ``gravity`` ((3,) m/s²).
    """

    def __init__(self, table: BipedTable, urdf_path: Path | None = None) -> None:
        self.table = table
        self.name = table.name
        self.n = table.n
        self.joint_names = tuple(f"q{k}" for k in range(1, self.n + 1))
        self.link_names = tuple(f"link{k}" for k in range(1, self.n + 1))
        if urdf_path is not None and Path(urdf_path).is_file():
            self.urdf_path = Path(urdf_path)
            self.model = pin.buildModelFromUrdf(str(self.urdf_path))
        else:  # an installed package without the repository's urdf/: build from the generator
            self.urdf_path = None
            self.model = pin.buildModelFromXML(urdf_text(table))
        self.model.gravity = pin.Motion(GRAVITY.copy(), np.zeros(3))
        self.gravity = GRAVITY.copy()
        m = self.model
        # seed joint k (0-based) -> pinocchio joint id / index in q, v
        self._jid = np.array([m.getJointId(name) for name in self.joint_names])
        if np.any(self._jid >= m.njoints) or m.nq != self.n or m.nv != self.n:
            raise ModelError(f"{self.name}: the URDF does not have the joints q1..q{self.n}")
        self._iq = np.array([m.joints[int(j)].idx_q for j in self._jid])
        self._iv = np.array([m.joints[int(j)].idx_v for j in self._jid])
        if not np.array_equal(self._iq, self._iv):  # pragma: no cover - revolute joints only
            raise ModelError(f"{self.name}: every joint must be a 1-DOF revolute joint")
        self.powered = np.array([lk.powered for lk in table.links])
        self.powered.setflags(write=False)
        self.roles = {lk.role: lk.id for lk in table.links}
        self.total_mass = float(sum(I.mass for I in m.inertias))
        self.sole = table.sole.as_dict()
        self._local = threading.local()
        # joint q1 and the universe: the ground wrench is data.f[q1] mapped to the world
        j1 = int(self._jid[0])
        if m.parents[j1] != 0:  # pragma: no cover
            raise ModelError(f"{self.name}: joint q1 must hang on the ground")
        self._j1 = j1
        self._M1 = m.jointPlacements[j1].copy()
        self._R1 = np.array(self._M1.rotation)      # q1 = 0: joint q1's frame in the world
        self._p1 = np.array(self._M1.translation)
        self._p1_zero = not np.any(self._p1)
        self._axis1 = np.asarray(table.link(1).axis, dtype=float)  # in joint 1's own frame
        self._frame_ids = {
            m.frames[i].name: i for i in range(m.nframes) if m.frames[i].type == pin.FrameType.BODY
        }

    # -- bookkeeping --------------------------------------------------------------------
    @property
    def data(self) -> pin.Data:
        """A pinocchio ``Data`` for the calling thread (created on first use)."""
        d = getattr(self._local, "data", None)
        if d is None:
            d = self._local.data = self.model.createData()
        return d

    def __repr__(self) -> str:
        return f"<Biped {self.name}: {self.n} joints, {self.total_mass:.2f} kg>"

    @cached_property
    def joints(self) -> list[dict]:
        """Per seed joint: name, role, words, parent/child link, axis (link frame and world in
        the reference posture), position in the reference posture [m], powered."""
        jpos, _ = self.table.reference_geometry()
        out = []
        for lk in self.table.links:
            p = int(self.table.parent[lk.id - 1])
            world_axis = R0 @ lk.axis
            out.append({
                "name": f"q{lk.id}",
                "number": lk.id,
                "role": lk.role,
                "description": lk.joint_text,
                "parent_link": "ground" if p == 0 else f"link{p}",
                "child_link": f"link{lk.id}",
                "axis": lk.axis.tolist(),
                "axis_world_reference": world_axis.tolist(),
                "axis_words": _axis_words(world_axis),
                "axis_as_printed": None if lk.axis_as_printed is None else lk.axis_as_printed.tolist(),
                "position_reference": jpos[lk.id - 1].tolist(),
                "powered": lk.powered,
            })
        return out

    @cached_property
    def links(self) -> list[dict]:
        """Per seed link: name, words, mass [kg], principal moments J [kg m²] about the mass
        centre (link frame), mass centre in the reference posture (world) [m], fictitious."""
        _, coms = self.table.reference_geometry()
        return [{
            "name": f"link{lk.id}",
            "number": lk.id,
            "description": lk.link_text,
            "mass": lk.mass,
            "inertia": lk.J.tolist(),
            "com_reference": coms[lk.id - 1].tolist(),
            "r": {str(j): v.tolist() for j, v in lk.r.items()},
            "fictitious": lk.fictitious,
        } for lk in self.table.links]

    def index(self, joint: str | int) -> int:
        """0-based position in the seed-ordered vectors of a joint given as ``"q15"``, ``15`` or
        a role key (``"trunk_sagittal"``)."""
        if isinstance(joint, (int, np.integer)) and not isinstance(joint, bool):
            k = int(joint)
        elif isinstance(joint, str) and joint in self.roles:
            k = self.roles[joint]
        elif isinstance(joint, str) and joint.startswith("q") and joint[1:].isdigit():
            k = int(joint[1:])
        else:
            raise ModelError(f"{self.name} has no joint {joint!r}; use q1..q{self.n} or a role: "
                             + ", ".join(self.roles), joint=str(joint))
        if not 1 <= k <= self.n:
            raise ModelError(f"{self.name} has joints q1..q{self.n}, not q{k}", joint=k)
        return k - 1

    def joint_id(self, joint: str | int) -> int:
        """Pinocchio joint id (index into ``model.joints``, ``data.oMi``, ``data.f``) of a seed
        joint given as ``"q5"``, ``5`` or a role key."""
        return int(self._jid[self.index(joint)])

    @property
    def joint_ids(self) -> np.ndarray:
        """Pinocchio joint ids of q1..qn, seed order, (n,) int."""
        return self._jid.copy()

    def _link_joint_id(self, link: str | int) -> int:
        """Pinocchio joint id that carries ``link`` (a link name, sole frame or seed number)."""
        if isinstance(link, (int, np.integer)) and not isinstance(link, bool):
            if not 1 <= int(link) <= self.n:
                raise ModelError(f"{self.name} has links 1..{self.n}, not {link}", link=int(link))
            return int(self._jid[int(link) - 1])
        fid = self._frame_ids.get(str(link))
        if fid is None or str(link) == "ground":
            raise ModelError(f"{self.name} has no link {link!r}; links are link1..link{self.n}, "
                             "stance_sole, swing_sole", link=str(link))
        return int(self.model.frames[fid].parentJoint)

    # -- state vectors ------------------------------------------------------------------
    def _vec(self, x: Any, what: str, batch: bool = True) -> np.ndarray:
        """``x`` as a finite float array (n,) or, if ``batch``, (N, n); else InvalidInputError."""
        try:
            a = np.asarray(x, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInputError(f"{what} must be a list of {self.n} numbers", value=repr(x)) from None
        ok_shape = a.ndim == 1 or (batch and a.ndim == 2)
        if not ok_shape or a.shape[-1] != self.n:
            got = a.shape[-1] if a.ndim >= 1 else 0
            raise InvalidInputError(
                f"{what} must have {self.n} numbers, one per joint q1..q{self.n} of {self.name} "
                f"(got {got})", expected=self.n, got=got, shape=list(a.shape))
        if not np.all(np.isfinite(a)):
            bad = np.argwhere(~np.isfinite(np.atleast_2d(a)))[0]
            raise InvalidInputError(
                f"{what} must contain finite numbers only; q{int(bad[-1]) + 1} is not",
                joint=f"q{int(bad[-1]) + 1}")
        return a

    def _state(self, q, v, a, batch: bool = False):
        q = self._vec(q, "q (joint angles, rad)", batch)
        v = self._vec(np.zeros_like(q) if v is None else v, "v (joint velocities, rad/s)", batch)
        a = self._vec(np.zeros_like(q) if a is None else a, "a (joint accelerations, rad/s²)", batch)
        if not (q.shape == v.shape == a.shape):
            raise InvalidInputError("q, v and a must have the same shape",
                                    q=list(q.shape), v=list(v.shape), a=list(a.shape))
        return q, v, a

    def to_pin_order(self, x: Any) -> np.ndarray:
        """Joint values (n,) or (N, n) in the seed's order → the same values in pinocchio's joint
        order (not a conversion to a pinocchio object, unlike ``Wrench.to_pin``)."""
        x = np.asarray(x, dtype=float)
        out = np.empty_like(x)
        out[..., self._iq] = x
        return out

    def from_pin_order(self, x: Any) -> np.ndarray:
        """Joint values (n,) or (N, n) in pinocchio's joint order → the seed's order."""
        return np.asarray(x, dtype=float)[..., self._iq]

    #: The earlier names of :meth:`to_pin_order` and :meth:`from_pin_order`.
    to_pin = to_pin_order
    from_pin = from_pin_order

    def neutral(self) -> np.ndarray:
        """The upright reference posture ``q = 0`` (n,)."""
        return np.zeros(self.n)

    # -- kinematics ---------------------------------------------------------------------
    def com(self, q: Any) -> np.ndarray:
        """Centre of mass of the whole mechanism [m], world: (n,) → (3,), (N, n) → (N, 3)."""
        q = self._vec(q, "q (joint angles, rad)")
        m, d = self.model, self.data
        if q.ndim == 1:
            return pin.centerOfMass(m, d, self.to_pin_order(q)).copy()
        qp = self.to_pin_order(q)
        return np.array([pin.centerOfMass(m, d, qi) for qi in qp])

    def link_placements(self, q: Any) -> dict[str, pin.SE3]:
        """World placement of every URDF link frame (``ground``, ``link1..n``, ``stance_sole``,
        ``swing_sole``) at ``q`` (n,): ``{name: pin.SE3}``. The URDF's visuals hang on these."""
        q = self._vec(q, "q (joint angles, rad)", batch=False)
        m, d = self.model, self.data
        pin.framesForwardKinematics(m, d, self.to_pin_order(q))
        return {name: d.oMf[fid].copy() for name, fid in self._frame_ids.items()}

    def joint_positions(self, q: Any) -> np.ndarray:
        """World positions of the joints q1..qn [m], seed order, (n, 3)."""
        q = self._vec(q, "q (joint angles, rad)", batch=False)
        m, d = self.model, self.data
        pin.forwardKinematics(m, d, self.to_pin_order(q))
        return np.array([d.oMi[int(j)].translation for j in self._jid])

    def joint_axes(self, q: Any) -> np.ndarray:
        """World unit axes of the joints q1..qn at ``q`` (n, 3), seed order."""
        q = self._vec(q, "q (joint angles, rad)", batch=False)
        m, d = self.model, self.data
        pin.forwardKinematics(m, d, self.to_pin_order(q))
        return np.array([d.oMi[int(j)].rotation @ lk.axis for j, lk in zip(self._jid, self.table.links)])

    # -- dynamics (seed eq. 27.27) ----------------------------------------------------------
    def mass_matrix(self, q: Any) -> np.ndarray:
        """Inertia matrix ``H(q)`` (n, n) of eq. 27.27, seed order, symmetric [kg m²]."""
        q = self._vec(q, "q (joint angles, rad)", batch=False)
        Hp = pin.crba(self.model, self.data, self.to_pin_order(q))
        Hp = np.triu(Hp) + np.triu(Hp, 1).T
        return Hp[np.ix_(self._iq, self._iq)]

    def bias(self, q: Any, v: Any) -> np.ndarray:
        """``h(q, q̇)`` (n,) of eq. 27.27: Coriolis, centrifugal and gravity torques [N m]."""
        q = self._vec(q, "q (joint angles, rad)", batch=False)
        v = self._vec(v, "v (joint velocities, rad/s)", batch=False)
        return self.from_pin_order(pin.nle(self.model, self.data, self.to_pin_order(q), self.to_pin_order(v)))

    def _fext(self, qp: np.ndarray, external: Iterable[ExternalWrench]) -> pin.StdVec_Force:
        """External wrenches as pinocchio's ``fext`` (per joint, local frames) at ``qp``."""
        m, d = self.model, self.data
        pin.forwardKinematics(m, d, qp)
        fext = pin.StdVec_Force()
        for _ in range(m.njoints):
            fext.append(pin.Force.Zero())
        for e in external:
            if not isinstance(e, ExternalWrench):
                raise InvalidInputError("external wrenches must be ExternalWrench(link, wrench) items",
                                        item=repr(e))
            jid = self._link_joint_id(e.link)
            fext[jid] = fext[jid] + d.oMi[jid].actInv(e.wrench.in_world().to_pin())
        return fext

    def inverse_dynamics(self, q: Any, v: Any = None, a: Any = None,
                         external: Sequence[ExternalWrench] | None = None) -> np.ndarray:
        """Joint torques ``P = H(q) q̈ + h(q, q̇)`` (seed eq. 27.27) [N m], seed order.

        ``q, v, a``: (n,) → (n,), or (N, n) → (N, n) along a trajectory (v, a default to zero).
        ``external``: wrenches on links (constant over a batch). ``P[0]``, ``P[1]`` are the
        unpowered foot-edge joints: the moments the mechanism demands of the ground.
        """
        q, v, a = self._state(q, v, a, batch=True)
        m, d = self.model, self.data
        if q.ndim == 1:
            qp = self.to_pin_order(q)
            if external:
                P = pin.rnea(m, d, qp, self.to_pin_order(v), self.to_pin_order(a), self._fext(qp, external))
            else:
                P = pin.rnea(m, d, qp, self.to_pin_order(v), self.to_pin_order(a))
            if not np.all(np.isfinite(P)):
                raise _overflow("joint torque P")
            return self.from_pin_order(P)
        Q, V, A = self.to_pin_order(q), self.to_pin_order(v), self.to_pin_order(a)
        out = np.empty_like(Q)
        for k in range(Q.shape[0]):
            if external:
                out[k] = pin.rnea(m, d, Q[k], V[k], A[k], self._fext(Q[k], external))
            else:
                out[k] = pin.rnea(m, d, Q[k], V[k], A[k])
        if not np.all(np.isfinite(out)):
            raise _overflow("joint torque P", int(np.argmax(~np.all(np.isfinite(out), axis=1))))
        return self.from_pin_order(out)

    # -- the ground wrench -----------------------------------------------------------------
    def _joint1_rotation(self, q1: np.ndarray) -> np.ndarray:
        """World rotation of joint q1's frame for angles ``q1`` (N,): (N, 3, 3) (Rodrigues)."""
        return self._M1.rotation @ axis_rotation(self._axis1, q1)

    def ground_wrench_many(self, q: Any, v: Any = None, a: Any = None,
                           external: Any = None) -> tuple[np.ndarray, np.ndarray]:
        """Ground wrench on the mechanism along a trajectory: (N, n) ×3 → ``(forces (N, 3),
        moments about O (N, 3))``, world frame.

        One ``pin.rnea`` per sample; the spatial force it transmits through joint q1
        (``data.f[q1]``, joint frame) is rotated to the world in one vectorised step.
        ``external``: a list of :class:`ExternalWrench` (constant, world) or a pair
        ``(forces (N, 3), moments about O (N, 3))`` of the total external wrench per sample;
        it is subtracted from the ground wrench (the ground need not supply it).
        """
        q, v, a = self._state(q, v, a, batch=True)
        q, v, a = np.atleast_2d(q), np.atleast_2d(v), np.atleast_2d(a)
        m, d = self.model, self.data
        Q, V, A = self.to_pin_order(q), self.to_pin_order(v), self.to_pin_order(a)
        N = Q.shape[0]
        F6 = np.empty((N, 6))
        j1 = self._j1
        f = d.f
        rnea = pin.rnea
        for k in range(N):
            rnea(m, d, Q[k], V[k], A[k])
            F6[k] = f[j1].vector
        R = self._joint1_rotation(q[:, 0])
        force = np.einsum("nij,nj->ni", R, F6[:, :3])
        moment = np.einsum("nij,nj->ni", R, F6[:, 3:])
        p1 = self._M1.translation
        if np.any(p1):
            moment += np.cross(p1, force)
        if external is not None:
            ef, em = self._external_arrays(external, N)
            force -= ef
            moment -= em
        ok = np.all(np.isfinite(force), axis=1) & np.all(np.isfinite(moment), axis=1)
        if not ok.all():
            raise _overflow("ground wrench", int(np.argmax(~ok)))
        return force, moment

    def _external_arrays(self, external: Any, N: int) -> tuple[np.ndarray, np.ndarray]:
        if isinstance(external, tuple) and len(external) == 2 and not isinstance(external[0], ExternalWrench):
            ef = np.asarray(external[0], dtype=float)
            em = np.asarray(external[1], dtype=float)
            for arr, what in ((ef, "external forces"), (em, "external moments")):
                if arr.shape not in ((N, 3), (3,)) or not np.all(np.isfinite(arr)):
                    raise InvalidInputError(f"{what} must be finite, shape (N, 3) or (3,)",
                                            shape=list(arr.shape))
            return np.broadcast_to(ef, (N, 3)), np.broadcast_to(em, (N, 3))
        ef, em = total_external(external)
        for e in external:
            self._link_joint_id(e.link)  # a wrong link name is an error even here
        return np.broadcast_to(ef, (N, 3)), np.broadcast_to(em, (N, 3))

    def ground_wrench_pin(self, qp: np.ndarray, vp: np.ndarray, ap: np.ndarray,
                          data: pin.Data | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The ground wrench for a state in *pinocchio's* order, unchecked: ``(force (3,),
        moment about O (3,))``, world frame. The same route as :meth:`ground_wrench` (which
        calls it): ``pin.rnea``, then the spatial force through joint q1 mapped to the world.
        For inner loops (the control simulation); ``data`` defaults to the thread's."""
        d = self.data if data is None else data
        pin.rnea(self.model, d, qp, vp, ap)
        return self._joint1_force_to_world(d.f[self._j1].vector, float(qp[self._iq[0]]))

    def _joint1_force_to_world(self, f6: np.ndarray, q1: float) -> tuple[np.ndarray, np.ndarray]:
        """``[f; τ]`` transmitted through joint q1 (its frame, moment about q1) → world force
        and moment about O."""
        R = self._R1 if q1 == 0.0 else self._joint1_rotation(np.array([q1]))[0]
        fm = R @ f6.reshape(2, 3).T           # (3, 2): force and moment columns
        force, moment = fm[:, 0], fm[:, 1]
        if not self._p1_zero:
            moment = moment + np.cross(self._p1, force)
        return force, moment

    def ground_wrench(self, q: Any, v: Any = None, a: Any = None,
                      external: Sequence[ExternalWrench] | None = None) -> Wrench:
        """The wrench the ground exerts on the mechanism (world frame, moment about O).

        Route of pinocchio's RNEA: the spatial force transmitted from the ground ("universe")
        through joint q1, i.e. minus the gravito-inertial wrench of seed eq. 27.2 minus the
        external wrenches. (The seed's own sum over links is
        :func:`screwzmp.models.link_sum.gravito_inertial_wrench`; the tests hold both equal.)
        """
        q, v, a = self._state(q, v, a)
        m, d = self.model, self.data
        qp = self.to_pin_order(q)
        if external:
            pin.rnea(m, d, qp, self.to_pin_order(v), self.to_pin_order(a), self._fext(qp, external))
        else:
            pin.rnea(m, d, qp, self.to_pin_order(v), self.to_pin_order(a))
        # [f; τ] in joint q1's frame, moment about joint q1
        force, moment = self._joint1_force_to_world(d.f[self._j1].vector, float(q[0]))
        if not (np.all(np.isfinite(force)) and np.all(np.isfinite(moment))):
            raise _overflow("ground wrench")
        return Wrench(force, moment)

    # -- ZMP, support -----------------------------------------------------------------------
    def zmp(self, q: Any, v: Any = None, a: Any = None, ground: Plane | None = None,
            external: Sequence[ExternalWrench] | None = None, support: Any = "single",
            swing_sole: Any = None):
        """The ZMP of the mechanism in motion (seed eqs. 27.2-27.7) and its support analysis.

        Returns a :class:`~screwzmp.models.multibody_zmp.ZmpResult` (``.zmp`` (3,),
        ``.ground_wrench``, ``.cop``, ``.inside``, ``.margin``, ``.unbalanced_moment``, …).
        ``support``: ``"single"`` (the stance sole), ``"double"`` (convex hull of both soles,
        the swing sole placed by ``q`` or by ``swing_sole``), or a
        :class:`~screwzmp.models.support.SupportPolygon`.
        """
        return multibody_zmp(self, q, v, a, ground=ground, external=external,
                             support=support, swing_sole=swing_sole)

    def zmp_many(self, q: Any, v: Any = None, a: Any = None, ground: Plane | None = None,
                 external: Any = None, support: Any = "single", swing_sole: Any = None):
        """Batch ZMP along a trajectory (N, n) → :class:`~screwzmp.models.multibody_zmp.ZmpBatch`
        (``support``: "single", "double" with ``swing_sole`` = (x, y, yaw), or a polygon)."""
        return multibody_zmp_many(self, q, v, a, ground=ground, external=external, support=support,
                                  swing_sole=swing_sole)

    def support_polygon(self, q: Any = None, mode: str = "single", swing_sole: Any = None):
        """The support polygon (see :func:`screwzmp.models.support.support_polygon`)."""
        return support_polygon(self, q, mode=mode, swing_sole=swing_sole)

    def static_equilibrium(self, q: Any, mode: str = "single", swing_sole: Any = None):
        """Static balance of a frozen posture: is the CoM's vertical projection inside the
        support polygon? (see :func:`screwzmp.models.support.static_equilibrium`)."""
        return static_equilibrium(self, q, mode=mode, swing_sole=swing_sole)

    # -- URDF, meshes ---------------------------------------------------------------------
    def urdf(self):
        """The model as a ``yourdfpy.URDF`` (validated, with its visual meshes via trimesh)."""
        import io

        import yourdfpy

        if self.urdf_path is not None:
            u = yourdfpy.URDF.load(str(self.urdf_path))
        else:
            u = yourdfpy.URDF.load(io.StringIO(urdf_text(self.table)))
        if not u.validate():
            raise ModelError(f"{self.name}: the URDF does not validate")
        return u

    def trimesh_scene(self, q: Any = None):
        """A ``trimesh.Scene`` of the visual figure in posture ``q`` (default upright)."""
        u = self.urdf()
        q = self.neutral() if q is None else self._vec(q, "q (joint angles, rad)", batch=False)
        u.update_cfg({name: float(x) for name, x in zip(self.joint_names, q)})
        return u.scene


@lru_cache(maxsize=None)
def load_biped(name: str) -> Biped:
    """The biped ``name`` (one of :data:`BIPED_NAMES`), cached. Unknown name → ModelError."""
    if name not in BIPED_NAMES:
        raise ModelError(f"there is no biped model called {name!r}; known models: "
                         + ", ".join(BIPED_NAMES), name=str(name), known=list(BIPED_NAMES))
    return Biped(read_table(name), URDF_DIR / f"{name}.urdf")
