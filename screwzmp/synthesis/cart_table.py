"""Kajita's ZMP preview servo on the cart-table model (Kajita et al., ICRA 2003, with the
integral action of Katayama et al. 1985): the first step of
:func:`screwzmp.synthesis.preview.preview_synthesize`.

Per horizontal axis: state ``x = (c, ċ, c̈)`` of the centre of mass at the constant height
``z_c``, input the jerk ``u``; ``x_{k+1} = A x_k + B u_k`` (exact discretisation, step ``dt``);
ZMP ``p_k = C x_k``, ``C = [1, 0, −z_c/g]``; cost ``Σ Q_e e_k² + R u_k²`` with ``e = p − p_ref`` on
the system augmented by the summed error; Riccati equation by ``scipy.linalg.solve_discrete_are``;
the control ``u_k = −G_i Σ e − G_x x_k − Σ_{j=1}^{N_L} G_d(j) p_ref(k + j)`` previews
``N_L dt`` seconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_discrete_are

from screwzmp.constants import G
from screwzmp.errors import InvalidInputError, SolverError

__all__ = ["PreviewController", "preview_controller"]


@dataclass(frozen=True)
class PreviewController:
    """Discrete cart-table preview servo: matrices ``A`` (3,3), ``B`` (3,), ``C`` (3,), gains
    ``Gi`` (scalar), ``Gx`` (3,), ``Gd`` (N_L,), ``dt`` [s], ``zc`` [m]."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    Gi: float
    Gx: np.ndarray
    Gd: np.ndarray
    dt: float
    zc: float

    def run(self, pref: np.ndarray, x0=None) -> tuple[np.ndarray, np.ndarray]:
        """Track ``pref`` (K, m) for m axes at once; returns CoM states (K, m, 3) and the
        cart-table ZMP (K, m). The reference is held at its last value beyond the end."""
        pref = np.asarray(pref, dtype=float)
        K, m = pref.shape
        NL = len(self.Gd)
        ext = np.vstack([pref, np.repeat(pref[-1:], NL + 1, axis=0)])
        x = np.zeros((m, 3)) if x0 is None else np.array(x0, dtype=float)
        if x0 is None:
            x[:, 0] = pref[0]
        xs = np.empty((K, m, 3))
        ps = np.empty((K, m))
        esum = np.zeros(m)
        for k in range(K):
            p = x @ self.C
            xs[k], ps[k] = x, p
            esum += p - pref[k]
            u = -self.Gi * esum - x @ self.Gx - self.Gd @ ext[k + 1:k + 1 + NL]
            x = x @ self.A.T + np.outer(u, self.B)
        return xs, ps


def preview_controller(zc: float, dt: float = 0.01, preview: float = 1.6, Qe: float = 1.0,
                       R: float = 1e-6, g: float = G) -> PreviewController:
    """The preview servo of Kajita (2003) for a cart at height ``zc`` [m], sampled every ``dt``
    [s], previewing ``preview`` seconds, weights ``Qe`` (ZMP error) and ``R`` (jerk)."""
    for name, v in (("zc", zc), ("dt", dt), ("preview", preview), ("Qe", Qe), ("R", R)):
        if not np.isfinite(v) or v <= 0:
            raise InvalidInputError(f"preview control: {name} must be positive", **{name: v})
    A = np.array([[1.0, dt, dt * dt / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([dt**3 / 6, dt * dt / 2, dt])
    C = np.array([1.0, 0.0, -zc / g])
    At = np.zeros((4, 4))
    At[0, 0] = 1.0
    At[0, 1:] = C @ A
    At[1:, 1:] = A
    Bt = np.concatenate([[C @ B], B])[:, None]
    Qt = np.zeros((4, 4))
    Qt[0, 0] = Qe
    try:
        P = solve_discrete_are(At, Bt, Qt, np.array([[R]]))
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise SolverError("the preview controller's Riccati equation has no stabilising solution",
                          reason=str(exc)) from None
    S = float(R + (Bt.T @ P @ Bt)[0, 0])
    Kt = (Bt.T @ P @ At) / S
    Gi, Gx = float(Kt[0, 0]), Kt[0, 1:].copy()
    Ac = At - Bt @ Kt
    NL = int(round(preview / dt))
    I1 = np.array([1.0, 0, 0, 0])[:, None]
    X = -Ac.T @ P @ I1
    Gd = np.empty(NL)
    Gd[0] = -Gi
    for j in range(1, NL):
        Gd[j] = float((Bt.T @ X)[0, 0]) / S
        X = Ac.T @ X
    return PreviewController(A, B, C, Gi, Gx, Gd, dt, float(zc))


