"""The parameters of the half-step simulation (seed 000, example 27.3.3) as one checked object,
and the alternative readings of the seed's eqs. 27.43-27.45.

The readings
------------
The seed's text leaves three choices open; each is an option of :class:`HalfStepSettings`:

* ``acceleration`` — eq. 27.43 ``Δq̈_T = Δq̈ + ΔP_ZMP/J_k*``: what is Δq̈?
  ``"measured"`` (default): the joint's present acceleration deviation from the backward
  difference the seed prints, ``(Δq̇(t) - Δq̇(t - Δt))/Δt``; ``"commanded"``: the acceleration the
  local law of eq. 27.37 commands at joint k in this sample, u*_k of eq. 27.33 (the seed's words
  "the regular change of acceleration due to the control already applied … defined by
  eq. 27.37"); zero when joint k has no local law (next option).
* ``local_on_compensating`` — eq. 27.44 subtracts the local input Δu^k of eq. 27.37, so that
  joint k receives ``Δu^k + Δu_ZMP^k``. ``True`` (default): joint k keeps its local law and the
  two inputs mix in the ratio (1 - k_ZMP) : k_ZMP. ``False``: joint k has no local law while the
  ZMP feedback is switched on (Δu^k = 0 in eqs. 27.44-27.45, even at k_ZMP = 0: then the joint
  gets its feed-forward only); its input is k_ZMP times the ZMP-serving input. At k_ZMP = 1 both
  give joint k the same input, so the two readings coincide there.
* ``law`` — eq. 27.33 ``"bang-bang"`` literally (it chatters at the sampling rate), or
  ``"proximate"`` (default): the same switching parabola tracked without chattering
  (:func:`~screwzmp.control.time_optimal.proximate_time_optimal_control`).

:data:`READINGS` names the four combinations the lesson and the bench compare.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

from screwzmp.errors import InvalidInputError, ModelError
from screwzmp.zmp.sensors import HUMAN_LAYOUT, SensorLayout

if TYPE_CHECKING:
    from screwzmp.models.biped import Biped

__all__ = [
    "ACTUATED_JOINTS",
    "COMPENSATING_JOINTS",
    "READINGS",
    "READING_TITLES",
    "HalfStepSettings",
    "reading_options",
]

#: The actuated joints of the simulation (Table 27.3), in the order of the current/input arrays.
ACTUATED_JOINTS = ("q4", "q5", "q6", "q11", "q12", "q13", "q15", "q16")
#: The joints that may compensate the ZMP (seed Fig. 27.20).
COMPENSATING_JOINTS = {"ankle": "q4", "hip": "q6"}

#: the readings of eqs. 27.43-27.45 compared by the lesson and the bench: name → options
READINGS = {
    "measured": {"acceleration": "measured", "local_on_compensating": True, "law": "proximate"},
    "commanded": {"acceleration": "commanded", "local_on_compensating": True, "law": "proximate"},
    "no-local": {"acceleration": "measured", "local_on_compensating": False, "law": "proximate"},
    "bang-bang": {"acceleration": "measured", "local_on_compensating": True, "law": "bang-bang"},
}
READING_TITLES = {
    "measured": "measured Δq̈ (backward difference), local Δu kept, proximate law",
    "commanded": "commanded Δq̈ (u* of the local law) in eq. 27.43",
    "no-local": "no local Δu on the compensating joint (eqs. 27.44-27.45 with Δu^k = 0)",
    "bang-bang": "the literal bang-bang law of eq. 27.33 at every joint",
}


def reading_options(name: str) -> dict:
    """The options of the reading ``name`` (a key of :data:`READINGS`)."""
    if name not in READINGS:
        raise InvalidInputError("the reading is one of " + ", ".join(READINGS), reading=str(name))
    return dict(READINGS[name])


def _num(name, value, lo, hi, unit=""):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{name} must be a number", **{name: repr(value)}) from None
    if not (np.isfinite(v) and lo <= v <= hi):
        raise InvalidInputError(f"{name} must be between {lo} and {hi}{unit}", **{name: value})
    return v


def _model_name(model) -> str:
    """The name of ``model``: a biped's name, or a :class:`~screwzmp.models.biped.Biped`."""
    if isinstance(model, str):
        return model
    from screwzmp.models.biped import Biped

    if isinstance(model, Biped):
        return model.name
    raise InvalidInputError("the model is a Biped or the name of one", model=repr(model))


