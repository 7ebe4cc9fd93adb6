"""Subsystem models of a mechanism with unpowered joints (seed 000, eqs. 27.47-27.59).

* A **powered subsystem** is one joint with its actuator (eq. 27.47 = 27.34): state
  ``x_c = (q, q̇, i_R)``, ``ẋ_c = A_c x_c + f_c P_c + b_c u`` (matrices from
  :class:`screwzmp.control.actuators.DcActuator`).
* The **unpowered joint** is modelled as an inverted pendulum (eqs. 27.49-27.50): the whole
  mechanism of mass M and inertia I_o about its mass centre, at distance ρ from the support
  point, ``q̈_N = c_o* q_N + f̄_N P_N`` with (small angles)

      c_o* = M g ρ / (I_o + M ρ²),    f̄_N = 1 / (I_o + M ρ²).

  (The seed prints ``M g/(I_o + Mρ²)`` for c_o*, which is not dimensionally a rate²; the
  pendulum equation ``(I_o + Mρ²) q̈ = M g ρ sin q + P`` gives the factor ρ.) The generalised
  force P_N of eq. 27.51 is whatever makes this exact.
* A **composite subsystem** (eqs. 27.52-27.55) joins one unpowered joint and one powered joint,
  state ``x_z = (q_N, q̇_N, q_c, q̇_c, i_R)``::

      A_z* = [[0,    1,    0,     0,    0  ],
              [c_o*, 0,    D1[0], D1[1], D1[2]],
              [0,    0,    0,     1,    0  ],
              [D2[0], D2[1], 0,   a22,  a23],
              [0,    0,    0,     a32,  a33]]
      F_z = [[0, 0], [f̄_N, 0], [0, 0], [0, f̄_c], [0, 0]],   B_z = (0, 0, 0, 0, b3)

  with the coupling forces ``P_N* = P_N - D1·x_c / f̄_N``, ``P_c* = P_c - D2·x_N / f̄_c``: the
  vectors D1 (influence of the powered on the unpowered joint) and D2 (the reverse) are free,
  and the model stays exact whatever they are (they are added to A and taken out of P).
* The **whole system** (eqs. 27.56-27.59) is the block-diagonal union of the subsystems, coupled
  only through their generalised forces: ``ẋ = A x + F P + B u``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np
from scipy.linalg import block_diag

from screwzmp.checks import finite_scalar
from screwzmp.constants import G
from screwzmp.errors import InvalidInputError

__all__ = [
    "GRAVITY",
    "Subsystem",
    "actuator_terms",
    "composite_subsystem",
    "pendulum_constants",
    "pendulum_subsystem",
    "powered_subsystem",
    "whole_system",
]

GRAVITY = G  # g [m/s²] (screwzmp.constants)

_TERMS = ("a22", "a23", "a32", "a33", "b", "f")


def actuator_terms(actuator: Any) -> dict[str, float]:
    """The six actuator terms (a22, a23, a32, a33, b, f) of eq. 27.34 as floats.

    Accepts a :class:`screwzmp.control.actuators.DcActuator` (fields ``b3``, ``f2``) or any
    mapping/object with keys ``a22, a23, a32, a33, b, f`` (or ``b3``, ``f2``).
    """
    out = {}
    for key in _TERMS:
        alt = {"b": "b3", "f": "f2"}.get(key)
        if isinstance(actuator, Mapping):
            val = actuator.get(key, actuator.get(alt) if alt else None)
        else:
            val = getattr(actuator, key, None)
            if val is None or callable(val) or isinstance(val, np.ndarray):
                val = getattr(actuator, alt, None) if alt else val
        if val is None:
            raise InvalidInputError(
                f"the actuator needs the term {key} of eq. 27.34 (a22, a23, a32, a33, b, f)",
                missing=key,
            )
        val = float(val)
        if not np.isfinite(val):
            raise InvalidInputError(f"the actuator term {key} must be finite", **{key: val})
        out[key] = val
    if out["b"] == 0.0:
        raise InvalidInputError("the actuator input gain b must not be zero (no control)", b=0.0)
    return out


@dataclass(frozen=True)
class Subsystem:
    """One subsystem ``ẋ = A x + F P + B u`` (eq. 27.59), with names for its states.

    ``A`` (n_i, n_i), ``F`` (n_i, p_i) (p_i = 1 powered, 2 composite), ``B`` (n_i,);
    ``states`` names each coordinate, ``joints`` the joints it holds (unpowered first),
    ``angle_index`` the positions of the joint angles in the state.
    """

    name: str
    A: np.ndarray
    F: np.ndarray
    B: np.ndarray
    states: tuple[str, ...]
    joints: tuple[str, ...]
    angle_index: tuple[int, ...]
    composite: bool = False

    @property
    def order(self) -> int:
        """The number of states of the subsystem (rows of A)."""
        return self.A.shape[0]


def pendulum_constants(mass: float, inertia: float, rho: float, g: float = GRAVITY) -> tuple[float, float]:
    """``(c_o*, f̄_N)`` of the inverted pendulum of eqs. 27.49-27.50.

    ``mass`` M (kg) and ``inertia`` I_o (kg·m², about the mass centre, for the axis of the
    unpowered joint) of the whole mechanism, ``rho`` ρ (m) from the support point to the mass
    centre: ``c_o* = M g ρ /(I_o + Mρ²)`` (1/s²), ``f̄_N = 1/(I_o + Mρ²)`` (1/(kg·m²)).
    """
    vals = np.array([mass, inertia, rho, g], dtype=float)
    if not np.all(np.isfinite(vals)) or mass <= 0 or inertia < 0 or rho <= 0:
        raise InvalidInputError(
            "the pendulum needs a positive mass, a non-negative inertia and a positive "
            "distance ρ from the support point to the mass centre",
            mass=mass,
            inertia=inertia,
            rho=rho,
        )
    J = inertia + mass * rho**2
    return mass * g * rho / J, 1.0 / J


def pendulum_subsystem(c0: float, f_n: float) -> tuple[np.ndarray, np.ndarray]:
    """``(A_N, f_N)`` of eq. 27.50: ``A_N = [[0, 1], [c_o*, 0]]``, ``f_N = (0, f̄_N)``."""
    c0, f_n = finite_scalar(c0, "c0"), finite_scalar(f_n, "f_n")
    return np.array([[0.0, 1.0], [c0, 0.0]]), np.array([0.0, f_n])


def _vector(name, v, n) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise InvalidInputError(
            f"{name} must be {n} finite numbers", **{name: np.asarray(v).tolist()}
        )
    return v


def powered_subsystem(actuator: Any, joint: str = "q", name: str | None = None) -> Subsystem:
    """The powered subsystem of eq. 27.47 for one joint driven by ``actuator`` (eq. 27.34)."""
    t = actuator_terms(actuator)
    A = np.array([[0.0, 1.0, 0.0], [0.0, t["a22"], t["a23"]], [0.0, t["a32"], t["a33"]]])
    F = np.array([[0.0], [t["f"]], [0.0]])
    B = np.array([0.0, 0.0, t["b"]])
    return Subsystem(
        name or f"S({joint})",
        A,
        F,
        B,
        (f"Δ{joint}", f"Δ{joint}'", f"Δi_R({joint})"),
        (joint,),
        (0,),
    )


def composite_subsystem(
    c0: float,
    f_n: float,
    d1: Sequence[float],
    d2: Sequence[float],
    actuator: Any,
    joints: tuple[str, str] = ("qN", "qc"),
    name: str | None = None,
) -> Subsystem:
    """The composite subsystem ``(A_z*, F_z, B_z)`` of eqs. 27.53-27.55 (see the module text).

    ``c0`` c_o* (1/s²), ``f_n`` f̄_N (1/(kg·m²)), ``d1`` (3,) D1 on x_c = (q_c, q̇_c, i_R),
    ``d2`` (2,) D2 on x_N = (q_N, q̇_N), ``actuator`` the powered joint's actuator terms.
    Returns A (5, 5), F (5, 2), B (5,).
    """
    c0, f_n = finite_scalar(c0, "c0"), finite_scalar(f_n, "f_n")
    if f_n == 0.0:
        raise InvalidInputError("f̄_N must not be zero: it divides the coupling P_N* (eq. 27.55)")
    d1 = _vector("d1", d1, 3)
    d2 = _vector("d2", d2, 2)
    t = actuator_terms(actuator)
    A = np.zeros((5, 5))
    A[0, 1] = 1.0
    A[1, 0] = c0
    A[1, 2:5] = d1
    A[2, 3] = 1.0
    A[3, 0:2] = d2
    A[3, 3], A[3, 4] = t["a22"], t["a23"]
    A[4, 3], A[4, 4] = t["a32"], t["a33"]
    F = np.zeros((5, 2))
    F[1, 0] = f_n
    F[3, 1] = t["f"]
    B = np.array([0.0, 0.0, 0.0, 0.0, t["b"]])
    n, c = joints
    return Subsystem(
        name or f"S*({n}+{c})",
        A,
        F,
        B,
        (f"Δ{n}", f"Δ{n}'", f"Δ{c}", f"Δ{c}'", f"Δi_R({c})"),
        (n, c),
        (0, 2),
        composite=True,
    )


def whole_system(subsystems: Sequence[Subsystem]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, F, B)`` of the whole system S (eq. 27.58): block-diagonal unions of the subsystems'
    matrices, ``A`` (N, N), ``F`` (N, Σp_i), ``B`` (N, m); the subsystems are coupled only
    through the generalised forces P (eq. 27.59)."""
    if not subsystems:
        raise InvalidInputError("the system needs at least one subsystem")
    A = block_diag(*[s.A for s in subsystems])
    F = block_diag(*[s.F for s in subsystems])
    B = block_diag(*[s.B[:, None] for s in subsystems])
    return A, F, B
