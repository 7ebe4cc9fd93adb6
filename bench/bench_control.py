"""Benchmark of the control simulation (issues 6, 13).

* One 0.75 s single-support half-step of the 20-link biped (seed example 27.3.3: Δq15(0) =
  0.2 rad, Ω_max = 5 rad/s², ZMP feedback through the ankle, k_ZMP = 0.5; 750 samples of 1 ms,
  RK4 with four ABA calls per step, one RNEA (the model's ground wrench) and one reduced CRBA
  (the two-body model) per sample): simulated time / wall-clock time, best of 7 after a
  warm-up (the nominal's samples — inverse dynamics and ground wrenches of the 751 nominal
  states, ~16 ms — are computed once per nominal and kept, like the reduced model; the cold start
  below includes them). Target (issue 13): at least 8x real time on a quiet machine. The load average
  (``/proc/loadavg``) is printed beside it, and the same ratio from the process's CPU time (what a
  quiet machine would give, minus cache effects of the neighbours).
* The same without ZMP feedback (local control only, Ω_max = 3 rad/s²): informative.
* The cold start (nominal + reduced model + run) once, as a ratio to real time: informative.
* The gain curve k_ZMP → (mean ZMP deviation, ankle drift) at Ω_max = 3, 5, 7 for each reading of
  eqs. 27.43-27.45 (:mod:`screwzmp.control.curves`), against the seed's "about 1 cm at
  k_ZMP = 0.5, ankle not affected much": one row per reading and Ω (no target; the figures are
  the result), for the hand-made and the synthesised nominal, each row opening with where the
  curve stands against the seed's mark (:func:`screwzmp.control.curves.seed_mark`: the value at
  k_ZMP = 0.5, the least gain from which it stays ≤ 1 cm, the ankle there). ``python -m bench
  control`` prints them.
"""

from __future__ import annotations

import time

from bench.timing import best_of
from screwzmp.control import nominal as _nominal
from screwzmp.control import plant as _plant
from screwzmp.control import simulate_half_step
from screwzmp.control.curves import SEED_CLAIM, k_zmp_curves, seed_mark


def _loadavg() -> str:
    try:
        return open("/proc/loadavg").read().split()[0]
    except OSError:  # pragma: no cover
        return "?"


def _best_cpu(fn, repeat: int = 7) -> float:
    best = float("inf")
    for _ in range(repeat):
        c0 = time.process_time()
        fn()
        best = min(best, time.process_time() - c0)
    return best


def _speedup_over_former(repeat: int = 5) -> float | None:
    """CPU time of the former implementation / the new one, runs interleaved (best of each)."""
    try:
        from tests import legacy_half_step as legacy
    except ImportError:  # pragma: no cover - bench run outside the repository
        return None
    legacy.simulate_half_step()
    new, old = float("inf"), float("inf")
    for _ in range(repeat):
        c0 = time.process_time()
        simulate_half_step()
        new = min(new, time.process_time() - c0)
        c0 = time.process_time()
        legacy.simulate_half_step()
        old = min(old, time.process_time() - c0)
    return old / new


def _pinocchio_share(cpu_run: float, n_samples: int, repeat: int = 2000) -> dict:
    """CPU time of the pinocchio calls one sample makes (4 ABA on the reduced model — RK4's k1
    is the measured acceleration —, one RNEA on the full model for the ground wrench, one CRBA
    for the two-body model) against the whole sample's CPU time (``cpu_run / n_samples``)."""
    import numpy as np
    import pinocchio as pin

    from screwzmp.control.nominal import nominal_half_step
    from screwzmp.control.simulation import plant_for

    plant = plant_for(nominal_half_step())
    d, rm = plant.new_data(), plant.rmodel
    q, v, tau = np.full(plant.n, 0.1), np.zeros(plant.n), np.zeros(plant.n)
    full = plant.biped.model
    fd = full.createData()
    qf = plant.q_locked.copy()
    zf = np.zeros(full.nv)

    def one():
        for _ in range(4):
            pin.aba(rm, d, q, v, tau)
        pin.rnea(full, fd, qf, zf, zf)
        pin.crba(rm, d, q)

    one()
    c0 = time.process_time()
    for _ in range(repeat):
        one()
    pin_us = (time.process_time() - c0) / repeat * 1e6
    return {"sample_us": cpu_run / n_samples * 1e6, "pinocchio_us": pin_us}