@dataclass(frozen=True)
class HalfStepSettings:
    """Everything :func:`~screwzmp.control.simulation.simulate` needs besides the nominal.

    ``model`` the 20-link biped simulated: a :class:`~screwzmp.models.biped.Biped`, or its name
    (``"vukobratovic20"``, resolved with :func:`~screwzmp.models.biped.load_biped`; see
    :attr:`biped`) — the library's one way to pass a model; ``disturbance`` initial angle
    deviations ``{"q15": 0.2}`` (rad) of actuated joints (the nominal velocities and currents
    are kept); ``omega_max`` Ω_max (rad/s²) of the ankle q4 and the trunk q15 (the joints the
    seed varies), ``omega_other`` that of the other actuated joints (None: the same);
    ``zmp_feedback``, ``k_zmp``, ``compensating_joint`` ("ankle" = q4, "hip" = q6): eqs.
    27.40-27.45; ``half_step`` the half-step's duration T (s; ``T`` is kept as a read-only alias),
    ``dt`` the sampling and integration step (s); ``law``,
    ``acceleration``, ``local_on_compensating``: the readings (module text); ``bandwidth`` the
    proximate law's linear-zone natural frequency (rad/s) at every joint but the compensating
    one, which gets ``compensating_bandwidth`` while the ZMP feedback is on (soft: a stiff local
    loop would refuse the accelerations the ZMP feedback asks of it); ``force_feedback`` the k4
    ΔP term of eq. 27.37; ``layout`` the sole sensors; ``stop_on_tip``: True ends the run when
    the ZMP reaches an edge; False goes on with the mechanism rotating about that edge
    (:mod:`~screwzmp.control.tipping`), flat again after it lands (plastic impact), until the
    half-step ends, the foot turns beyond 0.35 rad, lifts off or its centre of pressure reaches
    a corner.
    """

    model: str | Biped = "vukobratovic20"
    disturbance: dict = field(default_factory=lambda: {"q15": 0.2})
    omega_max: float = 5.0
    omega_other: float | None = None
    zmp_feedback: bool = True
    k_zmp: float = 0.5
    compensating_joint: str = "ankle"
    half_step: float = 0.75
    dt: float = 1e-3
    law: str = "proximate"
    acceleration: str = "measured"
    local_on_compensating: bool = True
    bandwidth: float = 25.0
    compensating_bandwidth: float = 3.0
    force_feedback: bool = True
    layout: SensorLayout = HUMAN_LAYOUT
    stop_on_tip: bool = True

    def __post_init__(self):
        s = object.__setattr__
        if _model_name(self.model) != "vukobratovic20":
            raise ModelError("the control example of seed 000 (27.3.3) uses the 20-link model "
                             "'vukobratovic20'", model=_model_name(self.model))
        s(self, "omega_max", _num("omega_max", self.omega_max, 0.1, 100.0, " rad/s²"))
        s(self, "omega_other", None if self.omega_other is None else
          _num("omega_other", self.omega_other, 0.1, 100.0, " rad/s²"))
        s(self, "k_zmp", _num("k_zmp", self.k_zmp, 0.0, 2.0))
        s(self, "half_step", _num("half_step", self.half_step, 0.2, 3.0, " s"))
        s(self, "dt", _num("dt", self.dt, 1e-4, 5e-3, " s"))
        s(self, "bandwidth", _num("bandwidth", self.bandwidth, 1.0, 200.0, " rad/s"))
        s(self, "compensating_bandwidth", _num("compensating_bandwidth", self.compensating_bandwidth,
                                               0.5, 200.0, " rad/s"))
        if self.compensating_joint not in COMPENSATING_JOINTS:
            raise InvalidInputError('the compensating joint is "ankle" (q4) or "hip" (q6)',
                                    compensating_joint=self.compensating_joint)
        if self.law not in ("proximate", "bang-bang"):
            raise InvalidInputError('the law is "proximate" or "bang-bang"', law=self.law)
        if self.acceleration not in ("measured", "commanded"):
            raise InvalidInputError('the acceleration of eq. 27.43 is "measured" (backward '
                                    'difference) or "commanded" (the local law\'s u*)',
                                    acceleration=self.acceleration)
        dist = {"q15": 0.2} if self.disturbance is None else dict(self.disturbance)
        for j, val in dist.items():
            if j not in ACTUATED_JOINTS:
                raise InvalidInputError(
                    "a disturbance is an initial deviation of an actuated joint: "
                    + ", ".join(ACTUATED_JOINTS), joint=j)
            dist[j] = _num(f"disturbance {j}", val, -0.6, 0.6, " rad")
        s(self, "disturbance", dist)
        for name in ("zmp_feedback", "local_on_compensating", "force_feedback", "stop_on_tip"):
            s(self, name, bool(getattr(self, name)))

    @property
    def feedback_active(self) -> bool:
        """The ZMP feedback acts (it is on, with a positive gain)."""
        return self.zmp_feedback and self.k_zmp > 0

    @property
    def model_name(self) -> str:
        """The name of the model (``"vukobratovic20"``), whether ``model`` is a name or a Biped."""
        return _model_name(self.model)

    @property
    def biped(self) -> Biped:
        """The model simulated: ``model`` itself when it is a
        :class:`~screwzmp.models.biped.Biped`, else ``load_biped(model)``."""
        if isinstance(self.model, str):
            from screwzmp.models import load_biped

            return load_biped(self.model)
        return self.model

    @property
    def T(self) -> float:
        """The half-step's duration (s) under its old name: read-only alias of ``half_step``."""
        return self.half_step

    @property
    def compensating_joint_name(self) -> str:
        """The name of the compensating joint (seed 27.3), e.g. "q9"."""
        return COMPENSATING_JOINTS[self.compensating_joint]

    def with_(self, **changes) -> "HalfStepSettings":
        """A copy with ``changes`` (checked again)."""
        return replace(self, **changes)

    def as_dict(self) -> dict:
        """The settings as JSON, with the sensor layout, the effective ``omega_other`` and the
        compensating joint's name."""
        # the model by name (a Biped is not JSON, and asdict would deep-copy it)
        d = asdict(self if isinstance(self.model, str) else replace(self, model=self.model_name))
        d["layout"] = {"d1": self.layout.d1, "d2": self.layout.d2, "s": self.layout.s}
        d["omega_other"] = self.omega_max if self.omega_other is None else self.omega_other
        d["compensating_joint_name"] = self.compensating_joint_name
        return d
