"""Pydantic building blocks shared by the routes: finite numbers and fixed-length vectors.

JSON from Python's parser may carry ``NaN`` and ``Infinity``; :data:`Finite` refuses them, so a
route never sees a non-finite number. Numbers are strict: ``true``/``false`` and ``"1.5"`` are
not numbers (an integer is a valid float); request bodies (:class:`Strict`) are strict in every
field (no bool for an int, no number for a string). Shapes are checked here; meaning is checked by the library
(which raises :class:`screwzmp.errors.ScrewZmpError`, turned into 422 by :mod:`app.main`).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal, Optional, Union

from pydantic import AliasChoices, BaseModel, ConfigDict, Field, StrictInt, StrictStr

from screwzmp.control import ACTUATED_JOINTS
from screwzmp.geometry import Line, Plane, Screw, Wrench
from screwzmp.models import ExternalWrench
from screwzmp.synthesis.double_support import Foot
from screwzmp.zmp import HUMAN_LAYOUT

__all__ = ["Finite", "Matrix", "Strict", "Vec2", "Vec3", "Vector"]

Finite = Annotated[float, Field(allow_inf_nan=False, strict=True)]
Vec2 = Annotated[list[Finite], Field(min_length=2, max_length=2)]
Vec3 = Annotated[list[Finite], Field(min_length=3, max_length=3)]
Vector = list[Finite]
Matrix = list[list[Finite]]


class Strict(BaseModel):
    """Base for request bodies: unknown fields are an error (a typo is not silently ignored),
    and no value is coerced (a boolean is not a number)."""

    model_config = ConfigDict(extra="forbid", strict=True)


# ---------------------------------------------------------------------------------------------
# geometry: app/routes/geometry.py
# ---------------------------------------------------------------------------------------------

_ORIGIN = [0.0, 0.0, 0.0]


# -- request bodies ---------------------------------------------------------------------------
class WrenchIn(Strict):
    """A wrench given by its force and its moment about ``point`` (world axes)."""

    force: Vec3 = Field(description="force f (N), world axes")
    moment: Vec3 = Field(description="moment m (N·m) about `point`, world axes")
    point: Vec3 = Field(default=_ORIGIN, description="the point the moment is about (m)")

    def wrench(self) -> Wrench:
        """The wrench in world coordinates (moment about the world origin)."""
        return Wrench.from_moment_about(self.force, self.moment, self.point)


class GroundIn(Strict):
    """A ground plane: a point of it and its outward normal (world coordinates, m)."""

    point: Vec3 = Field(default=_ORIGIN, description="a point of the ground plane (m)")
    normal: Vec3 = Field(default=[0.0, 0.0, 1.0], description="normal pointing out of the ground")

    def plane(self) -> Plane:
        """The ground as a :class:`~screwzmp.geometry.Plane`."""
        return Plane(self.point, self.normal)


class ZmpIn(WrenchIn):
    """Body of ``POST /api/zmp``: a wrench and the ground it acts on."""

    ground: GroundIn = Field(default_factory=GroundIn)


class ContactIn(Strict):
    """One contact: its point, its force and the moment measured at the point."""

    point: Vec3
    force: Vec3
    moment: Vec3 = Field(default=_ORIGIN, description="moment measured at the contact point")


class ContactsIn(Strict):
    """Body of ``POST /api/zmp/contacts``: the contacts and the ZMP height p_z."""

    contacts: list[ContactIn] = Field(min_length=1, max_length=10000)
    height: Finite = Field(default=0.0, description="the ZMP height p_z (m)")


class AxisIn(Strict):
    """A target axis of a decomposition: a line, or a screw when ``pitch`` is given."""

    point: Vec3 = Field(default=_ORIGIN, description="a point on the axis (m)")
    direction: Vec3 = Field(description="axis direction (its sign is the intensity's reference)")
    pitch: Union[Finite, Literal["inf"], None] = Field(
        default=None,
        description='pitch λ (m); "inf" for a pure moment; omitted: the rule\'s own (0 for a '
        "force axis, inf for a moment axis)",
    )

    def axis(self) -> Union[Line, Screw]:
        """The axis as a :class:`~screwzmp.geometry.Line` (no pitch) or a
        :class:`~screwzmp.geometry.Screw` (``pitch`` in m, "inf" for a pure moment)."""
        if self.pitch is None:
            return Line(self.point, self.direction)
        lam = math.inf if self.pitch == "inf" else float(self.pitch)
        return Screw(self.direction, self.point, lam)


class DecomposeIn(WrenchIn):
    """Body of ``POST /api/decompose``: a wrench, the rule (seed 001 DEC1-3, Theorems 1-3,
    general) and the two target axes."""

    rule: Literal["DEC1", "DEC2", "DEC3", "theorem1", "theorem2", "theorem3", "general"]
    axes: list[AxisIn] = Field(min_length=2, max_length=2, description="the two target screws/axes")


class SensorIn(Strict):
    """One force sensor's reading (F, M in sensor axes) and its height ``dz`` above the sole."""

    force: Vec3 = Field(description="F (N) in sensor axes")
    moment: Vec3 = Field(description="M (N·m) about the sensor origin, sensor axes")
    dz: Finite = Field(default=0.0, description="sensor origin above the surface along its z (m)")


