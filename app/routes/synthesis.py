"""Gait synthesis routes (seed 000, section 27.2).

* ``POST /api/synthesis[?job=ID]`` — a half-step by the semi-inverse method:
  ``{"model": "vukobratovic14" | "vukobratovic20", "zmp_law": "I".."V" | {"times", "dx", "dy"},
  "step_length": 0.6, "half_step": 0.75, "rate": 100, "synergy": "pendulum" |
  "human-angles", "phases": "half-step" | "cycle", "double_support_fraction": 0.2, "steps": 2,
  "transfer": "smooth", "method": "semi-inverse" | "preview" | "both"}`` →
  ``{"t" [N], "phase" [N] ("single" | "double"), "q", "v", "a" [N][n], "zmp_reference" [N][3],
  "zmp" [N][3] (full multibody), "zmp_law_per_phase", "torques" [N][n], "vertical_reaction",
  "friction_demand", "vertical_moment" (M_V), "torsion_demand" (the friction M_V alone needs),
  "feet" (double support: each foot's share by eqs. 27.20-27.26, and the friction ``couple``
  between the feet or the torsion that gives M_V, ``twist_by`` the cheaper),
  "repeatability", "trunk_joints", ...}`` in the seed's joint numbering, radians; with
  ``"arms": "passive"`` also ``"passive_arms"`` (the same half-step with unpowered arms: the
  trunk's change and the arms' swing, any law, with or without double support); with
  ``"phases": "cycle"`` also ``"walk"``: ``steps`` half-steps in a row in world coordinates
  (:mod:`screwzmp.synthesis.walk`), with the phase and stance side of every sample.
  ``method="both"`` adds ``"preview"`` (Kajita's preview control on the same model, step and law,
  realised by the legs; ``"preview_corrections"`` 0-5 passes of
  the two-stage correction, default 1; ``"preview_com_height"`` z_c in m, optional) and
  ``"comparison"`` (both measured the same way). Progress and
  cancellation: ``?job=ID`` with ``/api/jobs/ID/events`` and ``DELETE /api/jobs/ID``.
* ``POST /api/double-support`` — ``{"zmp": [x, y], "force": [Tx, Ty, Rz], "foot_a": {...},
  "foot_b": {...}, "mu"}`` → R_a, R_b, T_a, T_b, the feet's pressure centres (eqs. 27.20-27.26);
  a ZMP outside the enveloping polygon or a friction demand outside the cone → 422 with the
  reason.

``model`` and ``zmp_law`` are required; the other fields default to the seed's example:
S = 0.6 m, T = 1.5 s (half-step 0.75 s), 100 samples/s.
"""

from __future__ import annotations

from typing import Optional

from fastapi import APIRouter, Request

from screwzmp.errors import InvalidInputError
from screwzmp.models import load_biped
from screwzmp.progress import report
from screwzmp.synthesis import synthesize
from screwzmp.synthesis.double_support import distribute
from screwzmp.synthesis.passive_arms import passive_arm_effect
from screwzmp.synthesis.preview import compare, preview_synthesize
from screwzmp.synthesis.walk import MAX_STEPS, walk

from ..heavy import run_heavy
from ..jsonresp import NumpyJSONResponse
from ..schemas import CustomLaw, DoubleSupportSplitIn, SynthesisIn, SynthesisOut

router = APIRouter(tags=["synthesis"])


def _law(spec):
    if isinstance(spec, CustomLaw):
        d = {"times": spec.times, "dx": spec.dx}
        if spec.dy is not None:
            d["dy"] = spec.dy
        return d
    return spec


def _check(body: SynthesisIn) -> float:
    """The double-support fraction the request asks for (422 for inconsistent fields)."""
    if body.phases == "half-step":
        if body.double_support_fraction not in (None, 0, 0.0):
            raise InvalidInputError('double_support_fraction needs "phases": "cycle" (a half-step '
                                    "is the seed's single support only)",
                                    double_support_fraction=body.double_support_fraction)
        dsf = 0.0
    else:
        dsf = 0.2 if body.double_support_fraction is None else float(body.double_support_fraction)
        if not 0.0 < dsf < 0.5:
            raise InvalidInputError("double_support_fraction must be between 0 and 0.5 for a cycle "
                                    "(a share of the half-step)", double_support_fraction=dsf)
        if not 1 <= body.steps <= MAX_STEPS:
            raise InvalidInputError(f"steps must be between 1 and {MAX_STEPS} half-steps", steps=body.steps)
        if body.synergy != "pendulum":
            raise InvalidInputError('a cycle with double support needs "synergy": "pendulum"',
                                    synergy=body.synergy)
    if body.method != "semi-inverse" and (body.model != "vukobratovic14" or dsf > 0):
        raise InvalidInputError("preview control is available for the 14-link model's "
                                "single-support half-step only", model=body.model, phases=body.phases)
    return dsf


def _run(body: SynthesisIn, progress=None) -> dict:
    dsf = _check(body)
    biped = load_biped(body.model)
    law = _law(body.zmp_law)
    kw = dict(step_length=body.step_length, half_step=body.half_step, rate=body.rate,
              swing_foot=body.swing_foot)
    pkw = dict(kw, corrections=body.preview_corrections, com_height=body.preview_com_height)
    skw = dict(kw, synergy=body.synergy, double_support_fraction=dsf, transfer=body.transfer)
    if body.method == "preview":
        return preview_synthesize(biped, law, progress=progress, **pkw).as_dict()
    if body.method == "semi-inverse":
        res = synthesize(biped, law, progress=progress, **skw)
        out = res.as_dict()
        if body.phases == "cycle":
            out["walk"] = walk(res, body.steps).as_dict()
        if body.arms == "passive":
            report(progress, 0.9, "the same half-step with passive arms (collocation, scipy solve_bvp)")
            out["passive_arms"] = passive_arm_effect(res)
        return out

    def part(lo, hi):
        if progress is None:
            return None
        return lambda f, m: progress(lo + (hi - lo) * f, m)

    semi = synthesize(biped, law, progress=part(0.0, 0.7), **skw)
    prev = preview_synthesize(biped, law, progress=part(0.7, 0.99), **pkw)
    out = semi.as_dict()
    out["preview"] = prev.as_dict()
    out["comparison"] = compare(semi, prev)
    report(progress, 1.0, "done")
    return out


def synthesis_task(body: SynthesisIn, progress=None) -> bytes:
    """The worker's part of POST /api/synthesis (:mod:`app.heavy`): the answer as JSON bytes."""
    return NumpyJSONResponse(_run(body, progress)).body


@router.post("/api/synthesis", response_model=SynthesisOut)
async def synthesis(body: SynthesisIn, request: Request, job: Optional[str] = None):
    """Semi-inverse synthesis of a half-step (and/or preview control), with progress; runs in
    a worker process."""
    return await run_heavy(request, f"{__name__}:synthesis_task", body, job=job)


@router.post("/api/double-support")
def double_support(body: DoubleSupportSplitIn):
    """Distribute the ground reaction between the feet (eqs. 27.20-27.26), friction cone 27.21."""
    r = distribute(body.zmp, body.force, body.foot_a.foot(), body.foot_b.foot(), body.mu)
    return NumpyJSONResponse(r.as_dict())
