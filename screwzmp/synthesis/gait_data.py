"""Normative human gait (``screwzmp/data/normal_gait.csv``) as smooth periodic joint-angle curves.

The table (provenance in ``screwzmp/data/normal_gait.README.md``) gives, every 2 % of one gait
cycle of one leg (0 % = heel strike of that leg), the mean sagittal hip flexion, knee flexion,
ankle dorsiflexion and pelvic tilt in degrees (clinical signs: flexion, dorsiflexion and anterior
tilt positive). Degrees are converted to radians here, once.

The curves are periodic by nature (100 % is the next heel strike), so each column is represented
by a truncated Fourier series fitted (least squares) to the 50 samples 0 %, 2 %, …, 98 % (the
100 % row repeats 0 % up to 0.05°). The series gives exact periodicity and smooth first and
second derivatives, which the dynamics needs (the accelerations of the prescribed synergy enter
the driving torques and the ZMP). With :data:`HARMONICS` = 10 harmonics the fit stays within
0.3° RMS of every column (``tests/test_synthesis_gait_data.py``).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from screwzmp.errors import InvalidInputError

__all__ = ["GAIT_CSV", "HARMONICS", "FourierCurve", "GaitCycle", "normal_gait"]

GAIT_CSV = Path(__file__).resolve().parent.parent / "data" / "normal_gait.csv"
HARMONICS = 10


@dataclass(frozen=True)
class FourierCurve:
    """A 1-periodic function f(c) = a0 + Σ_k (a_k cos 2πkc + b_k sin 2πkc), c in cycles.

    ``__call__(c, order)`` returns the ``order``-th derivative with respect to c (order 0, 1, 2),
    vectorised over any array ``c``.
    """

    a0: float
    a: np.ndarray  # (K,)
    b: np.ndarray  # (K,)

    def __call__(self, c, order: int = 0) -> np.ndarray:
        """The ``order``-th derivative (0, 1 or 2) of f with respect to c at ``c`` (any shape)."""
        c = np.asarray(c, dtype=float)
        k = np.arange(1, len(self.a) + 1)
        w = 2.0 * np.pi * k
        ph = np.multiply.outer(c, w)
        cos, sin = np.cos(ph), np.sin(ph)
        if order == 0:
            return self.a0 + cos @ self.a + sin @ self.b
        if order == 1:
            return (-sin * w) @ self.a + (cos * w) @ self.b
        if order == 2:
            return (-cos * w**2) @ self.a + (-sin * w**2) @ self.b
        raise InvalidInputError("only derivatives of order 0, 1 and 2 are available", order=order)

    @classmethod
    def fit(cls, c: np.ndarray, y: np.ndarray, harmonics: int = HARMONICS) -> "FourierCurve":
        """Least-squares fit of ``harmonics`` harmonics to samples ``y`` at cycle fractions ``c``."""
        k = np.arange(1, harmonics + 1)
        ph = np.multiply.outer(c, 2.0 * np.pi * k)
        A = np.hstack([np.ones((len(c), 1)), np.cos(ph), np.sin(ph)])
        coef, *_ = np.linalg.lstsq(A, y, rcond=None)
        return cls(float(coef[0]), coef[1 : harmonics + 1].copy(), coef[harmonics + 1 :].copy())


@dataclass(frozen=True)
class GaitCycle:
    """The human gait cycle of one leg as periodic curves of the cycle fraction c (0 … 1).

    Attributes (all :class:`FourierCurve`, radians): ``hip`` (hip flexion, thigh relative to
    the pelvis), ``knee`` (knee flexion), ``ankle`` (ankle dorsiflexion), ``pelvis`` (anterior
    pelvic tilt). ``samples`` holds the raw table in radians: dict of (50,) arrays plus
    ``"c"`` (cycle fraction). ``events`` the event timings of the header in cycle fractions:
    ``opposite_foot_off``, ``opposite_foot_contact``, ``foot_off``.
    """

    hip: FourierCurve
    knee: FourierCurve
    ankle: FourierCurve
    pelvis: FourierCurve
    samples: dict
    events: dict


_COLUMNS = {
    "hip": "hip_flexion_deg",
    "knee": "knee_flexion_deg",
    "ankle": "ankle_dorsiflexion_deg",
    "pelvis": "pelvic_tilt_deg",
}


def _read(path: Path) -> tuple[dict, dict]:
    rows, events = [], {}
    with open(path, newline="") as fh:
        lines = [ln for ln in fh]
    for ln in lines:
        if ln.startswith("#") and "Events in % of cycle" in ln:
            txt = ln.split(":", 1)[1]
            for key, name in (
                ("opposite foot off", "opposite_foot_off"),
                ("opposite foot contact", "opposite_foot_contact"),
                ("foot off", "foot_off"),
            ):
                part = txt.split(key, 1)[1].split(",")[0].split(".")[0:2]
                events[name] = float(".".join(part).strip().split()[0]) / 100.0
                txt = txt.split(key, 1)[1]
    body = [ln for ln in lines if not ln.startswith("#")]
    reader = csv.DictReader(body)
    for r in reader:
        rows.append(r)
    data = {"c": np.array([float(r["cycle_percent"]) for r in rows]) / 100.0}
    for key, col in _COLUMNS.items():
        data[key] = np.deg2rad(np.array([float(r[col]) for r in rows]))
    return data, events


@lru_cache(maxsize=4)
def normal_gait(harmonics: int = HARMONICS) -> GaitCycle:
    """The normative gait cycle of ``normal_gait.csv`` (cached), in radians."""
    data, events = _read(GAIT_CSV)
    keep = data["c"] < 1.0 - 1e-9  # 0 … 98 %: 100 % is the next heel strike
    curves = {k: FourierCurve.fit(data["c"][keep], data[k][keep], harmonics) for k in _COLUMNS}
    return GaitCycle(samples=data, events=events, **curves)