class SensorBatchIn(Strict):
    """Many readings of one force sensor: forces and moments (N, 3) and its height ``dz``."""

    forces: list[Vec3] = Field(min_length=1, max_length=200000)
    moments: list[Vec3] = Field(min_length=1, max_length=200000)
    dz: Finite = 0.0


class LayoutIn(Strict):
    """The three-sensor sole layout of seed 27: ``d1``, ``d2``, ``s`` (m, positive)."""

    d1: Finite = Field(default=HUMAN_LAYOUT.d1, gt=0)
    d2: Finite = Field(default=HUMAN_LAYOUT.d2, gt=0)
    s: Finite = Field(default=HUMAN_LAYOUT.s, gt=0)


class ThreeSensorsIn(Strict):
    """Body of the three-sensor ZMP: the vertical reactions R_A, R_B, R_C (N) and the layout."""

    R_A: Finite = Field(ge=0)
    R_B: Finite = Field(ge=0)
    R_C: Finite = Field(ge=0)
    layout: LayoutIn = Field(default_factory=LayoutIn)


class FootIn(Strict):
    """One foot in double support: its contact point and force (world, m and N)."""

    point: Vec3
    force: Vec3


class DoubleSupportIn(Strict):
    """Body of the double-support ZMP: the right and the left foot."""

    right: FootIn
    left: FootIn


# ---------------------------------------------------------------------------------------------
# models: app/routes/models.py
# ---------------------------------------------------------------------------------------------

JointVector = list[Finite]


class ExternalIn(Strict):
    """An external wrench on a link of a seed biped (a push, a wire): force (N), moment (N·m)
    about ``point`` (m), world axes."""

    link: Union[StrictStr, StrictInt] = Field(
        description='the link pushed: "link10", "stance_sole", or a seed link number')
    force: Vec3 = Field(description="force (N), world axes")
    moment: Vec3 = Field(default=_ORIGIN, description="moment (N·m) about `point`, world axes")
    point: Vec3 = Field(default=_ORIGIN, description="point the force acts through (m), world")

    def external(self) -> ExternalWrench:
        """The push as an :class:`~screwzmp.models.ExternalWrench` whose wrench is about the world
        origin (m_O = m_P + P × f)."""
        return ExternalWrench(self.link, Wrench.from_moment_about(self.force, self.moment, self.point))


class SupportIn(Strict):
    """Which support polygon: the stance sole (single), or the hull of both soles (double),
    with the swing sole placed by ``q`` or explicitly."""

    mode: Literal["single", "double"] = Field(default="single", description="single: the stance sole; "
                                              "double: convex hull of both soles")
    swing_sole: Optional[Vec3] = Field(default=None, description="(x, y, yaw) of the swing foot on the "
                                       "ground [m, m, rad]; default: placed by the configuration q")


class StateIn(Strict):
    """A seed biped's state: q, v, a (rad, rad/s, rad/s²; seed order) and external wrenches."""

    q: JointVector = Field(max_length=64, description="joint angles q1..qn (rad), seed numbering")
    v: Optional[JointVector] = Field(default=None, max_length=64, description="joint velocities (rad/s); default 0")
    a: Optional[JointVector] = Field(default=None, max_length=64, description="joint accelerations (rad/s²); default 0")
    external: list[ExternalIn] = Field(default_factory=list, max_length=32,
                                       description="external wrenches on links (a push, wires)")


class ZmpStateIn(StateIn):
    """Body of ``POST /api/models/{name}/zmp``: a state, the support and the ground."""

    support: SupportIn = Field(default_factory=SupportIn)
    ground: Optional[GroundIn] = Field(default=None, description="default: the floor z = 0 (support "
                                       "analysis only on the floor)")


class TrajectoryIn(Strict):
    """Body of the trajectory ZMP: (N, n) joint angles, rates, accelerations and the support."""

    q: list[JointVector] = Field(min_length=1, max_length=20000, description="(N, n) joint angles (rad)")
    v: Optional[list[JointVector]] = Field(default=None, max_length=20000)
    a: Optional[list[JointVector]] = Field(default=None, max_length=20000)
    support: SupportIn = Field(default_factory=SupportIn, description="single; or double with the "
                               "swing sole placed explicitly (swing_sole), the same for every sample")


