"""The prescribed ZMP over a whole half-cycle: a law of Fig. 27.16 in single support, then its
transfer from the rear foot to the front foot in double support (seed 000, section 27.2.2).

In single support ``[0, T_ss]`` the ZMP follows a :class:`~screwzmp.synthesis.zmp_laws.ZmpLaw`
(piecewise constant, under the stance foot). In double support ``[T_ss, T_ss + T_ds]`` both feet
are on the ground and the ZMP may lie anywhere in their enveloping polygon (Fig. 27.6); here it
travels from where single support left it on the rear foot, ``p_end = nominal + Δ(T_ss⁻)``, to
where the next single support starts it on the front foot, ``p_next = (S, w) + mirror(nominal +
Δ(0))`` (the next half-step is the mirror image, y → −y, about the front foot at (S, w)):

    p(t) = p_end + (p_next − p_end) λ(s),   s = (t − T_ss)/T_ds,

with the transfer law λ chosen by the user: ``"linear"`` (λ = s, continuous, its rate jumps at the
boundaries), ``"smooth"`` (3s² − 2s³: value and rate continuous, since the single-support law is
constant near the boundaries) or ``"cosine"`` ((1 − cos πs)/2, likewise C¹). The ZMP is therefore
continuous across both phase boundaries (and across the support exchange into the next
half-cycle). With ``T_ds = 0`` this is the single-support law alone (the seed's example), where
the ZMP jumps from one foot to the other at the exchange.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from screwzmp.errors import InvalidInputError
from screwzmp.synthesis.zmp_laws import ZmpLaw

__all__ = ["TRANSFERS", "GaitZmp"]

#: The transfer laws λ(s) of the double-support ZMP, with their first two derivatives.
TRANSFERS = {
    "linear": (lambda s: s, lambda s: np.ones_like(s), lambda s: np.zeros_like(s)),
    "smooth": (lambda s: 3 * s**2 - 2 * s**3, lambda s: 6 * s - 6 * s**2, lambda s: 6 - 12 * s),
    "cosine": (lambda s: 0.5 * (1 - np.cos(np.pi * s)), lambda s: 0.5 * np.pi * np.sin(np.pi * s),
               lambda s: 0.5 * np.pi**2 * np.cos(np.pi * s)),
}


@dataclass(frozen=True)
class GaitZmp:
    """The ZMP reference of a half-cycle (see the module text).

    ``single`` the single-support law (its ``duration`` is T_ss); ``double_support`` T_ds [s];
    ``step_length`` S and ``step_width`` w [m] (the front foot's ankle at (S, w));
    ``transfer`` one of :data:`TRANSFERS`. Calling it at times ``t`` (N,) gives (N, 3) [m].
    """

    single: ZmpLaw
    double_support: float = 0.0
    step_length: float = 0.0
    step_width: float = 0.0
    transfer: str = "smooth"

    def __post_init__(self) -> None:
        if self.transfer not in TRANSFERS:
            raise InvalidInputError("the double-support ZMP transfer must be one of "
                                    + ", ".join(TRANSFERS), transfer=self.transfer)
        if not np.isfinite(self.double_support) or self.double_support < 0:
            raise InvalidInputError("the double-support duration must be ≥ 0",
                                    double_support=self.double_support)

    @property
    def single_support(self) -> float:
        """Duration of the single-support phase (s)."""
        return float(self.single.duration)

    @property
    def half_step(self) -> float:
        """Duration of the half-step T/2 = single + double support (s)."""
        return self.single_support + float(self.double_support)

    @property
    def breakpoints(self) -> np.ndarray:
        """Times where the reference jumps (the single-support law's jumps) [s]."""
        return self.single.breakpoints

    @property
    def nominal(self) -> np.ndarray:
        """The nominal ZMP (3,) m of the single-support law."""
        return self.single.nominal

    @property
    def name(self) -> str:
        """The single-support law's name (seed 27.2: "I" ... "V")."""
        return self.single.name

    def phase(self, t) -> np.ndarray:
        """"single" or "double" for every time of ``t`` (N,) s."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.where(t <= self.single_support + 1e-12, "single", "double")

    @property
    def p_end(self) -> np.ndarray:
        """The ZMP at the end of single support (on the stance foot, which becomes the rear one)."""
        return self.single.nominal + np.array([self.single.dx[-1], self.single.dy[-1]])

    @property
    def p_next(self) -> np.ndarray:
        """Where the next single support starts the ZMP: on the front foot, mirrored law."""
        p0 = self.single.nominal + np.array([self.single.dx[0], self.single.dy[0]])
        return np.array([self.step_length + p0[0], self.step_width - p0[1]])

    def transfer_point(self, t, order: int = 0) -> np.ndarray:
        """The double-support ZMP (or its ``order``-th time derivative) at ``t`` (N,) → (N, 2)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        Td = float(self.double_support)
        s = np.clip((t - self.single_support) / Td, 0.0, 1.0)
        lam = TRANSFERS[self.transfer][order](s) / Td**order
        base = self.p_end if order == 0 else np.zeros(2)
        return base + np.multiply.outer(lam, self.p_next - self.p_end)

    def __call__(self, t) -> np.ndarray:
        """The ZMP (N, 3) m at times ``t`` (N,) s: the single-support law, then the double
        support's transfer."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = self.single(np.minimum(t, np.nextafter(self.single_support, 0.0)))
        if self.double_support > 0:
            dbl = t > self.single_support + 1e-12
            if np.any(dbl):
                out[dbl, :2] = self.transfer_point(t[dbl])
        else:
            out = self.single(t)
        return out

    def as_dict(self) -> dict:
        """The law per phase, for the REST answer."""
        out = {"single": self.single.as_dict()}
        if self.double_support > 0:
            out["double"] = {"transfer": self.transfer, "duration": float(self.double_support),
                             "from": self.p_end.tolist(), "to": self.p_next.tolist(),
                             "meaning": "ZMP from the rear foot (p_end, end of single support) to "
                                        "the front foot (p_next, start of the next single "
                                        "support, mirrored), p = p_end + (p_next − p_end) λ(s)"}
        return out
