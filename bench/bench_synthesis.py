"""Benchmarks of the gait synthesis (issues 5, 12), measured in one run, with the load average.

* One half-step of the semi-inverse synthesis of the 14-link biped (law V, S = 0.6 m,
  T/2 = 0.75 s, 100 samples/s, everything: synergy, multiple shooting, the full-multibody ZMP
  check and the torques). Target ≤ 0.5 s (the lesson's sliders wait on it). Also given as a
  ratio to bare ``pin.rnea`` calls of the 14-link model timed in the same run (how many RNEA
  evaluations the whole synthesis costs), for comparison across machines.
* The same half-step of the 20-link biped. Target ≤ 2 s.
* A whole cycle with double support (20 % of each half-step, the walk of two half-steps) as a
  ratio to the 14-link half-step. Target ≤ 2.
* Preview control of the 14-link half-step (informative, no target).

Seconds depend on the machine's load: ``/proc/loadavg`` is read before and after and reported
beside every figure; the ratios are measured in the same run.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from bench.timing import best_of
from screwzmp.models import load_biped
from screwzmp.synthesis import synthesize, walk
from screwzmp.synthesis.preview import preview_synthesize


def _load() -> str:
    try:
        with open("/proc/loadavg") as fh:
            return " ".join(fh.read().split()[:3])
    except OSError:  # pragma: no cover - not Linux
        return "n/a"


def main() -> list[dict]:
    """Time the semi-inverse synthesis of both seed bipeds (ZMP law V); returns the rows."""
    load0 = _load()
    b = load_biped("vukobratovic14")
    b20 = load_biped("vukobratovic20")
    synthesize(b, "V")  # warm-up (imports, caches)
    synthesize(b20, "V")
    t_syn = best_of(lambda: synthesize(b, "V"), 3)
    t_20 = best_of(lambda: synthesize(b20, "V"), 3)
    t_cyc = best_of(lambda: walk(synthesize(b, "V", double_support_fraction=0.2), 2), 3)
    m, d = b.model, b.data
    rng = np.random.default_rng(0)
    Q, V, A = (rng.normal(size=(1000, b.n)) * s for s in (0.3, 1.0, 3.0))

    def bare():
        for k in range(1000):
            pin.rnea(m, d, Q[k], V[k], A[k])

    t_rnea = best_of(bare, 5) / 1000.0
    t_prev = best_of(lambda: preview_synthesize(b, "V"), 2)
    load = f"load average {load0} before, {_load()} after (2 cores)"
    return [
        {"name": "semi-inverse half-step, 14-link (law V, 100 samples/s)", "value": round(t_syn, 3),
         "target": 0.5, "ok": bool(t_syn <= 0.5),
         "note": f"seconds; = {t_syn / t_rnea:.0f} bare pin.rnea calls of the 14-link model "
                 f"({t_rnea * 1e6:.1f} µs each, same run); {load}"},
        {"name": "semi-inverse half-step, 20-link (law V, 100 samples/s)", "value": round(t_20, 3),
         "target": 2.0, "ok": bool(t_20 <= 2.0),
         "note": f"seconds; {t_20 / t_syn:.2f} × the 14-link half-step; {load}"},
        {"name": "cycle with double support (20 %) / 14-link half-step", "value": round(t_cyc / t_syn, 3),
         "target": 2.0, "ok": bool(t_cyc / t_syn <= 2.0),
         "note": f"ratio, same run ({t_cyc:.3f} s for the half-cycle synthesis and the walk of "
                 f"two half-steps); {load}"},
        {"name": "preview-control half-step (law V, 100 samples/s)", "value": round(t_prev, 3),
         "target": None, "ok": True, "note": "seconds, informative (8 half-steps previewed twice: "
                 f"plain and one two-stage correction; each plan realised by whole-body IK and "
                 f"checked by the multibody ZMP); {load}"},
    ]