class PostureIn(Strict):
    """Body of the static-balance check: a posture q (rad) and the support."""

    q: JointVector = Field(max_length=64)
    support: SupportIn = Field(default_factory=SupportIn)


# ---------------------------------------------------------------------------------------------
# humanoid_state: app/routes/humanoid_state.py
# ---------------------------------------------------------------------------------------------

Vec4 = Annotated[list[Finite], Field(min_length=4, max_length=4)]


JointMap = Annotated[dict[str, Finite], Field(max_length=64)]


class BaseIn(Strict):
    position: Optional[Vec3] = Field(default=None, description="base origin (m, world); default: the "
                                     "reference posture's, lowered so the lowest sole is on z = 0")
    rpy: Optional[Vec3] = Field(default=None, description="roll, pitch, yaw (rad), R = Rz Ry Rx")
    quaternion: Optional[Vec4] = Field(default=None, description="(x, y, z, w), instead of rpy")


class TwistIn(Strict):
    linear: Vec3 = Field(default=[0.0, 0.0, 0.0], description="of the base origin, world axes (m/s or m/s²)")
    angular: Vec3 = Field(default=[0.0, 0.0, 0.0], description="world axes (rad/s or rad/s²)")


class PushIn(Strict):
    link: str = Field(description='a link of the robot, e.g. "torso_2_link"')
    force: Vec3 = Field(description="force (N), world axes")
    point: Vec3 = Field(description="point of application (m), world")


class HumanoidStateIn(Strict):
    """A humanoid's state by joint name: angles, rates, accelerations (rad, rad/s, rad/s²) and
    the floating base's pose and twist."""

    joints: JointMap = Field(default_factory=dict, description="joint angles by name (rad)")
    base: BaseIn = Field(default_factory=BaseIn)
    velocities: JointMap = Field(default_factory=dict, description="joint rates by name (rad/s)")
    accelerations: JointMap = Field(default_factory=dict, description="joint accelerations (rad/s²)")
    base_velocity: TwistIn = Field(default_factory=TwistIn)
    base_acceleration: TwistIn = Field(default_factory=TwistIn)
    contact: Literal["auto", "left", "right", "double"] = Field(
        default="auto", description="auto: the soles lying on the floor; left/right: single support")
    pushes: list[PushIn] = Field(default_factory=list, max_length=16)


# ---------------------------------------------------------------------------------------------
# control: app/routes/control.py
# ---------------------------------------------------------------------------------------------

class TimeOptimalIn(Strict):
    """Body of POST /api/control/time-optimal: initial (α, β) and the bound Ω (eqs. 27.32-27.33)."""

    dq: Finite = Field(description="initial deviation α (rad)")
    dq_dot: Finite = Field(default=0.0, description="initial deviation rate β (rad/s)")
    omega: Finite = Field(default=5.0, description="acceleration bound Ω > 0 (rad/s²)")
    n: int = Field(default=201, ge=2, le=5001, description="number of samples")


class SimulateIn(Strict):
    """Body of POST /api/control/simulate; every field defaults to the seed example 27.3.3."""

    model: Literal["vukobratovic20"] = Field(default="vukobratovic20")
    disturbance: dict[str, Finite] = Field(
        default_factory=lambda: {"q15": 0.2}, max_length=8,
        description="initial angle deviations of actuated joints (rad), e.g. the trunk q15 leaning "
                    "back 0.2 rad; joints: " + ", ".join(ACTUATED_JOINTS))
    omega_max: Finite = Field(default=5.0, description="Ω_max of the ankle q4 and trunk q15 (rad/s²)")
    omega_other: Optional[Finite] = Field(default=None, description="Ω_max of the other actuated "
                                          "joints (rad/s²); default: omega_max")
    zmp_feedback: bool = Field(default=True, description="global ZMP feedback (eqs. 27.40-27.45)")
    k_zmp: Finite = Field(default=0.5, description="the gain k_ZMP of eq. 27.45")
    compensating_joint: Literal["ankle", "hip"] = Field(default="ankle")
    half_step: Finite = Field(default=0.75, validation_alias=AliasChoices("half_step", "T"),
                              description="duration of the half-step (s); \"T\": its deprecated old name")
    law: Literal["proximate", "bang-bang"] = Field(
        default="proximate", description="realisation of the time-optimal law: 'proximate' (no "
        "chattering) or 'bang-bang' (eq. 27.33 literally; it chatters at the sampling rate)")
    force_feedback: bool = Field(default=True, description="the k4 ΔP term of eq. 27.37")
    compensating_bandwidth: Finite = Field(
        default=3.0, description="linear-zone bandwidth of the compensating joint's own law (rad/s)")
    acceleration: Literal["measured", "commanded"] = Field(
        default="measured", description="the Δq̈ of eq. 27.43: 'measured' (backward difference) or "
        "'commanded' (the local law's u*)")
    local_on_compensating: bool = Field(
        default=True, description="keep the local law Δu of eq. 27.37 on the compensating joint "
        "(false: eqs. 27.44-27.45 with Δu^k = 0)")
    nominal: Literal["hand-made", "synthesised"] = Field(
        default="hand-made", description="the nominal half-step: the hand-made one or the 20-link "
        "gait synthesised by the semi-inverse method (law I, 0.4 m; its first use takes seconds)")
    stop_on_tip: bool = Field(default=True, description="end the run when the ZMP reaches an edge "
                              "of the sole (false: go on with the foot rotating about that edge)")
    every: int = Field(default=1, ge=1, le=100, description="return every k-th sample (1 ms each)")


