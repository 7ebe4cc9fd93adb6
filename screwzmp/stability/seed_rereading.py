"""Which composite constant c_o* produced the seed's printed H⁸? (seed 000, 27.4.3, eqs. 27.50,
27.55, 27.70, 27.71)

The seed prints ``A_z^{8*}`` with ``c_o* = 0.882`` and ``f̄_N = 0.01387``. With f̄_N = 1/(I_o + Mρ²)
(eq. 27.50) = 1/72.1 kg·m² and M = 70.53 kg, ``c_o* = Mgρ/(I_o + Mρ²)`` gives a pendulum arm
ρ = 0.092 m for 0.882 and 0.919 m (I_o = 12.5 kg·m²) for 8.82: physically 8.82 is the plausible
value. But which one did the seed *compute with*? The printed H⁸ tells: eq. 27.70,
``ÃᵀH + HÃ = -G``, with the unprinted local gains k of the composite (``Ã = A_z* - b kᵀ``) and
some G. We look for gains k and a scalar G = α·I (the simplest "arbitrarily defined" G) that
reproduce the printed H⁸, for each reading of c_o*: a nonlinear least-squares fit (scipy
``least_squares``, entries of H relative to ``(H_ii H_jj)^½``, several deterministic starts).
The reading whose fit reproduces H⁸ to the printed digits is the one the seed used.

The printed levels are checked the same way: with H⁸ (printed or fitted) the region
``{V_8 ≤ V_80}`` reaches ``|Δq_N| = V_80 ((H⁻¹)_11)^½``; the largest V_80 inside the printed
±0.01 rad (unpowered) and ±0.077 rad (ankle) is ``min_j bound_j / ((H⁻¹)_jj)^½`` (eq. 27.71).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_continuous_lyapunov
from scipy.optimize import least_squares

from screwzmp.constants import G
from screwzmp.errors import InvalidInputError
from screwzmp.stability import seed_example as se

__all__ = ["READINGS", "CompositeReading", "composite_reading", "pendulum_from_constants"]

#: the two readings of the printed c_o* (1/s²)
READINGS = (0.882, 8.82)
#: the seed's mechanism mass (Table 27.2, 14-link total) and g
_MASS, _G = 70.53, G
#: gain scales of the fit (V/rad, V·s/rad, V/rad, V·s/rad, V/A)
_K_SCALE = np.array([1e3, 1e2, 1e3, 1e2, 1e-1])


def pendulum_from_constants(c0: float, f_n: float, mass: float = _MASS, g: float = _G) -> dict:
    """ρ (m) and I_o (kg·m²) that ``c_o* = Mgρ/J``, ``f̄_N = 1/J`` (J = I_o + Mρ², eq. 27.50)
    imply."""
    if not (np.isfinite(c0) and np.isfinite(f_n)) or f_n <= 0 or c0 <= 0:
        raise InvalidInputError("c_o* and f̄_N must be positive numbers", c0=c0, f_n=f_n)
    J = 1.0 / f_n
    rho = c0 * J / (mass * g)
    return {"J": J, "rho": rho, "I_o": J - mass * rho**2}


@dataclass(frozen=True)
class CompositeReading:
    """The fit for one reading of c_o*: ``gains`` k (5,), ``alpha`` (G = α I), ``H`` the fitted
    H⁸, ``max_relative_error`` of its entries against the printed H⁸ (relative to
    (H_ii H_jj)^½), ``poles`` of the fitted closed loop, ``V80_from_bounds`` the largest level
    inside the printed ±0.01/±0.077 rad with the fitted H, ``reach_printed`` the |Δq_N| and
    |Δq_c| that the printed V_80 = 0.3291 (and the 0.355 the table implies) reach with the
    printed H⁸, and the pendulum ``rho`` (m), ``I_o`` (kg·m²) this c_o* implies."""

    c0: float
    gains: np.ndarray
    alpha: float
    H: np.ndarray
    max_relative_error: float
    poles: np.ndarray
    V80_from_bounds: float
    reach_printed: dict
    rho: float
    I_o: float

    def as_dict(self) -> dict:
        """The rereading as plain data (the poles split into real and imaginary parts)."""
        return {"c0": self.c0, "gains": self.gains, "alpha": self.alpha, "H": self.H,
                "max_relative_error": self.max_relative_error, "poles_real": self.poles.real,
                "poles_imag": self.poles.imag, "V80_from_bounds": self.V80_from_bounds,
                "reach_printed": self.reach_printed, "rho": self.rho, "I_o": self.I_o}


def _level(H, bounds=(0.01, 0.077)) -> float:
    Hi = np.linalg.inv(H)
    return float(min(bounds[0] / np.sqrt(Hi[0, 0]), bounds[1] / np.sqrt(Hi[2, 2])))


def composite_reading(c0: float, starts: int = 16) -> CompositeReading:
    """Fit the seed's composite with ``c_o* = c0`` to its printed H⁸ (module text)."""
    c0 = float(c0)
    if not np.isfinite(c0):
        raise InvalidInputError("c_o* must be a finite number", c0=c0)
    H8 = se.H8_PRINTED
    A = se.A_Z8_PRINTED.copy()
    A[1, 0] = c0
    b = np.array([0.0, 0.0, 0.0, 0.0, float(se.B_Z8_PRINTED[-1])])
    d = np.sqrt(np.diag(H8))
    w = 1.0 / np.outer(d, d)
    iu = np.triu_indices(5)

    def H_of(p):
        Acl = A - np.outer(b, p[:5] * _K_SCALE)
        if np.max(np.linalg.eigvals(Acl).real) >= 0:
            return None, Acl
        return solve_continuous_lyapunov(Acl.T, -np.exp(p[5]) * np.eye(5)), Acl

    def resid(p):
        H, _ = H_of(p)
        if H is None or not np.all(np.isfinite(H)):
            return np.full(iu[0].size, 1e3)
        return ((H - H8) * w)[iu]

    rng = np.random.default_rng(0)
    best = None
    for _ in range(int(starts)):
        p0 = np.r_[rng.normal(size=5) * 0.1, rng.uniform(-2.0, 10.0)]
        r = least_squares(resid, p0, max_nfev=3000)
        if best is None or r.cost < best.cost:
            best = r
    H, Acl = H_of(best.x)
    Hi_p = np.linalg.inv(H8)
    reach = {f"V80={v:g}": {"q_N": float(v * np.sqrt(Hi_p[0, 0])), "q_c": float(v * np.sqrt(Hi_p[2, 2]))}
             for v in (float(se.V0_PRINTED[7]), 0.3552)}
    pend = pendulum_from_constants(c0, se.COMPOSITE_FN)
    return CompositeReading(c0, best.x[:5] * _K_SCALE, float(np.exp(best.x[5])), H,
                            float(np.abs(resid(best.x)).max()), np.linalg.eigvals(Acl),
                            _level(H), reach, pend["rho"], pend["I_o"])
