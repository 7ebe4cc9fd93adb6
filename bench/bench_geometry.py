"""Benchmarks of the geometry/ZMP core (issue 2), ratios measured in one run.

* ``zmp_many`` on 10⁶ wrenches vs a bare numpy evaluation of seed 001 eq. 15 on the same
  arrays (target: within 3x), on a horizontal ground and on a tilted one (there the baseline
  is eq. 15 after rotating the arrays into the ground frame);
* ``zmp_many`` vs looping the scalar API ``explicit_zmp(Wrench(f, m))`` (target ≥ 50x; the loop
  is timed on a subsample and scaled);
* ``construct_zmp_many`` vs ``zmp_many`` (target within 10x).
"""

from __future__ import annotations

import numpy as np

from bench.timing import best_of
from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import construct_zmp_many, explicit_zmp, zmp_many

N = 1_000_000
N_LOOP = 3_000


def _best(fn, repeat: int = 5) -> float:
    return best_of(fn, repeat)


def _data(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    F = rng.normal(size=(n, 3)) * [20.0, 20.0, 5.0] + [0.0, 0.0, 600.0]
    M = rng.normal(size=(n, 3)) * 10.0
    return F, M


def bare_eq15(F: np.ndarray, M: np.ndarray) -> np.ndarray:
    """Seed 001 eq. 15 on the floor written bare: ZMP = (-M_y/F_z, M_x/F_z, 0) for (N, 3)
    arrays F (N), M (N·m) about the origin; the reference the library's speed is compared with."""
    fz = F[:, 2]
    return np.stack([-M[:, 1] / fz, M[:, 0] / fz, np.zeros_like(fz)], axis=1)


def main() -> list[dict]:
    """Time the vectorised ZMP (eq. 15) against :func:`bare_eq15`; returns the rows."""
    rng = np.random.default_rng(0)
    F, M = _data(N, rng)
    out = []

    t_bare = _best(lambda: bare_eq15(F, M))
    t_many = _best(lambda: zmp_many(F, M))
    assert np.allclose(zmp_many(F, M), bare_eq15(F, M))
    out.append({"name": "zmp_many / bare numpy eq. 15 (10^6, horizontal ground)",
                "ratio": t_many / t_bare, "target": "<= 3", "ok": t_many / t_bare <= 3.0,
                "note": f"zmp_many {t_many * 1e3:.1f} ms, bare {t_bare * 1e3:.1f} ms (incl. input validation)"})

    g = Plane([0.1, -0.2, 0.05], [0.1, 0.2, 1.0])
    R = g.ground_frame().rotation
    o = g.point

    def bare_tilted():
        Fg = F @ R
        Mg = (M - np.cross(o, F)) @ R  # moment about o, ground axes
        z0 = bare_eq15(Fg, Mg)
        return z0 @ R.T + o

    t_bare_t = _best(bare_tilted, 3)
    t_many_t = _best(lambda: zmp_many(F, M, g), 3)
    assert np.allclose(zmp_many(F, M, g), bare_tilted())
    out.append({"name": "zmp_many / bare numpy eq. 15 in the ground frame (10^6, tilted ground)",
                "ratio": t_many_t / t_bare_t, "target": "<= 3", "ok": t_many_t / t_bare_t <= 3.0,
                "note": f"zmp_many {t_many_t * 1e3:.1f} ms, bare {t_bare_t * 1e3:.1f} ms"})

    Fs, Ms = F[:N_LOOP], M[:N_LOOP]
    t_loop = _best(lambda: [explicit_zmp(Wrench(f, m)) for f, m in zip(Fs, Ms)], 2) * (N / N_LOOP)
    out.append({"name": "scalar-API loop / zmp_many (10^6)", "ratio": t_loop / t_many,
                "target": ">= 50", "ok": t_loop / t_many >= 50.0,
                "note": f"loop timed on {N_LOOP} samples and scaled: {t_loop:.1f} s for 10^6"})

    t_con = _best(lambda: construct_zmp_many(F, M), 3)
    out.append({"name": "construct_zmp_many / zmp_many (10^6)", "ratio": t_con / t_many,
                "target": "<= 10", "ok": t_con / t_many <= 10.0,
                "note": f"construct_zmp_many {t_con * 1e3:.1f} ms (every intermediate of steps 1-4)"})
    return out


if __name__ == "__main__":
    for r in main():
        print(r)
