"""Prescribed ZMP trajectories for the single-support half-step (seed 000, Fig. 27.16).

A law is piecewise constant in time: on ``[t_k, t_{k+1})`` the ZMP is displaced by
``(dx_k, dy_k)`` from the nominal ZMP point (default: the contact origin O under the stance
ankle, the point of joint q1; x forward, y left). The five laws of Fig. 27.16 (Δx in m):

====  =========================================  =====================
law   times (s, for the seed's half-step 0.75 s)  Δx (m)
====  =========================================  =====================
I     0 ÷ T/2                                    0.0
II    0 ÷ 0.3, 0.3 ÷ T/2                         0.0, 0.035
III   0 ÷ 0.5, 0.5 ÷ T/2                         0.0, 0.035
IV    0 ÷ 0.2, 0.2 ÷ 1.0, 1.0 ÷ T/2              −0.02, 0.0, 0.0
V     0 ÷ 0.2, 0.2 ÷ 0.6, 0.6 ÷ T/2              −0.02, 0.0, 0.035
====  =========================================  =====================

Reading chosen for the seed's ambiguity (DESIGN.md): Fig. 27.18's caption gives T = 1.5 s, the
duration of a whole step cycle (two half-steps), so a half-step lasts T/2 = 0.75 s — as in the
control example of 27.3.3. Law IV's breakpoint at 1.0 s then lies after the half-step; since the
displacement is 0.0 on both sides of it, it changes nothing, and law IV is −0.02 m until 0.2 s
and 0 after. The breakpoints are stated for the seed's 0.75 s half-step; for another
``half_step`` they are scaled in proportion (``scale_to``), so that each law keeps its shape
(law II switches at 40 % of the half-step). Laws are right-continuous: at a breakpoint the new
displacement holds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from screwzmp.errors import InvalidInputError
from screwzmp.models.support import SupportPolygon

__all__ = ["SEED_HALF_STEP", "SEED_LAWS", "ZmpLaw", "seed_law", "zmp_law"]

#: The half-step duration T/2 the seed's breakpoints refer to [s].
SEED_HALF_STEP = 0.75

#: the most pieces a user's law may have (a synthesis with 700 pieces takes ~2.5 s, 5000 minutes)
MAX_PIECES = 100

#: Fig. 27.16: law → (breakpoints after 0 [s], Δx per piece [m]).
SEED_LAWS = {
    "I": ((), (0.0,)),
    "II": ((0.3,), (0.0, 0.035)),
    "III": ((0.5,), (0.0, 0.035)),
    "IV": ((0.2, 1.0), (-0.02, 0.0, 0.0)),
    "V": ((0.2, 0.6), (-0.02, 0.0, 0.035)),
}


@dataclass(frozen=True)
class ZmpLaw:
    """A piecewise-constant ZMP law over a half-step of duration ``duration`` [s].

    ``times`` (K,) increasing, ``times[0] == 0``: start of each piece [s]; ``dx``, ``dy`` (K,)
    displacements [m] from ``nominal`` (2,) (world x, y of the nominal ZMP point, on the ground
    z = 0). ``name``: "I" … "V" or "custom".
    """

    times: np.ndarray
    dx: np.ndarray
    dy: np.ndarray
    duration: float
    nominal: np.ndarray
    name: str = "custom"

    def __post_init__(self) -> None:
        t = np.asarray(self.times, dtype=float)
        dx = np.asarray(self.dx, dtype=float)
        dy = np.asarray(self.dy, dtype=float)
        nom = np.asarray(self.nominal, dtype=float)
        if t.ndim != 1 or len(t) == 0:
            raise InvalidInputError("a ZMP law needs at least one piece: times = [0, ...]", times=t.tolist())
        if len(t) > MAX_PIECES:
            raise InvalidInputError(f"a ZMP law has at most {MAX_PIECES} pieces (each adds a "
                                    "node to the boundary-value problem)", pieces=len(t))
        if dx.shape != t.shape or dy.shape != t.shape:
            raise InvalidInputError("times, dx and dy of a ZMP law must have the same length",
                                    times=len(t), dx=int(dx.size), dy=int(dy.size))
        for arr, what in ((t, "times"), (dx, "dx"), (dy, "dy"), (nom, "nominal")):
            if not np.all(np.isfinite(arr)):
                raise InvalidInputError(f"the ZMP law's {what} must be finite numbers", **{what: arr.tolist()})
        if nom.shape != (2,):
            raise InvalidInputError("the nominal ZMP point is (x, y) on the ground", nominal=nom.tolist())
        if not np.isfinite(self.duration) or self.duration <= 0:
            raise InvalidInputError("the half-step duration must be positive", duration=self.duration)
        if t[0] != 0.0:
            raise InvalidInputError("the first piece of a ZMP law starts at t = 0", times=t.tolist())
        if np.any(np.diff(t) <= 0):
            raise InvalidInputError("the times of a ZMP law must increase strictly", times=t.tolist())
        if t[-1] >= self.duration:
            raise InvalidInputError("every piece of a ZMP law must start before the end of the "
                                    "half-step", times=t.tolist(), duration=self.duration)
        for name, arr in (("times", t), ("dx", dx), ("dy", dy), ("nominal", nom)):
            arr = arr.copy()
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def breakpoints(self) -> np.ndarray:
        """Times where the ZMP jumps (inside the half-step, displacement changes) [s]."""
        t, dx, dy = self.times, self.dx, self.dy
        jump = (np.diff(dx) != 0) | (np.diff(dy) != 0)
        return t[1:][jump]

    def displacement(self, t) -> np.ndarray:
        """(Δx, Δy) at times ``t`` (N,) → (N, 2) [m] (right-continuous)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        k = np.searchsorted(self.times, t, side="right") - 1
        k = np.clip(k, 0, len(self.times) - 1)
        return np.stack([self.dx[k], self.dy[k]], axis=-1)

    def __call__(self, t) -> np.ndarray:
        """The prescribed ZMP (world, on the ground) at times ``t`` (N,) → (N, 3) [m]."""
        d = self.displacement(t)
        out = np.zeros((d.shape[0], 3))
        out[:, :2] = self.nominal + d
        return out

    def as_dict(self) -> dict:
        """The law as JSON: name, breakpoint times (s), dx, dy (m), duration (s), nominal ZMP (m)."""
        return {"name": self.name, "times": self.times.tolist(), "dx": self.dx.tolist(),
                "dy": self.dy.tolist(), "duration": self.duration, "nominal": self.nominal.tolist()}

    def check_inside(self, sole: dict) -> None:
        """Refuse a law whose ZMP leaves the stance sole (x from −heel to toe, |y| ≤ width/2
        about the point under the ankle; ``sole`` as ``Biped.sole``)."""
        x = self.nominal[0] + self.dx
        y = self.nominal[1] + self.dy
        bad = ~SupportPolygon.of_sole(sole).contains(np.column_stack([x, y]))
        if np.any(bad):
            k = int(np.argmax(bad))
            raise InvalidInputError(
                "the prescribed ZMP must stay on the stance sole (x from "
                f"{-sole['heel']:.2f} to {sole['toe']:.2f} m, |y| ≤ {0.5 * sole['width']:.2f} m); "
                f"piece {k + 1} puts it at ({x[k]:.3f}, {y[k]:.3f}) m",
                piece=k + 1, zmp=[float(x[k]), float(y[k])])