# ---------------------------------------------------------------------------------------------
# synthesis: app/routes/synthesis.py
# ---------------------------------------------------------------------------------------------

class CustomLaw(Strict):
    """A piecewise-constant ZMP law: piece k holds (dx_k, dy_k) [m] from times[k] [s] on (1-100 pieces)."""

    times: list[Finite] = Field(description="start of each piece [s], the first 0")
    dx: list[Finite] = Field(description="forward displacement of the ZMP per piece [m]")
    dy: Optional[list[Finite]] = Field(default=None, description="lateral displacement per piece [m]")


class SynthesisIn(Strict):
    """Body of POST /api/synthesis: ``model`` and ``zmp_law`` required, the rest default to the seed example."""

    model: Literal["vukobratovic14", "vukobratovic20"] = Field(
        description="the 14-link biped of Table 27.1 or the 20-link one of Table 27.2 (required)")
    zmp_law: Union[Literal["I", "II", "III", "IV", "V"], CustomLaw] = Field(
        description="a law of Fig. 27.16 or a piecewise-constant law (required)")
    step_length: Finite = Field(default=0.6, description="S [m], distance between the feet at the exchange")
    half_step: Finite = Field(default=0.75, validation_alias=AliasChoices("half_step", "half_step_duration"),
                              description='T/2 [s] (seed: T = 1.5 s); "half_step_duration": its deprecated old name')
    rate: Finite = Field(default=100.0, description="output samples per second")
    swing_foot: Literal["human", "flat"] = Field(
        default="human", description="human-angle synergy only: the swing foot's pitch")
    synergy: Literal["pendulum", "human-angles"] = Field(
        default="pendulum", description="the legs' prescribed synergy: the hip keeps moving through "
        "the exchange (pendulum-like speed, knees bent in double support), or the human joint "
        "angles on the flat foot (14-link, single support; its hip stalls at the exchange)")
    phases: Literal["half-step", "cycle"] = Field(
        default="half-step", description="half-step: the seed's single-support half-step; cycle: "
        "single support then double support, repeated mirrored for `steps` half-steps (two = one "
        "whole cycle: SS, DS, SS on the other leg, DS)")
    double_support_fraction: Optional[Finite] = Field(
        default=None, description="cycle only: share of the half-step spent in double support "
        "(0-0.5, default 0.2)")
    steps: int = Field(default=2, description="cycle only: half-steps in a row (1-12)")
    transfer: Literal["linear", "smooth", "cosine"] = Field(
        default="smooth", description="cycle only: how the ZMP moves from the rear foot to the "
        "front foot in double support")
    arms: Literal["fixed", "passive"] = Field(
        default="fixed", description="fixed: hanging, fixed to the chest as in the seed's example "
        "(Table 27.1); passive: also report the half-step with unpowered arms (zero arm torques), "
        "which changes the trunk's frontal compensation (slow: ~10 s)")
    method: Literal["semi-inverse", "preview", "both"] = "semi-inverse"
    preview_corrections: int = Field(
        default=1, description="preview control: passes of Kajita's two-stage correction by the "
        "multibody ZMP error (0 = the plain cart-table plan; 0-5)")
    preview_com_height: Optional[Finite] = Field(
        default=None, description="preview control: height z_c of the cart-table CoM [m] (default: "
        "the synergy's CoM height at the exchange minus 6 cm; lower it when the legs cannot reach, "
        "e.g. for slow steps)")


class SoleIn(Strict):
    """A rectangular sole on the ground: centre (x, y) [m], yaw [rad], length and width [m]."""

    center: Vec2 = Field(description="centre of the sole [m], world x, y")
    yaw: Finite = 0.0
    length: Finite = 0.24
    width: Finite = 0.10

    def foot(self) -> Foot:
        """The foot as a :class:`~screwzmp.synthesis.Foot` (centre (m), yaw (rad), length and
        width (m))."""
        return Foot(tuple(self.center), self.yaw, self.length, self.width)


