"""Physical constants shared by the whole library (one value of gravity everywhere).

``G`` is the magnitude g = 9.81 m/s² used by the seed examples (seed 000, 27.2-27.4) and by
every model here; ``GRAVITY`` is the same as a world vector (0, 0, −g), z up.
"""

from __future__ import annotations

import numpy as np

__all__ = ["GRAVITY", "G"]

#: g [m/s²], the magnitude of the models' gravity.
G = 9.81

#: Gravity of every model [m/s²], world frame (z up); read-only (copy it to change it).
GRAVITY = np.array([0.0, 0.0, -G])
GRAVITY.setflags(write=False)
