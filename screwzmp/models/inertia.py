"""Inertia of point masses (seed 002, derivation 3) and of a biped about its centre of mass.

Seed 002 derives, for point masses ``m_i`` at ``p_i`` (origin at the centre of mass) rotating with
``ω``, the angular momentum ``L = Σ p_i × (m_i ω × p_i) = (Σ m_i p̂_i p̂_iᵀ) ω``, where ``p̂`` is the
skew matrix of ``p`` (``p̂ x = p × x``). So the inertia tensor of the masses is

    I = Σ m_i p̂_i p̂_iᵀ = Σ m_i (|p_i|² 1 − p_i p_iᵀ).

:func:`point_mass_inertia` computes it (batch over masses, vectorised); the tests hold it equal
to pinocchio's ``pin.Inertia`` of the same masses and to ``pin.ccrba`` of a biped whose links are
reduced to point masses.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from screwzmp.checks import as_array, as_vec3
from screwzmp.errors import InvalidInputError
from screwzmp.geometry.frames import skew  # p̂ x = p × x: (3,) → (3, 3), (N, 3) → (N, 3, 3)

__all__ = ["point_mass_angular_momentum", "point_mass_inertia", "skew"]


def point_mass_inertia(masses: Any, points: Any, about: Any = None) -> np.ndarray:
    """``Σ m_i p̂_i p̂_iᵀ`` (3, 3) [kg m²] of masses (N,) [kg] at points (N, 3) [m], the ``p_i``
    taken from ``about`` (default: the masses' own centre of mass, as in seed 002)."""
    m = as_array(masses, "masses")
    p = as_array(points, "points")
    if m.ndim != 1 or p.shape != (m.shape[0], 3) or not (np.all(np.isfinite(m)) and np.all(np.isfinite(p))):
        raise InvalidInputError("point masses need masses (N,) and points (N, 3), all finite",
                                masses=list(m.shape), points=list(p.shape))
    if np.any(m < 0):
        raise InvalidInputError("masses must not be negative", masses=m.tolist())
    if about is None:
        if m.sum() <= 0:
            raise InvalidInputError("the masses sum to zero: they have no centre of mass")
        about = (m @ p) / m.sum()
    r = p - as_vec3(about, "about")
    S = skew(r)
    return np.einsum("n,nij,nkj->ik", m, S, S)


def point_mass_angular_momentum(masses: Any, points: Any, omega: Any) -> np.ndarray:
    """``L = Σ p_i × (m_i ω × p_i)`` (3,) by the definition (points from their centre of mass)."""
    m = np.asarray(masses, dtype=float)
    p = np.asarray(points, dtype=float)
    r = p - (m @ p) / m.sum()
    w = np.asarray(omega, dtype=float)
    return np.einsum("n,nj->j", m, np.cross(r, np.cross(w, r)))