class DoubleSupportSplitIn(Strict):
    """Body of POST /api/double-support (eqs. 27.20-27.26): ZMP, total reaction, the two feet, μ."""

    zmp: list[Finite] = Field(description="ZMP [m], (x, y) or (x, y, 0)", min_length=2, max_length=3)
    force: Vec3 = Field(description="total ground reaction [N]: friction Tx, Ty and vertical Rz")
    foot_a: SoleIn = Field(default_factory=lambda: SoleIn(center=[0.06, 0.0]))
    foot_b: SoleIn = Field(default_factory=lambda: SoleIn(center=[0.66, 0.27]))
    mu: Finite = Field(default=0.6, description="friction coefficient")


# ---------------------------------------------------------------------------------------------
# scene: app/routes/scene.py
# ---------------------------------------------------------------------------------------------

class ScaleIn(Strict):
    """The glyph scale of seed 001 Fig. 2: metres per newton, per newton-metre, thickness."""

    newton: Finite = Field(0.01, gt=0, description="metres of arrow per newton")
    newton_metre: Finite = Field(0.1, gt=0, description="metres between the discs per newton-metre")
    width: Finite = Field(0.02, gt=0, description="glyph thickness in metres")


class WrenchGlyphIn(Strict):
    """A wrench to draw: force (N), moment (N·m) about the origin, its scene path and scale."""

    force: Vec3 = Field(description="force f (N), world coordinates")
    moment: Vec3 = Field(description="moment m (Nm) about the world origin")
    path: str = Field("wrench", max_length=200, pattern=r"^[A-Za-z0-9_/-]+$",
                      description="scene path (under /meshcat)")
    scale: ScaleIn = ScaleIn()
    near: Vec3 = Field([0.0, 0.0, 0.0], description="the glyph sits at the axis point nearest to this")


class SceneTrajectoryIn(Strict):
    """A biped animation: increasing times (s) and one posture row (rad, seed order) per time."""

    times: list[Finite] = Field(min_length=2, max_length=2000, description="seconds, increasing")
    q: list[list[Finite]] = Field(min_length=2, max_length=2000,
                                  description="joint angles (rad), one row per time, seed order")
    loop: bool = True


class BipedSceneIn(Strict):
    """A biped scene: the model, a posture or trajectory, and whether to draw the support."""

    model: str = Field("vukobratovic14", description="a name of screwzmp.models.BIPED_NAMES")
    q: list[Finite] | None = Field(None, description="posture (rad), seed order q1..qn; default upright")
    support: bool = Field(True, description="draw the ground, the support polygon and the CoM")
    trajectory: SceneTrajectoryIn | None = None


# ---------------------------------------------------------------------------------------------
# stability: app/routes/stability.py
# ---------------------------------------------------------------------------------------------

class ActuatorIn(Strict):
    """The DC-motor terms of eq. 27.34: a22 (1/s), a23 (rad/(s²·A)), a32 (A/rad), a33 (1/s),
    b (A/(V·s)), f (1/(kg·m²))."""

    a22: Finite
    a23: Finite
    a32: Finite
    a33: Finite
    b: Finite
    f: Finite


class CompositeIn(Strict):
    """Body of POST /api/stability/composite (eqs. 27.50-27.55)."""

    c0: Finite = Field(description="c_o* of the pendulum, eq. 27.50 (1/s²)")
    f_n: Finite = Field(description="f̄_N of the pendulum, eq. 27.50 (1/(kg·m²))")
    d1: Vec3 = Field(description="D1: influence of the powered joint on the unpowered one")
    d2: Vec2 = Field(description="D2: influence of the unpowered joint on the powered one")
    actuator: Union[ActuatorIn, Literal["M1", "M2"]] = Field(
        description="the powered joint's actuator terms of eq. 27.34, or a Table 27.3 name")


class AggregationIn(Strict):
    """Body of POST /api/stability/aggregation: G (m × m, eq. 27.75) and the levels V_o (m,)."""

    G: Matrix = Field(description="aggregation matrix G (m × m), eq. 27.75", max_length=64)
    V0: Vector = Field(description="levels V_io > 0 of the regions X̃_i (m)", max_length=64)


