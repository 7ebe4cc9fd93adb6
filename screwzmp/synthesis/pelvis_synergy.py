"""The prescribed synergy with a moving hip (seed 000, section 27.2.4): the legs of the 14- and
20-link bipeds follow a prescribed pelvis trajectory and swing-foot path, so that the stance hip
keeps moving through the support exchange.

Why (issue 12): the human joint angles mapped onto a rigid flat foot (:mod:`.synergy`) make the
stance hip stall at the exchange (its forward speed −0.01 m/s against 0.8 m/s at mid-stance: the
human heel rocker cannot be done by a flat foot), and the trunk must make up the difference by
swinging. Here the pelvis is prescribed instead, the way a human pelvis moves — forward without
stopping, lowest in double support with the knees bent, highest at mid-stance — and the joint
angles follow by inverse kinematics (closed form, exact derivatives).

One *half-cycle* ``t ∈ [0, T_hc]``, ``T_hc = T_ss + T_ds``: single support ``[0, T_ss]`` (the swing
foot travels from ``−S`` to ``+S``), then double support ``[T_ss, T_hc]`` (both feet flat, ``S``
apart, the hip moves on). With ``T_ds = 0`` it is the seed's single-support half-step ``T/2``.
After ``T_hc`` the legs swap roles and the world is mirrored (y → −y); the pattern repeats.

World (as :mod:`screwzmp.models.biped`): origin on the ground under the stance ankle, x forward,
y to the left (towards the swing foot), z up. ``τ = t − T_ss/2`` (0 at mid-stance), ``v̄ = S/T_hc``:

* **hip forward** (the stance hip, pelvis upright): ``X(τ) = v̄ τ − ε v̄ (T_hc/2π) sin(2πτ/T_hc)``,
  speed ``v̄ (1 − ε cos 2πτ/T_hc)``: slowest at mid-stance, fastest in double support / at the
  exchange (``v̄ (1 + ε)``), as an inverted pendulum walks; ``ε`` = ``hip_speed_variation``
  (default 0.3: the exchange speed within 30 % of the mean). ``X = 0`` at mid-stance, ``S/2`` in
  the middle of double support (or at the exchange).
* **hip height**: ``Z(τ) = z̄ + Δ cos(2πτ/T_hc)``, highest at mid-stance and lowest in the middle
  of double support; ``z̄, Δ`` from two knee flexions: ``knee_midstance`` (the stance knee
  with the hip over the ankle) and ``knee_exchange`` (the rear knee when its foot lifts off at
  t = 0, the most stretched leg of the half-cycle; with no double support both knees then).
  Defaults from the human data (``normal_gait.csv``): the stance knee's least flexion over
  mid-stance (25-45 % of the cycle, ≈ 5°, raised to at least 6° to keep the leg off its
  singular straight posture) and its peak flexion in the loading response (0-20 %, ≈ 18°) —
  the knees flex in double support as people's do.
* **lateral sway** (20-link only: its frontal ankle and hip joints; the 14-link legs move in
  sagittal planes): the stance hip at ``y_h(τ) = −A cos(πτ/T_hc)``, i.e. the pelvis centre
  ``A`` towards the stance foot at mid-stance and over the midline in the middle of double
  support; ``A`` = ``sway``. Default: what an inverted pendulum of the model's CoM height needs
  to keep its ZMP under the stance ankle, ``A_c = (w/2)(1 − 1/cosh(ω T_ss/2))`` with
  ``ω = √(g/z_c)``, scaled by the share of the mass the pelvis carries sideways (see
  :func:`default_sway`): the frontal hip and ankle joints carry the sway, so the trunk's frontal
  joint need not move the whole centre of mass.
* **swing foot**: flat (parallel to the ground), ``x_s = −S + 2S m(s)``, ``m = 3s² − 2s³``, sole
  height ``H · 16 s²(1 − s)²`` (``s = t/T_ss``, H = ``swing_height``): it lifts off and lands at
  rest, with a finite acceleration (upwards: 32 H/T_ss²) — a foot that starts as slowly as a
  minimum-jerk one (``s³``) would let the moving hip stretch the leg straight just after
  lift-off and just before landing; planted at ``+S`` in double support. (Leg accelerations
  that jump at lift-off and landing do not make the ZMP jump: the trunk's acceleration takes
  the jump, eq. 27.18.)
* the pelvis stays level (no pitch, roll, yaw): the 20-link frontal hip joint undoes the ankle's
  frontal tilt, the transverse hip joints stay at 0.

Periodicity: ``X(τ + T_hc) = X(τ) + S``, ``Z`` is ``T_hc``-periodic, ``y_h`` antiperiodic — after
the mirror every joint angle, rate and acceleration of the prescribed part repeats exactly
(the "implicitly satisfied" repeatability conditions of the text after eq. 27.19).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from screwzmp.constants import G
from screwzmp.errors import InfeasibleError, InvalidInputError
from screwzmp.synthesis.gait_data import GaitCycle, normal_gait

__all__ = [
    "LEG_ROLES",
    "MAX_SPEED_VARIATION",
    "PelvisSynergy",
    "default_knees",
    "default_sway",
    "pelvis_synergy",
]

#: Seed joint roles of the legs, per model (the order of ``PelvisSynergy.evaluate``'s columns).
LEG_ROLES = {
    8: ("edge_frontal", "edge_sagittal", "stance_ankle", "stance_knee", "stance_hip",
        "swing_hip", "swing_knee", "swing_ankle"),
    14: ("edge_frontal", "edge_sagittal", "stance_ankle_frontal", "stance_ankle_sagittal",
         "stance_knee", "stance_hip_sagittal", "stance_hip_transverse", "stance_hip_frontal",
         "swing_hip_frontal", "swing_hip_transverse", "swing_hip_sagittal", "swing_knee",
         "swing_ankle_sagittal", "swing_ankle_frontal"),
}
#: Largest hip speed variation ε accepted (the speed v̄(1 − ε cos) stays positive).
MAX_SPEED_VARIATION = 0.8
#: Least knee flexion accepted anywhere (the leg's Jacobian is singular when straight) [rad].
MIN_KNEE = np.deg2rad(1.0)


def default_knees(gait: GaitCycle | None = None) -> tuple[float, float]:
    """(knee_midstance, knee_exchange) [rad] from the human data: the stance knee's least flexion
    over 25-45 % of the cycle (at least 6°) and its peak over the loading response 0-20 %."""
    g = normal_gait() if gait is None else gait
    c = np.linspace(0.25, 0.45, 81)
    mid = max(float(np.min(g.knee(c))), np.deg2rad(6.0))
    c = np.linspace(0.0, 0.20, 81)
    ex = float(np.max(g.knee(c)))
    return mid, ex


def _leg_geometry(biped) -> dict:
    """Lengths and offsets of the legs from the model's reference posture (all joints stacked
    vertically there): thigh L1, shank L2, heights of the ankle pivots, the stance hip point P,
    the hip width w, and the fictitious-link offsets along the leg (20-link: 0.2 mm each)."""
    n_leg = 14 if "stance_ankle_frontal" in biped.roles else 8
    p = {r: np.array(biped.joints[biped.index(r)]["position_reference"]) for r in LEG_ROLES[n_leg][2:]}
    if n_leg == 8:
        ank, knee, hip = p["stance_ankle"], p["stance_knee"], p["stance_hip"]
        foot = ank
        top = hip
        sw_top, sw_hip, sw_knee, sw_ank, sw_foot = (p["swing_hip"],) * 2 + (p["swing_knee"], p["swing_ankle"],
                                                                            p["swing_ankle"])
    else:
        foot, ank, knee = p["stance_ankle_frontal"], p["stance_ankle_sagittal"], p["stance_knee"]
        hip, top = p["stance_hip_sagittal"], p["stance_hip_frontal"]
        sw_top, sw_hip = p["swing_hip_frontal"], p["swing_hip_sagittal"]
        sw_knee, sw_ank, sw_foot = p["swing_knee"], p["swing_ankle_sagittal"], p["swing_ankle_frontal"]
    L1, L2 = float(hip[2] - knee[2]), float(knee[2] - ank[2])
    for what, a, b in (("thigh", sw_hip[2] - sw_knee[2], L1), ("shank", sw_knee[2] - sw_ank[2], L2)):
        if abs(a - b) > 1e-9:  # pragma: no cover - the seed's legs mirror each other
            raise InvalidInputError(f"the two legs' {what}s differ; the synergy needs mirrored legs")
    return {
        "n_leg": n_leg, "L1": L1, "L2": L2,
        "h_foot": float(foot[2]),  # stance ankle's first pivot (frontal, or the ankle) above ground
        "d_stance": float((ank[2] - foot[2]) + (top[2] - hip[2])),  # offsets along the stance leg
        "d_swing": float((sw_top[2] - sw_hip[2]) + (sw_ank[2] - sw_foot[2])),
        "h_top": float(top[2]),  # stance hip point P in the upright posture
        "dz_hips": float(sw_top[2] - top[2]),
        "w": float(sw_top[1] - top[1]),  # hip width = step width
        "h_swing_foot": float(sw_foot[2]),
    }


def default_sway(biped, single_support: float, double_support: float = 0.0) -> float:
    """Default lateral sway amplitude A [m] of the stance hip (20-link model).

    A linear inverted pendulum of height z_c (the model's CoM in the upright posture) with its
    ZMP under the stance ankle, over the midline (w/2) at the exchange, sways towards the stance
    foot by ``A_c = (w/2)(1 − 1/cosh(ω T_ss/2))``, ω = √(g/z_c). Moving the pelvis sideways by
    A moves the CoM by about ``κ A``, κ the mass share that moves with it (pelvis, trunk, arms,
    the swing leg's thigh and half of the stance leg); ``A = A_c / κ``. With double support the
    exchange happens over ``T_ds``: the pendulum's half period is ``T_ss/2`` plus half of it."""
    g = _leg_geometry(biped)
    if g["n_leg"] != 14:
        return 0.0
    links = biped.links
    M = biped.total_mass
    zc = float(biped.com(biped.neutral())[2])
    omega = np.sqrt(G / zc)
    Ac = 0.5 * g["w"] * (1.0 - 1.0 / np.cosh(omega * (0.5 * single_support + 0.25 * double_support)))
    by = {lk["number"]: lk["mass"] for lk in links}
    # stance leg (links 4, 5: shank, thigh) tilts about the ankle: its CoM moves ~ by its height
    # fraction; pelvis 8, trunk 16, arms 17-20 and the swing leg's thigh 11 move with the pelvis;
    # the swing shank/foot (12, 14) about half (their foot keeps its track)
    moved = (by[8] + by[16] + sum(by[k] for k in (17, 18, 19, 20)) + by[11]
             + 0.5 * (by[12] + by[14]) + 0.75 * by[5] + 0.25 * by[4])
    kappa = moved / M
    return float(Ac / kappa)


def _jet_mul(a, b):
    return (a[0] * b[0], a[1] * b[0] + a[0] * b[1], a[2] * b[0] + 2 * a[1] * b[1] + a[0] * b[2])


def _polar(u, w):
    """(r, φ) jets from (u, w) jets with u = −r sin φ, w = r cos φ (φ = atan2(−u, w))."""
    u0, u1, u2 = u
    w0, w1, w2 = w
    r = np.hypot(u0, w0)
    r1 = (u0 * u1 + w0 * w1) / r
    r2 = (u1 * u1 + u0 * u2 + w1 * w1 + w0 * w2 - r1 * r1) / r
    phi = np.arctan2(-u0, w0)
    p1 = (-u1 * w0 + u0 * w1) / r**2
    p2 = (-u2 * w0 + u0 * w2) / r**2 - 2.0 * p1 * r1 / r
    return (r, r1, r2), (phi, p1, p2)


def _planar(x, z, L1: float, L2: float, what: str, t):
    """Two-link inverse kinematics with exact derivatives: ankle relative to hip at (x forward,
    z downward) = (L1 sin θ + L2 sin σ, L1 cos θ + L2 cos σ), knee ahead (k = θ − σ ≥ 0).
    Returns θ and σ jets."""
    x0, x1, x2 = x
    z0, z1, z2 = z
    ell2 = x0 * x0 + z0 * z0
    ck = (ell2 - L1 * L1 - L2 * L2) / (2.0 * L1 * L2)
    if np.any(ck > np.cos(MIN_KNEE)) or np.any(~np.isfinite(ck)):
        k = int(np.argmax(np.where(np.isfinite(ck), ck, np.inf)))
        raise InfeasibleError(
            f"the {what} would have to stretch straight (or beyond its length) at t = {t[k]:.2f} s; "
            "choose a shorter step, more knee flexion or a lower hip",
            time=float(t[k]), leg=what)
    kk = np.arccos(np.clip(ck, -1.0, 1.0))
    th = np.arctan2(x0, z0) + np.arctan2(L2 * np.sin(kk), L1 + L2 * np.cos(kk))
    sg = th - kk
    sth, cth, ssg, csg = np.sin(th), np.cos(th), np.sin(sg), np.cos(sg)
    det = L1 * L2 * np.sin(kk)

    def solve(bx, bz):
        return (-L2 * ssg * bx - L2 * csg * bz) / det, (L1 * sth * bx + L1 * cth * bz) / det

    th1, sg1 = solve(x1, z1)
    dx = -L1 * sth * th1**2 - L2 * ssg * sg1**2
    dz = -L1 * cth * th1**2 - L2 * csg * sg1**2
    th2, sg2 = solve(x2 - dx, z2 - dz)
    return (th, th1, th2), (sg, sg1, sg2)


@dataclass(frozen=True)
class PelvisSynergy:
    """The prescribed motion of the legs over one half-cycle (see the module text).

    ``evaluate(t)`` → ``(q, v, a)``, each (N, n_leg) [rad, rad/s, rad/s²] in seed order (q1-q8
    of the 14-link model, q1-q14 of the 20-link one), ``t`` (N,) in [0, ``half_step``].
    ``hip(t)`` → the stance hip point's position, velocity, acceleration (N, 3) ×3 (world);
    ``swing_ankle(t)`` likewise; ``phase(t)`` → array of "single" / "double".

    Attributes: ``step_length`` S [m]; ``half_step`` T_hc [s] (= T/2 of the seed when there is no
    double support); ``single_support`` T_ss, ``double_support`` T_ds [s];
    ``hip_speed_variation`` ε; ``knee_midstance``, ``knee_exchange`` [rad]; ``swing_height`` H
    [m]; ``sway`` A [m]; ``n_leg``; ``clearance`` (lowest swing-sole height over 10-90 % of
    single support [m]); ``swing_foot`` ("flat"); ``kind`` ("pendulum").
    """

    step_length: float
    half_step: float
    single_support: float
    double_support: float
    hip_speed_variation: float
    knee_midstance: float
    knee_exchange: float
    swing_height: float
    sway: float
    n_leg: int
    geometry: dict = field(repr=False)
    hip_offset: float = 0.0
    z_mean: float = 0.0
    z_amp: float = 0.0
    clearance: float = float("nan")
    swing_foot: str = "flat"
    kind: str = "pendulum"

    # -- Cartesian targets --------------------------------------------------------------
    def hip(self, t):
        """Stance hip point P (14-link: joint q5; 20-link: q8) → position, velocity,
        acceleration, each (N, 3), world."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        T, S, e = self.half_step, self.step_length, self.hip_speed_variation
        vb = S / T
        tau = t - 0.5 * self.single_support
        w = 2.0 * np.pi / T
        s, c = np.sin(w * tau), np.cos(w * tau)
        X = (self.hip_offset + vb * tau - e * vb / w * s, vb * (1.0 - e * c), vb * e * w * s)
        Z = (self.z_mean + self.z_amp * c, -self.z_amp * w * s, -self.z_amp * w * w * c)
        wy = np.pi / T
        sy, cy = np.sin(wy * tau), np.cos(wy * tau)
        A = self.sway
        Y = (-A * cy, A * wy * sy, A * wy * wy * cy)
        return tuple(np.stack([X[i], Y[i], Z[i]], axis=-1) for i in range(3))

    def swing_ankle(self, t):
        """The swing ankle's last pivot (14-link q8, 20-link q14): position, velocity,
        acceleration (N, 3) ×3, world; planted at (S, w) in double support."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        Tss, S, H = self.single_support, self.step_length, self.swing_height
        s = np.clip(t / Tss, 0.0, 1.0)
        ss = t <= Tss
        m = (3 * s**2 - 2 * s**3, (6 * s - 6 * s**2) / Tss, (6 - 12 * s) / Tss**2)
        b = s * (1.0 - s)
        h = (16 * b**2, 32 * b * (1 - 2 * s) / Tss, (32 * (1 - 2 * s) ** 2 - 64 * b) / Tss**2)
        g = self.geometry
        X = (-S + 2 * S * m[0], 2 * S * m[1] * ss, 2 * S * m[2] * ss)
        Z = (g["h_swing_foot"] + H * h[0] * ss, H * h[1] * ss, H * h[2] * ss)
        z0 = np.zeros_like(t)
        Y = (np.full_like(t, g["w"]), z0, z0)
        return tuple(np.stack([X[i], Y[i], Z[i]], axis=-1) for i in range(3))

    def phase(self, t) -> np.ndarray:
        """"single" or "double" support at times ``t`` (the instant T_ss itself is single)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.where(t <= self.single_support + 1e-12, "single", "double")

    # -- joint angles ---------------------------------------------------------------------
    def evaluate(self, t):
        """Joint angles, rates, accelerations of the legs at ``t`` (N,) → 3 × (N, n_leg)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        g = self.geometry
        L1, L2 = g["L1"], g["L2"]
        P = self.hip(t)
        Aw = self.swing_ankle(t)
        # stance leg: P relative to the ankle's first pivot, tilted frontally by φ
        r, phi = _polar(tuple(P[i][:, 1] for i in range(3)),
                        (P[0][:, 2] - g["h_foot"], P[1][:, 2], P[2][:, 2]))
        zl = (r[0] - g["d_stance"], r[1], r[2])
        xl = tuple(-P[i][:, 0] for i in range(3))  # ankle relative to hip, forward
        th_st, sg_st = _planar(xl, zl, L1, L2, "stance leg", t)
        # swing leg: its ankle relative to the swing hip (P + (0, w, dz))
        d = [Aw[i] - P[i] for i in range(3)]
        d[0] = d[0] - np.array([0.0, g["w"], g["dz_hips"]])
        rs, psi = _polar(tuple(-d[i][:, 1] for i in range(3)), tuple(-d[i][:, 2] for i in range(3)))
        zs = (rs[0] - g["d_swing"], rs[1], rs[2])
        xs = tuple(d[i][:, 0] for i in range(3))
        th_sw, sg_sw = _planar(xs, zs, L1, L2, "swing leg", t)
        N = t.shape[0]
        out = np.zeros((3, N, self.n_leg))
        for i in range(3):
            k_st = th_st[i] - sg_st[i]
            k_sw = th_sw[i] - sg_sw[i]
            if self.n_leg == 8:
                cols = (sg_st[i], k_st, -th_st[i], -th_sw[i], k_sw, sg_sw[i])
                for j, c in enumerate(cols):
                    out[i, :, 2 + j] = c
            else:
                out[i, :, 2] = phi[i]
                out[i, :, 3] = sg_st[i]
                out[i, :, 4] = k_st
                out[i, :, 5] = -th_st[i]
                out[i, :, 7] = -phi[i]
                out[i, :, 8] = psi[i]
                out[i, :, 10] = -th_sw[i]
                out[i, :, 11] = k_sw
                out[i, :, 12] = sg_sw[i]
                out[i, :, 13] = -psi[i]
        return out[0], out[1], out[2]

    def full(self, t, n: int, rest=None):
        """``evaluate`` padded to ``n`` joints (N, n) ×3, the joints after the legs from ``rest``
        (constant angles; default zeros)."""
        ql, vl, al = self.evaluate(t)
        N = ql.shape[0]
        q, v, a = np.zeros((N, n)), np.zeros((N, n)), np.zeros((N, n))
        k = self.n_leg
        q[:, :k], v[:, :k], a[:, :k] = ql, vl, al
        if rest is not None:
            q[:, k:] = np.asarray(rest, dtype=float)
        return q, v, a

    def hip_speed_ratio(self) -> float:
        """Stance hip forward speed at the exchange (the start of single support) over its mean."""
        return float(self.hip(0.0)[1][0, 0] / (self.step_length / self.half_step))

    def describe(self) -> dict:
        """Plain data for the REST answer."""
        return {"kind": self.kind, "step_length": self.step_length,
                "half_step": self.half_step, "single_support": self.single_support,
                "double_support": self.double_support, "swing_foot": self.swing_foot,
                "hip_speed_variation": self.hip_speed_variation,
                "hip_speed_at_exchange_over_mean": self.hip_speed_ratio(),
                "knee_midstance": self.knee_midstance, "knee_exchange": self.knee_exchange,
                "swing_height": self.swing_height, "sway": self.sway, "hip_offset": self.hip_offset,
                "hip_height_mean": self.z_mean, "hip_height_amplitude": self.z_amp,
                "clearance": self.clearance}


def _build(geo, S, half_step, T_ss, T_ds, e, km, ke, H, A, x_off) -> PelvisSynergy:
    """The synergy for given parameters: the hip height's mean and amplitude from the two knee
    flexions (mid-stance; the most stretched leg at lift-off)."""
    L1, L2 = geo["L1"], geo["L2"]
    ell = lambda k: np.sqrt(L1 * L1 + L2 * L2 + 2 * L1 * L2 * np.cos(k))  # noqa: E731
    # mid-stance: the hip x_off ahead of the ankle, A towards the stance foot
    zl = ell(km) ** 2 - x_off**2
    z_max = np.sqrt((np.sqrt(zl) + geo["d_stance"]) ** 2 - A * A) + geo["h_foot"]
    # lift-off of the rear foot (t = 0): the more stretched of the two legs
    vb, w = S / half_step, 2.0 * np.pi / half_step
    x_front = x_off - vb * 0.5 * T_ss + e * vb / w * np.sin(w * 0.5 * T_ss)
    x_crit = max(abs(x_front), S + x_front)
    zl = ell(ke) ** 2 - x_crit**2
    if zl <= 0:
        raise InfeasibleError("with this knee flexion at the exchange the legs cannot reach feet "
                              f"{S:.2f} m apart; choose a shorter step", step_length=S)
    z0 = np.sqrt(zl) + geo["d_stance"] + geo["h_foot"]
    c0 = np.cos(np.pi * T_ss / half_step)  # Z(0) = z̄ + Δ c0, Z(T_ss/2) = z̄ + Δ
    if z0 >= z_max:
        raise InvalidInputError("the knee at the exchange must be flexed more than at mid-stance "
                                "(the hip is lowest in double support)",
                                knee_midstance=km, knee_exchange=ke)
    z_amp = (z_max - z0) / (1.0 - c0)
    return PelvisSynergy(step_length=S, half_step=float(half_step), single_support=T_ss,
                         double_support=T_ds, hip_speed_variation=float(e), knee_midstance=km,
                         knee_exchange=ke, swing_height=float(H), sway=A, n_leg=geo["n_leg"],
                         geometry=geo, hip_offset=float(x_off), z_mean=float(z_max - z_amp),
                         z_amp=float(z_amp))


def _mean_zmp_x(biped, syn: PelvisSynergy, samples: int = 41) -> float:
    """Time-mean of the multibody ZMP's x over the half-cycle with the trunk upright and the arms
    hanging (``Biped.zmp_many``: RNEA over all links)."""
    t = (np.arange(samples) + 0.5) * syn.half_step / samples
    q, v, a = syn.full(t, biped.n)
    return float(np.mean(biped.zmp_many(q, v, a).zmp[:, 0]))


#: With the default knee flexion at the exchange, the hip is lowered (that knee flexed more, 1° at
#: a time, up to AUTO_MAX_KNEE) until every knee of the half-cycle stays flexed by AUTO_MIN_KNEE:
#: a long step or a fast hip stretches the rear leg just after lift-off (its foot still at rest).
AUTO_MIN_KNEE = np.deg2rad(3.0)
AUTO_MAX_KNEE = np.deg2rad(45.0)


def _least_knee(syn: PelvisSynergy, samples: int = 301) -> float:
    q, _, _ = syn.evaluate(np.linspace(0.0, syn.half_step, samples))
    ks = (3, 6) if syn.n_leg == 8 else (4, 11)
    return float(np.min(q[:, ks]))


def _with_offset(biped, args, ke, H, A, hip_offset, nominal_x) -> PelvisSynergy:
    """The synergy with the hip offset given, or (None) the one whose motion with the trunk
    upright already has the law's mean ZMP (X → X + δ moves that mean by about κ δ: one secant
    step)."""
    geo, S, half_step, T_ss, T_ds, e, km = args
    if hip_offset is None:
        c0 = _mean_zmp_x(biped, _build(geo, S, half_step, T_ss, T_ds, e, km, ke, H, A, 0.0))
        c1 = _mean_zmp_x(biped, _build(geo, S, half_step, T_ss, T_ds, e, km, ke, H, A, 0.01))
        # the mean ZMP: nominal in single support, halfway to the front foot in double support
        target = nominal_x + 0.5 * S * T_ds / float(half_step)
        hip_offset = float(np.clip((target - c0) * 0.01 / (c1 - c0), -0.08, 0.08))
    if not np.isfinite(hip_offset) or abs(hip_offset) > 0.1:
        raise InvalidInputError("hip_offset must be between −0.1 and 0.1 m", hip_offset=hip_offset)
    return _build(geo, S, half_step, T_ss, T_ds, e, km, ke, H, A, float(hip_offset))


def pelvis_synergy(biped, step_length: float = 0.6, half_step: float = 0.75,
                   double_support_fraction: float = 0.0, hip_speed_variation: float = 0.3,
                   knee_midstance: float | None = None, knee_exchange: float | None = None,
                   swing_height: float = 0.06, sway: float | None = None,
                   hip_offset: float | None = None, nominal_x: float = 0.0) -> PelvisSynergy:
    """Build the moving-hip synergy for the 14- or 20-link biped (see the module text).

    ``step_length`` S [m]; ``half_step`` T_hc [s] (single plus double support; the seed's T/2);
    ``double_support_fraction`` T_ds/T_hc in [0, 0.5); ``hip_speed_variation`` ε in [0, 0.8];
    ``knee_midstance``, ``knee_exchange`` [rad] (defaults from the human data,
    :func:`default_knees`; with the default ``knee_exchange`` the hip is lowered further when a
    leg would stretch straight, see :data:`AUTO_MIN_KNEE`); ``swing_height`` H [m]; ``sway`` A [m] (20-link; default
    :func:`default_sway`; the 14-link model cannot sway and refuses A ≠ 0); ``hip_offset`` δ [m]
    the hip's lead over the stance ankle at mid-stance (default: the one whose motion with the
    trunk upright has, on time average, the law's mean ZMP — ``nominal_x`` in single support,
    halfway to the front foot in double support — computed from the full multibody ZMP; the
    trunk then compensates only the ZMP's variation, and its mean lean is small: a periodic
    trunk's rates and accelerations average out, only its mean lean moves the mean ZMP).

    Raises InvalidInputError (out-of-range values), InfeasibleError (a leg would have to be
    straight or longer than it is).
    """
    geo = _leg_geometry(biped)
    checks = (("step_length", step_length, 0.2, 0.8), ("half_step", half_step, 0.3, 3.0),
              ("double_support_fraction", double_support_fraction, 0.0, 0.5),
              ("hip_speed_variation", hip_speed_variation, 0.0, MAX_SPEED_VARIATION),
              ("swing_height", swing_height, 0.01, 0.2))
    for name, val, lo, hi in checks:
        if val is None or not np.isfinite(val) or not lo <= val <= hi:
            raise InvalidInputError(f"{name} must be a number between {lo} and {hi}", **{name: val})
    if double_support_fraction >= 0.5:
        raise InvalidInputError("double_support_fraction must be below 0.5 (single support "
                                "must last longer than double support)",
                                double_support_fraction=double_support_fraction)
    km, ke = default_knees()
    km = km if knee_midstance is None else float(knee_midstance)
    ke = ke if knee_exchange is None else float(knee_exchange)
    for name, val in (("knee_midstance", km), ("knee_exchange", ke)):
        if not np.isfinite(val) or not np.deg2rad(2.0) <= val <= np.deg2rad(60.0):
            raise InvalidInputError(f"{name} must be between 2° and 60° (in radians)", **{name: val})
    T_ds = float(half_step) * float(double_support_fraction)
    T_ss = float(half_step) - T_ds
    if geo["n_leg"] == 8:
        if sway not in (None, 0, 0.0):
            raise InvalidInputError("the 14-link biped has no frontal hip or ankle joints: it "
                                    "cannot sway sideways (sway must be 0)", sway=sway)
        A = 0.0
    else:
        A = default_sway(biped, T_ss, T_ds) if sway is None else float(sway)
        if not np.isfinite(A) or not 0.0 <= A <= 0.12:
            raise InvalidInputError("sway must be between 0 and 0.12 m", sway=sway)
    S = float(step_length)
    args = (geo, S, half_step, T_ss, T_ds, hip_speed_variation, km)
    auto_knee = knee_exchange is None
    while True:
        try:
            syn = _with_offset(biped, args, ke, swing_height, A, hip_offset, nominal_x)
            if not auto_knee or _least_knee(syn) >= AUTO_MIN_KNEE:
                break
        except InfeasibleError:
            if not auto_knee or ke >= AUTO_MAX_KNEE:
                raise
        if ke >= AUTO_MAX_KNEE:
            break
        ke = min(ke + np.deg2rad(1.0), AUTO_MAX_KNEE)
    # feasibility over the whole half-cycle (the IK raises InfeasibleError with the time)
    t = np.linspace(0.0, syn.half_step, 151)
    syn.evaluate(t)
    ts = np.linspace(0.1, 0.9, 81) * T_ss
    clearance = float(np.min(syn.swing_ankle(ts)[0][:, 2] - geo["h_swing_foot"]))
    object.__setattr__(syn, "clearance", clearance)
    return syn
