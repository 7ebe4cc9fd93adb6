"""A real humanoid (a URDF with a free-flyer base and two sole frames) and the ZMP of its motion.

>>> h = load_humanoid("talos")
>>> h.nq, h.nv, round(h.total_mass, 1)
(39, 38, 90.3)

**State.** Pinocchio's free-flyer convention: ``q = (base position (3), base quaternion
(x, y, z, w), joint angles)`` (``nq``), ``v = (base linear, base angular velocity in the base
frame, joint velocities)`` (``nv``), ``a`` likewise. :meth:`Humanoid.configuration` builds ``q``
from joint angles *by name* (missing joints keep the reference posture, e.g. Talos' SRDF
``half_sitting``) and a base pose; :meth:`Humanoid.velocity` builds ``v``/``a`` from joint rates
by name and a base twist in **world** axes (converted to pinocchio's base-frame convention).

**Ground wrench, two routes** (what the ground must supply so the motion happens; world frame,
moment about the world origin O; seed 000 eq. 27.2 with the ground as the only other body):

1. RNEA: with a free-flyer base, the first six entries of ``pin.rnea(q, v, a)`` are the spatial
   force the base joint would have to transmit, in the base frame ``[f; τ]`` — for a robot
   that only touches the ground, exactly the ground wrench. Mapped to the world by the base
   placement's dual action (``SE3.act`` on a ``pin.Force``).
2. Centroidal momentum: ``ḣ_G = (ṗ; k̇_G)`` from ``pin.computeCentroidalMomentumTimeVariation``
   and Newton-Euler about the CoM: ``f = ṗ − m g``, ``m_G = k̇_G``, moved to O:
   ``m_O = m_G + c × f``.

The ZMP is then seed 001's construction and eq. 15 on the floor z = 0
(:func:`screwzmp.models.multibody_zmp`, the same function as for the seed's bipeds).

**Support polygon from the soles' contact geometry.** Each foot link's collision geometry
(meshes' vertices, spheres' lowest points, boxes' corners) is expressed in its sole frame; the
points within 5 mm of the lowest form the contact patch, whose convex hull is the sole polygon
(Talos: 0.21 m × 0.124 m; G1: 0.17 m × 0.06 m between its four contact spheres). In a posture, a
sole is *on the ground* when all its patch points lie within ``tol`` of z = 0; the support
polygon is the convex hull of the soles on the ground (one: single support, two: double).
Against it, :func:`screwzmp.models.support.assess` gives the CoP or the imaginary ZMP, the
balance margin and the unbalanced moment (seed 000, 27.1.2-27.1.3).
"""

from __future__ import annotations

import functools
import hashlib
import pathlib
import tempfile
import threading
from typing import Any, Mapping, Sequence

import numpy as np
import pinocchio as pin

from screwzmp.checks import finite_array
from screwzmp.constants import GRAVITY
from screwzmp.errors import InvalidInputError, ModelError
from screwzmp.geometry import Plane, Wrench
from screwzmp.humanoids.robots import HUMANOIDS, HumanoidSpec, robots_dir
from screwzmp.models.external import ExternalWrench
from screwzmp.models.support import SupportPolygon, convex_polygon

__all__ = ["GRAVITY", "SOLE_LAYER", "Humanoid", "load_humanoid", "load_urdf_humanoid", "rpy_quaternion"]

#: Contact-patch thickness: collision points within this of the lowest one touch the ground (m).
SOLE_LAYER = 0.005
_SIDES = ("left", "right")


def rpy_quaternion(rpy: Any) -> np.ndarray:
    """Roll-pitch-yaw (rad; R = Rz(yaw) Ry(pitch) Rx(roll)) → quaternion (x, y, z, w)."""
    r = np.asarray(rpy, dtype=float)
    if r.shape != (3,) or not np.all(np.isfinite(r)):
        raise InvalidInputError("a base orientation rpy is 3 finite angles (rad)", rpy=np.asarray(rpy).tolist())
    return pin.Quaternion(pin.rpy.rpyToMatrix(*r)).coeffs().copy()


