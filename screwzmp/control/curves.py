"""The gain curve of the ZMP feedback: k_ZMP → (mean ZMP deviation, ankle drift) at Ω_max = 3, 5,
7 rad/s² for each reading of eqs. 27.43-27.45 (seed 000, example 27.3.3, Fig. 27.24).

The seed reports one point: with the ankle compensating and k_ZMP = 0.5, "maximal average
deviation is about 1 cm … Behavior of the other joints, especially of the ankle, is not
affected much" (:data:`SEED_CLAIM`). Each point of a curve is one simulated half-step
(:func:`~screwzmp.control.simulation.simulate_half_step`, trunk disturbed by 0.2 rad, the ankle
compensating): ``mean_zmp_deviation`` = the mean of |ZMP - nominal ZMP| over the samples (m),
``ankle_drift`` = max |Δq4| (rad), ``final_ankle`` = Δq4 at the end, ``tipped``/``tip_time``
(a run that tips ends there: its mean is over the samples before the foot turned, and says
little). The lesson shows a stored copy (``screwzmp/data/control/k_zmp_curves.json``, written
by ``python -m screwzmp.control.curves``; tests/test_control_curves.py recomputes points of it).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from screwzmp.control.settings import READING_TITLES, READINGS
from screwzmp.progress import report

__all__ = [
    "CURVES_PATH",
    "K_ZMP_GRID",
    "OMEGAS",
    "SEED_CLAIM",
    "curve_point",
    "k_zmp_curves",
    "seed_mark",
    "stored_curves",
]

#: the gains of the published curve
K_ZMP_GRID = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0)
#: the seed's three acceleration bounds (rad/s²)
OMEGAS = (3.0, 5.0, 7.0)
#: what seed 000 (27.3.3) says about Fig. 27.24
SEED_CLAIM = {
    "k_zmp": 0.5,
    "mean_zmp_deviation": 0.01,
    "text": "seed 000, Fig. 27.24 (ankle, k_ZMP = 0.5): \"maximal average deviation is about 1 cm\"; "
            "\"the ankle is not affected much\"",
}
CURVES_PATH = Path(__file__).resolve().parents[1] / "data" / "control" / "k_zmp_curves.json"


def curve_point(reading: str, omega: float, k_zmp: float, nominal=None) -> dict:
    """One point: the seed's disturbed half-step with the ankle compensating at gain ``k_zmp``
    under Ω_max = ``omega`` in ``reading`` (a key of :data:`READINGS`)."""
    from screwzmp.control.simulation import simulate_half_step

    r = simulate_half_step(omega_max=omega, k_zmp=k_zmp, zmp_feedback=True,
                           compensating_joint="ankle", nominal=nominal, **READINGS[reading])
    s = r.summary()
    return {"k_zmp": k_zmp, "mean_zmp_deviation": s["mean_zmp_deviation"],
            "max_zmp_deviation": s["max_zmp_deviation"], "ankle_drift": s["ankle_drift"],
            "final_ankle": s["final_dq"]["q4"], "tipped": r.tipped, "tip_time": r.tip_time,
            "tip_edge": r.tip_edge}


def k_zmp_curves(readings=tuple(READINGS), omegas=OMEGAS, ks=K_ZMP_GRID, nominal=None,
                 progress=None) -> dict:
    """``{"readings": {name: {"title", "options", "curves": {"3": [points…], …}}}, "ks", "omegas",
    "seed_claim", "nominal"}`` (see :func:`curve_point`)."""
    total = len(readings) * len(omegas) * len(ks)
    done = 0
    out = {}
    for name in readings:
        curves = {}
        for om in omegas:
            pts = []
            for k in ks:
                pts.append(curve_point(name, om, k, nominal))
                done += 1
                report(progress, done / total, f"{name}, Ω = {om:g}, k = {k:g}")
            curves[f"{om:g}"] = pts
        out[name] = {"title": READING_TITLES[name], "options": dict(READINGS[name]), "curves": curves}
    from screwzmp.control.nominal import nominal_half_step

    nom = nominal_half_step() if nominal is None else nominal
    return {"readings": out, "ks": list(ks), "omegas": list(omegas), "seed_claim": SEED_CLAIM,
            "nominal": nom.describe() if hasattr(nom, "describe") else {"kind": type(nom).__name__}}


def seed_mark(points: list[dict], claim: dict = SEED_CLAIM) -> dict:
    """Where one curve stands against the seed's mark (about 1 cm at k_ZMP = 0.5).

    ``points`` the points of one curve (:func:`curve_point`, rising k_ZMP). Returns
    ``at_seed_gain``: the point at the seed's k_ZMP (or None if it is not on the grid);
    ``reaches``: where the curve comes down to the seed's 1 cm for good — from the first grid
    run from which every later run holds the foot flat within 1 cm, the crossing interpolated
    linearly from the run before it when that one held the foot flat too
    (``{"k_zmp", "mean_zmp_deviation", "ankle_drift", "interpolated"}``), or None;
    ``ankle_there``: the ankle drift there (rad); ``best``: the flat-foot run with the smallest mean deviation
    (or None when every run tips); and ``text``, one sentence."""
    target = claim["mean_zmp_deviation"]
    at = next((p for p in points if abs(p["k_zmp"] - claim["k_zmp"]) < 1e-12), None)
    reaches = None
    for i, p in enumerate(points):
        if all(not q["tipped"] and q["mean_zmp_deviation"] <= target for q in points[i:]):
            reaches = dict(p)
            prev = points[i - 1] if i > 0 else None
            if prev is not None and not prev["tipped"]:
                # the crossing of the seed's 1 cm, interpolated linearly between the two runs
                d0, d1 = prev["mean_zmp_deviation"], p["mean_zmp_deviation"]
                w = (d0 - target) / (d0 - d1) if d0 != d1 else 1.0
                reaches = {"k_zmp": prev["k_zmp"] + w * (p["k_zmp"] - prev["k_zmp"]),
                           "mean_zmp_deviation": target,
                           "ankle_drift": prev["ankle_drift"] + w * (p["ankle_drift"] - prev["ankle_drift"]),
                           "interpolated": True}
            break
    flat = [p for p in points if not p["tipped"]]
    best = min(flat, key=lambda p: p["mean_zmp_deviation"]) if flat else None
    if at is None:
        head = f"k_ZMP = {claim['k_zmp']:g} not computed"
    elif at["tipped"]:
        head = f"at the seed's k_ZMP = {claim['k_zmp']:g} the foot tips ({at['tip_edge']}, {at['tip_time']:.3f} s)"
    else:
        head = (f"at the seed's k_ZMP = {claim['k_zmp']:g}: {100 * at['mean_zmp_deviation']:.2f} cm "
                f"(seed: about {100 * target:g} cm), ankle {at['ankle_drift']:.3f} rad")
    if reaches is not None:
        how = "interpolated between the grid's runs" if reaches.get("interpolated") else "a run of the grid"
        tail = (f"{100 * target:g} cm reached at k_ZMP ≈ {reaches['k_zmp']:.3g} ({how}; "
                f"{100 * reaches['mean_zmp_deviation']:.2f} cm, ankle {reaches['ankle_drift']:.3f} rad "
                "there) and not exceeded for larger gains")
    elif best is not None:
        tail = (f"never ≤ {100 * target:g} cm (least {100 * best['mean_zmp_deviation']:.2f} cm at "
                f"k_ZMP = {best['k_zmp']:g}, ankle {best['ankle_drift']:.3f} rad)")
    else:
        tail = "every run tips"
    return {"at_seed_gain": at, "reaches": reaches,
            "ankle_there": None if reaches is None else reaches["ankle_drift"], "best": best,
            "text": head + "; " + tail}


def stored_curves() -> dict:
    """The stored curves ``{nominal kind: k_zmp_curves(...)}`` the lesson shows."""
    return json.loads(CURVES_PATH.read_text())


def main(argv=None) -> None:  # pragma: no cover - the generator of the stored file
    """Recompute the stored curves for every nominal available and write CURVES_PATH."""
    data = {"hand-made": k_zmp_curves()}
    try:
        from screwzmp.control.nominal import synthesised_half_step  # type: ignore[attr-defined]
    except ImportError:
        synthesised_half_step = None
    if synthesised_half_step is not None:
        data["synthesised"] = k_zmp_curves(nominal=synthesised_half_step())
    CURVES_PATH.parent.mkdir(parents=True, exist_ok=True)
    CURVES_PATH.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {CURVES_PATH}", file=sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    main()