class AnalyseIn(Strict):
    """Body of POST /api/stability/analyse; every field has the example's default."""

    laws: list[Literal[1, 2, 3]] = Field(default=[1, 2, 3], min_length=1, max_length=3)
    nominal: Literal["upright", "half-step"] = Field(
        default="upright", description="upright posture at rest, or the control example's "
        "nominal half-step (sampled at `nominal_samples` instants)")
    nominal_samples: int = Field(default=3, ge=1, le=20)
    dt: Finite = Field(default=0.005, description="control sampling period Δt (s)")
    omega: Finite = Field(default=10.0, description="bandwidth ω of the local acceleration law "
                          "(gain_design 'local') and the composite's design scale (rad/s)")
    zeta: Finite = Field(default=1.0, description="damping ζ of the local acceleration law")
    omega_max: Finite = Field(default=5.0, description="Ω_max bounding joint accelerations in X̃ (rad/s²)")
    composite_poles: Optional[list[Finite]] = Field(default=None, min_length=5, max_length=5)
    gains: Optional[dict[Literal["1", "2", "3", "4", "5", "6", "7", "8"], list[Finite]]] = None
    deviations: Optional[list[Union[Finite, list[Finite]]]] = Field(
        default=None, min_length=8, max_length=8,
        description="allowed deviations (rad): seven numbers, then [q2, q4] for the composite")
    input_limit: Optional[Finite] = Field(default=None, description="|Δu| bound (V), eq. 27.83")
    k_zmp: Finite = Field(default=0.5)
    d1: Optional[Vec3] = Field(default=None, description="D1 of the composite (decomposition 'seed' only)")
    d2: Optional[Vec2] = Field(default=None, description="D2 of the composite (decomposition 'seed' only)")
    decomposition: Literal["loaded", "seed", "block"] = Field(
        default="block", description="the decoupled model of each subsystem: its block of the full "
        "linearised loop ('block'), its exact model with the other joints locked ('loaded') or the "
        "bare models of eqs. 27.47 and 27.55 ('seed')")
    groups: Union[Literal["default", "seed"], list[list[Literal[1, 2, 3, 4, 5, 6, 7, 8]]]] = Field(
        default="default", max_length=8, description="the subsystems of the test: 'default' (the "
        "stance chain S1+S2+S3+S7+S8*, then S4, S5, S6), 'seed' (the eight of 27.4.3) or a partition "
        "of 1..8")
    gain_design: Literal["full", "local"] = Field(
        default="full", description="local gains designed on the 26-state closed loop ('full') "
        "or each subsystem on its own model ('local')")
    powered_degree: Finite = Field(default=100.0, description="stability degree p (1/s) of the "
                                   "powered joints in the full design: poles -p·(1, 1.3, 1.6)")
    subsystem_degrees: Optional[dict[Literal["1", "2", "3", "4", "5", "6", "7"], Finite]] = None
    lyapunov: Literal["optimised", "balanced", "modal"] = Field(
        default="optimised", description="how each H_i is chosen (eq. 27.70)")
    samples: int = Field(default=200, ge=0, le=5000)
    seed: int = Field(default=0, ge=0)


# ---------------------------------------------------------------------------------------------
# lessons: app/routes/lessons.py
# ---------------------------------------------------------------------------------------------

class AnswerIn(Strict):
    """Body of an exercise check: the learner's answer and the attempt number."""

    answer: Union[Finite, list[Finite], str, dict[str, Union[bool, Finite, str]]] = Field(
        description="a number (numeric, choice index), a list of numbers (vector, point), a "
        "formula, or for a design task the values of its fields {control id: value}"
    )
    attempt: Optional[int] = Field(
        default=None, ge=1, le=10000,
        description="the learner's attempt at this exercise, 1 for the first (the hints escalate "
        "with it; counted by the page); default 1")


class Criterion(Strict):
    """One criterion of a design task and whether it is met."""

    text: str
    met: bool


class CheckOut(Strict):
    """The verdict on an answer (see :class:`app.exercises.CheckResult`)."""

    correct: bool
    message: str
    hint: Optional[str] = None
    distance: Optional[float] = Field(default=None, description="a right point's distance to the answer")
    echo: Optional[str] = None
    level: int = Field(default=0, description="the rung of the hint ladder shown (0: none)")
    solution_available: bool = Field(default=False, description="the solution may be asked for")
    counts: bool = Field(default=True, description="false when the input could not be read (no attempt)")
    criteria: Optional[list[Criterion]] = Field(default=None, description="design task: the goal's parts")


class SolutionIn(Strict):
    """Body of a solution request: the learner's wrong attempts so far."""

    attempts: int = Field(ge=0, le=10000, description="the learner's wrong attempts so far")


class SolutionOut(Strict):
    """An exercise's worked solution (HTML)."""

    solution: str


