"""Benchmarks of the stability analysis (issue 7), ratios measured in one run.

* Exact closed-loop states of the 9-DOF mechanism with motors
  (``SagittalMechanism.accelerations_many``: crba + nle + one 9×9 solve per state) vs bare
  ``pin.crba`` + ``pin.nle`` on the same 20-DOF states (target: within 4x — the baseline has
  no 9×9 solve of the motor and unpowered-joint equations, which costs about as much as crba).
* The full analysis of the three control laws with 200 sampled states (``analyse``, its
  defaults: gains designed on the 26-state loop, the stance chain grouped, H_i chosen and tuned
  on the Perron root of G): wall time (target < 6 s), and one law with 150 samples as the lesson
  widget calls it on a slider move (the seed's eight subsystems; target < 2 s).
* What the stronger test costs, in the same run: the default analysis (H_i chosen among four
  shapes, then tuned by Powell's method on the Perron root of G — what proves law 1) against
  the same with every H_i the balanced γ = 0.95 Π solve, one law, no sampling (target ≤ 8×;
  the tuning is about 0.5 s per law).
* The fit of the seed's composite to its printed H⁸ for one reading of c_o*
  (:func:`screwzmp.stability.seed_rereading.composite_reading`, target < 5 s).
* The aggregation test on the seed's 8×8 G (``aggregation_test``): time per call (target < 1 ms).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from bench.timing import best_of
from screwzmp.models import load_biped
from screwzmp.stability import aggregation_test, analyse
from screwzmp.stability import seed_example as se
from screwzmp.stability.mechanism import SagittalMechanism

N = 400


def _best(fn, repeat: int = 5) -> float:
    return best_of(fn, repeat)


def main() -> list[dict]:
    """Time the sagittal mechanism's dynamics of the 20-joint biped over N states; returns the
    rows."""
    b = load_biped("vukobratovic20")
    m = SagittalMechanism(b)
    rng = np.random.default_rng(0)
    X = m.x0 + rng.normal(size=(N, 26)) * 0.01
    qs = np.tile(m.q0, (N, 1))
    vs = np.tile(m.v0, (N, 1))
    for k, x in enumerate(X):
        qa, va, _ = m._split(x)
        qs[k, m._a], vs[k, m._a] = qa, va
    qp, vp = b.to_pin_order(qs), b.to_pin_order(vs)
    model, data = b.model, b.data

    def bare():
        for q, v in zip(qp, vp):
            pin.crba(model, data, q)
            pin.nle(model, data, q, v)

    t_ours = _best(lambda: m.accelerations_many(X))
    t_bare = _best(bare)
    ratio = t_ours / t_bare
    t_an = _best(lambda: analyse(samples=200), repeat=2)
    t_widget = _best(lambda: analyse(laws=[1], samples=150, groups="seed", decomposition="loaded"),
                     repeat=2)
    t_new = _best(lambda: analyse(laws=[1], samples=0), repeat=2)
    # the same default analysis with every H_i the balanced solve: what the choice and the Powell
    # tuning of the H_i (which make the test prove law 1) cost
    t_old = _best(lambda: analyse(laws=[1], samples=0, lyapunov="balanced"), repeat=2)
    from screwzmp.stability.seed_rereading import composite_reading

    t_fit = _best(lambda: composite_reading(0.882), repeat=1)
    G, V = se.G_TABLE_27_4[0], np.array([2.055, 0.6507, 0.4256, 0.1545, 0.7517, 0.7395, 0.1814, 0.3552])
    t_agg = _best(lambda: [aggregation_test(G, V) for _ in range(1000)]) / 1000
    return [
        {"name": f"mechanism states ({N}) vs bare crba+nle", "ratio": ratio, "target": 4.0,
         "ok": ratio <= 4.0, "note": f"{t_ours / N * 1e6:.0f} µs vs {t_bare / N * 1e6:.0f} µs per state"},
        {"name": "analyse(3 laws, 200 samples)", "value": t_an, "target": 6.0, "ok": t_an <= 6.0,
         "note": "seconds, wall time"},
        {"name": "analyse(law 1, 150 samples) — one widget update", "value": t_widget, "target": 2.0,
         "ok": t_widget <= 2.0, "note": "seconds, wall time"},
        {"name": "H_i chosen and tuned (the proof) vs balanced H_i (law 1, default groups, no sampling)",
         "ratio": t_new / t_old, "target": 8.0, "ok": t_new / t_old <= 8.0,
         "note": f"{t_new:.2f} s vs {t_old:.2f} s"},
        {"name": "seed composite fitted to the printed H⁸ (one c_o*)", "value": t_fit, "target": 5.0,
         "ok": t_fit <= 5.0, "note": "seconds, 16 least-squares starts"},
        {"name": "aggregation_test 8×8", "value": t_agg * 1e3, "target": 1.0, "ok": t_agg * 1e3 <= 1.0,
         "note": "milliseconds per call"},
    ]


if __name__ == "__main__":  # pragma: no cover
    for row in main():
        print(row)
