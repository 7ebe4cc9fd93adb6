"""Passive arms (screwzmp.synthesis.passive_arms): zero arm torques along the solution, the ZMP
still on the law, the mirror repeatability, and the size of the change of the trunk's
compensation (the reason the passive swing is offered); laws with jumps and double support (the
right-hand side jumps: a multipoint problem)."""

import numpy as np
import pytest

from screwzmp.models import load_biped
from screwzmp.synthesis import synthesize
from screwzmp.synthesis.passive_arms import _mirror, _rhs, passive_arm_effect


@pytest.fixture(scope="module")
def case():
    b = load_biped("vukobratovic14")
    r = synthesize(b, "I", step_length=0.4)
    return b, r, passive_arm_effect(r)


@pytest.fixture(scope="module")
def jumps():
    """Law V (two jumps) with 20 % double support (the landing): four pieces."""
    b = load_biped("vukobratovic14")
    r = synthesize(b, "V", step_length=0.4, double_support_fraction=0.2)
    return b, r, passive_arm_effect(r)


@pytest.mark.parametrize("which", ["case", "jumps"])
def test_passive_arms_are_torque_free_and_the_zmp_stays_on_the_law(which, request):
    b, r, e = request.getfixturevalue(which)
    from screwzmp.synthesis.passive_arms import synthesize_passive_arms

    t = r.t[::5]
    tt, yy = synthesize_passive_arms(r)
    y = yy[:, ::5]
    assert np.allclose(y[:2].T, e["trunk_passive"][::5])
    acc = _rhs(b, r.synergy, r.law)(t, y)[6:]
    Q, V, A = r.synergy.full(t, b.n)
    Q[:, 8:14], V[:, 8:14], A[:, 8:14] = y[:6].T, y[6:].T, acc.T
    P = b.inverse_dynamics(Q, V, A)
    assert np.max(np.abs(P[:, 10:14])) < 1e-8  # unpowered arms: no driving torque
    z = b.zmp_many(Q, V, A).zmp
    assert np.max(np.linalg.norm(z[:, :2] - r.zmp_reference[::5, :2], axis=1)) < 1e-6
    # repeatability under the mirror (arms right ↔ left, trunk frontal sign)
    assert np.max(np.abs(_mirror(yy[:, -1]) - yy[:, 0])) < 1e-6


def test_passive_swing_changes_the_frontal_compensation(case):
    _, _, e = case
    assert e["offer"] and e["trunk_frontal_change"] > np.deg2rad(1.0)
    assert e["trunk_sagittal_change"] < np.deg2rad(0.5)  # the arms swing sideways only


def test_a_law_with_jumps_and_double_support_has_its_passive_swing(jumps):
    """The law's jumps (0.16 s, 0.48 s) and the landing (0.6 s) cut the problem into pieces; the
    solution is continuous across the cuts, and the passive swing is offered there too."""
    from screwzmp.synthesis.passive_arms import _cuts, synthesize_passive_arms

    _, r, e = jumps
    assert np.allclose(_cuts(r), [0.0, 0.16, 0.48, 0.6, 0.75])
    tt, yy = synthesize_passive_arms(r)
    assert np.max(np.abs(np.diff(yy[:6], axis=1))) < np.deg2rad(3.0)  # no jump between samples
    assert e["offer"] and e["trunk_frontal_change"] > np.deg2rad(1.0)