class WidgetIn(Strict):
    """Body of ``POST /api/widgets/{name}``: the control values and the lesson's params."""

    values: dict[str, Union[bool, Finite, str]] = Field(
        default_factory=dict, description="control id → value (number, option, or true/false)"
    )
    params: dict[str, Any] = Field(
        default_factory=dict,
        description="the widget's settings; ignored when `lesson` and `instance` are given (then "
        "the lesson file's settings are used)",
    )
    lesson: Optional[str] = Field(default=None, max_length=100, description="lesson slug")
    instance: Optional[str] = Field(default=None, max_length=100, description="widget id in the lesson")
    page: Optional[str] = Field(
        default=None,
        max_length=100,
        pattern=r"^[A-Za-z0-9_-]+$",
        description="the scene id the page attached (ScrewzmpScene.attach); omit for numbers only",
    )
    seq: Optional[int] = Field(default=None, description="echoed back: lets a page drop stale answers")


# ---------------------------------------------------------------------------------------------
# answers of the main routes (documentation of /docs: the routes answer with their own JSON
# response, which FastAPI does not re-validate; keys beyond these may be present)
# ---------------------------------------------------------------------------------------------


class Answer(BaseModel):
    """Base of the documented answers: the keys listed are always there, more may be."""

    model_config = ConfigDict(extra="allow")


class ZmpOut(Answer):
    """Answer of ``POST /api/zmp`` (seed 001 section V and eq. 15)."""

    zmp: list[float] = Field(description="the ZMP (m), world, by the construction")
    explicit_zmp: list[float] = Field(description="the ZMP (m) by eq. 15 (the same point)")
    construction: dict[str, Any] = Field(description="every step of the construction: P, W'_n, W'_⊥, l, ...")
    moment_at_zmp: list[float] = Field(description="the wrench's moment about the ZMP (N·m), normal to the ground")


class DecomposeOut(Answer):
    """Answer of ``POST /api/decompose``: the two components of the wrench (seed 001 §IV)."""

    rule: str
    case: str = Field(description="which case of the rule applied")
    unique: bool = Field(description="whether the decomposition is unique")
    why: str = Field(description="why it is (not) unique")
    intensities: list[float] = Field(description="signed intensities v'_1, v'_2 on the two screws")
    pseudo: list[bool] = Field(description="which intensities are pseudo-intensities (pure moments)")
    components: list[dict[str, Any]] = Field(description="each component: force, moment, axis, pitch")


class ModelZmpOut(Answer):
    """Answer of ``POST /api/models/{name}/zmp`` for a seed biped (a humanoid's has its own keys):
    the ZMP, the ground wrench and the support analysis (seed eqs. 27.2-27.7)."""

    zmp: list[float] = Field(description="the ZMP (m), world")
    ground_wrench: dict[str, Any] = Field(description="force (N) and moment (N·m) about the origin")
    normal_force: Optional[float] = Field(default=None, description="R_z (N)")
    inside: Optional[bool] = Field(default=None, description="ZMP inside the support polygon")
    cop: Optional[list[float]] = Field(default=None, description="the CoP (m): the ZMP, or on the nearest edge")
    margin: Optional[float] = Field(default=None, description="distance to the nearest edge (m), + inside")
    torques: list[float] = Field(default_factory=list, description="joint torques (N·m), seed order")
    model: Optional[str] = None


class SynthesisOut(Answer):
    """Answer of ``POST /api/synthesis`` (semi-inverse method, seed 000 27.2): the half-step in
    the seed's numbering (rad, s, m); see the route's description for every key."""

    t: list[float] = Field(default_factory=list, description="sample times (s)")
    q: list[list[float]] = Field(default_factory=list, description="joint angles (N, n) (rad)")
    zmp: list[list[float]] = Field(default_factory=list, description="the realised ZMP (N, 3) (m)")
    zmp_reference: list[list[float]] = Field(default_factory=list, description="the prescribed ZMP (N, 3) (m)")


class SimulateOut(Answer):
    """Answer of ``POST /api/control/simulate`` (seed 000 example 27.3.3): the disturbed
    half-step's time series and its summary."""

    t: list[float] = Field(default_factory=list, description="sample times (s)")
    zmp: list[list[float]] = Field(default_factory=list, description="the ZMP (N, 3) (m)")
    zmp_deviation: list[list[float]] = Field(default_factory=list, description="ZMP minus nominal (m)")
    tipped: Optional[bool] = Field(default=None, description="the foot tipped over an edge")
    summary: dict[str, Any] = Field(default_factory=dict)


class ScrewOut(Answer):
    """Answer of ``POST /api/screw``: the wrench's screw (seed 001 §III) and its Plücker coordinates."""

    axis_point: list[float] = Field(description="the axis point closest to the origin (m)")
    axis_direction: list[float] = Field(description="unit direction of the axis (along f)")
    pitch: Optional[float] = Field(description="λ (m); null for a pure moment (λ = ∞)")
    pure_moment: bool
    intensity: float = Field(description="v = |f| (N)")
    pseudo_intensity: Optional[float] = Field(default=None, description="v* = |m| of a pure moment (N·m)")
    kind: str
    plucker: list[float] = Field(description="(m; f) about the world origin")
    plucker_order: str


