"""The prescribed synergy of the legs (seed 000, section 27.2.4, Fig. 27.15): human gait mapped
onto joints q1-q8 of the 14-link biped over one single-support half-step.

What is prescribed, and how (every choice below is tested in ``tests/test_synthesis_synergy.py``)
------------------------------------------------------------------------------------------------
*Which part of the human cycle.* The 14-link example has single support only: the support passes
from one foot to the other in an instant. One half-step ``t ∈ [0, T/2]`` (``s = t/(T/2)``) is
therefore mapped onto one half of the human cycle: the stance leg walks the cycle fraction
``c_st = s/2`` (heel strike 0 % → opposite heel strike 50 %), the swing leg ``c_sw = 1/2 + s/2``
(50 % → its next heel strike 100 %). The human double support (0-16 % and 50-66 %) is folded
into the two instants of support exchange. At ``t = T/2`` the stance leg is where the swing leg
was at ``t = 0`` and vice versa, so the prescribed part repeats itself exactly after the legs
swap roles ("repeatability conditions implicitly satisfied", text after eq. 27.19).

*Angles used.* Sagittal plane only (the 14-link legs have no ab/adduction). From the table:
hip flexion ``h``, knee flexion ``k``, ankle dorsiflexion ``d``, pelvic tilt ``p``. The model's
pelvis is kept upright (its pitch is ``−(q3 + q4 + q5)``), so the human thigh's absolute angle
``θ = h − p`` (knee ahead of the hip positive) is imposed relative to the model's upright pelvis.
The shank angle is ``σ = θ − k`` (ankle ahead of the knee positive), the foot pitch (toe up) of
the human foot ``ψ = d + σ``.

*Signs of the model's joints* (:mod:`screwzmp.models.biped`, world axes in the table there):

=====  ===============================  ==============================================
joint  role                             prescribed value
=====  ===============================  ==============================================
q1,q2  foot edge (unpowered)            0: the stance foot stays flat
q3     stance ankle, + = shank back      σ_st (the flat stance foot fixes the ankle)
q4     stance knee, + = flexion          k_st
q5     stance hip, + = extension         −θ_st (pelvis upright)
q6     swing hip, + = extension          −θ_sw
q7     swing knee, + = flexion           k_sw
q8     swing ankle, + = toe down         σ_sw − ψ_sw
=====  ===============================  ==============================================

*The stance foot stays flat* (q1 = q2 = 0), so its ankle follows from hip and knee (the human
ankle is used on the swing foot only; :func:`human_likeness` compares the stance ankle with the
human one over the human foot-flat interval).

*The swing foot* lifts off flat and lands flat, at rest (the next half-step starts with it flat on
the ground, q1 = q2 = 0): its pitch is the human one blended in by ``w(s) = sin²(π s)``,
``ψ_sw = w(s) (ψ(c_sw) − ψ₀)`` with ψ₀ the human foot-flat pitch (the mean over 16-40 % of the
cycle, an offset of the marker model), or kept parallel to the ground (``swing_foot="flat"``).
It clears the ground because the human swing knee flexes (up to 64°). Lift-off and landing
happen at rest, so the foot's height grows like s² after lift-off and shrinks like (1 − s)²
before landing only if its vertical acceleration there is upward: one-sided curvature bumps of
the swing knee (right after c = 50 %, right before c = 100 %, swing leg only) make it at least
:data:`LIFT_ACCELERATION`. Should a corner of the swing sole still come within
:data:`MIN_CLEARANCE` of the ground over 10-90 % of the half-step, the swing thigh and knee are
flexed together in late swing (a bump around c = 90 %, ending before the landing; the shank
keeps its angle and the foot rises). :class:`Synergy` reports the clearance (``clearance``) and
refuses a step whose swing foot would still touch the ground before landing.

*Step length and exact exchange.* With the model's thigh 0.44 m and shank 0.42 m the human angles
give a step of about 0.62 m. For a step ``S`` the thigh angle is scaled about the middle of its
exchange values, ``θ = θ̄ + λ (θ_h − θ̄)``, λ solved so that the feet are ``S`` apart at the
exchange. Then four exchange conditions must hold exactly: both feet flat on the ground
``S`` apart (step length, equal heights) and both at rest (equal hip velocity relative to
either foot, two components). The human data (heel rocker and push-off, which a flat rigid foot
cannot do) miss them by about a centimetre and by a hip velocity mismatch; they are met by the
smallest (minimum-norm, Newton) smooth correction of θ(c) and k(c) built from eight C² bumps
(value and slope, at c = 0 and c = 50 %, support ±15 % of the cycle). The corrections are
reported (``corrections``; typically a few degrees).

*Options* (not used by the seed example): ``phase_offset`` starts the stance leg a little after
heel strike (c = c0 instead of 0, both legs shifted alike, still exactly periodic), and
``warp`` then lets the stance leg's clock run faster at the start of the half-step and slower at
its end, ψ'(0) = φ'(1), so that the hip's forward speed relative to either foot agrees at the
exchange before any correction (the ratio is clamped to [1/4, 6] and left at 1 when the two
speeds have opposite signs — as at c0 = 0, where the human hip stalls on the heel rocker).

Everything is evaluated analytically (Fourier series of the table, bumps, window), so the
velocities and accelerations of the prescribed joints are exact derivatives.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from screwzmp.errors import InfeasibleError, InvalidInputError, SolverError
from screwzmp.synthesis.gait_data import GaitCycle, normal_gait

__all__ = [
    "BUMP_WIDTH",
    "LIFT_ACCELERATION",
    "Synergy",
    "human_likeness",
    "prescribed_synergy",
    "swing_clearance",
]

#: Half-width of the correction bumps, in cycle fractions.
BUMP_WIDTH = 0.15
#: Least upward acceleration of the swing foot at lift-off and at landing [m/s²] (it lifts off
#: and touches down at rest; with this it rises ~5 mm in the first 10 % of the half-step).
LIFT_ACCELERATION = 2.0
#: Where (cycle fraction, swing side) and how wide the late-swing knee bump that lifts the foot
#: clear of the ground is; it ends before the landing, so the exchange is untouched.
CLEAR_AT, CLEAR_WIDTH = 0.9, 0.095
#: Least clearance of the swing sole's corners over 10-90 % of the half-step [m].
MIN_CLEARANCE = 0.002
#: Cycle fraction of the stance leg at the start of the half-step (just after heel strike,
#: where the human hip already moves forward over the foot; at 0 % it stalls on the heel rocker).
PHASE_OFFSET = 0.0


def _bump(c, c0: float, width: float, kind: int):
    """C² bump of the cycle fraction ``c`` around ``c0`` (periodic) and its first two c-derivatives.

    kind 0: value bump ``(1 − u²)³`` (1 at c0, slope 0); kind 1: slope bump ``u (1 − u²)³``
    (0 at c0, slope 1/width). ``u = (c − c0)/width`` wrapped to (−1/2/width, 1/2/width).
    """
    c = np.asarray(c, dtype=float)
    dc = (c - c0 + 0.5) % 1.0 - 0.5
    u = dc / width
    inside = np.abs(u) < 1.0
    g = np.where(inside, 1.0 - u * u, 0.0)
    if kind == 0:
        f = g**3
        f1 = -6.0 * u * g**2
        f2 = -6.0 * g**2 + 24.0 * u * u * g
    else:
        f = u * g**3
        f1 = g**3 - 6.0 * u * u * g**2
        f2 = -18.0 * u * g**2 + 24.0 * u**3 * g
    f1 = np.where(inside, f1, 0.0)
    f2 = np.where(inside, f2, 0.0)
    return f, f1 / width, f2 / width**2


def _warp(s, m0: float, m1: float):
    """Stance clock: c = φ(s) = ½ h(s), h the cubic Hermite from 0 to 1 with slopes m0 at s = 0
    and m1 at s = 1 (m0 + m1 = 2, both positive: monotone). Returns φ, dφ/ds, d²φ/ds²."""
    s = np.asarray(s, dtype=float)
    h = (s**3 - 2 * s**2 + s) * m0 + (-2 * s**3 + 3 * s**2) + (s**3 - s**2) * m1
    h1 = (3 * s**2 - 4 * s + 1) * m0 + (-6 * s**2 + 6 * s) + (3 * s**2 - 2 * s) * m1
    h2 = (6 * s - 4) * m0 + (-12 * s + 6) + (6 * s - 2) * m1
    return 0.5 * h, 0.5 * h1, 0.5 * h2


def _one_sided(c, c0: float, side: float, width: float):
    """One-sided C¹ curvature bump: ½ (c − c0)² (1 − u²)³ on the ``side`` of c0 (+1 after,
    −1 before), u = (c − c0)/width; zero value and slope at c0, second derivative 1 there.
    Only the swing leg ever evaluates these cycle ranges (1/2 … 1), so the stance leg and the
    exchange configuration are untouched; only the foot's acceleration at lift-off/landing moves.
    Returns value and the two c-derivatives (no periodic wrap: c stays in [0, 1])."""
    c = np.asarray(c, dtype=float)
    x = c - c0
    u = x / width
    inside = (side * x >= 0.0) & (np.abs(u) < 1.0)
    g = np.where(inside, 1.0 - u * u, 0.0)
    f = 0.5 * x * x * g**3
    # d/dc: x g³ + ½x² · 3g² · (−2u/width)
    f1 = x * g**3 - 3.0 * x * x * u * g**2 / width
    f2 = (g**3 - 6.0 * x * u * g**2 / width - 6.0 * x * u * g**2 / width
          - 3.0 * x * x * g**2 / width**2 + 12.0 * x * x * u * u * g / width**2)
    return f, np.where(inside, f1, 0.0), np.where(inside, f2, 0.0)


@dataclass
class _LegCurves:
    """θ(c) and k(c) of one leg with scaling and corrections; values and c-derivatives."""

    gait: GaitCycle
    lam: float
    theta_mid: float
    coef: np.ndarray = field(default_factory=lambda: np.zeros(8))
    width: float = BUMP_WIDTH

    # basis order: (θ value c0=0, θ slope c0=0, θ value 0.5, θ slope 0.5, same for k)
    def _corr(self, c, offset: int):
        out = [np.zeros_like(np.asarray(c, float)) for _ in range(3)]
        for j, (c0, kind) in enumerate(((0.0, 0), (0.0, 1), (0.5, 0), (0.5, 1))):
            c0 = c0 + self.c0
            w = self.coef[offset + j]
            if w != 0.0:
                b = _bump(c, c0, self.width, kind)
                for i in range(3):
                    out[i] = out[i] + w * b[i]
        return out

    def clocks(self, s):
        """(c_st, dc_st/ds, d²c_st/ds²), (c_sw, …) at half-step fractions ``s``: the stance leg
        runs c = φ(s), the swing leg c = 1/2 + ψ(s) with ψ(s) = 1/2 − φ(1 − s), so that after
        the swap each leg goes on at the rate it had (ψ'(0) = φ'(1), ψ'(1) = φ'(0))."""
        st = _warp(s, self.m0, self.m1)
        st = (self.c0 + st[0], st[1], st[2])
        f = _warp(1.0 - np.asarray(s, dtype=float), self.m0, self.m1)
        sw = (self.c0 + 1.0 - f[0], f[1], -f[2])
        return st, sw

    def theta(self, c, swing: bool = False):
        """Thigh angle and its c-derivatives; ``swing=True`` adds the swing-only late-swing
        lift (thigh and knee flexed together by the same bump: the shank keeps its angle and the
        foot rises)."""
        g = self.gait
        th = [g.hip(c, o) - g.pelvis(c, o) for o in range(3)]
        th[0] = self.theta_mid + self.lam * (th[0] - self.theta_mid)
        th[1] = self.lam * th[1]
        th[2] = self.lam * th[2]
        corr = self._corr(c, 0)
        out = [th[i] + corr[i] for i in range(3)]
        if swing and self.clear != 0.0:
            b = _bump(c, self.c0 + CLEAR_AT, CLEAR_WIDTH, 0)
            out = [out[i] + self.clear * b[i] for i in range(3)]
        return out

    c0: float = 0.0  # cycle fraction of the stance leg at the start of the half-step
    m0: float = 1.0  # stance clock slope at lift-off of the other foot (dh/ds at s = 0)
    m1: float = 1.0  # stance clock slope at the end of the half-step
    clear: float = 0.0  # extra swing hip + knee flexion in late swing (bump at c0 + CLEAR_AT), rad
    lift: float = 0.0  # extra swing-knee curvature at lift-off (c = 1/2⁺) [rad per cycle²]
    land: float = 0.0  # extra swing-knee curvature at landing (c = 1⁻) [rad per cycle²]

    def knee(self, c, swing: bool = False):
        """Knee flexion and its c-derivatives; ``swing=True`` adds the swing-only curvature
        bumps (the swing leg evaluates c in [1/2, 1], the stance leg c in [0, 1/2])."""
        k = [self.gait.knee(c, o) for o in range(3)]
        corr = self._corr(c, 4)
        out = [k[i] + corr[i] for i in range(3)]
        if swing and self.clear != 0.0:
            b = _bump(c, self.c0 + CLEAR_AT, CLEAR_WIDTH, 0)
            out = [out[i] + self.clear * b[i] for i in range(3)]
        if swing:
            for amp, c0, side in ((self.lift, self.c0 + 0.5, 1.0), (self.land, self.c0 + 1.0, -1.0)):
                if amp != 0.0:
                    b = _one_sided(c, c0, side, self.width)
                    out = [out[i] + amp * b[i] for i in range(3)]
        return out


def _chain(f, ct, ctt):
    """Time derivatives of f(c(t)) from c-derivatives ``f`` = [f, f', f''] and ċ, c̈."""
    return [f[0], f[1] * ct, f[2] * ct**2 + f[1] * ctt]


@dataclass(frozen=True)
class Synergy:
    """The prescribed motion of joints q1-q8 over one half-step.

    ``evaluate(t)`` → ``(q, v, a)``, each (N, 8) [rad, rad/s, rad/s²] in seed order q1…q8, for
    times ``t`` (N,) in [0, T/2]. Attributes: ``step_length`` S [m], ``half_step`` T/2 [s],
    ``swing_foot`` ("human" or "flat"), ``thigh_scale`` λ, ``corrections`` (dict of the eight
    bump amplitudes and the late-swing lift ``swing_knee_clearance`` [rad]),
    ``exchange_residual`` (the four exchange conditions after the correction:
    step-length error [m], height mismatch [m], velocity mismatch [m per cycle]
    ×2), ``clearance`` (minimum height of the swing sole's corners over the open half-step [m]),
    ``segment_lengths`` (thigh, shank, ankle height) [m].
    """

    step_length: float
    half_step: float
    swing_foot: str
    thigh_scale: float
    corrections: dict
    exchange_residual: np.ndarray
    clearance: float
    clearance_time: float
    segment_lengths: tuple
    _legs: _LegCurves = field(repr=False)
    _psi0: float = field(repr=False)

    # ------------------------------------------------------------------------------------
    def evaluate(self, t):
        """Joint angles, velocities, accelerations of q1..q8 at times ``t`` (N,) → 3 × (N, 8)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        T2 = self.half_step
        s = t / T2
        legs = self._legs
        (c_st, c1_st, c2_st), (c_sw, c1_sw, c2_sw) = legs.clocks(s)
        th_st = _chain(legs.theta(c_st), c1_st / T2, c2_st / T2**2)
        k_st = _chain(legs.knee(c_st), c1_st / T2, c2_st / T2**2)
        th_sw = _chain(legs.theta(c_sw, swing=True), c1_sw / T2, c2_sw / T2**2)
        k_sw = _chain(legs.knee(c_sw, swing=True), c1_sw / T2, c2_sw / T2**2)
        sg_st = [th_st[i] - k_st[i] for i in range(3)]
        sg_sw = [th_sw[i] - k_sw[i] for i in range(3)]
        psi = self._swing_pitch(t)
        N = t.shape[0]
        q = np.zeros((3, N, 8))
        for i in range(3):
            q[i, :, 2] = sg_st[i]
            q[i, :, 3] = k_st[i]
            q[i, :, 4] = -th_st[i]
            q[i, :, 5] = -th_sw[i]
            q[i, :, 6] = k_sw[i]
            q[i, :, 7] = sg_sw[i] - psi[i]
        return q[0], q[1], q[2]

    def _swing_pitch(self, t):
        """ψ_sw(t) = w(s) (ψ(c_sw) − ψ₀) and its two time derivatives (toe up, rad)."""
        t = np.asarray(t, dtype=float)
        if self.swing_foot == "flat":
            z = np.zeros_like(t)
            return [z, z, z]
        T2 = self.half_step
        s = t / T2
        legs, g = self._legs, self._legs.gait
        _, (c, c1, c2) = legs.clocks(s)
        th = legs.theta(c, swing=True)
        kn = legs.knee(c, swing=True)
        d = [g.ankle(c, o) for o in range(3)]
        p = [th[i] - kn[i] + d[i] for i in range(3)]  # ψ = d + σ, c-derivatives
        p[0] = p[0] - self._psi0
        p = _chain(p, c1 / T2, c2 / T2**2)
        ws = np.pi / T2
        w = [np.sin(ws * t) ** 2, ws * np.sin(2 * ws * t), 2 * ws**2 * np.cos(2 * ws * t)]
        return [w[0] * p[0], w[1] * p[0] + w[0] * p[1], w[2] * p[0] + 2 * w[1] * p[1] + w[0] * p[2]]

    kind = "human-angles"
    single_support = property(lambda self: self.half_step)
    double_support = 0.0

    def describe(self) -> dict:
        """Plain data for the REST answer."""
        return {"kind": self.kind, "step_length": self.step_length,
                "half_step": self.half_step, "single_support": self.half_step,
                "double_support": 0.0, "swing_foot": self.swing_foot,
                "thigh_scale": self.thigh_scale, "corrections": self.corrections,
                "clearance": self.clearance}

    def phase(self, t):
        """"single" for every time of ``t`` (the synergy is single support only)."""
        return np.full(np.shape(np.atleast_1d(t)), "single")

    def full(self, t, n: int, rest=None):
        """``evaluate`` padded to an ``n``-joint vector (N, n) ×3, joints 9…n from ``rest``
        ((n − 8,) angles, constant; default zeros)."""
        q8, v8, a8 = self.evaluate(t)
        N = q8.shape[0]
        q = np.zeros((N, n))
        v = np.zeros((N, n))
        a = np.zeros((N, n))
        q[:, :8], v[:, :8], a[:, :8] = q8, v8, a8
        if rest is not None:
            q[:, 8:] = np.asarray(rest, dtype=float)
        return q, v, a


def _exchange_conditions(legs: _LegCurves, L1: float, L2: float, S: float) -> np.ndarray:
    """The four exchange conditions (zero when met): front leg at c = 0, rear leg at c = 1/2.

    Hip-to-ankle vector of a leg: x = L1 sin θ + L2 sin σ, z = L1 cos θ + L2 cos σ. Conditions:
    x_F − x_R = S (step), z_F = z_R (both feet on the ground), x'_F = x'_R and z'_F = z'_R (both
    feet at rest: the hip moves the same relative to either)."""
    vals = {}
    for name, c in (("F", legs.c0), ("R", legs.c0 + 0.5)):
        th = legs.theta(np.array([c]))
        kn = legs.knee(np.array([c]))
        t0, t1 = th[0][0], th[1][0]
        s0, s1 = t0 - kn[0][0], t1 - kn[1][0]
        x = L1 * np.sin(t0) + L2 * np.sin(s0)
        z = L1 * np.cos(t0) + L2 * np.cos(s0)
        dx = L1 * np.cos(t0) * t1 + L2 * np.cos(s0) * s1
        dz = -L1 * np.sin(t0) * t1 - L2 * np.sin(s0) * s1
        vals[name] = (x, z, dx, dz)
    F, R = vals["F"], vals["R"]
    m0, m1 = legs.m0, legs.m1  # hip velocity: front leg runs at φ'(0), rear leg at ψ'(0) = φ'(1)
    return np.array([F[0] - R[0] - S, F[1] - R[1], m0 * F[2] - m1 * R[2], m0 * F[3] - m1 * R[3]])


def _swing_ankle_zdd(legs: _LegCurves, L1: float, L2: float, T2: float, at_end: bool) -> float:
    """Vertical acceleration [m/s²] of the swing ankle right after lift-off (``at_end`` False)
    or right before landing: z = (L1 cos θ_st + L2 cos σ_st) − (L1 cos θ_sw + L2 cos σ_sw), the
    second time derivative from the clocks and the curves' c-derivatives (one-sided: the swing
    leg's own side of c = 1/2 and c = 1)."""
    s = np.array([1.0 if at_end else 0.0])
    (c_st, c1_st, c2_st), (c_sw, c1_sw, c2_sw) = legs.clocks(s)
    if at_end:
        c_sw = c_sw - 1e-12  # the swing leg reaches c = 1 from below
    out = 0.0
    for c, c1, c2, swing, sign in ((c_st, c1_st, c2_st, False, 1.0), (c_sw, c1_sw, c2_sw, True, -1.0)):
        th = _chain(legs.theta(c, swing=swing), c1 / T2, c2 / T2**2)
        kn = _chain(legs.knee(c, swing=swing), c1 / T2, c2 / T2**2)
        t0, t1, t2 = th[0][0], th[1][0], th[2][0]
        s0, s1, s2 = t0 - kn[0][0], t1 - kn[1][0], t2 - kn[2][0]
        Hdd = -L1 * (np.cos(t0) * t1**2 + np.sin(t0) * t2) - L2 * (np.cos(s0) * s1**2 + np.sin(s0) * s2)
        out += sign * Hdd
    return float(out)


def _segment_lengths(biped) -> tuple[float, float, float]:
    """(thigh, shank, ankle height) [m] of the stance leg in the reference posture."""
    p = np.array([j["position_reference"] for j in biped.joints])
    ankle, knee, hip = p[biped.index("stance_ankle")], p[biped.index("stance_knee")], p[biped.index("stance_hip")]
    return float(hip[2] - knee[2]), float(knee[2] - ankle[2]), float(ankle[2])


def _check_model(biped) -> None:
    need = ("edge_frontal", "edge_sagittal", "stance_ankle", "stance_knee", "stance_hip",
            "swing_hip", "swing_knee", "swing_ankle", "trunk_sagittal", "trunk_frontal")
    for k, role in enumerate(need):
        if biped.roles.get(role) != k + 1:
            raise InvalidInputError(
                "the prescribed synergy is defined for the 14-link biped of Table 27.1 "
                "(q1-q8 legs, q9-q10 trunk); this model's joints are numbered differently",
                model=biped.name, role=role)


def prescribed_synergy(biped, step_length: float = 0.6, half_step: float = 0.75,
                       swing_foot: str = "human", gait: GaitCycle | None = None,
                       warp: bool = True, phase_offset: float = PHASE_OFFSET) -> Synergy:
    """Build the prescribed synergy of joints q1-q8 (see the module text).

    ``biped``: the 14-link model (``load_biped("vukobratovic14")``); ``step_length`` S [m]
    (distance between the feet at the support exchange, seed example 0.6); ``half_step`` T/2 [s]
    (seed example 0.75: T = 1.5 s is the full step cycle of Fig. 27.18); ``swing_foot``:
    ``"human"`` (windowed human foot pitch) or ``"flat"`` (parallel to the ground).

    Raises InvalidInputError for values out of range, SolverError if the exchange conditions
    cannot be met, InfeasibleError if the swing foot would touch the ground mid-swing.
    """
    _check_model(biped)
    for name, val, lo, hi in (("step_length", step_length, 0.2, 0.8),
                              ("half_step", half_step, 0.3, 3.0)):
        if not np.isfinite(val) or not lo <= val <= hi:
            raise InvalidInputError(f"{name} must be a number between {lo} and {hi}", **{name: val})
    if swing_foot not in ("human", "flat"):
        raise InvalidInputError('swing_foot must be "human" or "flat"', swing_foot=swing_foot)
    gait = normal_gait() if gait is None else gait
    L1, L2, h_ankle = _segment_lengths(biped)
    th = lambda c: float(gait.hip(c) - gait.pelvis(c))  # noqa: E731
    theta_mid = 0.5 * (th(phase_offset) + th(phase_offset + 0.5))
    legs = _LegCurves(gait, 1.0, theta_mid, c0=phase_offset)

    # 1) thigh scale λ for the step length (secant on the first condition)
    lam0, lam1 = 1.0, 0.9
    r0 = _exchange_conditions(_LegCurves(gait, lam0, theta_mid, c0=phase_offset), L1, L2, step_length)[0]
    for _ in range(30):
        r1 = _exchange_conditions(_LegCurves(gait, lam1, theta_mid, c0=phase_offset), L1, L2, step_length)[0]
        if abs(r1) < 1e-13 or r1 == r0:
            break
        lam0, lam1, r0 = lam1, lam1 - r1 * (lam1 - lam0) / (r1 - r0), r1
    legs.lam = float(lam1)
    # 1b) clock warp: the hip's forward velocity relative to the front foot (human heel strike)
    #     and to the rear foot (human push-off) differ ~5×; the stance clock runs faster at the
    #     start of the half-step and slower at its end so that they agree (m0 x'_F = m1 x'_R)
    if warp:
        c0 = phase_offset
        tF, kF = legs.theta(np.array([c0])), legs.knee(np.array([c0]))
        tR, kR = legs.theta(np.array([c0 + 0.5])), legs.knee(np.array([c0 + 0.5]))
        dxF = L1 * np.cos(tF[0][0]) * tF[1][0] + L2 * np.cos(tF[0][0] - kF[0][0]) * (tF[1][0] - kF[1][0])
        dxR = L1 * np.cos(tR[0][0]) * tR[1][0] + L2 * np.cos(tR[0][0] - kR[0][0]) * (tR[1][0] - kR[1][0])
        rho = float(np.clip(dxR / dxF if dxF * dxR > 0 else 1.0, 0.25, 6.0))
        legs.m0, legs.m1 = 2.0 * rho / (1.0 + rho), 2.0 / (1.0 + rho)

    # 2) minimum-norm Newton on the eight bump amplitudes for the four exchange conditions
    coef = np.zeros(8)
    for _ in range(30):
        legs.coef = coef
        r = _exchange_conditions(legs, L1, L2, step_length)
        if np.max(np.abs(r)) < 1e-12:
            break
        J = np.empty((len(r), 8))
        h = 1e-7
        for j in range(8):
            cp = coef.copy()
            cp[j] += h
            legs.coef = cp
            J[:, j] = (_exchange_conditions(legs, L1, L2, step_length) - r) / h
        coef = coef - np.linalg.pinv(J) @ r
    legs.coef = coef
    r = _exchange_conditions(legs, L1, L2, step_length)
    if np.max(np.abs(r)) > 1e-9:
        raise SolverError("the exchange conditions of the prescribed synergy could not be met "
                          "(feet flat, at rest, S apart)", residual=r.tolist(), step_length=step_length)

    # 3) swing-foot vertical acceleration at lift-off and landing: at least LIFT_ACCELERATION
    #    (z̈ is affine in each one-sided knee-curvature amplitude: two evaluations each)
    for attr, at_end in (("lift", False), ("land", True)):
        z0 = _swing_ankle_zdd(legs, L1, L2, half_step, at_end)
        setattr(legs, attr, 1.0)
        z1 = _swing_ankle_zdd(legs, L1, L2, half_step, at_end)
        setattr(legs, attr, 0.0)
        if z0 < LIFT_ACCELERATION:
            setattr(legs, attr, (LIFT_ACCELERATION - z0) / (z1 - z0))

    c_flat = np.linspace(gait.events.get("opposite_foot_off", 0.16), 0.40, 40)
    psi0 = float(np.mean(gait.ankle(c_flat) + gait.hip(c_flat) - gait.pelvis(c_flat) - gait.knee(c_flat)))
    names = ["theta_value_0", "theta_slope_0", "theta_value_50", "theta_slope_50",
             "knee_value_0", "knee_slope_0", "knee_value_50", "knee_slope_50"]
    syn = Synergy(step_length=float(step_length), half_step=float(half_step), swing_foot=swing_foot,
                  thigh_scale=float(legs.lam), corrections=dict(zip(names, coef.tolist())),
                  exchange_residual=r, clearance=np.nan, clearance_time=np.nan,
                  segment_lengths=(L1, L2, h_ankle), _legs=legs, _psi0=psi0)
    clear, t_clear = swing_clearance(biped, syn)
    if clear < MIN_CLEARANCE:
        # 4) lift the swing foot in late swing by extra knee flexion (bisection on its amplitude)
        lo, hi = 0.0, np.deg2rad(25.0)
        legs.clear = hi
        if swing_clearance(biped, syn)[0] >= MIN_CLEARANCE:
            for _ in range(12):
                legs.clear = 0.5 * (lo + hi)
                if swing_clearance(biped, syn)[0] >= MIN_CLEARANCE:
                    hi = legs.clear
                else:
                    lo = legs.clear
            legs.clear = hi
        else:
            legs.clear = 0.0
        clear, t_clear = swing_clearance(biped, syn)
    if clear < 0.0:
        raise InfeasibleError(
            f"with this step the swing foot would touch the ground {abs(clear) * 1000:.0f} mm "
            f"deep at t = {t_clear:.2f} s; choose a shorter step or swing_foot=\"flat\"",
            clearance=clear, time=t_clear, step_length=step_length)
    object.__setattr__(syn, "clearance", clear)
    object.__setattr__(syn, "clearance_time", t_clear)
    syn.corrections["swing_knee_clearance"] = float(legs.clear)
    return syn


def swing_clearance(biped, syn: Synergy, samples: int = 61) -> tuple[float, float]:
    """Lowest height [m] of the swing sole's four corners over the open half-step, and when [s].

    Ignores the first and last 10 % of the half-step, where the foot lifts off and lands (its
    height is zero there by construction; the exchange residual states how exactly)."""
    t = np.linspace(0.1, 0.9, samples) * syn.half_step
    q, _, _ = syn.full(t, biped.n)
    corners = np.array(biped.table.sole.corners())
    centre = np.array(biped.table.sole.center)
    local = corners - centre  # sole corners about the sole centre (the swing_sole frame)
    best, when = np.inf, 0.0
    for ti, qi in zip(t, q):
        M = biped.link_placements(qi)["swing_sole"]
        z = (M.rotation @ local.T).T[:, 2] + M.translation[2]
        if z.min() < best:
            best, when = float(z.min()), float(ti)
    return best, when


def human_likeness(syn: Synergy) -> dict:
    """How far the prescribed synergy is from the human data, in degrees (RMS over the half-step).

    Keys: ``stance_hip``, ``stance_knee``, ``swing_hip``, ``swing_knee`` (thigh and knee angles
    against the unscaled human ones), ``stance_ankle_foot_flat`` (the stance ankle, fixed by the
    flat foot, against the human dorsiflexion over the human foot-flat interval 16-40 %).
    """
    g = syn._legs.gait
    s = np.linspace(0.0, 1.0, 201)
    out = {}
    for leg, c in (("stance", 0.5 * s), ("swing", 0.5 + 0.5 * s)):
        th = syn._legs.theta(c)[0]
        kn = syn._legs.knee(c)[0]
        out[f"{leg}_hip"] = float(np.rad2deg(np.sqrt(np.mean((th - (g.hip(c) - g.pelvis(c))) ** 2))))
        out[f"{leg}_knee"] = float(np.rad2deg(np.sqrt(np.mean((kn - g.knee(c)) ** 2))))
    c = np.linspace(0.16, 0.40, 60)
    sg = syn._legs.theta(c)[0] - syn._legs.knee(c)[0]
    out["stance_ankle_foot_flat"] = float(np.rad2deg(np.sqrt(np.mean((-sg - g.ankle(c)) ** 2))))
    return out
