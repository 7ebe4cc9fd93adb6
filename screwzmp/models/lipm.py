"""The linear inverted pendulum (cart-table) model and the capture point, along one horizontal
axis (beyond the seeds: Kajita et al. 2001/2003; the capture point of Pratt, Carff, Drakunov &
Goswami 2006 and the velocity-based margins of Pratt & Tedrake 2006, seed 001's ref. [12]).

The model. A point mass ``m`` (the centre of mass ``c``) is held at the constant height ``z_c``
above a flat ground by a massless leg; the ground pushes through the centre of pressure ``p``
(= the ZMP, lesson 4). Moments about ``p`` of the weight and the inertial force (seed 000,
eq. 27.7 with one body and no moment of its own), and a vertical force balance with ``z̈ = 0``:

    R_z = m g,        m g (c − p) − m c̈ z_c = 0    ⇒    c̈ = ω² (c − p),   ω = √(g / z_c)

— read the other way round, ``p = c − (z_c / g) c̈``: Kajita's cart on a table, the ZMP
equation preview control uses (:mod:`screwzmp.synthesis.preview`).

With ``p`` constant the solution is (``c₀``, ``v₀`` at ``t = 0``)

    c(t) = p + (c₀ − p) cosh ωt + (v₀ / ω) sinh ωt .

The **capture point** ``ξ = c + ċ / ω`` (the divergent component of motion) obeys the first-order
equation ``ξ̇ = ω (ξ − p)``: it runs away from the CoP exponentially, while ``c`` follows ``ξ``
(``ċ = −ω (c − ξ)``, stable). Putting the CoP on ξ stops the body: ``c → ξ``, ``ċ → 0``.
So ξ is *where to step to stop*; with a sole ``[heel, toe]`` the ankle alone can stop the body
only if ξ lies on the sole.

Units: metres, seconds, m/s; ``g`` = 9.81 m/s² (the models' gravity) unless given.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from screwzmp.checks import finite_scalar, positive_scalar
from screwzmp.constants import G as GRAVITY  # g [m/s²], the magnitude of the models' gravity
from screwzmp.errors import InvalidInputError

__all__ = [
    "Phase",
    "Recovery",
    "capture_point",
    "cop_for_acceleration",
    "lipm_state",
    "omega",
    "recover",
]


def omega(z_c: float, g: float = GRAVITY) -> float:
    """ω = √(g / z_c) [1/s], the pendulum's rate of divergence (height ``z_c`` [m])."""
    return float(np.sqrt(positive_scalar(g, "g") / positive_scalar(z_c, "z_c")))


def capture_point(c, v, z_c: float, g: float = GRAVITY):
    """ξ = c + v / ω [m] (arrays broadcast): where the CoP must be for the body to come to rest."""
    return np.asarray(c, float) + np.asarray(v, float) / omega(z_c, g)


def cop_for_acceleration(c, a, z_c: float, g: float = GRAVITY):
    """The cart-table ZMP ``p = c − (z_c / g) c̈`` [m] of a CoM at ``c`` with acceleration ``a``."""
    return np.asarray(c, float) - positive_scalar(z_c, "z_c") / positive_scalar(g, "g") * np.asarray(a, float)


def lipm_state(t, c0: float, v0: float, p: float, z_c: float, g: float = GRAVITY):
    """Closed-form state ``(c, ċ, c̈)`` at times ``t`` (array, from 0) of the pendulum over the
    constant CoP ``p``: ``c = p + (c₀ − p) cosh ωt + (v₀/ω) sinh ωt``."""
    w = omega(z_c, g)
    t = np.asarray(t, float)
    ch, sh = np.cosh(w * t), np.sinh(w * t)
    c = p + (c0 - p) * ch + v0 / w * sh
    v = (c0 - p) * w * sh + v0 * ch
    return c, v, w * w * (c - p)


@dataclass(frozen=True)
class Phase:
    """One stretch of constant CoP: from ``t0`` [s], CoP ``p`` [m], on the sole ``[heel, toe]``
    of the foot standing at ``foot`` (the ankle) [m]."""

    t0: float
    p: float
    foot: float
    heel: float
    toe: float


@dataclass(frozen=True)
class Recovery:
    """A push-recovery trial (:func:`recover`). ``t`` (N,) [s]; ``c``, ``v`` (N,) the CoM;
    ``xi`` (N,) the capture point; ``p`` (N,) the CoP; ``phases`` list of :class:`Phase`;
    ``outcome`` "rest" | "falls forward" | "falls backward"; ``rest_at`` the CoM's final
    position when it comes to rest (else NaN); ``strictly_inside`` True when the CoP stayed
    strictly inside the sole at every instant; ``fall_time`` the first instant the CoM is
    ``lean_limit`` beyond the CoP (NaN if never in the window); ``omega``; ``z_c``."""

    t: np.ndarray
    c: np.ndarray
    v: np.ndarray
    xi: np.ndarray
    p: np.ndarray
    phases: list = field(default_factory=list)
    outcome: str = "rest"
    rest_at: float = float("nan")
    strictly_inside: bool = True
    fall_time: float = float("nan")
    omega: float = 0.0
    z_c: float = 0.0