def _curve_rows(nominal=None, label: str = "hand-made") -> list[dict]:
    data = k_zmp_curves(nominal=nominal)
    rows = []
    for name, r in data["readings"].items():
        for om, pts in r["curves"].items():
            cells = []
            for p in pts:
                if p["tipped"]:
                    cells.append(f"k={p['k_zmp']:g}: tips {p['tip_edge']} at {p['tip_time']:.3f}s")
                else:
                    cells.append(f"k={p['k_zmp']:g}: {100 * p['mean_zmp_deviation']:.2f} cm, "
                                 f"ankle {p['ankle_drift']:.3f} rad")
            mark = seed_mark(pts)
            rows.append({
                "name": f"control: k_ZMP curve, {label} nominal, reading '{name}', Ω = {om} rad/s² "
                        "(mean |ΔZMP|, max |Δq4|)",
                "ratio": None, "target": None, "ok": True,
                "seed_mark": mark["text"],
                "note": "SEED'S MARK: " + mark["text"] + " | curve: " + "; ".join(cells)
                        + f" — seed: {SEED_CLAIM['text']}",
            })
    return rows


def main() -> list[dict]:
    """Time the closed-loop half-step simulation (cold and warm); returns the rows."""
    _nominal.nominal_half_step.cache_clear()
    _plant.half_step_plant.cache_clear()
    t0 = time.perf_counter()
    r = simulate_half_step()
    cold = time.perf_counter() - t0
    T = float(r.t[-1])
    assert not r.tipped
    load0 = _loadavg()
    wall = best_of(lambda: simulate_half_step(), 7)
    cpu = _best_cpu(lambda: simulate_half_step())
    load1 = _loadavg()
    wall_local = best_of(lambda: simulate_half_step(omega_max=3.0, zmp_feedback=False), 5)
    speedup = _speedup_over_former()
    share = _pinocchio_share(cpu, len(r.t) - 1)
    rows = [
        {
            "name": "control: 0.75 s half-step, ZMP feedback (simulated / wall time)",
            "ratio": T / wall,
            "target": 8.0,
            "ok": T / wall >= 8.0,
            "note": f"{wall * 1e3:.0f} ms wall for {T:.2f} s simulated, {len(r.t) - 1} RK4 steps "
                    f"of 1 ms; load average {load0}-{load1} (2 cores); from CPU time: "
                    f"{T / cpu:.1f}x ({cpu * 1e3:.0f} ms)",
        },
        {
            "name": "control: where a sample's CPU time goes (pinocchio's share)",
            "ratio": share["pinocchio_us"] / share["sample_us"],
            "target": None,
            "ok": True,
            "note": f"{share['sample_us']:.0f} µs CPU per 1 ms sample, of which "
                    f"{share['pinocchio_us']:.0f} µs in pinocchio (4 ABA, 1 RNEA, 1 CRBA); the rest "
                    "is Python and numpy on 8-element arrays (~100 small operations per sample: "
                    "controller, sensing, RK4 bookkeeping). 8x real time needs <= 125 µs per "
                    "sample; pinocchio alone would allow "
                    f"{1e3 / share['pinocchio_us']:.0f}x",
        },
        {
            "name": "control: the half-step against the former single-function simulation "
                    "(CPU time, interleaved, same run)",
            "ratio": speedup,
            "target": None,
            "ok": True,
            "note": "tests/legacy_half_step.py (the code before issue 13's split) / the new code; "
                    "the former one ran 3-8x real time depending on load",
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
    from screwzmp.control.nominal import synthesised_half_step

    return rows + _curve_rows() + _curve_rows(synthesised_half_step(), "synthesised")


if __name__ == "__main__":
    for res in main():
        print(res)
