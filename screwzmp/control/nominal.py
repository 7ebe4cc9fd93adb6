"""A simple smooth nominal half-step of the 20-link biped for the control example (27.3.3).

The seed synthesises its nominal with the prescribed-synergy method (section 27.2); the gait
synthesis of this library (``screwzmp.synthesis``) works on the 14-link model. For the control
example we need only *a* dynamically balanced single-support half-step of the 20-link model, so
we state a simple one (it is a choice, not the seed's):

* **Frontal plane, constant.** The stance leg leans sideways by γ at the frontal ankle (q3 = -γ)
  and the pelvis is levelled again at the frontal hip (q8 = +γ), so that the whole body's mass
  centre stands over the middle of the stance sole (γ is solved for: γ ≈ -0.17 rad, the
  stance leg leans to the right, q3 ≈ +0.17). The other
  joints the seed leaves out of its subsystem modelling (hip rotations q7, q10, swing frontal
  q9, q14, arms q17-q20) stay at 0.
* **Sagittal plane, smooth.** Over the half-step T the hip travels from behind the ankle to in
  front of it like an inverted pendulum, ``x_h(t) = p + X sinh((t - T/2)/τ)/sinh(T/2τ)`` with
  τ = sqrt(z_h/g) and p the middle of the sole, so the ZMP stays near p; the stance knee is
  slightly flexed (constant), the pelvis and trunk stay upright (q6 = -(q4 + q5), q15 = 0); the
  swing thigh swings from behind to in front with a cosine profile, the swing knee flexes
  (clearance) and the swing foot stays level.

Angles follow :mod:`screwzmp.models.biped` (q4 > 0: shank leans back; q6 > 0: hip extension;
q11 > 0: swing thigh backwards; q12 > 0 knee flexion; q15 > 0 trunk leans back). All joint
trajectories are analytic, with exact velocities and accelerations.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from screwzmp.checks import renamed
from screwzmp.constants import G
from screwzmp.errors import InvalidInputError

__all__ = ["NominalHalfStep", "SynthesisedHalfStep", "nominal_half_step", "synthesised_half_step"]

_G = G


@dataclass(frozen=True)
class NominalHalfStep:
    """The nominal: ``half_step`` T (s) and the parameters; :meth:`__call__` gives (q, v, a) in the
    seed order (N, 20) for times ``t`` (N,)."""

    half_step: float
    gamma: float          # frontal lean of the stance leg (rad)
    p: float              # point the hip swings over, x (m), ahead of the ankle
    X: float              # half travel of the hip (m)
    knee: float           # constant stance knee flexion (rad)
    swing: float          # swing thigh amplitude (rad)
    swing_knee: float     # swing knee flexion (base, rad)
    swing_knee_bump: float  # extra swing knee flexion at mid swing (rad)
    leg: float = 0.86     # ankle-to-hip length of the stance leg (m), Table 27.2
    n: int = 20

    def describe(self) -> dict:
        """What this nominal is, as plain data (the simulation's ``parameters["nominal"]``)."""
        return {"kind": "hand-made", "title": "hand-made smooth half-step (inverted-pendulum hip, "
                "cosine swing)", "half_step": self.half_step, "gamma": self.gamma, "p": self.p, "X": self.X,
                "swing": self.swing}

    @property
    def T(self) -> float:
        """The half-step's duration (s) under its old name: read-only alias of ``half_step``."""
        return self.half_step

    def states(self, samples: int) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """The nominal at ``samples`` evenly spaced instants of [0, T]: a list of ``(q, v, a)``,
        each (n,), in the seed order (the nominal states a stability analysis linearises about,
        seed 000, 27.4.3)."""
        q, v, a = self(np.linspace(0.0, self.half_step, int(samples)))
        return list(zip(q, v, a))

    def __call__(self, t):
        """``(q, v, a)``, each (N, n), of the nominal half-step at times ``t`` (N,) s."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        N = t.shape[0]
        q = np.zeros((N, self.n))
        v = np.zeros_like(q)
        a = np.zeros_like(q)
        T = self.half_step
        # frontal, constant
        q[:, 2] = -self.gamma
        q[:, 7] = self.gamma
        # stance leg: hip abscissa x_h(t), sinh profile (inverted pendulum about p)
        zh = self.leg * np.cos(self.gamma)
        tau = np.sqrt(zh / _G)
        s = (t - T / 2) / tau
        S = np.sinh(T / (2 * tau))
        xh = self.p + self.X * np.sinh(s) / S
        xh_d = self.X * np.cosh(s) / (S * tau)
        xh_dd = self.X * np.sinh(s) / (S * tau**2)
        # the leg is a straight segment of length L' (knee flexion shortens it slightly; keep the
        # shank angle as the leg angle minus half the knee flexion)
        Lp = self.leg * np.cos(self.knee / 2) * np.cos(self.gamma)
        u = xh / Lp
        th = np.arcsin(u)             # leg leans forward by th: shank leans back by -th
        c = np.sqrt(1 - u * u)
        th_d = xh_d / (Lp * c)
        th_dd = xh_dd / (Lp * c) + (u / c) * th_d**2   # d/dt of xh_d / (Lp c)
        # the knee (flexed by `knee`) lies ahead of the ankle-hip line: shank back-angle
        # -th - knee/2, thigh back-angle q4 + q5 = -th + knee/2
        q[:, 3], v[:, 3], a[:, 3] = -th - self.knee / 2, -th_d, -th_dd
        q[:, 4] = self.knee
        q[:, 5], v[:, 5], a[:, 5] = -(q[:, 3] + q[:, 4]), th_d, th_dd
        # swing leg: thigh from +swing (behind) to -swing (in front), cosine profile
        w = np.pi / T
        q[:, 10] = self.swing * np.cos(w * t)
        v[:, 10] = -self.swing * w * np.sin(w * t)
        a[:, 10] = -self.swing * w * w * np.cos(w * t)
        q[:, 11] = self.swing_knee + self.swing_knee_bump * np.sin(w * t) ** 2
        v[:, 11] = self.swing_knee_bump * w * np.sin(2 * w * t)
        a[:, 11] = 2 * self.swing_knee_bump * w * w * np.cos(2 * w * t)
        q[:, 12], v[:, 12], a[:, 12] = -(q[:, 10] + q[:, 11]), -(v[:, 10] + v[:, 11]), -(a[:, 10] + a[:, 11])
        return q, v, a


def nominal_half_step(half_step: float = 0.75, X: float = 0.08, swing: float = 0.3, *,
                      T: float | None = None) -> NominalHalfStep:
    """The nominal half-step of duration ``half_step`` (s; its ``T``): hip travel ±``X`` (m) about
    the middle of the stance sole, swing thigh ±``swing`` (rad). γ and the hip's mid-point p are
    solved so that the nominal ZMP is, on average over the half-step, at the middle of the sole.
    Cached (``nominal_half_step.cache_clear()`` empties it). ``T=``: deprecated old name."""
    return _nominal_half_step(renamed(half_step, T, "half_step", "T", 0.75), X, swing)


nominal_half_step.cache_clear = lambda: _nominal_half_step.cache_clear()


@lru_cache(maxsize=16)
def _nominal_half_step(T: float, X: float, swing: float) -> NominalHalfStep:
    from screwzmp.models import load_biped

    for name, val, lo, hi in (("T", T, 0.2, 3.0), ("X", X, 0.0, 0.15), ("swing", swing, 0.0, 0.6)):
        if not (np.isfinite(val) and lo <= val <= hi):
            raise InvalidInputError(f"the nominal half-step needs {lo} ≤ {name} ≤ {hi}", **{name: val})
    b = load_biped("vukobratovic20")
    sole = b.sole
    centre = 0.5 * (sole["toe"] - sole["heel"])  # middle of the sole, x (m) ahead of the ankle
    t = np.linspace(0.0, T, 31)

    def mean_zmp(gamma: float, p: float) -> np.ndarray:
        nom = NominalHalfStep(T, gamma, p, X, 0.1, swing, 0.5, 0.3)
        q, v, a = nom(t)
        f, m = b.ground_wrench_many(q, v, a)
        # ZMP on the plane z = 0 from the moment about O: x = -m_y/f_z, y = m_x/f_z
        return np.array([np.mean(-m[:, 1] / f[:, 2]) - centre, np.mean(m[:, 0] / f[:, 2])])

    x = np.array([0.15, centre])  # (γ, p)
    for _ in range(12):  # Newton with a finite-difference Jacobian
        r = mean_zmp(*x)
        if np.max(np.abs(r)) < 1e-6:
            break
        J = np.empty((2, 2))
        for k in range(2):
            dx = np.zeros(2)
            dx[k] = 1e-5
            J[:, k] = (mean_zmp(*(x + dx)) - r) / 1e-5
        x = x - np.linalg.solve(J, r)
    return NominalHalfStep(T, float(x[0]), float(x[1]), X, 0.1, swing, 0.5, 0.3)


class SynthesisedHalfStep:
    """The nominal half-step of the 20-link biped synthesised by the semi-inverse method
    (seed 000, 27.2; :func:`screwzmp.synthesis.synthesize`), as a smooth function of time.

    The synthesis gives (q, q̇, q̈) on its sample grid; between samples each joint is the quintic
    Hermite polynomial matching all three at both ends (scipy's ``BPoly.from_derivatives``), so
    the nominal is C² and reproduces the synthesised samples exactly. ``T`` (s); ``__call__(t)``
    → (q, v, a) (N, 20) seed order; ``result`` the :class:`~screwzmp.synthesis.semi_inverse.
    SynthesisResult`; ``describe()`` plain data. Unlike the hand-made nominal it moves joints the
    seed leaves out of its subsystem modelling (the frontal ankle q3, hip q8, q9, q14: the lateral
    sway): the simulation prescribes them (ideal servos) instead of locking them.
    """

    def __init__(self, result, law: str, step_length: float):
        from scipy.interpolate import BPoly

        self.result = result
        self.law = law
        self.step_length = float(step_length)
        t = np.asarray(result.t, float)
        self.half_step = float(t[-1])
        self.n = result.q.shape[1]
        self._poly = [BPoly.from_derivatives(t, np.stack([result.q[:, j], result.v[:, j], result.a[:, j]], axis=1))
                      for j in range(self.n)]

    @property
    def T(self) -> float:
        """The half-step's duration (s) under its old name: read-only alias of ``half_step``."""
        return self.half_step

    def __call__(self, t):
        """``(q, v, a)``, each (N, n), of the synthesised half-step at times ``t`` (N,) s
        (clipped to [0, T])."""
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.half_step)
        q = np.stack([p(t) for p in self._poly], axis=1)
        v = np.stack([p(t, 1) for p in self._poly], axis=1)
        a = np.stack([p(t, 2) for p in self._poly], axis=1)
        return q, v, a

    def describe(self) -> dict:
        """What the nominal is, as JSON: kind, title, half_step T (s), ZMP law, step length (m), samples
        and the largest ZMP error of the synthesis (m)."""
        r = self.result
        return {"kind": "synthesised", "title": f"semi-inverse synthesis (seed 27.2), ZMP law {self.law}, "
                f"step {self.step_length:g} m", "half_step": self.half_step, "law": self.law,
                "step_length": self.step_length, "samples": int(len(r.t)),
                "max_zmp_error": float(np.max(r.zmp_error))}


def synthesised_half_step(law: str = "I", step_length: float = 0.4, half_step: float = 0.75,
                          rate: float = 200.0, *, T: float | None = None) -> SynthesisedHalfStep:
    """The 20-link half-step of duration ``half_step`` (s) synthesised with ZMP law ``law``
    (Fig. 27.16) and step length ``step_length`` (m), sampled at ``rate`` (1/s) and interpolated
    (cached: a synthesis takes seconds). ``T=``: deprecated old name of ``half_step``."""
    return _synthesised_half_step(law, step_length, renamed(half_step, T, "half_step", "T", 0.75), rate)


synthesised_half_step.cache_clear = lambda: _synthesised_half_step.cache_clear()


@lru_cache(maxsize=4)
def _synthesised_half_step(law: str, step_length: float, T: float, rate: float) -> SynthesisedHalfStep:
    from screwzmp.models import load_biped
    from screwzmp.synthesis import synthesize

    res = synthesize(load_biped("vukobratovic20"), law, step_length=step_length, half_step=T, rate=rate)
    return SynthesisedHalfStep(res, law, step_length)
