"""The figures of issue 12 (gait synthesis), recomputed: ``python -m bench.synthesis_figures [part ...]``.

Parts (all by default): ``hip`` (the stance hip's forward speed at the exchange over its mean, by
pinocchio's kinematics along the synthesised gait), ``laws`` (the trunk joints of laws I-V on both
models, S = 0.4 and 0.6 m, with the ZMP error, the friction demand and M_V), ``nominal`` (the
nominal ZMP positions along the sole, 1 cm apart, for which a periodic solution exists), ``double``
(double support: continuity of the ZMP reference, the trunk, M_V and how it is given), ``arms``
(passive arms: the change of the trunk's compensation). Not a benchmark (no target, not run by
``python -m bench``); it prints one line per case and takes a few minutes.
"""

from __future__ import annotations

import sys

import numpy as np
import pinocchio as pin

from screwzmp.errors import ScrewZmpError
from screwzmp.models import load_biped
from screwzmp.synthesis import synthesize, walk

LAWS = ("I", "II", "III", "IV", "V")


def _deg(x):
    return np.rad2deg(x)


def hip_speed(b, r) -> np.ndarray:
    """The stance hip joint's forward speed [m/s] along the result ``r`` (pinocchio, world)."""
    j = b.joint_id("stance_hip" if b.n == 14 else "stance_hip_frontal")
    out = []
    for q, v in zip(r.q, r.v):
        pin.forwardKinematics(b.model, b.data, b.to_pin(q), b.to_pin(v))
        out.append(pin.getVelocity(b.model, b.data, j, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear[0])
    return np.array(out)


def hip(models) -> None:
    """The hip speed at the exchange against its mean, both synergies, with and without double support."""
    for b in models:
        for dsf in (0.0, 0.2):
            for syn in ("pendulum", "human-angles"):
                if syn == "human-angles" and (b.n == 20 or dsf):
                    continue
                r = synthesize(b, "I", step_length=0.4, double_support_fraction=dsf, synergy=syn)
                vx = hip_speed(b, r)
                mean = np.trapezoid(vx, r.t) / r.t[-1]
                print(f"hip {b.name} ds {dsf} {syn}: exchange {vx[0]:.3f} m/s, mean {mean:.3f}, "
                      f"ratio {vx[0] / mean:.3f}, least {vx.min():.3f}", flush=True)


def laws(models) -> None:
    """The trunk joints of the five laws."""
    for S in (0.4, 0.6):
        for b in models:
            it = b.index("trunk_sagittal")
            for law in LAWS:
                for syn in ("pendulum", "human-angles") if b.n == 14 else ("pendulum",):
                    try:
                        r = synthesize(b, law, step_length=S, synergy=syn)
                    except ScrewZmpError as exc:
                        print(f"laws {b.name} S {S} {law} {syn}: refused ({exc.message})")
                        continue
                    q = _deg(r.q[:, it:it + 2])
                    print(f"laws {b.name} S {S} {law:>3} {syn:12s}: q{it + 1} {q[:, 0].min():6.2f}.."
                          f"{q[:, 0].max():6.2f} (p-p {np.ptp(q[:, 0]):5.2f}), q{it + 2} {q[:, 1].min():6.2f}.."
                          f"{q[:, 1].max():6.2f}; ZMP error {r.zmp_error.max():.1e} m, |T|/Rz "
                          f"{r.friction_demand.max():.2f}, |M_V| {np.abs(r.vertical_moment).max():.1f} N m, "
                          f"twist needs {np.nanmax(r.torsion_demand):.2f}", flush=True)


def nominal(models) -> None:
    """The nominal ZMP positions with a periodic solution (law I, 14-link)."""
    b = models[0]
    for S in (0.4, 0.6):
        for label, kw in (("made for the nominal point", {}),
                          ("made for the ankle", {"synergy_options": {"nominal_x": 0.0}}),
                          ("human angles", {"synergy": "human-angles"})):
            ok = []
            for x in np.round(np.arange(-0.06, 0.1801, 0.01), 3):
                try:
                    r = synthesize(b, "I", step_length=S, nominal=(float(x), 0.0), **kw)
                except ScrewZmpError:
                    continue
                ok.append(f"{100 * x:+.0f} cm (q9 {_deg(r.q[:, 8].min()):.0f}..{_deg(r.q[:, 8].max()):.0f})")
            print(f"nominal S {S} {label}: " + ", ".join(ok), flush=True)


def double(models) -> None:
    """Double support: the three transfers, laws I and V."""
    for b in models:
        it = b.index("trunk_sagittal")
        for tr in ("linear", "smooth", "cosine"):
            for law in ("I", "V"):
                r = synthesize(b, law, step_length=0.4, double_support_fraction=0.2, transfer=tr)
                w = walk(r, 4)
                dz = np.linalg.norm(np.diff(w.zmp_reference[:, :2], axis=0), axis=1).max()
                d = r.phase == "double"
                by = r.feet["twist_by"][d]
                print(f"double {b.name} {tr} {law}: ZMP error {r.zmp_error.max():.1e} m, repeat "
                      f"{np.abs(r.repeatability).max():.1e}, largest reference step {1000 * dz:.1f} mm, "
                      f"q{it + 1} {_deg(r.q[:, it].min()):.1f}..{_deg(r.q[:, it].max()):.1f}, "
                      f"|M_V| in double support {np.abs(r.vertical_moment[d]).max():.1f} N m, twist needs "
                      f"{np.nanmax(r.torsion_demand[d]):.2f} ({np.sum(by == 'couple')} samples by the "
                      f"couple, {np.sum(by == 'torsion')} by torsion)", flush=True)


def arms(models) -> None:
    """Passive arms against fixed ones."""
    from screwzmp.synthesis.passive_arms import passive_arm_effect

    for b in models:
        for S, law, dsf in ((0.4, "I", 0.0), (0.6, "V", 0.0), (0.4, "V", 0.2)):
            e = passive_arm_effect(synthesize(b, law, step_length=S, double_support_fraction=dsf))
            print(f"arms {b.name} law {law} S {S} ds {dsf}: sagittal change "
                  f"{_deg(e['trunk_sagittal_change']):.2f}°, frontal {_deg(e['trunk_frontal_change']):.2f}°, "
                  f"arm swing {_deg(e['arm_swing']):.1f}°, offered {e['offer']}", flush=True)


PARTS = {"hip": hip, "laws": laws, "nominal": nominal, "double": double, "arms": arms}


def main(argv: list[str]) -> int:
    """Print the parts named in ``argv`` (all when none); returns the exit code."""
    models = [load_biped("vukobratovic14"), load_biped("vukobratovic20")]
    for name in argv or list(PARTS):
        PARTS[name](models)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
