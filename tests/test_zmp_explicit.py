"""Eq. 15 itself (seed 001 §VI-A) on hand-checked numbers, and input validation."""

import numpy as np
import pytest

from screwzmp.errors import InvalidInputError
from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import explicit_zmp, explicit_zmp_many


def test_eq15_on_a_horizontal_ground():
    # z = (−m_y/f_z, m_x/f_z, 0)
    w = Wrench([3, -2, 100], [5, -8, 1])
    assert explicit_zmp(w) == pytest.approx([0.08, 0.05, 0.0])


def test_eq15_on_a_tilted_ground_in_its_own_frame():
    # ground tilted 30° about x through (0, 0, 0.2): in its frame the force is (0, 0, 100) at (0.1, 0, 0)
    a = np.radians(30)
    R = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    g = Plane([0, 0, 0.2], R[:, 2])
    p = np.array([0, 0, 0.2]) + R @ np.array([0.1, 0.0, 0.0])
    f = R @ np.array([5.0, 0, 100])
    w = Wrench(f, np.cross(p, f) + 2.0 * R[:, 2])  # plus a moment normal to the ground
    assert explicit_zmp(w, g) == pytest.approx(p)
    assert explicit_zmp_many(f[None], w.moment[None], g)[0] == pytest.approx(p)


@pytest.mark.parametrize(
    "forces, moments",
    [([[0, 0, 1]], [[0, 0]]), ([[0, 0, np.nan]], [[0, 0, 0]]), ([0, 0, 1], [0, 0, 0]), ([[0, 0, 1]] * 2, [[0, 0,
                                                                                                           0]] * 3)],
)
def test_bad_batch_input(forces, moments):
    with pytest.raises(InvalidInputError):
        explicit_zmp_many(forces, moments)