def _quat_matrices(qx: np.ndarray) -> np.ndarray:
    """(N, 4) quaternions (x, y, z, w), normalised → (N, 3, 3) rotation matrices."""
    x, y, z, w = (qx / np.linalg.norm(qx, axis=1, keepdims=True)).T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], axis=1)


class Humanoid:
    """One humanoid of example-robot-data as a pinocchio free-flyer model (see module doc)."""

    def __init__(self, spec: HumanoidSpec) -> None:
        self.spec = spec
        self.name = spec.name
        self.source_urdf = _data_path(spec.urdf)
        if not self.source_urdf.is_file():
            where = "" if pathlib.Path(spec.urdf).is_absolute() else " from example-robot-data"
            raise ModelError(f"the URDF of {spec.name} is missing{where}: {self.source_urdf}",
                             path=str(self.source_urdf))
        try:
            model = pin.buildModelFromUrdf(str(self.source_urdf), pin.JointModelFreeFlyer())
        except (RuntimeError, ValueError) as e:
            raise ModelError(f"pinocchio could not read the URDF of {spec.name}: {str(e)[:300]}",
                             path=str(self.source_urdf)) from None
        self._sole_fid: dict[str, int] = {}
        for side in _SIDES:
            frame, parent, offset = spec.soles[side]
            if parent is not None:
                pf = model.getFrameId(parent)
                if pf >= model.nframes:
                    raise ModelError(f"{spec.name} has no frame {parent}")
                par = model.frames[pf]
                placement = par.placement * pin.SE3(np.eye(3), np.asarray(offset, float))
                model.addFrame(pin.Frame(frame, par.parentJoint, pf, placement, pin.FrameType.OP_FRAME))
            fid = model.getFrameId(frame)
            if fid >= model.nframes:
                raise ModelError(f"{spec.name} has no sole frame {frame}", frame=frame)
            self._sole_fid[side] = fid
        self.model = model
        self._local = threading.local()
        self.total_mass = float(pin.computeTotalMass(model))
        self.joint_names = tuple(model.names[2:])  # [0] universe, [1] the free-flyer
        self._jq = {n: model.joints[model.getJointId(n)].idx_q for n in self.joint_names}
        self._jv = {n: model.joints[model.getJointId(n)].idx_v for n in self.joint_names}
        for n in self.joint_names:
            if model.joints[model.getJointId(n)].nq != 1:
                raise ModelError(f"{spec.name}: joint {n} is not a one-DOF joint")
        self.reference = self._reference_posture()
        self.foot_links = {s: spec.foot_links.get(s) or self._foot_link(s) for s in _SIDES}
        self.sole_patches = {s: self._sole_patch(s) for s in _SIDES}
        self.reference = self.on_ground(self.reference)

    def __repr__(self) -> str:
        return f"Humanoid({self.name!r}, nq={self.nq}, mass={self.total_mass:.1f} kg)"

    # -- basics -------------------------------------------------------------------------
    @property
    def nq(self) -> int:
        """Size of the pinocchio configuration q (free-flyer base: 7 + joints)."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Size of the pinocchio velocity v (free-flyer base: 6 + joints)."""
        return int(self.model.nv)

    @property
    def n(self) -> int:  # what scenes.biped expects of a model: its configuration size
        """The configuration size, :attr:`nq` (what a scene of a model expects)."""
        return self.nq

    @property
    def data(self) -> pin.Data:
        """Pinocchio data, one per thread (the app's routes run in threads)."""
        d = getattr(self._local, "data", None)
        if d is None:
            d = self._local.data = self.model.createData()
        return d

    def _reference_posture(self) -> np.ndarray:
        q = pin.neutral(self.model)
        if self.spec.srdf and self.spec.posture:
            pin.loadReferenceConfigurations(self.model, str(_data_path(self.spec.srdf)), False)
            if self.spec.posture in self.model.referenceConfigurations:
                q = np.array(self.model.referenceConfigurations[self.spec.posture])
            elif pathlib.Path(self.spec.srdf).is_absolute():
                raise ModelError(f"the SRDF of {self.name} has no posture {self.spec.posture!r}",
                                 posture=self.spec.posture,
                                 available=sorted(self.model.referenceConfigurations.keys()))
        return q

    @functools.cached_property
    def limits(self) -> dict[str, tuple[float, float]]:
        """(lower, upper) position limit of every joint by name (rad, or m for a prismatic one)."""
        lo, hi = self.model.lowerPositionLimit, self.model.upperPositionLimit
        return {n: (float(lo[i]), float(hi[i])) for n, i in self._jq.items()}

    # -- state by joint name -------------------------------------------------------------
    def _names(self, values: Mapping[str, float] | None, what: str) -> dict[str, float]:
        if values is None:
            return {}
        if not isinstance(values, Mapping):
            raise InvalidInputError(f"{what} must be a mapping joint name → number")
        unknown = [k for k in values if k not in self._jq]
        if unknown:
            raise InvalidInputError(
                f"{self.name} has no joint {unknown[0]!r}; its joints are "
                f"{', '.join(self.joint_names[:6])}, … ({len(self.joint_names)} in all, "
                f"GET /api/models/{self.name})", joint=unknown[0])
        out = {}
        for k, x in values.items():
            if isinstance(x, bool) or not isinstance(x, (int, float, np.floating)) or not np.isfinite(x):
                raise InvalidInputError(f"{what} of {k} must be a finite number", joint=k)
            out[k] = float(x)
        return out

    def configuration(self, joints: Mapping[str, float] | None = None, base_position: Any = None,
                      base_rpy: Any = None, base_quaternion: Any = None,
                      check_limits: bool = True) -> np.ndarray:
        """``q`` (nq,) from joint angles by name (rad; the others keep the reference posture)
        and a base pose (position m, world; orientation as ``base_rpy`` or ``base_quaternion``
        (x, y, z, w)). Without ``base_position`` the robot is lowered or raised so that its
        lowest sole touches the floor z = 0 (its x, y and orientation are kept)."""
        q = self.reference.copy()
        for k, x in self._names(joints, "the angle").items():
            lo, hi = self.limits[k]
            if check_limits and not (lo - 1e-9 <= x <= hi + 1e-9):
                raise InvalidInputError(
                    f"{k} = {x:.3g} rad is outside the joint's range [{lo:.3g}, {hi:.3g}] rad",
                    joint=k, value=x, lower=lo, upper=hi)
            q[self._jq[k]] = x
        if base_rpy is not None and base_quaternion is not None:
            raise InvalidInputError("give the base orientation once: rpy or quaternion")
        if base_rpy is not None:
            q[3:7] = rpy_quaternion(base_rpy)
        if base_quaternion is not None:
            qq = np.asarray(base_quaternion, dtype=float)
            if qq.shape != (4,) or not np.all(np.isfinite(qq)) or np.linalg.norm(qq) < 1e-9:
                raise InvalidInputError("a base quaternion is 4 finite numbers (x, y, z, w), not all 0")
            q[3:7] = qq / np.linalg.norm(qq)
        if base_position is not None:
            p = np.asarray(base_position, dtype=float)
            if p.shape != (3,) or not np.all(np.isfinite(p)):
                raise InvalidInputError("a base position is 3 finite numbers (m)")
            q[:3] = p
            return q
        return self.on_ground(q)

    def on_ground(self, q: np.ndarray) -> np.ndarray:
        """``q`` moved vertically so that the lowest sole-patch point is on z = 0."""
        q = np.array(q, dtype=float)
        low = min(float(self.sole_points(q)[s][:, 2].min()) for s in _SIDES) \
            if hasattr(self, "sole_patches") else 0.0
        q[2] -= low
        return q

    def velocity(self, joints: Mapping[str, float] | None = None, base_linear: Any = None,
                 base_angular: Any = None, q: Any = None, v: Any = None) -> np.ndarray:
        """``v`` (nv,) from joint rates by name (rad/s) and the base's linear velocity (of its
        origin) and angular velocity in **world** axes; pinocchio wants them in the base
        frame: ``v_B = Rᵀ v_W``, ``ω_B = Rᵀ ω_W`` (``R`` from ``q``)."""
        return self._rates(joints, base_linear, base_angular, q, None, "velocity")

    def acceleration(self, joints: Mapping[str, float] | None = None, base_linear: Any = None,
                     base_angular: Any = None, q: Any = None, v: Any = None) -> np.ndarray:
        """``a`` (nv,) from joint accelerations by name (rad/s²) and the base origin's
        (classical) acceleration and angular acceleration in world axes. Pinocchio's base
        acceleration is spatial, in the base frame: ``a_B = Rᵀ a_W − ω_B × v_B``,
        ``ω̇_B = Rᵀ ω̇_W`` (``v_B``, ``ω_B`` from ``v``)."""
        return self._rates(joints, base_linear, base_angular, q, v, "acceleration")

    def _rates(self, joints, lin, ang, q, v, what) -> np.ndarray:
        out = np.zeros(self.nv)
        for k, x in self._names(joints, f"the {what}").items():
            out[self._jv[k]] = x
        if lin is None and ang is None:
            return out
        q = self.reference if q is None else np.asarray(q, float)
        R = pin.Quaternion(np.asarray(q[3:7], float) / np.linalg.norm(q[3:7])).matrix()
        for arr, sl, nm in ((lin, slice(0, 3), "linear"), (ang, slice(3, 6), "angular")):
            if arr is None:
                continue
            x = np.asarray(arr, dtype=float)
            if x.shape != (3,) or not np.all(np.isfinite(x)):
                raise InvalidInputError(f"the base {nm} {what} is 3 finite numbers (world axes)")
            out[sl] = R.T @ x
        if what == "acceleration" and v is not None:
            vb = np.asarray(v, float)
            out[:3] -= np.cross(vb[3:6], vb[:3])
        return out

    def _state(self, q, v, a):
        q = finite_array(q, "q", self.nq)
        v = np.zeros(self.nv) if v is None else finite_array(v, "v", self.nv)
        a = np.zeros(self.nv) if a is None else finite_array(a, "a", self.nv)
        return q, v, a

    # -- kinematics ---------------------------------------------------------------------
    def com(self, q: Any) -> np.ndarray:
        """The centre of mass (3,) m in the world at configuration ``q`` (nq,)."""
        return np.array(pin.centerOfMass(self.model, self.data, finite_array(q, "q", self.nq)))

    def frame_placement(self, q: Any, frame: str) -> pin.SE3:
        """The world pose of frame ``frame`` at configuration ``q`` (nq,), as a ``pin.SE3``."""
        fid = self.model.getFrameId(frame)
        if fid >= self.model.nframes:
            raise ModelError(f"{self.name} has no frame {frame!r}", frame=frame)
        pin.framesForwardKinematics(self.model, self.data, finite_array(q, "q", self.nq))
        return pin.SE3(self.data.oMf[fid])

    def link_placements(self, q: Any) -> dict[str, pin.SE3]:
        """World placements of every URDF link (body frame) at ``q`` (for the 3D view)."""
        d = self.data
        pin.framesForwardKinematics(self.model, d, finite_array(q, "q", self.nq))
        return {f.name: pin.SE3(d.oMf[i]) for i, f in enumerate(self.model.frames)
                if f.type == pin.FrameType.BODY}

    # -- soles ---------------------------------------------------------------------------
    def _foot_link(self, side: str) -> str:
        """The link whose collision geometry is the ``side`` sole's: the sole frame's own link
        or the nearest one above it (URDF parent links) that has collision geometry."""
        u = _urdf_cached(str(self.source_urdf))
        parent_of = {j.child: j.parent for j in u.robot.joints}
        frame, parent, _ = self.spec.soles[side]
        link = parent if parent is not None else frame
        if link not in u.link_map:  # an operational frame of the URDF: its parent body
            f = self.model.frames[self.model.getFrameId(link)]
            link = self.model.frames[f.parentFrame].name
        seen = link
        while link is not None:
            lk = u.link_map.get(link)
            if lk is not None and lk.collisions:
                return link
            link = parent_of.get(link)
        raise ModelError(f"{self.name}: neither the link of the {side} sole frame ({seen}) nor a "
                         "link above it has collision geometry, so the sole's contact patch (the "
                         "support polygon) is unknown; name the foot link", side=side, link=seen)

    def _sole_patch(self, side: str) -> np.ndarray:
        """Contact patch of one sole (k, 3) in the sole frame, from the foot's collision
        geometry (module doc); z ≈ the sole plane's offset (0 when the frame is on it)."""
        import trimesh

        u = _urdf_cached(str(self.source_urdf))
        link_name = self.foot_links[side]
        link = u.link_map.get(link_name)
        if link is None or not link.collisions:
            raise ModelError(f"{self.name}: the foot link {link_name} has no collision geometry")
        pts = []
        for c in link.collisions:
            T = np.eye(4) if c.origin is None else np.asarray(c.origin, float)
            gm = c.geometry
            if gm.sphere is not None:
                r = float(gm.sphere.radius)
                local = np.array([[0.0, 0.0, 0.0]])
                P = (T[:3, :3] @ local.T).T + T[:3, 3]
                P[:, 2] -= r  # the lowest point of the sphere (foot link z ≈ sole normal)
            elif gm.box is not None:
                s = np.asarray(gm.box.size, float) / 2
                local = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * s
                P = (T[:3, :3] @ local.T).T + T[:3, 3]
            elif gm.mesh is not None:
                fn = self._resolve(gm.mesh.filename)
                m = trimesh.load(fn, force="mesh")
                sc = np.asarray(gm.mesh.scale if gm.mesh.scale is not None else (1, 1, 1), float)
                P = (T[:3, :3] @ (np.asarray(m.vertices) * sc).T).T + T[:3, 3]
            else:
                continue
            pts.append(P)
        if not pts:
            raise ModelError(f"{self.name}: no usable collision geometry on {link_name}")
        P = np.vstack(pts)  # in the foot link frame
        body = self.model.frames[self.model.getFrameId(link_name)].placement
        sole = self.model.frames[self._sole_fid[side]].placement
        X = sole.inverse() * body  # foot link → sole frame (both relative to the same joint)
        S = (X.rotation @ P.T).T + X.translation
        low = S[:, 2] <= S[:, 2].min() + SOLE_LAYER
        patch = S[low]
        hull = convex_polygon(patch[:, :2])
        z = float(np.mean(patch[:, 2]))
        return np.column_stack([hull, np.full(len(hull), z)])

    def sole_points(self, q: Any) -> dict[str, np.ndarray]:
        """World points (k, 3) of each sole's contact patch at ``q``."""
        d = self.data
        pin.framesForwardKinematics(self.model, d, finite_array(q, "q", self.nq))
        out = {}
        for s in _SIDES:
            X = d.oMf[self._sole_fid[s]]
            out[s] = (X.rotation @ self.sole_patches[s].T).T + X.translation
        return out

    def soles_on_ground(self, q: Any, tol: float = 0.005) -> dict[str, bool]:
        """Which soles lie flat on z = 0 (every patch point within ``tol`` m)."""
        return {s: bool(np.all(np.abs(P[:, 2]) <= tol)) for s, P in self.sole_points(q).items()}

    def support_polygon(self, q: Any, contact: str = "auto", tol: float = 0.005) -> SupportPolygon:
        """The support polygon at ``q``: ``contact`` = ``"left"``, ``"right"`` (single support on
        that sole), ``"double"`` (both) or ``"auto"`` (the soles that lie on the ground)."""
        pts = self.sole_points(q)
        on = self.soles_on_ground(q, tol)
        if contact == "auto":
            sides = [s for s in _SIDES if on[s]]
            if not sides:
                low = min(float(np.abs(P[:, 2]).max()) for P in pts.values())
                raise InvalidInputError(
                    f"no sole of {self.name} lies flat on the ground (the nearest is {low:.3f} m "
                    "off it): there is no support polygon", height=low)
        elif contact in _SIDES:
            sides = [contact]
        elif contact == "double":
            sides = list(_SIDES)
        else:
            raise InvalidInputError('contact must be "auto", "left", "right" or "double"',
                                    contact=str(contact))
        for s in sides:
            if not on[s]:
                h = float(np.abs(pts[s][:, 2]).max())
                raise InvalidInputError(
                    f"the {s} sole is {h:.3f} m off the ground (or tilted) in this posture, so it "
                    "cannot support the robot", sole=s, height=h)
        P = np.vstack([pts[s] for s in sides])
        mode = "double" if len(sides) == 2 else "single"
        return SupportPolygon(convex_polygon(P), mode, {f"{s}_sole": pts[s] for s in sides})

    # -- dynamics ------------------------------------------------------------------------
    def _fext(self, external: Sequence[ExternalWrench] | None) -> pin.StdVec_Force | None:
        if not external:
            return None
        d = self.data
        fext = pin.StdVec_Force()
        for _ in range(self.model.njoints):
            fext.append(pin.Force.Zero())
        for e in external:
            if not isinstance(e, ExternalWrench):
                raise InvalidInputError("external wrenches must be ExternalWrench(link, Wrench)")
            fid = self.model.getFrameId(str(e.link))
            if isinstance(e.link, int) or fid >= self.model.nframes:
                raise ModelError(f"{self.name} has no link {e.link!r}", link=str(e.link))
            j = self.model.frames[fid].parentJoint
            w = e.wrench.in_world()
            fext[j] = fext[j] + d.oMi[j].actInv(pin.Force(w.force, w.moment))
        return fext

    def inverse_dynamics(self, q: Any, v: Any = None, a: Any = None,
                         external: Sequence[ExternalWrench] | None = None) -> np.ndarray:
        """``pin.rnea``: (nv,) generalised forces; ``[:6]`` the base wrench ``[f; τ]`` (base
        frame) that the ground must supply, ``[6:]`` the joint torques (N·m)."""
        q, v, a = self._state(q, v, a)
        m, d = self.model, self.data
        if external:
            pin.forwardKinematics(m, d, q)
            return np.array(pin.rnea(m, d, q, v, a, self._fext(external)))
        return np.array(pin.rnea(m, d, q, v, a))

    def ground_wrench(self, q: Any, v: Any = None, a: Any = None,
                      external: Sequence[ExternalWrench] | None = None) -> Wrench:
        """Route 1 (module doc): RNEA's base wrench, mapped to the world (moment about O)."""
        tau = self.inverse_dynamics(q, v, a, external)
        # the base placement from q itself (pin.rnea works in local frames: it does not
        # refresh data.oMi); the free-flyer's joint placement is the identity
        base = pin.XYZQUATToSE3(np.asarray(q, float)[:7])
        f = base.act(pin.Force(tau[:3], tau[3:6]))
        return Wrench(f.linear, f.angular)

    def ground_wrench_centroidal(self, q: Any, v: Any = None, a: Any = None,
                                 external: Sequence[ExternalWrench] | None = None) -> Wrench:
        """Route 2 (module doc): the rate of change of centroidal momentum minus gravity."""
        q, v, a = self._state(q, v, a)
        m, d = self.model, self.data
        pin.computeCentroidalMomentumTimeVariation(m, d, q, v, a)
        c = np.array(d.com[0])
        f = np.array(d.dhg.linear) - self.total_mass * GRAVITY
        mo = np.array(d.dhg.angular) + np.cross(c, f)
        if external:
            for e in external:
                w = e.wrench.in_world()
                f = f - w.force
                mo = mo - w.moment
        return Wrench(f, mo)

    def ground_wrench_many(self, q: Any, v: Any = None, a: Any = None,
                           external: Any = None) -> tuple[np.ndarray, np.ndarray]:
        """Route 1 along N samples: (N, nq), (N, nv) ×2 → forces, moments about O (N, 3).
        One ``pin.rnea`` per sample; the base rotation from the quaternions, vectorised."""
        if external:
            raise InvalidInputError("external wrenches along a trajectory are not supported for "
                                    "humanoids; compute one state at a time")
        Q = np.atleast_2d(finite_array(q, "q", self.nq))
        N = Q.shape[0]
        V = np.zeros((N, self.nv)) if v is None else np.atleast_2d(finite_array(v, "v", self.nv))
        A = np.zeros((N, self.nv)) if a is None else np.atleast_2d(finite_array(a, "a", self.nv))
        if not (V.shape[0] == A.shape[0] == N):
            raise InvalidInputError("q, v and a need the same number of samples")
        m, d, rnea = self.model, self.data, pin.rnea
        T = np.empty((N, 6))
        for k in range(N):
            T[k] = rnea(m, d, Q[k], V[k], A[k])[:6]
        R = _quat_matrices(Q[:, 3:7])
        f = np.einsum("nij,nj->ni", R, T[:, :3])
        mo = np.einsum("nij,nj->ni", R, T[:, 3:6]) + np.cross(Q[:, :3], f)
        return f, mo

    def zmp(self, q: Any, v: Any = None, a: Any = None, contact: str | SupportPolygon = "auto",
            external: Sequence[ExternalWrench] | None = None):
        """The multibody ZMP on the floor and its support analysis
        (:class:`~screwzmp.models.multibody_zmp.ZmpResult`: CoP or IZMP, margin, ...)."""
        from screwzmp.models.multibody_zmp import multibody_zmp

        poly = contact if isinstance(contact, SupportPolygon) else self.support_polygon(q, contact)
        return multibody_zmp(self, q, v, a, ground=Plane.horizontal(), external=external,
                             support=poly)

    def zmp_many(self, q: Any, v: Any = None, a: Any = None, contact: str | SupportPolygon = "auto"):
        """Batch ZMP (:class:`~screwzmp.models.multibody_zmp.ZmpBatch`); ``contact`` a polygon
        fixed over the batch, or a mode evaluated at the first sample."""
        from screwzmp.models.multibody_zmp import multibody_zmp_many

        Q = np.atleast_2d(np.asarray(q, float))
        poly = contact if isinstance(contact, SupportPolygon) else self.support_polygon(Q[0], contact)
        return multibody_zmp_many(self, Q, v, a, support=poly)

    # -- description and view ------------------------------------------------------------
    def _resolve(self, fn: str) -> str:
        """A mesh file name of the URDF as a path: ``package://`` (example-robot-data's, or a
        package folder among ``spec.package_dirs`` or above the URDF), ``file://``, or relative
        to the URDF's folder."""
        return _resolve(fn, self.source_urdf.parent, self.spec.package_dirs)

    @functools.cached_property
    def urdf_path(self) -> pathlib.Path:
        """A copy of the URDF with every mesh path resolved to an absolute file (for the view)."""
        import re

        text = self.source_urdf.read_text()
        text = re.sub(r'(<mesh\b[^>]*?\bfilename\s*=\s*)(["\'])(.*?)\2',
                      lambda m: m.group(1) + m.group(2) + self._resolve(m.group(3)) + m.group(2), text)
        d = pathlib.Path(tempfile.gettempdir()) / "screwzmp-urdf"
        d.mkdir(exist_ok=True)
        registered = self.name in HUMANOIDS and HUMANOIDS[self.name] == self.spec
        tag = "" if registered else "-" + hashlib.sha1(str(self.source_urdf).encode()).hexdigest()[:8]
        out = d / f"{self.name}{tag}.urdf"
        if not out.exists() or out.read_text() != text:
            tmp = d / f"{self.name}.{threading.get_ident()}.tmp"
            tmp.write_text(text)
            tmp.replace(out)
        return out

    def joint_values(self, q: Any) -> dict[str, float]:
        """The joints' values (rad or m) of the configuration ``q`` (nq,), by joint name (the base's
        seven coordinates left out)."""
        q = np.asarray(q, dtype=float)
        return {k: float(q[i]) for k, i in self._jq.items()}


