"""Benchmark of the control simulation (issue 6).

* One 0.75 s single-support half-step of the 20-link biped (seed example 27.3.3: Δq15(0) =
  0.2 rad, Ω_max = 5 rad/s², ZMP feedback through the ankle, k_ZMP = 0.5; 750 samples of 1 ms,
  RK4 with four ABA calls per step, one RNEA, CRBA and the sensor model per sample): simulated
  time / wall-clock time, measured in this run (best of 5, after one warm-up that builds and
  caches the nominal and the reduced model). Target: at least 5x faster than real time.
* The same without ZMP feedback (local control only, Ω_max = 3 rad/s², no tipping): ratio to
  real time, informative.
* The cold start (nominal synthesis + reduced model + simulation) once, as a ratio to real time:
  informative.
"""

from __future__ import annotations

import time


from screwzmp.control import simulate_half_step
from screwzmp.control import nominal as _nominal
from screwzmp.control import plant as _plant

from bench.timing import best_of


def _best(fn, repeat: int = 5) -> float:
    return best_of(fn, repeat)


def main() -> list[dict]:
    _nominal.nominal_half_step.cache_clear()
    _plant.half_step_plant.cache_clear()
    t0 = time.perf_counter()
    r = simulate_half_step()
    cold = time.perf_counter() - t0
    T = float(r.t[-1])
    assert not r.tipped
    wall = _best(lambda: simulate_half_step())
    wall_local = _best(lambda: simulate_half_step(omega_max=3.0, zmp_feedback=False))
    return [
        {
            "name": "control: 0.75 s half-step, ZMP feedback (simulated / wall time)",
            "ratio": T / wall,
            "target": 5.0,
            "ok": T / wall >= 5.0,
            "note": f"{wall * 1e3:.0f} ms wall for {T:.2f} s simulated, {len(r.t) - 1} RK4 steps of 1 ms",
        },
        {
            "name": "control: 0.75 s half-step, local control only (simulated / wall time)",
            "ratio": 0.75 / wall_local,
            "target": None,
            "ok": True,
            "note": f"{wall_local * 1e3:.0f} ms wall",
        },
        {
            "name": "control: cold start (nominal + reduced model + run) vs real time",
            "ratio": T / cold,
            "target": None,
            "ok": True,
            "note": f"{cold * 1e3:.0f} ms wall, once per process",
        },
    ]


if __name__ == "__main__":
    for res in main():
        print(res)
