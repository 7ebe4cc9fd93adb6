"""Benchmark of the real humanoids (issue 14), a ratio measured in one run.

* The ZMP of Talos along a 1000-sample squat (``Humanoid.zmp_many``: one RNEA per sample, the
  base wrench to the world, the ZMP, the support polygon, margin, CoP) vs 1000 bare ``pin.rnea``
  calls of the same model on the same states (target: within 3x).
"""

from __future__ import annotations

import pinocchio as pin

from bench.timing import best_of
from screwzmp.humanoids import load_humanoid
from screwzmp.humanoids.postures import squat_motion

N = 1000


def main() -> list[dict]:
    """Time the ZMP of a Talos squat (N = 1000 samples) with pinocchio; returns the rows."""
    h = load_humanoid("talos")
    _, Q, V, A = squat_motion(h, 0.4, 2.0, N)
    m, d = h.model, h.model.createData()
    poly = h.support_polygon(Q[0], "double")

    def bare():
        for k in range(N):
            pin.rnea(m, d, Q[k], V[k], A[k])

    t_bare = best_of(bare, 7)
    t_zmp = best_of(lambda: h.zmp_many(Q, V, A, contact=poly), 7)
    ratio = t_zmp / t_bare
    return [{"name": "Talos ZMP along 1000 samples / 1000 bare pin.rnea", "ratio": ratio,
             "target": "<= 3", "ok": ratio <= 3.0, "bare_ms": 1e3 * t_bare, "zmp_ms": 1e3 * t_zmp}]
