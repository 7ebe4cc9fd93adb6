"""Talos' three experiments of the lesson: a squat, a lean, a push (feet planted on the floor).

* :func:`plant` — the base pose that puts a sole exactly where it is in the reference posture
  (flat on z = 0): ``B = S_ref · M⁻¹`` with ``M`` the base → sole placement at the new joint
  angles. All postures below keep the left sole planted; the legs' symmetric motions keep the
  right one planted too (the tests check both soles stay on the floor).
* :func:`squat` — both knees bend by ``depth`` (rad): hip pitch −depth/2, knee +depth, ankle
  pitch −depth/2 relative to the reference, so each foot keeps its orientation (the pitch
  angles along a leg sum to zero) and the trunk stays upright.
* :func:`lean` — an "ankle strategy": both ankle pitches change by ``angle`` (rad) and the
  whole body above the ankles rotates forward about them (positive ``angle`` leans forward).
* :func:`squat_motion` — a squat in time, ``depth(t) = D (1 − cos 2πt/T)/2``: q(t) by
  :func:`squat`, v and a by differentiating q with pinocchio's ``difference`` (second-order
  central differences on the configuration manifold; the error is O(h²) with h = T/(N−1)).
* Push: an external force on the torso in any posture,
  :func:`screwzmp.models.push("torso_2_link", force, point) <screwzmp.models.push>`.

* :func:`one_foot` — the right foot lifted (hip flexed, knee bent), standing on the left.

The leg joints are the spec's ``pitch_joints`` (Talos: ``leg_{left,right}_{3,4,5}_joint``,
G1: ``{left,right}_{hip_pitch,knee,ankle_pitch}_joint``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from screwzmp.errors import InvalidInputError, ModelError
from screwzmp.humanoids.humanoid import Humanoid

__all__ = ["lean", "one_foot", "pitch_joints", "plant", "squat", "squat_motion"]


def pitch_joints(h: Humanoid) -> dict:
    """Per leg, its (hip pitch, knee, ankle pitch) joint names."""
    pj = h.spec.pitch_joints
    if not pj:
        raise ModelError(f"{h.name} does not say which of its joints are the hips, knees and "
                         "ankles", model=h.name)
    return pj


def plant(h: Humanoid, q: Any, side: str = "left", reference: Any = None) -> np.ndarray:
    """``q`` with the base moved so that the ``side`` sole has its placement in ``reference``
    (default: the robot's reference posture, soles flat on z = 0)."""
    q = np.array(q, dtype=float)
    ref = h.reference if reference is None else np.asarray(reference, float)
    fid = h._sole_fid[side]
    S_ref = h.frame_placement(ref, h.model.frames[fid].name)
    qb = q.copy()
    qb[:7] = [0, 0, 0, 0, 0, 0, 1]
    M = h.frame_placement(qb, h.model.frames[fid].name)  # base → sole
    B = S_ref * M.inverse()
    q[:3] = B.translation
    q[3:7] = pin.Quaternion(B.rotation).coeffs()
    return q


def _offsets(h: Humanoid, d_hip: float, d_knee: float, d_ankle: float,
             sides=("left", "right")) -> np.ndarray:
    q = h.reference.copy()
    for side in sides:
        hip, knee, ankle = pitch_joints(h)[side]
        for j, d in ((hip, d_hip), (knee, d_knee), (ankle, d_ankle)):
            i = h._jq[j]
            x = q[i] + d
            lo, hi = h.limits[j]
            if not lo <= x <= hi:
                raise InvalidInputError(f"{j} would reach {x:.3f} rad, outside [{lo:.3f}, {hi:.3f}]",
                                        joint=j, value=x)
            q[i] = x
    return plant(h, q, "left")


def squat(h: Humanoid, depth: float) -> np.ndarray:
    """Knees bent ``depth`` rad more than in the reference posture (negative: straighter)."""
    d = float(depth)
    return _offsets(h, -d / 2, d, -d / 2)


def lean(h: Humanoid, angle: float) -> np.ndarray:
    """The body above the ankles turned forward by ``angle`` rad about the ankle axes (the
    ankle pitch joints turn about +y, so leaning forward *decreases* their angle)."""
    return _offsets(h, 0.0, 0.0, -float(angle))


def one_foot(h: Humanoid, lift: float = 0.5) -> np.ndarray:
    """Standing on the left foot: the right hip flexed by ``lift`` rad and the right knee bent
    by 1.6 ``lift`` (the right sole comes off the floor)."""
    return _offsets(h, -float(lift), 1.6 * float(lift), 0.0, sides=("right",))


def squat_motion(h: Humanoid, depth: float = 0.4, period: float = 2.0, n: int = 201):
    """``(t (n,), Q (n, nq), V (n, nv), A (n, nv))`` of one squat of amplitude ``depth`` rad and
    period ``period`` s (module doc). One extra sample at each end gives the central
    differences at the ends."""
    if not (n >= 3 and period > 0):
        raise InvalidInputError("a squat motion needs n ≥ 3 samples and a period > 0")
    t = np.linspace(0.0, period, n)
    dt = t[1] - t[0]
    tt = np.concatenate([[t[0] - dt], t, [t[-1] + dt]])
    Q = np.array([squat(h, depth * (1 - np.cos(2 * np.pi * s / period)) / 2) for s in tt])
    m = h.model
    D = np.array([pin.difference(m, Q[k], Q[k + 1]) for k in range(len(tt) - 1)]) / dt  # mid-steps
    V = (D[:-1] + D[1:]) / 2
    A = (D[1:] - D[:-1]) / dt
    return t, Q[1:-1], V, A
