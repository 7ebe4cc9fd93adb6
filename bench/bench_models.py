"""Benchmarks of the biped models (issue 3), ratios measured in one run.

* The ZMP along a 1000-sample trajectory of the 20-link model (``Biped.zmp_many``: RNEA per
  sample, ground wrench, ZMP, support polygon, margin, CoP, unbalanced moment) vs 1000 bare
  ``pin.rnea`` calls on the same states (target: within 3x).
* The seed's link-sum route (``link_sum.gravito_inertial_wrench``: numpy kinematics from the
  table, vectorised over the samples) vs the same bare RNEA (informative: no target).
* Batch inverse dynamics ``Biped.inverse_dynamics`` (N, n) vs bare RNEA (target: within 2x).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from bench.timing import best_of
from screwzmp.models import load_biped
from screwzmp.models.link_sum import gravito_inertial_wrench

N = 1000


def _best(fn, repeat: int = 7) -> float:
    return best_of(fn, repeat)


def trajectory(b, n: int = N, T: float = 0.75):
    """A smooth walking-like trajectory (sinusoids per joint), seed order: q, q̇, q̈ (n, b.n)."""
    t = np.linspace(0.0, T, n)[:, None]
    rng = np.random.default_rng(1)
    amp = rng.uniform(0.05, 0.3, b.n)
    amp[:2] = 0.0  # no rocking about the foot edges ...
    w = 2 * np.pi / (2 * T) * rng.uniform(0.5, 2.0, b.n)
    ph = rng.uniform(0, 2 * np.pi, b.n)
    q = amp * np.sin(w * t + ph)
    q[:, 0] = np.arctan2(0.135, 1.06)  # ... but the body leant over the stance foot
    v = amp * w * np.cos(w * t + ph)
    a = -amp * w**2 * np.sin(w * t + ph)
    return q, v, a


def main() -> list[dict]:
    """Time the multibody ZMP of the 20-joint seed biped over a trajectory; returns the rows."""
    b = load_biped("vukobratovic20")
    q, v, a = trajectory(b)
    m, d = b.model, b.model.createData()
    Qp, Vp, Ap = b.to_pin_order(q), b.to_pin_order(v), b.to_pin_order(a)

    def bare():
        for k in range(N):
            pin.rnea(m, d, Qp[k], Vp[k], Ap[k])

    out = []
    t_bare = _best(bare)
    t_zmp = _best(lambda: b.zmp_many(q, v, a))
    res = b.zmp_many(q, v, a)
    ratio = t_zmp / t_bare
    out.append({"name": "20-link ZMP along 1000 samples / 1000 bare pin.rnea",
                "ratio": ratio, "target": "<= 3", "ok": ratio <= 3.0,
                "note": f"zmp_many {t_zmp * 1e3:.2f} ms, bare rnea {t_bare * 1e3:.2f} ms; "
                        f"{int(res.inside.sum())}/{N} samples inside the stance sole"})

    t_ls = _best(lambda: gravito_inertial_wrench(b, q, v, a))
    f, m_ = gravito_inertial_wrench(b, q, v, a)
    err = float(np.abs(f + res.forces).max() / np.abs(res.forces).max())
    out.append({"name": "seed link-sum route (numpy table kinematics, batch) / bare pin.rnea",
                "ratio": t_ls / t_bare, "target": "informative", "ok": True,
                "note": f"{t_ls * 1e3:.2f} ms per 1000 samples; max relative difference to RNEA {err:.1e}"})

    t_id = _best(lambda: b.inverse_dynamics(q, v, a))
    out.append({"name": "20-link inverse dynamics (N, n) in seed order / bare pin.rnea",
                "ratio": t_id / t_bare, "target": "<= 2", "ok": t_id / t_bare <= 2.0,
                "note": f"{t_id * 1e3:.2f} ms vs {t_bare * 1e3:.2f} ms"})
    return out


if __name__ == "__main__":  # pragma: no cover
    import json

    for r in main():
        print(json.dumps(r))
