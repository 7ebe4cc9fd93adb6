"""Stability routes (seed 000, section 27.4): composite subsystems and the aggregation test.

* ``POST /api/stability/composite`` — ``{"c0", "f_n", "d1": [3], "d2": [2], "actuator": {"a22",
  "a23", "a32", "a33", "b", "f"}}`` (or ``"actuator": "M1"``/``"M2"`` of Table 27.3) →
  ``{"A": 5×5, "F": 5×2, "B": [5]}`` of eqs. 27.53-27.55.
* ``POST /api/stability/aggregation`` — ``{"G": m×m, "V0": [m]}`` → ``{"GV0", "beta" (β_i of
  eq. 27.77), "shrinkage_rate" (β), "stable", "failing", "verdict"}``; plus ``"proven_levels"``:
  smaller regions that would pass when the given ones do not (or null).
* ``POST /api/stability/analyse`` — the full analysis of the nine-DOF sagittal biped for the
  three control laws of example 27.4.3 (``?job=<id>`` for progress and cancelling). With ``{}``
  it proves law 1 (and 2, 3) by G·V_o < 0 on the default decomposition (``groups``: the stance
  chain S1+S2+S3+S7+S8* as one subsystem, then S4, S5, S6); ``"groups": "seed"`` gives the
  seed's eight subsystems, which no H_i can make pass (S8*'s own block is unstable).
* ``GET /api/stability/seed-example`` — the numbers printed in the seed's example (Table 27.4
  etc.) and what recomputing them gives, with the two readings of c_o* (0.882, 8.82) fitted to
  the printed H⁸ (``composite_readings``).

"stable": true means G·V_o < 0 PROVES asymptotic stability in X̃(0); false means NOT PROVEN —
the test is sufficient, not necessary, so it never says "unstable"; then ``shrinkage_rate`` (β) is
null (the β_i keep their signs). Every subsystem of the analysis carries ``condition_number``
(cond(H_i) with each state in its own scale), ``condition_floor`` (a lower bound of that number
for ANY Lyapunov matrix of the subsystem's loop: its largest transient growth, squared),
``condition_number_si`` and ``reach`` (the largest
deviation of each state inside X̃_i: rad, rad/s, A); each law carries ``closed_loop_max_real``
(the eigenvalue check), ``block_abscissa`` (a lower bound of each G_ii, whatever H_i),
``obstructions``, ``xi_roundoff`` (how much the linear ξ changes when recomputed in other units:
the round-off the ill-conditioned H_i bring) and ``groups`` (the subsystems of the test, as
groups of S1..S8*); each
subsystem's ``V0`` is the level the test used and ``V0_allowed`` the largest its limits allow
(smaller when the regions were shrunk to pass). Units SI, radians. Bad input answers 422 with a
sentence.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Optional

import numpy as np
from fastapi import APIRouter, Query, Request

from screwzmp.errors import InvalidInputError
from screwzmp.stability import (
    aggregation_test,
    analyse,
    composite_subsystem,
    implied_level_constants,
    largest_proven_levels,
)
from screwzmp.stability import seed_example as se

from ..heavy import run_heavy
from ..jsonresp import NumpyJSONResponse
from ..schemas import AggregationIn, AnalyseIn, AnalyseOut, CompositeIn

router = APIRouter(tags=["stability"])


def _actuator(a):
    if isinstance(a, str):
        from screwzmp.control.actuators import ACTUATORS

        return ACTUATORS[a]
    return a.model_dump()


@router.post("/api/stability/composite")
def composite(body: CompositeIn):
    """The composite subsystem matrices A_z*, F_z, B_z (seed eqs. 27.53-27.55)."""
    s = composite_subsystem(body.c0, body.f_n, body.d1, body.d2, _actuator(body.actuator))
    return NumpyJSONResponse({"A": s.A, "F": s.F, "B": s.B, "states": list(s.states)})


@router.post("/api/stability/aggregation")
def aggregation(body: AggregationIn):
    """The sufficient test G·V_o < 0 and the shrinkage rate (seed eqs. 27.74-27.77)."""
    rows = {len(r) for r in body.G}
    if len(rows) > 1:
        raise InvalidInputError("every row of G must have the same length", row_lengths=sorted(rows))
    res = aggregation_test(np.array(body.G, dtype=float), np.array(body.V0, dtype=float))
    out = res.as_dict()
    out["proven_levels"] = None if res.stable else largest_proven_levels(res.G, res.V0)
    out["sufficient_only"] = "a failed test means 'not proven', not 'unstable'"
    return NumpyJSONResponse(out)


def _analyse(body: AnalyseIn, progress=None):
    nominal = None
    if body.nominal == "half-step":
        from screwzmp.control.nominal import nominal_half_step

        nominal = nominal_half_step().states(body.nominal_samples)
    gains = None if body.gains is None else {int(k): v for k, v in body.gains.items()}
    degrees = (None if body.subsystem_degrees is None
               else {int(k): v for k, v in body.subsystem_degrees.items()})
    return analyse(
        body.laws,
        nominal=nominal,
        gain_design=body.gain_design,
        powered_degree=body.powered_degree,
        subsystem_degrees=degrees,
        lyapunov=body.lyapunov,
        dt=body.dt,
        omega=body.omega,
        zeta=body.zeta,
        omega_max=body.omega_max,
        composite_poles=body.composite_poles,
        gains=gains,
        deviations=body.deviations,
        input_limit=body.input_limit,
        k_zmp=body.k_zmp,
        d1=body.d1,
        d2=body.d2,
        decomposition=body.decomposition,
        groups=body.groups,
        samples=body.samples,
        seed=body.seed,
        progress=progress,
    )


def analyse_task(body: AnalyseIn, progress=None) -> bytes:
    """The worker's part of POST /api/stability/analyse: the answer as JSON bytes."""
    return NumpyJSONResponse(_analyse(body, progress).as_dict()).body


