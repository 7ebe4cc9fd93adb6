"""DC-motor actuator models of seed 000 (eq. 27.34, Table 27.3) and the joints they drive.

Each powered joint i is driven by a geared DC motor whose model, in the state
x = (q, q̇, i_R) (joint angle in rad, joint velocity in rad/s, rotor current in A), is::

    q̇      = q̇
    q̈      = a22 q̇ + a23 i_R + f2 P          (P: the joint torque the motor delivers to the
    di_R/dt = a32 q̇ + a33 i_R + b3 u          mechanism, N·m; u: the motor voltage, V)

i.e. ẋ = A x + f P + b u with A = [[0, 1, 0], [0, a22, a23], [0, a32, a33]], f = (0, f2, 0),
b = (0, 0, b3) (seed 000, eq. 27.34). The model is linear, so the same matrices hold for the
deviations (Δq, Δq̇, Δi_R, ΔP, Δu) from a nominal (eq. 27.31).

Physical reading (our interpretation, used to couple the motors with the rigid-body dynamics):
the second row is the rotor's torque balance reflected to the joint,
``J_m q̈ = -B_m q̇ + K_t i_R - P`` with the reflected rotor inertia ``J_m = -1/f2`` (kg·m²),
viscous friction ``B_m = -a22 J_m`` and torque constant ``K_t = a23 J_m`` (N·m/A, at the
joint); the third is the armature circuit ``L di/dt = u - R i - K_e q̇`` with ``L = 1/b3``,
``R = -a33 L``, ``K_e = -a32 L``. Eliminating P with the mechanism's ``P = H q̈ + h`` gives
``(H + diag J_m) q̈ = K_t i_R - B_m q̇ - h``: the motors add their reflected inertia to the
diagonal of the mass matrix (pinocchio's ``model.armature``).

Table 27.3 (seed 000) gives two actuator types:

======  ======  ======  ======  ======  =====  ==========  ==============================
type    a22     a23     a32     a33     b3     f2          J_m = -1/f2
======  ======  ======  ======  ======  =====  ==========  ==============================
M1      -3.0    0.13    -1e5    -450    2000   -7e-4       1428.6 kg·m² (very stiff)
M2      -1.928  4.03    -6800   -264    400    -0.179      5.587 kg·m²
======  ======  ======  ======  ======  =====  ==========  ==============================

"Used at joint" 2, 3, 6, 7 (M1) and 4, 5, 8, 9 (M2) refers to the nine sagittal DOFs of the
stability example (seed Fig. 27.25, section 27.4.3), where joint 1 is the unpowered rotation
about the foot edge and joint 2 the stance ankle (the composite subsystem S8* = ankle + unpowered
DOF uses M1's numbers: a22 = -3, a23 = 0.13, ..., b3 = 2000). The seed says the powered
subsystems are S1..S7 = joints 3..9 = "hip and knee of the supporting leg, hip, knee and ankle of
the swing leg, trunk frontal and sagittal" (Table 27.4). We read joints 3, 4 in the chain order
knee, hip (the text lists "hip and knee"; the order of the chain makes 3 the knee); the mapping
to the 20-link model of Table 27.2 (joint numbers of that table, which are the numbers of
``load_biped("vukobratovic20")``) is :data:`SEED_9DOF_TO_20LINK`:

    9-DOF 1 2  3  4  5   6   7   8   9
    20-l. 2 4  5  6  11  12  13  16  15
    type  - M1 M1 M2 M2  M1  M1  M2  M2

so M1 drives the stance ankle and knee and the swing knee and ankle, M2 both sagittal hips and
the trunk (frontal q16 and sagittal q15). The other powered joints of the 20-link model (frontal
ankle and hip joints, hip rotations, arms) are not in Table 27.3: the seed leaves these
"inactive DOFs" out of the subsystem modelling; :func:`actuator_for_joint` returns ``None`` for
them and the simulation holds them at their nominal.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from screwzmp.errors import InvalidInputError, ModelError

__all__ = [
    "ACTUATORS",
    "ACTUATOR_OF_JOINT_20LINK",
    "M1",
    "M2",
    "SEED_9DOF_TO_20LINK",
    "TABLE_27_3_JOINTS",
    "DcActuator",
    "actuator_for_joint",
]


@dataclass(frozen=True)
class DcActuator:
    """One DC-motor type of Table 27.3 (seed 000, eq. 27.34). SI units, joint side."""

    name: str
    a22: float
    a23: float
    a32: float
    a33: float
    b3: float
    f2: float

    # --- matrices of eq. 27.34 -------------------------------------------------------------
    @property
    def A(self) -> np.ndarray:
        """The 3×3 state matrix [[0, 1, 0], [0, a22, a23], [0, a32, a33]]."""
        return np.array([[0.0, 1.0, 0.0], [0.0, self.a22, self.a23], [0.0, self.a32, self.a33]])

    @property
    def b(self) -> np.ndarray:
        """The input distribution vector (0, 0, b3), shape (3,)."""
        return np.array([0.0, 0.0, self.b3])

    @property
    def f(self) -> np.ndarray:
        """The load-torque distribution vector (0, f2, 0), shape (3,)."""
        return np.array([0.0, self.f2, 0.0])

    # --- physical reading ------------------------------------------------------------------
    @property
    def reflected_inertia(self) -> float:
        """J_m = -1/f2 (kg·m²): the rotor inertia seen at the joint."""
        return -1.0 / self.f2

    @property
    def torque_constant(self) -> float:
        """K_t = a23·J_m (N·m/A at the joint): motor torque per ampere."""
        return self.a23 * self.reflected_inertia

    @property
    def viscous_friction(self) -> float:
        """B_m = -a22·J_m (N·m·s/rad at the joint)."""
        return -self.a22 * self.reflected_inertia

    @property
    def inductance(self) -> float:
        """L = 1/b3 (H)."""
        return 1.0 / self.b3

    @property
    def resistance(self) -> float:
        """R = -a33/b3 (Ω)."""
        return -self.a33 / self.b3

    @property
    def back_emf_constant(self) -> float:
        """K_e = -a32/b3 (V·s/rad at the joint)."""
        return -self.a32 / self.b3

    # --- the three rows, vectorised ----------------------------------------------------------
    def derivative(self, x, P, u) -> np.ndarray:
        """ẋ = A x + f P + b u (eq. 27.34); ``x`` (..., 3), ``P`` and ``u`` (...) → (..., 3)."""
        x = np.asarray(x, dtype=float)
        if x.shape[-1:] != (3,):
            raise InvalidInputError("the actuator state is (q, q̇, i_R): 3 numbers", shape=x.shape)
        P = np.asarray(P, dtype=float)
        u = np.asarray(u, dtype=float)
        qd, i = x[..., 1], x[..., 2]
        return np.stack(
            [qd, self.a22 * qd + self.a23 * i + self.f2 * P, self.a32 * qd + self.a33 * i + self.b3 * u],
            axis=-1,
        )

    def current_for(self, qdd, qd, P):
        """The rotor current (A) that gives the joint acceleration ``qdd`` at velocity ``qd``
        under the load torque ``P`` — second row of eq. 27.34 solved for i_R (eq. 27.35)."""
        return (np.asarray(qdd, float) - self.a22 * np.asarray(qd, float)
                - self.f2 * np.asarray(P, float)) / self.a23

    def input_for(self, di_dt, qd, i):
        """The voltage u (V) that gives the current rate ``di_dt`` — third row of eq. 27.34."""
        return (np.asarray(di_dt, float) - self.a32 * np.asarray(qd, float)
                - self.a33 * np.asarray(i, float)) / self.b3

    def torque(self, qdd, qd, i):
        """The joint torque P (N·m) delivered when the joint moves with (q̇, q̈) at current i —
        the second row of eq. 27.34 solved for P."""
        return (np.asarray(qdd, float) - self.a22 * np.asarray(qd, float)
                - self.a23 * np.asarray(i, float)) / self.f2

    def poles(self) -> np.ndarray:
        """Eigenvalues of A (1/s): the free actuator's modes (one at 0: the angle)."""
        return np.linalg.eigvals(self.A)