def _data_path(p: str) -> pathlib.Path:
    """A spec's file: an absolute path as it is, else relative to example-robot-data's robots/."""
    path = pathlib.Path(p)
    return path if path.is_absolute() else robots_dir() / path


def _resolve(fn: str, base: pathlib.Path | None = None, package_dirs: Sequence = ()) -> str:
    """A URDF mesh file name as a path (see :meth:`Humanoid._resolve`); unresolvable names are
    returned as they are (reading them then fails with the file's name)."""
    if fn.startswith("package://example-robot-data/robots/"):
        return str(robots_dir() / fn[len("package://example-robot-data/robots/"):])
    if fn.startswith("file://"):
        return fn[7:]
    if fn.startswith("package://"):
        pkg, _, rest = fn[len("package://"):].partition("/")
        roots = [pathlib.Path(d) for d in package_dirs]
        if base is not None:
            roots += [base, *base.parents]
        for r in roots:
            for cand in ((r / rest) if r.name == pkg else None, r / pkg / rest):
                if cand is not None and cand.is_file():
                    return str(cand)
        return fn
    if base is not None and not pathlib.Path(fn).is_absolute():
        return str((base / fn).resolve())
    return fn


@functools.lru_cache(maxsize=8)
def _urdf_cached(path: str):
    import yourdfpy

    return yourdfpy.URDF.load(path, build_scene_graph=False, load_meshes=False,
                              load_collision_meshes=False)


