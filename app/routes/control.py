"""Control routes (seed 000, section 27.3): the time-optimal law and the biped simulation.

* ``POST /api/control/time-optimal`` — ``{"dq": α, "dq_dot": β, "omega": Ω}`` → the
  time-optimal trajectory of eqs. 27.32-27.33 back to (0, 0): ``t``, ``dq``, ``dq_dot``, ``u``,
  ``switch_time``, ``final_time``, and the switching curve for a phase-plane plot.
* ``POST /api/control/simulate`` — one single-support half-step of the 20-link biped with the
  DC motors, the local law with limited acceleration and (optionally) the ZMP feedback
  (defaults: the seed's example 27.3.3 with Ω_max = 5 rad/s² and ZMP feedback through the
  ankle, k_ZMP = 0.5) → time series and whether (and when, at which edge) the biped tipped.
  ``?job=<id>`` reports progress (``/api/jobs/<id>/events``) and allows cancelling.

Units SI, radians. Bad parameters answer 422 with a sentence.
"""

from __future__ import annotations

from typing import Optional

import numpy as np
from fastapi import APIRouter, Query, Request

from screwzmp.control import (
    simulate_half_step,
    switching_curve_through,
    time_optimal_trajectory,
)
from screwzmp.control.nominal import synthesised_half_step
from screwzmp.errors import InvalidInputError

from ..heavy import run_heavy
from ..jsonresp import NumpyJSONResponse
from ..schemas import SimulateIn, SimulateOut, TimeOptimalIn

router = APIRouter(tags=["control"])


@router.post("/api/control/time-optimal")
def time_optimal(body: TimeOptimalIn):
    """The time-optimal return of the double integrator Δq̈ = u, |u| ≤ Ω (seed eqs. 27.32-27.33)."""
    tr = time_optimal_trajectory(body.dq, body.dq_dot, body.omega, n=body.n)
    curve, v = switching_curve_through(body.dq, body.dq_dot, body.omega)
    out = tr.as_dict()
    out["curve"] = {"dq": curve, "dq_dot": v}
    out["law"] = ("u = +Ω below the switching curve Δq = -Δq̇|Δq̇|/(2Ω) (and on its branch "
                  "Δq̇ < 0), u = -Ω above it (and on its branch Δq̇ > 0)")
    return NumpyJSONResponse(out)


@router.post("/api/control/simulate", response_model=SimulateOut)
async def simulate(body: SimulateIn, request: Request, job: Optional[str] = Query(default=None)):
    """Simulate the disturbed half-step of seed example 27.3.3 (see the module text); runs in
    a worker process."""
    if body.nominal == "synthesised" and abs(body.half_step - 0.75) > 1e-12:
        raise InvalidInputError("the synthesised nominal is the 0.75 s half-step: leave half_step at 0.75",
                                half_step=body.half_step)
    return await run_heavy(request, f"{__name__}:simulate_task", body, job=job)


def simulate_task(body: SimulateIn, progress=None) -> bytes:
    """The worker's part of POST /api/control/simulate: the answer as JSON bytes."""
    res = simulate_half_step(
        progress=progress, model=body.model, disturbance=body.disturbance,
        omega_max=body.omega_max, omega_other=body.omega_other, zmp_feedback=body.zmp_feedback, k_zmp=body.k_zmp,
        compensating_joint=body.compensating_joint, half_step=body.half_step, law=body.law,
        force_feedback=body.force_feedback, compensating_bandwidth=body.compensating_bandwidth,
        stop_on_tip=body.stop_on_tip, acceleration=body.acceleration,
        local_on_compensating=body.local_on_compensating,
        nominal=synthesised_half_step() if body.nominal == "synthesised" else None,
    )
    d = res.as_dict(every=body.every)
    d["margin"] = np.where(np.isfinite(d["margin"]), d["margin"], -1.0)
    d["friction_ratio"] = np.where(np.isfinite(d["friction_ratio"]), d["friction_ratio"], -1.0)
    d["sole"] = d["parameters"]["sole"]
    return NumpyJSONResponse(d).body