@router.post("/api/stability/analyse", responses={200: {"model": AnalyseOut}})
async def analyse_route(body: AnalyseIn, request: Request, job: Optional[str] = Query(default=None)):
    """The full stability analysis of the nine-DOF sagittal biped (seed 27.4.3 from first
    principles): per law the decoupled subsystems (poles, Π, H, V_io), ξ, G, G·V_o, β, the
    verdict, and the eigenvalue check of the linearised closed loop. Runs in a worker process."""
    return await run_heavy(request, f"{__name__}:analyse_task", body, job=job)


@lru_cache(maxsize=1)
def _readings():
    from screwzmp.stability.seed_rereading import READINGS, composite_reading

    return [composite_reading(c).as_dict() for c in READINGS]


@router.get("/api/stability/seed-example")
def seed_example():
    """The seed's printed example 27.4.3 and Table 27.4, with the recomputed rows."""
    laws = []
    for k in range(3):
        G = se.G_TABLE_27_4[k]
        implied = implied_level_constants(G, se.GV0_TABLE_27_4[k], se.ETA_TABLE_27_4[k])
        laws.append({
            "law": k + 1,
            "description": se.CONTROL_LAWS[k],
            "G": G,
            "GV0_printed": se.GV0_TABLE_27_4[k],
            "eta_printed": se.ETA_TABLE_27_4[k],
            "V0_implied": implied,
            "with_printed_V0": aggregation_test(G, se.V0_PRINTED).as_dict(),
        })
    return NumpyJSONResponse({
        "A_z8": se.A_Z8_PRINTED,
        "c0": se.COMPOSITE_C0,
        "f_n": se.COMPOSITE_FN,
        "d1": se.COMPOSITE_D1,
        "d2": se.COMPOSITE_D2,
        "V0_printed": se.V0_PRINTED,
        "deviations": [d if isinstance(d, float) else list(d) for d in se.DEVIATIONS_PRINTED],
        "laws": laws,
        "composite_readings": _readings(),
    })
