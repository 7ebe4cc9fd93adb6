"""Several steps in a row from one synthesised half-step (seed 000, eq. 27.19).

A half-step (single support, and double support when there is one) repeats after the legs swap
roles and the world is mirrored (y → −y); the repeatability conditions (27.19) make the joint
angles and rates continuous across the swap. Half-step ``k`` (k = 0, 1, …) has its stance foot at
``(k S, 0)`` when k is even (the right foot, the model's stance leg as built) and at ``(k S, w)``
when k is odd (the left foot); its model-frame points ``(x, y, z)`` are at
``foot_k + (x, ±y, z)`` in the world, + for even k, − for odd k. Two half-steps make the whole
cycle: single support, double support, single support on the other leg, double support.

:func:`walk` returns the whole walk sampled as the half-step was, in world coordinates; the
joint vectors stay in the model's numbering (stance leg / swing leg of their own half-step),
with ``stance_side`` saying which foot that is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from screwzmp.errors import InvalidInputError

__all__ = ["MAX_STEPS", "Walk", "walk"]

#: Most half-steps one walk may have.
MAX_STEPS = 12


@dataclass(frozen=True)
class Walk:
    """A walk of ``steps`` half-steps (see the module text).

    ``t`` (M,) [s] from the first lift-off; ``step`` (M,) the half-step index; ``phase`` (M,)
    "single" | "double"; ``stance_side`` (M,) "right" | "left"; ``stance_foot`` (M, 2) world x, y
    of the stance ankle [m]; ``mirror`` (M,) ±1 (−1: model y is world −y); ``q``, ``v``, ``a``
    (M, n) in the model's numbering; ``zmp``, ``zmp_reference`` (M, 3) world [m];
    ``hip`` (M, 3) world position of the pelvis centre (halfway between the hip joints) [m]
    (NaN for the human-angle synergy); ``law_per_phase`` the ZMP law of each
    phase (model frame of every half-step); ``half_step`` [s]; ``step_length``, ``step_width``
    [m]."""

    t: np.ndarray
    step: np.ndarray
    phase: np.ndarray
    stance_side: np.ndarray
    stance_foot: np.ndarray
    mirror: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    zmp: np.ndarray
    zmp_reference: np.ndarray
    hip: np.ndarray
    law_per_phase: dict
    half_step: float
    step_length: float
    step_width: float

    def to_world(self, points: np.ndarray) -> np.ndarray:
        """Model-frame points (M, 3) (one per sample) → world (M, 3)."""
        p = np.array(points, dtype=float)
        p[:, 1] *= self.mirror
        p[:, :2] += self.stance_foot
        return p

    def as_dict(self) -> dict:
        """The walk's arrays and scalars by name (JSON; the half-step duration as ``half_step``, the
        library's one name for it)."""
        return {"t": self.t, "step": self.step, "phase": self.phase, "stance_side": self.stance_side,
                "stance_foot": self.stance_foot, "mirror": self.mirror, "q": self.q, "v": self.v,
                "a": self.a, "zmp": self.zmp, "zmp_reference": self.zmp_reference, "hip": self.hip,
                "zmp_law_per_phase": self.law_per_phase, "half_step": self.half_step,
                "step_length": self.step_length, "step_width": self.step_width,
                "frames": "world: origin under the first stance (right) ankle, x forward, y left; "
                          "q in the model's numbering of each half-step (stance/swing leg)"}

    to_dict = as_dict  # the earlier name


def walk(result, steps: int = 2) -> Walk:
    """``steps`` half-steps in a row from the synthesised half-step ``result`` (a
    :class:`~screwzmp.synthesis.semi_inverse.SynthesisResult`); ``steps = 2`` is one whole
    cycle. The last sample of each half-step is the first of the next (it is dropped, except at
    the very end)."""
    if int(steps) != steps or not 1 <= steps <= MAX_STEPS:
        raise InvalidInputError(f"steps must be a whole number from 1 to {MAX_STEPS}", steps=steps)
    steps = int(steps)
    r = result
    S, w = float(r.law.step_length), float(r.law.step_width)
    T = float(r.t[-1])
    n = len(r.t)
    # the pelvis centre, halfway between the hip joints (the stance hip changes side at a swap)
    hip = r.synergy.hip(r.t)[0] + np.array([0.0, 0.5 * w, 0.0]) if hasattr(r.synergy, "hip") else None
    parts = {k: [] for k in ("t", "step", "phase", "side", "foot", "mirror", "q", "v", "a", "zmp",
                             "zref", "hip")}
    for k in range(steps):
        keep = slice(0, n if k == steps - 1 else n - 1)
        sgn = 1.0 if k % 2 == 0 else -1.0
        foot = np.array([k * S, 0.0 if k % 2 == 0 else w])
        m = len(r.t[keep])
        parts["t"].append(k * T + r.t[keep])
        parts["step"].append(np.full(m, k))
        parts["phase"].append(np.asarray(r.phase)[keep])
        parts["side"].append(np.full(m, "right" if k % 2 == 0 else "left"))
        parts["foot"].append(np.repeat(foot[None], m, axis=0))
        parts["mirror"].append(np.full(m, sgn))
        for key in ("q", "v", "a"):
            parts[key].append(getattr(r, key)[keep])
        for key, src in (("zmp", r.zmp), ("zref", r.zmp_reference)):
            p = np.array(src[keep], dtype=float)
            p[:, 1] *= sgn
            p[:, :2] += foot
            parts[key].append(p)
        if hip is not None:
            h = np.array(hip[keep], dtype=float)
            h[:, 1] *= sgn
            h[:, :2] += foot
            parts["hip"].append(h)
    cat = {k: np.concatenate(v) if v else None for k, v in parts.items()}
    return Walk(t=cat["t"], step=cat["step"], phase=cat["phase"], stance_side=cat["side"],
                stance_foot=cat["foot"], mirror=cat["mirror"], q=cat["q"], v=cat["v"], a=cat["a"],
                zmp=cat["zmp"], zmp_reference=cat["zref"],
                hip=cat["hip"] if cat["hip"] is not None else np.full((len(cat["t"]), 3), np.nan),
                law_per_phase=r.law.as_dict(), half_step=T, step_length=S, step_width=w)
