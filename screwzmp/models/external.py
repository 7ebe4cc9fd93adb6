"""External wrenches applied to a biped's links: a push, the wires of a rehabilitation robot.

Seed 001 insists that the ZMP definitions must allow external forces other than the ground's;
seed 000 section 27.5.4 hangs a patient in the RehaRob wires. An :class:`ExternalWrench` says
*which link* receives a wrench (that matters for the joint torques ``P``) and *what* wrench (a
:class:`~screwzmp.geometry.Wrench`, world coordinates with the moment about the world origin
unless it carries a frame). For the ground wrench and the ZMP only the sum matters:

    ground wrench = (rate of change of momentum) − (gravity) − Σ external        (world, about O)

which is how :meth:`screwzmp.models.Biped.ground_wrench` adds them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable

import numpy as np

from screwzmp.checks import finite_scalar
from screwzmp.errors import InvalidInputError
from screwzmp.geometry import Wrench

__all__ = ["ExternalWrench", "push", "total_external", "wire"]


@dataclass(frozen=True)
class ExternalWrench:
    """A wrench ``wrench`` exerted on link ``link`` of a biped by something other than the ground.

    ``link``: a link name of the model (``"link10"``, ``"stance_sole"``) or a seed link number
    (``10``). ``wrench``: a :class:`Wrench`; without a frame its force is in world axes [N] and
    its moment about the world origin [N m].
    """

    link: str | int
    wrench: Wrench

    def __post_init__(self) -> None:
        if not isinstance(self.wrench, Wrench):
            raise InvalidInputError("an external wrench needs a Wrench", wrench=repr(self.wrench))
        if not isinstance(self.link, (str, int)) or isinstance(self.link, bool):
            raise InvalidInputError("an external wrench needs a link name or a seed link number",
                                    link=repr(self.link))


def push(link: str | int, force: Any, point: Any) -> ExternalWrench:
    """A pure force ``force`` (3,) [N, world axes] acting at the world point ``point`` (3,) [m] of
    ``link``: the wrench ``(f, p × f)`` about the world origin."""
    f = _vec3(force, "the push force")
    p = _vec3(point, "the push point")
    return ExternalWrench(link, Wrench(f, np.cross(p, f)))


def wire(link: str | int, attachment: Any, anchor: Any, tension: float) -> ExternalWrench:
    """A wire of tension ``tension`` [N] (a wire only pulls: ``tension >= 0``) from the world point
    ``attachment`` on ``link`` to the fixed ``anchor`` [m], e.g. one of the RehaRob wires that
    carry part of the patient's weight at the trunk and pelvis (seed 000, 27.5.4): the pure force
    ``tension · (anchor − attachment)/|anchor − attachment|`` through ``attachment``."""
    p = _vec3(attachment, "the wire's attachment point")
    o = _vec3(anchor, "the wire's anchor point")
    t = finite_scalar(tension, "tension")
    if t < 0:
        raise InvalidInputError("a wire can only pull: its tension must be a finite number >= 0 N",
                                tension=t)
    d = o - p
    L = float(np.linalg.norm(d))
    if L == 0.0:
        raise InvalidInputError("a wire needs its anchor away from its attachment point",
                                attachment=p.tolist(), anchor=o.tolist())
    return push(link, t * d / L, p)


def _vec3(x: Any, what: str) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{what} must be 3 numbers", value=repr(x)) from None
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{what} must be 3 finite numbers", value=np.asarray(x).tolist())
    return a


def total_external(external: Iterable[ExternalWrench] | None) -> tuple[np.ndarray, np.ndarray]:
    """Σ of the external wrenches in world coordinates: ``(force (3,), moment about O (3,))``."""
    f = np.zeros(3)
    m = np.zeros(3)
    for e in external or ():
        if not isinstance(e, ExternalWrench):
            raise InvalidInputError("external wrenches must be ExternalWrench(link, wrench) items",
                                    item=repr(e))
        w = e.wrench.in_world()
        f += w.force
        m += w.moment
    return f, m