def _cop(xi: float, heel: float, toe: float, strategy: str, cop: float) -> float:
    if strategy == "ankle":      # put the CoP as near the capture point as the sole allows
        return float(np.clip(xi, heel, toe))
    return float(np.clip(cop, heel, toe))  # "fixed": a chosen point of the sole


def recover(v0: float, z_c: float = 1.0, c0: float = 0.0, sole=(-0.06, 0.18), strategy: str = "ankle",
            cop: float = 0.0, step_time: float | None = None, step_to: float | None = None,
            duration: float = 2.5, rate: float = 200.0, lean_limit: float = 0.5,
            g: float = GRAVITY) -> Recovery:
    """A pushed body on one foot, in the linear-inverted-pendulum model, along x.

    At ``t = 0`` the CoM is at ``c0`` with velocity ``v0`` (the push), the stance ankle at 0,
    its sole ``sole = (heel, toe)`` relative to the ankle [m] (``(0, 0)``: a point foot).
    ``strategy`` "ankle": the CoP goes as near the capture point as the sole allows (the best
    the ankle can do); "fixed": the CoP stays at ``cop`` (clipped to the sole). At
    ``step_time`` [s] (None: no step) the other foot lands with its ankle at ``step_to`` [m]
    (None: at the capture point of that instant) and takes over, with the same sole and
    strategy. The CoP is constant within each phase after the first choice and is re-chosen
    at every step; with "ankle" this is exact (the capture point is constant while it lies on
    the sole).

    Returns a :class:`Recovery` sampled at ``rate`` Hz over ``duration`` s; ``outcome`` from
    the last phase: rest when its capture point equals its CoP (|ξ − p| ≤ 1e-9 m).
    """
    z_c = positive_scalar(z_c, "z_c")
    v0, c0 = finite_scalar(v0, "v0"), finite_scalar(c0, "c0")
    heel, toe = (float(s) for s in sole)
    if not (np.isfinite(heel) and np.isfinite(toe)) or heel > toe:
        raise InvalidInputError("the sole is (heel, toe) relative to the ankle, heel ≤ toe", sole=list(sole))
    if strategy not in ("ankle", "fixed"):
        raise InvalidInputError("strategy is 'ankle' or 'fixed'", strategy=strategy)
    duration = positive_scalar(duration, "duration")
    if step_time is not None and not (0.0 < float(step_time) < duration):
        raise InvalidInputError("the step must land between 0 and the end of the trial", step_time=step_time)
    w = omega(z_c, g)
    # phases
    xi0 = c0 + v0 / w
    phases = [Phase(0.0, _cop(xi0, heel, toe, strategy, cop), 0.0, heel, toe)]
    if step_time is not None:
        ts = float(step_time)
        c1, v1, _ = lipm_state(ts, c0, v0, phases[0].p, z_c, g)
        xi1 = float(c1 + v1 / w)
        foot = xi1 if step_to is None else finite_scalar(step_to, "step_to")
        phases.append(Phase(ts, _cop(xi1 - foot, heel, toe, strategy, cop) + foot, foot, foot + heel, foot + toe))
    n = int(round(duration * rate)) + 1
    t = np.linspace(0.0, duration, n)
    c, v, p = np.empty(n), np.empty(n), np.empty(n)
    cs, vs = c0, v0
    for k, ph in enumerate(phases):
        t_end = phases[k + 1].t0 if k + 1 < len(phases) else np.inf
        sel = (t >= ph.t0) & (t < t_end) if k + 1 < len(phases) else (t >= ph.t0)
        c[sel], v[sel], _ = lipm_state(t[sel] - ph.t0, cs, vs, ph.p, z_c, g)
        p[sel] = ph.p
        if k + 1 < len(phases):
            cs, vs, _ = lipm_state(t_end - ph.t0, cs, vs, ph.p, z_c, g)
            cs, vs = float(cs), float(vs)
    xi = c + v / w
    last = phases[-1]
    gap = float(cs + vs / w - last.p)   # ξ − p at the start of the last phase; it grows as e^{ω t}
    if abs(gap) <= 1e-9:
        outcome, rest_at = "rest", float(last.p)
    else:
        outcome, rest_at = ("falls forward" if gap > 0 else "falls backward"), float("nan")
    inside = all((ph.heel < ph.p < ph.toe) for ph in phases)
    over = np.flatnonzero(np.abs(c - p) > lean_limit)
    fall_time = float(t[over[0]]) if over.size and outcome != "rest" else float("nan")
    return Recovery(t=t, c=c, v=v, xi=xi, p=p, phases=phases, outcome=outcome, rest_at=rest_at,
                    strictly_inside=bool(inside), fall_time=fall_time, omega=w, z_c=z_c)
