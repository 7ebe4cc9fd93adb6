"""Passive arms (screwzmp.synthesis.passive_arms): zero arm torques along the solution, the ZMP
still on the law, the mirror repeatability, and the size of the change of the trunk's
compensation (the reason the passive swing is offered)."""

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


def test_passive_arms_are_torque_free_and_the_zmp_stays_on_the_law(case):
    b, r, e = case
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
