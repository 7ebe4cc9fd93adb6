"""Several steps in a row (screwzmp.synthesis.walk): world placement of the mirrored half-steps,
continuity of the feet, the ZMP and the joint motion across the swaps."""

import numpy as np
import pytest

from screwzmp.errors import InvalidInputError
from screwzmp.models import load_biped
from screwzmp.synthesis import synthesize, walk


@pytest.fixture(scope="module")
def res():
    b = load_biped("vukobratovic14")
    return b, synthesize(b, "V", step_length=0.4, double_support_fraction=0.2, rate=50)


def test_whole_cycle_phases_and_feet(res):
    b, r = res
    w = walk(r, 4)
    n = len(r.t)
    assert len(w.t) == 4 * (n - 1) + 1 and np.all(np.diff(w.t) > 0)
    # SS, DS, SS on the other leg, DS, ...
    runs = [w.phase[0]] + [p for p0, p in zip(w.phase[:-1], w.phase[1:]) if p != p0]
    assert runs == ["single", "double"] * 4
    assert list(np.unique(w.stance_side[w.step == 1])) == ["left"]
    # the swing sole lands where the next half-step's stance foot is
    for k in range(3):
        last = np.flatnonzero(w.step == k)[-1]
        q_end = r.q[-1]
        sole = b.link_placements(q_end)["swing_sole"].translation
        world = w.to_world(np.array([sole]).repeat(len(w.t), 0))[last]
        nxt = w.stance_foot[last + 1]
        cx = 0.5 * (b.sole["toe"] - b.sole["heel"])
        assert np.allclose(world[:2], nxt + [cx, 0.0], atol=1e-9)


def test_zmp_and_hip_continuous_across_swaps(res):
    _, r = res
    w = walk(r, 3)
    dt = np.diff(w.t)
    dz = np.linalg.norm(np.diff(w.zmp_reference[:, :2], axis=0), axis=1)
    # no jump: at most the smooth transfer's peak rate (1.5 × mean) over one sample
    span = np.linalg.norm(r.law.p_next - r.law.p_end)
    assert np.max(dz) <= 1.5 * span / (0.15 * 50) + 1e-9
    vh = np.linalg.norm(np.diff(w.hip, axis=0), axis=1) / dt
    assert np.max(vh) < 1.0 and np.min(np.diff(w.hip[:, 0])) > 0  # the hip always moves on
    assert np.isclose(w.zmp_reference[-1, 0], 3 * 0.4 + r.zmp_reference[0, 0])


def test_steps_bounds(res):
    with pytest.raises(InvalidInputError, match="steps"):
        walk(res[1], 0)
