"""Semi-inverse synthesis (screwzmp.synthesis.semi_inverse): ZMP law followed by the full
multibody dynamics, repeatability (27.19), dynamic consistency, plausibility, refusals."""

import numpy as np
import pytest

from screwzmp.errors import Cancelled, InvalidInputError, SolverError
from screwzmp.models import load_biped
from screwzmp.synthesis import synthesize
from screwzmp.synthesis.semi_inverse import TrunkModel
from screwzmp.synthesis.zmp_laws import SEED_LAWS


@pytest.fixture(scope="module")
def biped():
    return load_biped("vukobratovic14")


@pytest.fixture(scope="module")
def results(biped):
    return {law: synthesize(biped, law) for law in SEED_LAWS}


def test_reduced_trunk_model_equals_full_rnea(biped):
    """The solver's reduced route (lower body by RNEA + rigid upper body in numpy) gives the
    same moment about a point as the full model's ground wrench, for random states."""
    tm = TrunkModel(biped, np.zeros(4))
    assert np.isclose(tm.mass, sum(biped.links[i]["mass"] for i in range(8, 14)))
    rng = np.random.default_rng(3)
    for _ in range(5):
        q, v, a = (rng.normal(size=14) * s for s in (0.3, 1.0, 3.0))
        q[10:] = v[10:] = a[10:] = 0
        p = np.array([rng.uniform(-0.05, 0.15), rng.uniform(-0.04, 0.04), 0.0])
        pre = {k: x[0] for k, x in tm.prescribed(q[None], v[None], a[None]).items()}
        A, b = tm.condition(pre, np.array([q[8], q[9], v[8], v[9]]), p)
        w = biped.ground_wrench(q, v, a)
        full = w.moment - np.cross(p, w.force)
        assert np.allclose(A @ a[8:10] + b, full[:2], rtol=1e-10, atol=1e-9)


@pytest.mark.parametrize("law", list(SEED_LAWS))
def test_multibody_zmp_follows_the_law_within_1mm(biped, results, law):
    r = results[law]
    z = biped.zmp_many(r.q, r.v, r.a).zmp  # recomputed here, the models' route
    err = np.linalg.norm(z[:, :2] - r.zmp_reference[:, :2], axis=1)
    assert np.all(err < 1e-3), err.max()
    assert len(r.t) == 76 and np.isclose(r.t[-1], 0.75)


@pytest.mark.parametrize("law", list(SEED_LAWS))
def test_repeatability_conditions(results, law):
    r = results[law]
    assert np.max(np.abs(r.repeatability)) < 1e-6
    # stated directly: q9(T/2) = q9(0), q10(T/2) = −q10(0), same for the rates
    assert abs(r.q[-1, 8] - r.q[0, 8]) < 1e-6 and abs(r.q[-1, 9] + r.q[0, 9]) < 1e-6
    assert abs(r.v[-1, 8] - r.v[0, 8]) < 1e-6 and abs(r.v[-1, 9] + r.v[0, 9]) < 1e-6


def test_output_shapes_and_torques(biped, results):
    r = results["I"]
    N = len(r.t)
    for x in (r.q, r.v, r.a, r.torques):
        assert x.shape == (N, 14)
    assert np.allclose(r.q[:, 10:], 0) and np.all(r.q[:, :2] == 0)
    P = biped.inverse_dynamics(r.q[7], r.v[7], r.a[7])
    assert np.allclose(r.torques[7], P)
    # law I: ZMP at O, so the moment about the foot-edge axis q1 (through O) vanishes; q2's
    # axis is 0.2 mm higher (the seed's fictitious link 1), so P2 is friction × 0.2 mm
    assert np.max(np.abs(r.torques[:, 0])) < 1e-6
    assert np.all(np.abs(r.torques[:, 1]) <= 2.0001e-4 * np.abs(r.ground_force[:, 0]) + 1e-6)
    assert np.all(r.vertical_reaction > 0)
    assert np.allclose(r.friction_demand, np.hypot(*r.ground_force[:, :2].T) / r.ground_force[:, 2])


def test_law_I_trunk_motion_bounded(results):
    """Plausibility bound: for law I the trunk stays within ±25° sagittally, ±20° frontally
    (what the 14-link model with a flat foot and the human synergy needs; see the report)."""
    q = np.rad2deg(results["I"].q)
    assert np.abs(q[:, 8]).max() < 25 and np.abs(q[:, 9]).max() < 20
    # frontally the trunk leans towards the stance foot (q10 > 0 = to its right) mid-step
    assert q[len(q) // 2, 9] > 5


def test_dynamically_consistent_at_fine_rate(biped):
    """q, v, a are derivatives of each other (finite differences at 1 kHz), and the ZMP
    computed with finite-difference accelerations still follows the law (away from jumps)."""
    r = synthesize(biped, "V", rate=1000)
    h = 1e-3
    v_fd = np.gradient(r.q[:, 8:10], h, axis=0)
    a_fd = np.gradient(r.v[:, 8:10], h, axis=0)
    far = np.ones(len(r.t), bool)
    # away from the law's jumps and from the ends of the synergy's C² correction bumps
    # (c = 0.15, 0.35, 0.65, 0.85 of the cycle ↔ t = 0.225 s, 0.525 s), where the jerk jumps
    # and a central difference is off by ~h·Δjerk
    for b in list(r.law.breakpoints) + [0.0, 0.75, 0.225, 0.525]:
        far &= np.abs(r.t - b) > 0.003
    assert np.max(np.abs(v_fd - r.v[:, 8:10])[far]) < 1e-3
    assert np.max(np.abs(a_fd - r.a[:, 8:10])[far]) < 5e-2
    A = r.a.copy()
    A[:, 8:10] = a_fd
    z = biped.zmp_many(r.q[far], r.v[far], A[far]).zmp
    assert np.max(np.linalg.norm(z[:, :2] - r.zmp_reference[far, :2], axis=1)) < 2e-3


def test_no_periodic_solution_is_reported(biped):
    with pytest.raises(SolverError, match="no periodic solution"):
        synthesize(biped, {"times": [0.0], "dx": [0.18]})


def test_bad_parameters(biped):
    with pytest.raises(InvalidInputError, match="stance sole"):
        synthesize(biped, {"times": [0.0], "dx": [0.3]})
    with pytest.raises(InvalidInputError, match="rate"):
        synthesize(biped, "I", rate=1.0)
    with pytest.raises(InvalidInputError, match="mirror"):
        synthesize(biped, "I", arms=[0.1, 0, 0, 0])


def test_progress_and_cancel(biped):
    seen = []

    def cb(f, m):
        seen.append(f)
        if f > 0.3:
            raise Cancelled("stop")

    with pytest.raises(Cancelled):
        synthesize(biped, "II", progress=cb)
    assert seen == sorted(seen) and seen[0] == 0.0


def test_sample_count_is_bounded(biped):
    with pytest.raises(InvalidInputError, match="samples"):
        synthesize(biped, "I", half_step=3.0, rate=1000)
