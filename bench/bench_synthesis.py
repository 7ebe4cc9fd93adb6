"""Benchmarks of the gait synthesis (issue 5), measured in one run.

* One half-step of the semi-inverse synthesis (seed example: 14-link biped, law V, S = 0.6 m,
  T/2 = 0.75 s, 100 samples/s, everything: synergy, multiple shooting, the full-multibody ZMP
  check and the torques). Target: under 2 s on this machine (``value`` in seconds). The same
  time is also given as a ratio to bare ``pin.rnea`` calls of the 14-link model, timed in the
  same run (how many RNEA evaluations the whole synthesis costs), for comparison across machines.
* Preview control of the same half-step (informative, no target).
"""

from __future__ import annotations


import numpy as np
import pinocchio as pin

from screwzmp.models import load_biped
from screwzmp.synthesis import synthesize
from screwzmp.synthesis.preview import preview_synthesize

from bench.timing import best_of


def _best(fn, repeat: int = 3) -> float:
    return best_of(fn, repeat)


def main() -> list[dict]:
    b = load_biped("vukobratovic14")
    synthesize(b, "V")  # warm-up (imports, caches)
    t_syn = _best(lambda: synthesize(b, "V"))
    m, d = b.model, b.data
    rng = np.random.default_rng(0)
    Q, V, A = (rng.normal(size=(1000, b.n)) * s for s in (0.3, 1.0, 3.0))

    def bare():
        for k in range(1000):
            pin.rnea(m, d, Q[k], V[k], A[k])

    t_rnea = _best(bare, 5) / 1000.0
    t_prev = _best(lambda: preview_synthesize(b, "V"))
    return [
        {"name": "semi-inverse half-step (law V, 100 samples/s)", "value": round(t_syn, 3),
         "target": 2.0, "ok": bool(t_syn < 2.0),
         "note": f"seconds; = {t_syn / t_rnea:.0f} bare pin.rnea calls of the 14-link model "
                 f"({t_rnea * 1e6:.1f} µs each, same run)"},
        {"name": "preview-control half-step (law V, 100 samples/s)", "value": round(t_prev, 3),
         "target": None, "ok": True, "note": "seconds, informative (8 half-steps previewed twice: plain and one two-stage "
                 "correction; each plan realised by whole-body IK and checked by the multibody ZMP)"},
    ]
