"""Benchmarks of the stability analysis (issue 7), ratios measured in one run.

* Exact closed-loop states of the 9-DOF mechanism with motors
  (``SagittalMechanism.accelerations_many``: crba + nle + one 9×9 solve per state) vs bare
  ``pin.crba`` + ``pin.nle`` on the same 20-DOF states (target: within 4x — the baseline has
  no 9×9 solve of the motor and unpowered-joint equations, which costs about as much as crba).
* The full analysis of the three control laws with 200 sampled states (``analyse``): wall time
  (informative; the lesson widget calls it on every slider move, target < 2 s).
* The aggregation test on the seed's 8×8 G (``aggregation_test``): time per call (target < 1 ms).
"""

from __future__ import annotations


import numpy as np
import pinocchio as pin

from screwzmp.models import load_biped
from screwzmp.stability import aggregation_test, analyse
from screwzmp.stability import seed_example as se
from screwzmp.stability.mechanism import SagittalMechanism

from bench.timing import best_of

N = 400


def _best(fn, repeat: int = 5) -> float:
    return best_of(fn, repeat)


def main() -> list[dict]:
    b = load_biped("vukobratovic20")
    m = SagittalMechanism(b)
    rng = np.random.default_rng(0)
    X = m.x0 + rng.normal(size=(N, 26)) * 0.01
    qs = np.tile(m.q0, (N, 1))
    vs = np.tile(m.v0, (N, 1))
    for k, x in enumerate(X):
        qa, va, _ = m._split(x)
        qs[k, m._a], vs[k, m._a] = qa, va
    qp, vp = b.to_pin(qs), b.to_pin(vs)
    model, data = b.model, b.data

    def bare():
        for q, v in zip(qp, vp):
            pin.crba(model, data, q)
            pin.nle(model, data, q, v)

    t_ours = _best(lambda: m.accelerations_many(X))
    t_bare = _best(bare)
    ratio = t_ours / t_bare
    t_an = _best(lambda: analyse(samples=200), repeat=3)
    G, V = se.G_TABLE_27_4[0], np.array([2.055, 0.6507, 0.4256, 0.1545, 0.7517, 0.7395, 0.1814, 0.3552])
    t_agg = _best(lambda: [aggregation_test(G, V) for _ in range(1000)]) / 1000
    return [
        {"name": f"mechanism states ({N}) vs bare crba+nle", "ratio": ratio, "target": 4.0,
         "ok": ratio <= 4.0, "note": f"{t_ours / N * 1e6:.0f} µs vs {t_bare / N * 1e6:.0f} µs per state"},
        {"name": "analyse(3 laws, 200 samples)", "value": t_an, "target": 2.0, "ok": t_an <= 2.0,
         "note": "seconds, wall time"},
        {"name": "aggregation_test 8×8", "value": t_agg * 1e3, "target": 1.0, "ok": t_agg * 1e3 <= 1.0,
         "note": "milliseconds per call"},
    ]


if __name__ == "__main__":  # pragma: no cover
    for row in main():
        print(row)