def seed_law(name: str, half_step: float = SEED_HALF_STEP, nominal=(0.0, 0.0)) -> ZmpLaw:
    """Law ``name`` ("I" … "V") of Fig. 27.16 for a half-step of ``half_step`` seconds
    (breakpoints scaled by half_step / 0.75 s; those at or after the end dropped)."""
    key = str(name).strip().upper()
    if key not in SEED_LAWS:
        raise InvalidInputError(f"there is no ZMP law {name!r}; the seed's laws are I, II, III, IV, V",
                                law=str(name), known=list(SEED_LAWS))
    if not np.isfinite(half_step) or half_step <= 0:
        raise InvalidInputError("the half-step duration must be positive", half_step=half_step)
    bps, dxs = SEED_LAWS[key]
    scale = half_step / SEED_HALF_STEP
    times, dx = [0.0], [dxs[0]]
    for b, d in zip(bps, dxs[1:]):
        tb = b * scale
        if tb < half_step - 1e-12:
            times.append(tb)
            dx.append(d)
    return ZmpLaw(np.array(times), np.array(dx), np.zeros(len(times)), float(half_step),
                  np.asarray(nominal, dtype=float), name=key)


def zmp_law(spec, half_step: float = SEED_HALF_STEP, nominal=(0.0, 0.0)) -> ZmpLaw:
    """A law from a seed name ("I" … "V"), a :class:`ZmpLaw`, or a dict
    ``{"times": [...], "dx": [...], "dy": [...]}`` (``dy`` optional, zeros) in seconds and
    metres for this half-step (a user law is not rescaled)."""
    if isinstance(spec, ZmpLaw):
        return spec
    if isinstance(spec, str):
        return seed_law(spec, half_step, nominal)
    if isinstance(spec, dict):
        extra = set(spec) - {"times", "dx", "dy"}
        if extra or "times" not in spec or "dx" not in spec:
            raise InvalidInputError('a custom ZMP law is {"times": [...], "dx": [...], "dy": [...]}',
                                    keys=sorted(spec))
        try:
            times = np.asarray(spec["times"], dtype=float)
            dx = np.asarray(spec["dx"], dtype=float)
            dy = np.asarray(spec.get("dy", np.zeros_like(times)), dtype=float)
        except (TypeError, ValueError):
            raise InvalidInputError("the times and displacements of a ZMP law must be numbers") from None
        return ZmpLaw(times, dx, dy, float(half_step), np.asarray(nominal, dtype=float))
    raise InvalidInputError("a ZMP law is one of 'I'…'V' or {times, dx, dy}", law=repr(spec)[:80])
