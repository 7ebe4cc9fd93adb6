"""Step postures: both soles flat where the step puts them, pelvis upright."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.errors import InfeasibleError
from screwzmp.models import BIPED_NAMES, R0, load_biped
from screwzmp.models.postures import step_posture


@pytest.mark.parametrize("name", BIPED_NAMES)
@pytest.mark.parametrize("step, shift, clearance", [(0.0, 0.5, 0.0), (0.5, 0.5, 0.0), (-0.4, 0.3, 0.0),
                                                    (0.3, 0.2, 0.08), (0.6, 0.8, 0.0)])
def test_step_posture_closes_the_chain(name, step, shift, clearance):
    b = load_biped(name)
    q = step_posture(b, step, shift, 0.02, clearance)
    X = b.link_placements(q)
    sw = X["swing_sole"]
    assert np.allclose(sw.translation, [step + b.sole["length"] / 2 - b.sole["heel"], 0.27, clearance], atol=1e-12)
    assert np.allclose(sw.rotation, np.eye(3), atol=1e-12)  # flat
    pelvis = "link5" if name.endswith("14") else "link8"
    assert np.allclose(X[pelvis].rotation, R0, atol=1e-12)  # upright
    assert X[pelvis].translation[0] == pytest.approx(shift * step, abs=1e-12)
    knees = [q[b.index("stance_knee")], q[b.index("swing_knee")]]
    assert min(knees) >= 0  # knees bend forward, never backwards
    if clearance == 0:
        poly = b.support_polygon(q, mode="double")  # the configuration places the swing sole
        assert b.zmp(q, support=poly).inside == poly.contains(b.com(q))[0]


def test_too_long_a_step():
    with pytest.raises(InfeasibleError, match="longer than the legs"):
        step_posture(load_biped("vukobratovic14"), 2.0)


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_planted_accelerations_keep_the_swing_sole_still(name):
    import pinocchio as pin

    from screwzmp.models.postures import planted_accelerations

    b = load_biped(name)
    rng = np.random.default_rng(4)
    q = step_posture(b, 0.35, 0.4, 0.03)
    v = np.zeros(b.n)
    a = rng.normal(0, 2.0, b.n)
    a[:2] = 0.0  # the unpowered foot-edge joints stay at rest in double support
    if name.endswith("14"):  # its legs are sagittal: only the trunk and the stance ankle move freely
        keep = [b.index(r) for r in ("stance_ankle", "trunk_sagittal", "trunk_frontal")]
        a = np.where(np.isin(np.arange(b.n), keep) | (np.arange(b.n) >= 10), a, 0.0)
    a2 = planted_accelerations(b, q, a, v)
    m, d = b.model, b.model.createData()
    pin.forwardKinematics(m, d, b.to_pin(q), b.to_pin(v), b.to_pin(a2))
    pin.updateFramePlacements(m, d)
    acc = pin.getFrameAcceleration(m, d, m.getFrameId("swing_sole"), pin.ReferenceFrame.LOCAL).vector
    assert np.abs(acc).max() < 1e-9
    kept = [b.index(r) for r in ("trunk_sagittal", "trunk_frontal")]
    assert np.allclose(a2[kept], a[kept])
    with pytest.raises(InfeasibleError, match="planted"):
        planted_accelerations(b, q, a, v, free=["trunk_sagittal"])