_LOCK = threading.Lock()


@functools.lru_cache(maxsize=None)
def _load(name: str) -> Humanoid:
    return Humanoid(HUMANOIDS[name])


def load_humanoid(name: str) -> Humanoid:
    """A humanoid of :data:`~screwzmp.humanoids.robots.HUMANOIDS` (cached)."""
    if name not in HUMANOIDS:
        raise ModelError(f"no humanoid {name!r}; available: {', '.join(HUMANOIDS)}", name=name)
    with _LOCK:
        return _load(name)


def load_urdf_humanoid(urdf: str | pathlib.Path, left_sole: str | tuple, right_sole: str | tuple, *,
                       name: str | None = None, foot_links: Mapping[str, str] | None = None,
                       srdf: str | pathlib.Path | None = None, posture: str | None = None,
                       pitch_joints: Mapping[str, Sequence[str]] | None = None,
                       package_dirs: Sequence[str | pathlib.Path] = (), title: str | None = None) -> Humanoid:
    """Any humanoid URDF as a :class:`Humanoid`: loaded by pinocchio with a free-flyer base, its
    two sole frames named.

    ``left_sole`` / ``right_sole``: a frame (link) of the URDF lying on the sole, origin on the
    sole plane, z along its normal (Romeo: ``"l_sole"``), or ``(frame, parent_frame, (x, y, z))``
    to add one at an offset in a foot link. ``foot_links``: the links whose collision geometry
    touches the ground (default: the nearest link with collision geometry at or above each sole
    frame). ``srdf`` + ``posture``: a reference posture (e.g. ``"half_sitting"``; default
    pinocchio's neutral one). ``pitch_joints``: per side, (hip pitch, knee, ankle pitch) for
    :mod:`screwzmp.humanoids.postures`. ``package_dirs``: folders holding the ``package://``
    packages of the mesh paths (the folders above the URDF are searched too).

    Not cached: keep the object (building it reads the URDF and its collision meshes).
    """
    path = pathlib.Path(urdf).expanduser().resolve()

    def sole(x, side):
        if isinstance(x, str):
            return (x, None, None)
        if isinstance(x, (tuple, list)) and len(x) == 3 and isinstance(x[0], str) and isinstance(x[1], str):
            off = np.asarray(x[2], dtype=float)
            if off.shape != (3,) or not np.all(np.isfinite(off)):
                raise InvalidInputError(f"the {side} sole's offset is 3 finite numbers (m)")
            return (x[0], x[1], tuple(off.tolist()))
        raise InvalidInputError(f"the {side} sole is a frame name, or (frame, parent frame, (x, y, z))",
                                sole=repr(x))

    spec = HumanoidSpec(
        name=name or path.stem, title=title or f"{path.name} (URDF)", urdf=str(path),
        srdf=None if srdf is None else str(pathlib.Path(srdf).expanduser().resolve()),
        posture=posture, soles={"left": sole(left_sole, "left"), "right": sole(right_sole, "right")},
        foot_links=dict(foot_links or {}), source=str(path),
        pitch_joints={k: tuple(v) for k, v in (pitch_joints or {}).items()},
        package_dirs=tuple(str(pathlib.Path(d).expanduser().resolve()) for d in package_dirs),
    )
    if srdf is not None and posture is None:
        raise InvalidInputError("an SRDF is read for a posture: name it (e.g. posture='half_sitting')")
    return Humanoid(spec)