class ContactsZmpOut(Answer):
    """Answer of ``POST /api/zmp/contacts`` (seed 002 (A), (B))."""

    zmp: list[float] = Field(description="the ZMP (m) at the height asked")
    total_force: list[float] = Field(description="the sum of the contact forces (N)")


class ModelEntryOut(Answer):
    """One model of ``GET /api/models``."""

    name: str
    kind: str = Field(description='"biped" or "humanoid"')
    title: str
    url: str = Field(description="its GET /api/models/{name}")


class ModelsOut(Answer):
    """Answer of ``GET /api/models``: one entry per model (the seed's bipeds, kind "biped", and the
    real humanoids, kind "humanoid"), each with at least these keys."""

    models: list[ModelEntryOut]


class ModelOut(Answer):
    """Answer of ``GET /api/models/{name}``: a seed biped (joints, links, mass, sole, roles, powered
    joints, gravity, URDF) or a humanoid (nq, nv, limits, reference posture, sole patches)."""

    name: str
    title: str
    total_mass: float = Field(description="kg")
    joint_names: list[str]


class JobOut(Answer):
    """Answer of ``GET /api/jobs/{job_id}``: a long computation's progress."""

    id: str
    fraction: float = Field(description="0 to 1")
    message: str
    state: str


class AnalyseOut(Answer):
    """Answer of ``POST /api/stability/analyse`` (seed 27.4.3 from first principles)."""

    laws: list[dict[str, Any]] = Field(description="per control law: subsystems, ξ, G, G·V_o, β, verdict")
    pendulum: dict[str, Any]
    composite: dict[str, Any]
    parameters: dict[str, Any] = Field(description="the analysis' parameters, echoed")
    notes: list[str]
    sufficient_only: str


class WidgetOut(Answer):
    """Answer of ``POST /api/widgets/{name}``: what the widget shows for these control values (its
    scene commands go to the page's scene, not into this answer)."""

    widget: str
    seq: Optional[int] = Field(description="the request's seq, echoed")
    values: dict[str, Any] = Field(description="the control values used (validated)")
    numbers: list[dict[str, Any]] = Field(description="labelled numbers: id, label, value, unit, ...")
    plots: list[dict[str, Any]] = Field(description="Plotly figures: id, data, layout")
    legend: list[dict[str, Any]] = Field(description="colour and label of what the scene shows")
    message: str
    error: Optional[str] = Field(description='"no answer here": the library\'s sentence, else null')
    error_kind: Optional[str]
    scene_commands: int = Field(description="scene commands of this update")
    scene_forwarded: int = Field(description="of them, the ones the page's scene did not have yet")
    server_ms: float


class PointZmpOut(Answer):
    """Answer of ``POST /api/zmp/double-support``: the ZMP (m)."""

    zmp: list[float]


class SensorCopOut(Answer):
    """Answer of ``POST /api/zmp/sensor``: the CoP (m, sensor axes; z = −dz)."""

    cop: list[float]


class ThreeSensorsOut(Answer):
    """Answer of ``POST /api/zmp/three-sensors`` (seed 000 eq. 27.39)."""

    zmp: list[float] = Field(description="the ZMP (m), sole frame, origin at the nominal point 0")
    sensors: dict[str, list[float]] = Field(description="positions of A, B, C (m)")
    sole: dict[str, float] = Field(description="the sole rectangle (m)")


class DynamicsOut(Answer):
    """Answer of ``POST /api/models/{name}/dynamics`` (seed eq. 27.27, seed numbering)."""

    model: str
    P: list[float] = Field(description="joint torques P = H q̈ + h (N·m)")
    H: list[list[float]] = Field(description="the mass matrix H(q)")
    h: list[float] = Field(description="the bias h(q, q̇)")
    powered: list[bool]
    unpowered_torques: list[float] = Field(description="P at the unpowered joints (the ground must supply them)")
    ground_wrench: dict[str, list[float]] = Field(description="force (N) and moment about O (N·m)")


class StaticOut(Answer):
    """Answer of ``POST /api/models/{name}/static``: is the frozen posture statically balanced?"""

    model: str
    com: list[float] = Field(description="the centre of mass (m)")
    projection: list[float] = Field(description="its vertical projection on the ground (m)")
    inside: bool
    margin: float = Field(description="signed distance to the support polygon's edge (m), + inside")
    support: dict[str, Any] = Field(description="the support polygon")
