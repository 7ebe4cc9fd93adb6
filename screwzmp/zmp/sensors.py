"""The ZMP from force sensors: a 6-axis force/torque sensor (or force plate) and the three
vertical force sensors A, B, C of seed 000 (section 27.3.2, Fig. 27.19, eq. 27.39).

**6-axis sensor** (seed 001 §VI-B; seed 002 (A),(B) with N = 1): a sensor whose axes are
parallel to the sole (z normal to it) measures ``F`` and ``M`` about its own origin. With
``dz`` the z coordinate of the sensor origin *above the contact surface, along the sensor's z
axis* (the surface is the plane z = −dz of the sensor axes), the CoP in sensor axes is

    COPx = (−M_y − F_x·dz) / F_z,    COPy = (M_x − F_y·dz) / F_z,    COPz = −dz.

``dz = 0``: sensor at the sole (eq. 15). A force plate whose z axis points down and whose origin
lies ``d`` below the surface has ``dz = +d`` (the plate-depth term of the shared data README);
an ankle sensor with z up at height ``h`` above the sole has ``dz = +h``. The formula is
unchanged when (F, M) are replaced by (−F, −M), so action or reaction does not matter.

**Three sensors** (seed 000 eq. 27.39): vertical forces R_A at the heel (x = −d₂, y = 0) and
R_B, R_C at the front (x = d₁, y = ±s; B on +y), the nominal ZMP at the origin "0":

    s (ΔR_B − ΔR_C) = R_z Δy,    d₁ (ΔR_B + ΔR_C) − d₂ ΔR_A = R_z Δx.                (27.39)

(The seed writes the left sides as M_x and M_y; its M_y is the moment that tips the foot
forward, i.e. −(right-hand M_y) in our axes.) The layout of Fig. 27.19 has no numbers in the
seed; :data:`HUMAN_LAYOUT` is this library's one stated, human-like choice.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import resources
from typing import Any

import numpy as np

from screwzmp.checks import as_array, as_batch3, finite_scalar
from screwzmp.errors import InvalidInputError, ZmpUndefinedError

__all__ = [
    "HUMAN_LAYOUT",
    "SOLE",
    "SensorLayout",
    "sensor_cop",
    "three_sensor_deviation",
    "three_sensor_zmp",
]

def _sole() -> dict:
    """The one stated sole (``screwzmp/data/models/sole.toml``, shared with the biped models)."""
    with resources.files("screwzmp.data").joinpath("models/sole.toml").open("rb") as fh:
        d = tomllib.load(fh)
    length, width, heel = float(d["length"]), float(d["width"]), float(d["heel"])
    return {"length": length, "width": width, "x_min": -heel, "x_max": length - heel,
            "y_min": -width / 2, "y_max": width / 2}


#: The sole this library assumes for a human-sized foot (metres, sole frame with origin at the
#: nominal ZMP "0" below the ankle, x forward, y to the left): 0.24 m × 0.10 m, the heel edge
#: 0.06 m behind the origin — read from the same file as the bipeds' soles.
SOLE = _sole()


@dataclass(frozen=True)
class SensorLayout:
    """Fig. 27.19 of seed 000: sensor A at (−d2, 0), B at (d1, +s), C at (d1, −s) (metres)."""

    d1: float = 0.12
    d2: float = 0.06
    s: float = 0.04

    def positions(self) -> np.ndarray:
        """(3, 3): the sensor points A, B, C in the sole frame (z = 0)."""
        return np.array([[-self.d2, 0.0, 0.0], [self.d1, self.s, 0.0], [self.d1, -self.s, 0.0]])


#: The one human-like sensor layout used by default (seed 000 gives none): heel sensor 6 cm
#: behind the ankle (under the heel edge of :data:`SOLE`), two sensors under the metatarsal
#: heads 12 cm in front of it, 4 cm either side of the foot's axis.
HUMAN_LAYOUT = SensorLayout(d1=0.12, d2=0.06, s=0.04)


def sensor_cop(forces: Any, moments: Any, dz: float = 0.0, min_fz: float = 0.0, invalid: str = "raise") -> np.ndarray:
    """CoP from a 6-axis sensor / force plate, in sensor axes: (N, 3) or (3,) → same shape.

    ``dz``: z coordinate of the sensor origin above the contact surface (see module doc).
    Samples with ``|F_z| ≤ min_fz`` have no CoP: ``invalid="raise"`` (ZmpUndefinedError naming
    the first one) or ``"nan"``.
    """
    if not (isinstance(invalid, str) and invalid in ("raise", "nan")):
        raise InvalidInputError('invalid must be "raise" or "nan"', invalid=repr(invalid))
    F = as_batch3(forces, "forces")
    single = F.shape[0] == 1 and np.ndim(forces) == 1
    M = as_batch3(moments, "moments", n=F.shape[0])
    d = finite_scalar(dz, "dz")
    fz = F[:, 2]
    bad = ~(np.abs(fz) > max(finite_scalar(min_fz, "min_fz"), 0.0))
    out = np.empty((max(F.shape[0], M.shape[0]), 3))
    with np.errstate(divide="ignore", invalid="ignore"):
        out[:, 0] = (-M[:, 1] - F[:, 0] * d) / fz
        out[:, 1] = (M[:, 0] - F[:, 1] * d) / fz
    out[:, 2] = -d
    if np.any(bad):
        if invalid == "nan":
            out[bad] = np.nan
        else:
            i = int(np.flatnonzero(bad)[0])
            raise ZmpUndefinedError(
                f"sample {i}: the normal force F_z = {fz[i]:.3g} N is (nearly) zero, so the "
                "centre of pressure does not exist (nobody stands on the sensor)",
                sample=i, fz=float(fz[i]),
            )
    return out[0] if single else out


def _forces(x: Any, name: str) -> np.ndarray:
    a = as_array(x, name)
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{name} must be finite numbers")
    return a


def three_sensor_zmp(R_A: Any, R_B: Any, R_C: Any, layout: SensorLayout = HUMAN_LAYOUT) -> np.ndarray:
    """Absolute ZMP (sole frame, z = 0) from the three vertical forces (scalars or (N,)).

    ``x = (d1 (R_B + R_C) − d2 R_A)/R_z``, ``y = s (R_B − R_C)/R_z``, ``R_z = R_A + R_B + R_C``:
    eq. 27.39 with the nominal forces zero (the CoP of the three sensor forces).
    """
    a, b, c = (_forces(v, n) for v, n in ((R_A, "R_A"), (R_B, "R_B"), (R_C, "R_C")))
    a, b, c = np.broadcast_arrays(a, b, c)
    Rz = a + b + c
    if np.any(~(Rz > 0)):
        raise ZmpUndefinedError("the three sensor forces sum to zero or less: no ZMP", R_z=Rz.tolist())
    x = (layout.d1 * (b + c) - layout.d2 * a) / Rz
    y = layout.s * (b - c) / Rz
    return np.stack([x, y, np.zeros_like(x)], axis=-1)


def three_sensor_deviation(dR_A: Any, dR_B: Any, dR_C: Any, R_z: Any,
                           layout: SensorLayout = HUMAN_LAYOUT) -> np.ndarray:
    """Seed 000 eq. 27.39: ZMP displacement ``(Δx, Δy, 0)`` from the nominal point 0, given the
    deviations ΔR_A, ΔR_B, ΔR_C of the measured forces from their nominal values and the total
    vertical reaction R_z (scalars or (N,))."""
    a, b, c, rz = (_forces(v, n) for v, n in ((dR_A, "dR_A"), (dR_B, "dR_B"), (dR_C, "dR_C"), (R_z, "R_z")))
    a, b, c, rz = np.broadcast_arrays(a, b, c, rz)
    if np.any(~(rz > 0)):
        raise ZmpUndefinedError("the total vertical reaction R_z must be positive", R_z=rz.tolist())
    dx = (layout.d1 * (b + c) - layout.d2 * a) / rz
    dy = layout.s * (b - c) / rz
    return np.stack([dx, dy, np.zeros_like(dx)], axis=-1)
