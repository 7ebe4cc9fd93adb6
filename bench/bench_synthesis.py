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

Seconds depend on the machine's load: every row gives the wall time (best of the runs) and the
process's CPU time (``time.process_time``, best of the same runs: what the synthesis itself
costs, whatever else the cores do), with ``/proc/loadavg`` read before and after that row; the
targets are judged on the CPU time when the machine is loaded (load average above the core
count), on the wall time otherwise. The ratios are measured in the same run.
"""

from __future__ import annotations

import os
import time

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


def _timed(fn, repeat: int = 3) -> tuple[float, float, str]:
    """(best wall time, best CPU time [s], the load average before → after) of ``repeat`` calls."""
    before = _load()
    wall = cpu = float("inf")
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall = min(wall, time.perf_counter() - w0)
        cpu = min(cpu, time.process_time() - c0)
    return wall, cpu, f"load average {before} → {_load()}"


def _loaded() -> bool:
    try:
        return os.getloadavg()[0] > (os.cpu_count() or 1)
    except OSError:  # pragma: no cover - not Unix
        return False


def main() -> list[dict]:
    """Time the semi-inverse synthesis of both seed bipeds (ZMP law V); returns the rows."""
    b = load_biped("vukobratovic14")
    b20 = load_biped("vukobratovic20")
    synthesize(b, "V")  # warm-up (imports, caches)
    synthesize(b20, "V")
    w14, c14, l14 = _timed(lambda: synthesize(b, "V"))
    w20, c20, l20 = _timed(lambda: synthesize(b20, "V"))
    wcy, ccy, lcy = _timed(lambda: walk(synthesize(b, "V", double_support_fraction=0.2), 2))
    m, d = b.model, b.data
    rng = np.random.default_rng(0)
    Q, V, A = (rng.normal(size=(1000, b.n)) * s for s in (0.3, 1.0, 3.0))

    def bare():
        for k in range(1000):
            pin.rnea(m, d, Q[k], V[k], A[k])

    t_rnea = best_of(bare, 5) / 1000.0
    wpr, cpr, lpr = _timed(lambda: preview_synthesize(b, "V"), 2)
    loaded = _loaded()
    v14, v20, vcy = (c14, c20, ccy / c14) if loaded else (w14, w20, wcy / w14)
    judged = "CPU time (machine loaded)" if loaded else "wall time"
    return [
        {"name": "semi-inverse half-step, 14-link (law V, 100 samples/s)", "value": round(v14, 3),
         "target": 0.5, "ok": bool(v14 <= 0.5),
         "note": f"seconds, {judged}; wall {w14:.3f} s, CPU {c14:.3f} s; = {c14 / t_rnea:.0f} bare "
                 f"pin.rnea calls of the 14-link model ({t_rnea * 1e6:.1f} µs each, same run); {l14}"},
        {"name": "semi-inverse half-step, 20-link (law V, 100 samples/s)", "value": round(v20, 3),
         "target": 2.0, "ok": bool(v20 <= 2.0),
         "note": f"seconds, {judged}; wall {w20:.3f} s, CPU {c20:.3f} s; {c20 / c14:.2f} × the "
                 f"14-link half-step (CPU); {l20}"},
        {"name": "cycle with double support (20 %) / 14-link half-step", "value": round(vcy, 3),
         "target": 2.0, "ok": bool(vcy <= 2.0),
         "note": f"ratio, {judged}, same run (wall {wcy:.3f} s, CPU {ccy:.3f} s for the "
                 f"half-cycle synthesis and the walk of two half-steps; wall ratio {wcy / w14:.2f}, "
                 f"CPU ratio {ccy / c14:.2f}); {lcy}"},
        {"name": "preview-control half-step (law V, 100 samples/s)", "value": round(wpr, 3),
         "target": None, "ok": True, "note": "seconds (wall), informative (8 half-steps previewed "
                 "twice: plain and one two-stage correction; each plan realised by whole-body IK "
                 f"and checked by the multibody ZMP); CPU {cpr:.3f} s; {lpr}"},
    ]