M1 = DcActuator("M1", a22=-3.0, a23=0.13, a32=-1e5, a33=-450.0, b3=2000.0, f2=-7e-4)
M2 = DcActuator("M2", a22=-1.928, a23=4.03, a32=-6800.0, a33=-264.0, b3=400.0, f2=-0.179)

ACTUATORS = MappingProxyType({"M1": M1, "M2": M2})

#: Table 27.3, "Used at joint": joint numbers of the nine-DOF sagittal scheme (seed Fig. 27.25).
TABLE_27_3_JOINTS = MappingProxyType({"M1": (2, 3, 6, 7), "M2": (4, 5, 8, 9)})

#: The nine sagittal DOFs of the stability example (Fig. 27.25) as joints of the 20-link model
#: (Table 27.2 numbering): 1 unpowered foot-edge rotation, 2 stance ankle, 3 stance knee,
#: 4 stance hip, 5 swing hip, 6 swing knee, 7 swing ankle, 8 trunk frontal, 9 trunk sagittal.
SEED_9DOF_TO_20LINK = MappingProxyType(
    {1: "q2", 2: "q4", 3: "q5", 4: "q6", 5: "q11", 6: "q12", 7: "q13", 8: "q16", 9: "q15"}
)

#: The actuator type of each powered joint of the 20-link model that Table 27.3 covers.
ACTUATOR_OF_JOINT_20LINK = MappingProxyType(
    {
        SEED_9DOF_TO_20LINK[j]: ACTUATORS[kind]
        for kind, joints in TABLE_27_3_JOINTS.items()
        for j in joints
    }
)


def actuator_for_joint(joint: str, model="vukobratovic20") -> DcActuator | None:
    """The Table 27.3 actuator driving ``joint`` ("q4", ...) of ``model`` (a
    :class:`~screwzmp.models.biped.Biped` or its name), or ``None`` if the seed gives none
    (unpowered joints and the inactive DOFs the seed leaves out)."""
    model = getattr(model, "name", model)
    if model != "vukobratovic20":
        raise ModelError(
            "Table 27.3 assigns actuators to the 20-link model only", model=model
        )
    if not (isinstance(joint, str) and joint.startswith("q") and joint[1:].isdigit()
            and 1 <= int(joint[1:]) <= 20):
        raise ModelError("joints of the 20-link model are named q1 ... q20", joint=joint)
    return ACTUATOR_OF_JOINT_20LINK.get(joint)
