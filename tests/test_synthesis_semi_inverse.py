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


# -- issue 12: the moving-hip synergy, the 20-link biped, double support, M_V -----------------

def _hip_speed(biped, r, role):
    """Forward speed of a joint (world) along a result, by pinocchio's kinematics."""
    import pinocchio as pin

    j = biped.joint_id(role)
    out = []
    for q, v in zip(r.q, r.v):
        pin.forwardKinematics(biped.model, biped.data, biped.to_pin(q), biped.to_pin(v))
        out.append(pin.getVelocity(biped.model, biped.data, j, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear[0])
    return np.array(out)


@pytest.fixture(scope="module")
def short_steps(biped):
    return {syn: synthesize(biped, "I", step_length=0.4, synergy=syn) for syn in ("pendulum", "human-angles")}


def test_a_moving_hip_needs_little_trunk_swing(biped, short_steps):
    """Law I, S = 0.4 m, T/2 = 0.75 s: with the hip moving through the exchange (≥ 0.5 × its
    mean speed) the sagittal trunk swing q9 stays within 10° peak to peak; with the human angles
    on the flat foot the hip stalls at the exchange and the trunk must swing far more."""
    r = short_steps["pendulum"]
    vx = _hip_speed(biped, r, "stance_hip")
    mean = np.trapezoid(vx, r.t) / r.t[-1]
    assert vx[0] >= 0.5 * mean and vx[-1] >= 0.5 * mean
    assert np.ptp(np.rad2deg(r.q[:, 8])) <= 10.0
    old = short_steps["human-angles"]
    v_old = _hip_speed(biped, old, "stance_hip")
    assert v_old[0] < 0.1 * mean  # the stall
    assert np.ptp(np.rad2deg(old.q[:, 8])) > 1.5 * np.ptp(np.rad2deg(r.q[:, 8]))


def test_mid_sole_nominal_zmp_now_has_a_periodic_solution(biped):
    """The seed's step (S = 0.6 m), nominal ZMP at mid-sole (6 cm ahead of the ankle): the
    pendulum synergy made for that nominal point (the default) walks it with the trunk within a
    few degrees of upright; the synergy made for the ZMP under the ankle walks it too, bent
    forward by ~22° (the trunk's weight must move the ZMP 6 cm); the human-angle synergy, whose
    hip stalls, has no periodic solution there."""
    r = synthesize(biped, "I", step_length=0.6, nominal=(0.06, 0.0))
    assert np.max(r.zmp_error) < 1e-3 and np.max(np.abs(r.repeatability)) < 1e-6
    q9 = np.rad2deg(r.q[:, 8])
    assert np.ptp(q9) <= 10 and np.max(np.abs(q9)) <= 6
    same = synthesize(biped, "I", step_length=0.6, nominal=(0.06, 0.0), synergy_options={"nominal_x": 0.0})
    assert -26 < np.rad2deg(same.q[:, 8]).mean() < -18 and np.ptp(np.rad2deg(same.q[:, 8])) <= 10
    with pytest.raises(SolverError, match="no periodic solution"):
        synthesize(biped, "I", step_length=0.6, nominal=(0.06, 0.0), synergy="human-angles")


@pytest.mark.parametrize("x", [-0.06, 0.18])
def test_a_periodic_solution_from_heel_to_toe(biped, x):
    """With the synergy made for the nominal point, a periodic gait exists for a nominal ZMP
    anywhere on the sole (heel −6 cm to toe +18 cm), S = 0.6 m."""
    r = synthesize(biped, "I", step_length=0.6, nominal=(x, 0.0))
    assert np.max(r.zmp_error) < 1e-3 and np.max(np.abs(r.repeatability)) < 1e-6


@pytest.fixture(scope="module")
def b20():
    return load_biped("vukobratovic20")


@pytest.fixture(scope="module")
def r20(b20):
    return synthesize(b20, "I", step_length=0.4)


def test_20_link_synthesis_follows_the_law_and_repeats(b20, r20):
    r = r20
    assert r.q.shape == (76, 20) and r.trunk == (15, 16)
    z = b20.zmp_many(r.q, r.v, r.a).zmp  # recomputed here
    assert np.max(np.linalg.norm(z[:, :2] - r.zmp_reference[:, :2], axis=1)) < 1e-3
    assert abs(r.q[-1, 14] - r.q[0, 14]) < 1e-6 and abs(r.q[-1, 15] + r.q[0, 15]) < 1e-6
    assert np.allclose(r.q[:, 16:], 0) and np.all(r.q[:, :2] == 0)
    assert np.all(r.vertical_reaction > 0)


def test_20_link_sway_keeps_the_trunk_within_5_degrees(b20, r20, results):
    """Law I: the frontal hip and ankle joints sway the pelvis; the trunk stays within ±5° in
    both planes (the 14-link trunk, which must carry the whole CoM sideways, leans ~16°)."""
    q = np.rad2deg(r20.q)
    assert np.abs(q[:, 14]).max() <= 5 and np.abs(q[:, 15]).max() <= 5
    assert np.abs(q[:, 2]).max() > 2  # the ankle's frontal joint does move
    assert np.rad2deg(results["I"].q[:, 9]).max() > 10


@pytest.fixture(scope="module")
def ds(biped):
    return synthesize(biped, "V", step_length=0.4, double_support_fraction=0.2, transfer="smooth")


def test_double_support_phase_zmp_continuous_and_followed(biped, ds):
    r = ds
    T_ss = 0.6
    assert set(r.phase) == {"single", "double"}
    assert np.all(r.phase[r.t <= T_ss + 1e-9] == "single") and np.all(r.phase[r.t > T_ss + 1e-9] == "double")
    z = biped.zmp_many(r.q, r.v, r.a).zmp
    assert np.max(np.linalg.norm(z[:, :2] - r.zmp_reference[:, :2], axis=1)) < 1e-3
    dbl = r.phase == "double"
    zr = r.zmp_reference[:, :2]
    # continuous across the boundary into double support and into the next half-step (mirror)
    p_end, p_next = r.law.p_end, r.law.p_next
    assert np.allclose(zr[r.t <= T_ss][-1], p_end) and np.allclose(zr[-1], p_next)
    assert np.allclose(p_next, [0.4 + zr[0, 0], 0.27 - zr[0, 1]])
    steps = np.linalg.norm(np.diff(zr[dbl], axis=0), axis=1)
    assert steps.max() < 1.6 * np.linalg.norm(p_next - p_end) / dbl.sum() * 1.5 + 1e-12
    # on the segment from the rear to the front foot
    u = (zr[dbl] - p_end) @ (p_next - p_end) / np.sum((p_next - p_end) ** 2)
    assert np.allclose(zr[dbl], p_end + np.outer(u, p_next - p_end), atol=1e-12)
    # the feet share the load (27.22), rear to front
    Ra, Rb = r.feet["R_a"][dbl], r.feet["R_b"][dbl]
    assert np.allclose(Ra + Rb, r.vertical_reaction[dbl]) and Ra[0] > Rb[0] and Rb[-1] > Ra[-1]
    assert np.max(np.abs(r.repeatability)) < 1e-6


def test_vertical_friction_moment_by_the_link_sum(biped, results):
    """M_V (27.13/27.15) = the vertical moment about the ZMP of the ground wrench, checked by the
    seed's sum over links (an independent route) at a few samples."""
    from screwzmp.models.link_sum import gravito_inertial_wrench

    r = results["V"]
    for k in (0, 20, 50, 75):
        f, m = gravito_inertial_wrench(biped, r.q[k], r.v[k], r.a[k])
        f, m = -f, -m  # the ground wrench
        p = r.zmp[k]
        assert np.isclose(m[2] - (p[0] * f[1] - p[1] * f[0]), r.vertical_moment[k], atol=1e-8)
    assert np.all(np.isfinite(r.torsion_demand)) and np.all(r.torsion_demand >= 0)


def test_double_support_twist_by_a_friction_couple_or_torsion(ds):
    """In double support the seed's split gives the feet pure forces with no moment about the
    vertical; the M_V the motion needs comes from a friction couple between the feet (c ⊥ the
    line between their pressure centres) or from torsion under both soles, and the cheaper is the
    torsion demand there (finite at every sample: the twist is accounted for in both phases)."""
    r = ds
    dbl = r.phase == "double"
    f = r.feet
    assert np.all(np.isfinite(r.torsion_demand)) and np.all(r.torsion_demand >= 0)
    pa, pb, c = f["p_a"][dbl], f["p_b"][dbl], f["couple"][dbl]
    d = pa - pb
    assert np.allclose(d[:, 0] * c[:, 1] - d[:, 1] * c[:, 0], r.vertical_moment[dbl], atol=1e-9)
    assert np.allclose(np.sum(d * c, axis=1), 0.0, atol=1e-9)  # the least couple: across the feet
    light = np.minimum(f["R_a"][dbl], f["R_b"][dbl])
    with np.errstate(divide="ignore"):
        assert np.allclose(f["twist_demand_couple"][dbl], np.linalg.norm(c, axis=1) / light)
    assert np.allclose(r.torsion_demand[dbl], np.minimum(f["twist_demand_couple"][dbl],
                                                         f["twist_demand_torsion"][dbl]))
    by = f["twist_by"][dbl]
    # both feet loaded (mid double support): the couple's lever, the feet's distance, wins
    mid = (light > 0.3 * r.vertical_reaction[dbl])
    assert mid.any() and np.all(by[mid] == "couple")
    assert by[0] == "torsion"  # the front foot still carries nothing at touch-down
    assert np.all(np.isnan(f["couple"][~dbl]))
