"""Global control with respect to the ZMP position (seed 000, section 27.3.2, eqs. 27.40-27.45).

One powered joint k (the stance ankle or the stance hip) is chosen to compensate the ZMP
displacement. With every other joint frozen, the mechanism is two rigid bodies hinged at k
(seed Fig. 27.20): the lower one rests on the ground, the upper one (everything beyond k: mass
m, mass centre C, moment of inertia J_k* about the axis of k) is driven by the extra torque
ΔP_ZMP^k.

**Two-body model (eq. 27.40).** An extra torque ΔP about the unit axis a of joint k (applied
to the upper body, reacted by the lower one) gives the upper body the angular acceleration
Δφ̈ = ΔP/J_k* (the lower body does not move). Velocities do not change at once, so neither do
gravity and the centripetal terms (the seed neglects φ̇Δφ̇ and Δφ̇²); the moment the ground must
supply about the nominal ZMP point O changes by the rate of change of the upper body's angular
momentum about O::

    ΔM_O·a = J_k* Δφ̈ + m (r_Ok × (Δφ̈ a × r_kC))·a = ΔP (1 + m ℓ L cos(φ - α) / J_k*)

with ℓ = |kC|, L = |Ok| and φ, α the directions of kC and Ok in the plane normal to a, so
m ℓ L cos(φ - α) = m (r_Ok⊥ · r_kC⊥) = κ. This is the seed's denominator
1 + mℓL(cos φ cos α + sin φ sin α)/J_k*. Requiring ΔM_O·a = M_ZMP gives eq. 27.40,
``ΔP_ZMP^k = M_ZMP / (1 + κ/J_k*)``.

**Which moment.** A ZMP displaced by Δp = (Δx, Δy) from O with vertical reaction R_z means the
ground moment about O has changed by Δp × R_z ẑ = R_z(Δy, -Δx, 0) (seed: M_ZMP^x = R_z Δx). To
bring the ZMP back the joint torque must change the ground moment by the opposite,
``ΔM = R_z(-Δy, Δx, 0)``, and the part joint k can act on is ``M_ZMP = a · ΔM``
(:func:`zmp_moment`). With the sensors of Fig. 27.19 the same moment is read directly from the
force deviations (eq. 27.39, ``screwzmp.zmp``).

**Actuator input (eqs. 27.41-27.45).** The compensating joint should move with the total
acceleration Δq̈_T = Δq̈ + ΔP_ZMP/J_k* (27.43; Δq̈ the present one, from a backward difference)
while delivering the torque ΔP_c + ΔP_ZMP, which needs the current (27.42)
``Δi* = (Δq̈_T - a22 Δq̇ - f2 (ΔP_c + ΔP_ZMP)) / a23``, reached in one sample (the rate
``(Δi* - Δi)/Δt``), hence the input ``(dΔi/dt - a32 Δq̇ - a33 Δi)/b3``. Eq. 27.45 adds to the
local input Δu of eq. 27.37 the share k_ZMP of the difference::

    Δu_ZMP^k = k_ZMP ((dΔi/dt - a32 Δq̇ - a33 Δi)/b3 - Δu).

Reading the seed: eq. 27.44 defines the current rate as (Δi(t) - Δi(t + Δt))/Δt, a sign slip
for the forward difference (Δi(t+Δt) - Δi(t))/Δt towards the wanted current, which we use.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from screwzmp.control.actuators import DcActuator
from screwzmp.errors import DegenerateGeometryError, InvalidInputError

__all__ = [
    "TwoBodyModel",
    "two_body_gain",
    "two_body_model",
    "two_body_of",
    "zmp_correction_torque",
    "zmp_input",
    "zmp_moment",
]


@dataclass(frozen=True)
class TwoBodyModel:
    """The two-body model of Fig. 27.20 for compensating joint k.

    ``m`` (kg) mass beyond k, ``J`` (kg·m²) J_k* about the axis of k, ``ell`` = ℓ = |kC| (m),
    ``L`` = |Ok| (m), ``cos_phi_alpha`` = cos(φ - α) (directions of kC and Ok in the plane
    normal to the axis), ``kappa`` = mℓL cos(φ - α) (kg·m²), ``axis`` (3,) unit axis of k in the
    world, ``joint_point`` (3,), ``com`` (3,), ``zmp_point`` (3,) O.
    """

    m: float
    J: float
    ell: float
    L: float
    cos_phi_alpha: float
    kappa: float
    axis: np.ndarray
    joint_point: np.ndarray
    com: np.ndarray
    zmp_point: np.ndarray

    @property
    def gain(self) -> float:
        """1/(1 + κ/J_k*): ΔP_ZMP per unit M_ZMP (eq. 27.40)."""
        return 1.0 / (1.0 + self.kappa / self.J)


def two_body_model(axis, joint_point, mass, com, inertia_about_com, zmp_point) -> TwoBodyModel:
    """Build the two-body model from the upper body's mass properties (all in the world frame).

    ``axis`` (3,) the joint axis (normalised here), ``joint_point`` (3,) a point on it,
    ``mass`` (kg), ``com`` (3,) mass centre of everything beyond the joint, ``inertia_about_com``
    (3, 3) its rotational inertia about that centre, ``zmp_point`` (3,) O, the nominal ZMP.
    """
    a = np.asarray(axis, float).reshape(3)
    n = np.linalg.norm(a)
    if not np.isfinite(n) or n < 1e-12:
        raise DegenerateGeometryError("the joint axis must be a non-zero direction", axis=a)
    a = a / n
    pk = np.asarray(joint_point, float).reshape(3)
    c = np.asarray(com, float).reshape(3)
    o = np.asarray(zmp_point, float).reshape(3)
    Ic = np.asarray(inertia_about_com, float).reshape(3, 3)
    m = float(mass)
    if not (np.isfinite(m) and m > 0):
        raise InvalidInputError("the upper body's mass must be positive", mass=mass)
    J, kappa, ell, L = _two_body(a, pk, m, c, Ic, o)
    cos_pa = kappa / (m * ell * L) if ell * L > 1e-15 else 1.0
    return TwoBodyModel(m, J, ell, L, cos_pa, kappa, a, pk, c, o)


def two_body_of(biped, q, joint, zmp_point=(0.0, 0.0, 0.0)) -> TwoBodyModel:
    """The two-body model of Fig. 27.20 of a :class:`~screwzmp.models.Biped` at the angles ``q``
    (n,) (seed order, rad) for its joint ``joint`` (a name such as ``"q4"`` or a seed number):
    the upper body is everything the joint carries (the subtree beyond it, as the stance foot is
    the model's root), O = ``zmp_point`` (3,) (default the contact origin under the ankle)."""
    import pinocchio as pin

    qq = np.asarray(q, float)
    m, d = biped.model, biped.data
    pin.crba(m, d, biped.to_pin_order(qq), pin.Convention.WORLD)
    j = biped.joint_id(joint)
    Y = d.oYcrb[j]
    k = biped.index(joint)
    axis = biped.joint_axes(qq)[k]
    point = biped.joint_positions(qq)[k]
    return two_body_model(axis, point, Y.mass, Y.lever, Y.inertia, zmp_point)


def _two_body(a, pk, m, c, Ic, o):
    """(J_k*, κ, ℓ, L) for a unit axis ``a`` (3,) through ``pk``, upper body of mass ``m`` with
    mass centre ``c`` and inertia ``Ic`` about it, O = ``o`` (the math of :func:`two_body_model`)."""
    r_kc = c - pk
    r_ok = pk - o
    rkc_p = r_kc - (r_kc @ a) * a   # components in the plane normal to the axis
    rok_p = r_ok - (r_ok @ a) * a
    ell2, L2 = float(rkc_p @ rkc_p), float(rok_p @ rok_p)
    J = float(a @ Ic @ a) + m * ell2  # parallel axes: J_k* = J_C + m ℓ²
    kappa = m * float(rok_p @ rkc_p)
    return J, kappa, ell2**0.5, L2**0.5


def two_body_gain(axis, joint_point, mass, com, inertia_about_com, zmp_point) -> tuple[float, float]:
    """``(1/(1 + κ/J_k*), J_k*)`` of :func:`two_body_model` without its checks or its record: the
    gain of eq. 27.40 and the upper body's inertia about the axis (unit ``axis`` expected), for
    inner loops. The same formulas in plain floats (tests hold it equal to two_body_model)."""
    a0, a1, a2 = np.asarray(axis, float).tolist()
    p0, p1, p2 = np.asarray(joint_point, float).tolist()
    c0, c1, c2 = np.asarray(com, float).tolist()
    o0, o1, o2 = np.asarray(zmp_point, float).tolist()
    (i00, i01, i02), (i10, i11, i12), (i20, i21, i22) = np.asarray(inertia_about_com, float).tolist()
    m = float(mass)
    r0, r1, r2 = c0 - p0, c1 - p1, c2 - p2           # r_kC
    s0, s1, s2 = p0 - o0, p1 - o1, p2 - o2           # r_Ok
    ra = r0 * a0 + r1 * a1 + r2 * a2
    sa = s0 * a0 + s1 * a1 + s2 * a2
    r0, r1, r2 = r0 - ra * a0, r1 - ra * a1, r2 - ra * a2   # in the plane normal to the axis
    s0, s1, s2 = s0 - sa * a0, s1 - sa * a1, s2 - sa * a2
    Ja = (a0 * (i00 * a0 + i01 * a1 + i02 * a2) + a1 * (i10 * a0 + i11 * a1 + i12 * a2)
          + a2 * (i20 * a0 + i21 * a1 + i22 * a2))
    J = Ja + m * (r0 * r0 + r1 * r1 + r2 * r2)        # parallel axes: J_k* = J_C + m ℓ²
    kappa = m * (s0 * r0 + s1 * r1 + s2 * r2)
    return 1.0 / (1.0 + kappa / J), J


def zmp_moment(axis, Rz, dp) -> np.ndarray:
    """M_ZMP = a · R_z(-Δy, Δx, 0) (N·m): the ground-moment change about joint axis ``a`` that
    brings a ZMP displaced by ``dp`` = (Δx, Δy) (m) back, for vertical reaction ``Rz`` (N).
    Broadcasts: ``Rz`` (N,), ``dp`` (N, 2) → (N,)."""
    a = np.asarray(axis, float).reshape(3)
    dp = np.asarray(dp, float)
    Rz = np.asarray(Rz, float)
    return Rz * (-a[0] * dp[..., 1] + a[1] * dp[..., 0])


def zmp_correction_torque(M_zmp, model: TwoBodyModel):
    """ΔP_ZMP^k = M_ZMP / (1 + mℓL cos(φ-α)/J_k*) (N·m), seed 000 eq. 27.40."""
    return np.asarray(M_zmp, float) * model.gain


def zmp_input(actuator: DcActuator, dt: float, dq_dot, dq_ddot, di, dP, dP_zmp, du, J_star,
              k_zmp: float):
    """Δu_ZMP^k of eq. 27.45 (V) for the compensating joint's actuator.

    ``dq_dot`` (rad/s), ``dq_ddot`` (rad/s², the present acceleration deviation, e.g. a backward
    difference), ``di`` (A), ``dP`` (N·m, measured torque deviation ΔP_c^k), ``dP_zmp`` (N·m,
    eq. 27.40), ``du`` (V, the local input of eq. 27.37), ``J_star`` (kg·m²), ``k_zmp`` the gain.
    """
    a = actuator
    # plain arithmetic: floats stay floats (the simulation's inner loop), arrays broadcast
    qdd_T = dq_ddot + dP_zmp / J_star                                   # 27.43
    i_star = (qdd_T - a.a22 * dq_dot - a.f2 * (dP + dP_zmp)) / a.a23    # 27.42
    di_dt = (i_star - di) / dt
    u_needed = (di_dt - a.a32 * dq_dot - a.a33 * di) / a.b3
    return k_zmp * (u_needed - du)                                      # 27.45
