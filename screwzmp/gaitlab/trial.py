"""One C3D trial analysed for the REST API and the lesson: a plain function from bytes or a
path to a JSON-ready dict (no web framework here, so a worker process can run it).

Shape (SI units, lab frame; ``null`` where a plate, or every plate, is unloaded)::

    {"rate": Hz, "time": [N],
     "plates": [{"type": 4, "corners": [[x, y, z]×4], "centre": [x, y, z], "depth": m,
                 "cop": [[x, y, z] or null]×N, "force": [[fx, fy, fz]]×N,
                 "free_moment": [T_n or null]×N}],
     "zmp": [[x, y, z] or null]×N, "double_support": [bool]×N,
     "markers": {"labels": [...], "rate": Hz}, "min_fz": N, "samples": N, "step": k}

``force`` is the ground reaction on the foot (what pushes the subject up), ``free_moment`` its
moment about the CoP along the plate's upward normal (see :mod:`screwzmp.gaitlab.plates`).
``step`` keeps one analog sample in ``step`` (``rate`` is then ``analog_rate / step``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from screwzmp.errors import InvalidInputError
from screwzmp.gaitlab.c3d import MAX_ANALOG_SAMPLES, MAX_C3D_BYTES, C3dTrial, read_c3d
from screwzmp.gaitlab.plates import DEFAULT_MIN_FZ, trial_reactions, whole_body_zmp

__all__ = ["MAX_OUTPUT_SAMPLES", "analyse_c3d", "trial_summary"]

#: At most this many samples per series in one answer (choose ``step`` to stay below).
MAX_OUTPUT_SAMPLES = 20_000


def _rows(a: np.ndarray, digits: int = 6) -> list:
    """(N, 3) → list of [x, y, z] or None for NaN rows (rounded to ``digits`` decimals)."""
    r = np.round(a, digits)
    bad = ~np.isfinite(r).all(axis=1)
    out = r.tolist()
    for i in np.flatnonzero(bad):
        out[i] = None
    return out


def _vals(a: np.ndarray, digits: int = 6) -> list:
    r = np.round(a, digits)
    return [None if not np.isfinite(v) else v for v in r.tolist()]


def trial_summary(trial: C3dTrial, min_fz: float = DEFAULT_MIN_FZ, step: int = 1,
                  markers: bool = False) -> dict[str, Any]:
    """The JSON-ready analysis of a loaded trial (module doc); ``markers=True`` adds the
    marker positions (``"positions"``: frames × markers × [x, y, z] or null) and their times."""
    if not (isinstance(step, int) and not isinstance(step, bool) and step >= 1):
        raise InvalidInputError("step must be a whole number ≥ 1 (keep one sample in step)",
                                step=repr(step))
    n_out = -(-len(trial) // step)
    if n_out > MAX_OUTPUT_SAMPLES:
        need = -(-len(trial) // MAX_OUTPUT_SAMPLES)
        raise InvalidInputError(
            f"the trial has {len(trial)} samples; with step={step} the answer would hold "
            f"{n_out} samples per series, more than {MAX_OUTPUT_SAMPLES}: use step ≥ {need}",
            samples=len(trial), step=step, limit=MAX_OUTPUT_SAMPLES)
    reactions = trial_reactions(trial, min_fz)
    body = whole_body_zmp(reactions)
    sl = slice(None, None, step)
    plates = []
    for r in reactions:
        p = r.plate
        plates.append({
            "type": p.type,
            "corners": np.round(p.corners, 6).tolist(),
            "centre": np.round(p.centre, 6).tolist(),
            "normal": np.round(p.normal, 9).tolist(),
            "depth": round(p.depth, 6),
            "cop": _rows(r.cop[sl]),
            "force": np.round(r.force[sl], 4).tolist(),
            "free_moment": _vals(r.free_moment[sl], 5),
        })
    out: dict[str, Any] = {
        "rate": trial.analog_rate / step,
        "time": np.round(trial.time[sl], 6).tolist(),
        "plates": plates,
        "zmp": _rows(body.zmp[sl]),
        "double_support": body.double_support[sl].tolist(),
        "markers": {"labels": list(trial.marker_labels), "rate": trial.marker_rate},
        "min_fz": float(min_fz),
        "samples": len(trial),
        "step": step,
    }
    if markers:
        F = trial.markers.shape[0]
        out["markers"]["time"] = np.round(trial.marker_time, 6).tolist()
        out["markers"]["positions"] = [_rows(trial.markers[k]) for k in range(F)]
    return out


def analyse_c3d(src: Any, *, min_fz: float = DEFAULT_MIN_FZ, step: int = 1,
                markers: bool = False, max_bytes: int = MAX_C3D_BYTES,
                max_samples: int = MAX_ANALOG_SAMPLES) -> dict[str, Any]:
    """Read a C3D trial (bytes of an upload, or a path) and analyse it: see the module doc.

    Raises :class:`~screwzmp.errors.RecordingFormatError` (not C3D, no platform, inconsistent
    parameters, too large) or :class:`~screwzmp.errors.InvalidInputError` (bad options).
    """
    if not (isinstance(min_fz, (int, float)) and np.isfinite(min_fz) and min_fz >= 0):
        raise InvalidInputError("min_fz must be a number of newtons ≥ 0", min_fz=repr(min_fz))
    trial = read_c3d(src, max_bytes=max_bytes, max_samples=max_samples)
    return trial_summary(trial, float(min_fz), step, markers)
