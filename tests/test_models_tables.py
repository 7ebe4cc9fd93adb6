"""The seed tables as data: the reading of DESIGN.md ("Reading the seed tables") holds."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.errors import ModelError
from screwzmp.models.tables import R0, read_table

NAMES = ("vukobratovic14", "vukobratovic20")


@pytest.mark.parametrize("name", NAMES)
def test_total_mass_is_70_53_kg(name):
    assert read_table(name).total_mass == pytest.approx(70.53, abs=1e-9)


def test_table_27_1_reference_heights_and_mirror():
    t = read_table("vukobratovic14")
    j, c = t.reference_geometry()
    z = j[:, 2]
    # joint 1 at the origin; the massless link 1 adds 0.0002 m: ankle 0.1002, knee 0.5202, hip 0.9602
    assert np.allclose(j[0], 0.0)
    assert z[2] == pytest.approx(0.10, abs=5e-4) and z[2] == pytest.approx(0.1002, abs=1e-12)
    assert z[3] == pytest.approx(0.52, abs=5e-4) and z[3] == pytest.approx(0.5202, abs=1e-12)
    assert z[4] == pytest.approx(0.96, abs=5e-4) and z[4] == pytest.approx(0.9602, abs=1e-12)
    # the swing leg mirrors the stance leg through the pelvis: same heights, y mirrored about C_5
    pelvis_y = c[4, 1]
    for stance, swing in ((5, 6), (4, 7), (3, 8)):
        assert j[swing - 1, 2] == pytest.approx(j[stance - 1, 2], abs=1e-12)
        assert j[swing - 1, 1] - pelvis_y == pytest.approx(-(j[stance - 1, 1] - pelvis_y), abs=1e-12)
    assert j[4, 1] - pelvis_y == pytest.approx(-0.135) and j[5, 1] - pelvis_y == pytest.approx(0.135)
    # feet: mass centres 0.0302 m above the ground, on the vertical of their ankles
    assert c[1] == pytest.approx([0, 0, 0.0302]) and c[7] == pytest.approx([0, 0.27, 0.0302])
    # every link of the upright figure lies above the ground, the head end highest
    assert np.all(j[:, 2] >= 0) and np.argmax(c[:, 2]) == 9


def test_table_27_2_reference_heights():
    t = read_table("vukobratovic20")
    j, c = t.reference_geometry()
    assert j[3, 2] == pytest.approx(0.10, abs=5e-4)   # stance ankle (3-4)
    assert j[4, 2] == pytest.approx(0.52, abs=5e-4)   # stance knee
    assert j[5, 2] == pytest.approx(0.96, abs=1e-3)   # stance hip (6-8)
    assert j[11, 2] == pytest.approx(0.52, abs=5e-4)  # swing knee
    pelvis_y = c[7, 1]
    assert j[7, 1] - pelvis_y == pytest.approx(-0.135) and j[8, 1] - pelvis_y == pytest.approx(0.135)


def test_link_frames_point_down():
    # z down, x forward: R0 is the half-turn about x
    assert np.allclose(R0, [[1, 0, 0], [0, -1, 0], [0, 0, -1]])
    assert np.allclose(R0 @ R0.T, np.eye(3)) and np.linalg.det(R0) == pytest.approx(1.0)


def test_ms_topology_as_printed():
    t = read_table("vukobratovic14")
    assert t.ms == ((1, 2, 3, 4, 5, 6, 7, 8), (1, 2, 3, 4, 5, 9, 10, 11, 12), (1, 2, 3, 4, 5, 9, 10, 13, 14))
    assert t.series_from_tree() == t.ms
    # branching links 5 and 10 (section 27.2.4)
    assert [lk.id for lk in t.links if len(lk.children) > 1] == [5, 10]
    t20 = read_table("vukobratovic20")
    assert t20.series_from_tree() == t20.ms
    assert [lk.id for lk in t20.links if len(lk.children) > 1] == [8, 16]


def test_fictitious_links_of_table_27_2():
    t = read_table("vukobratovic20")
    fict = [lk.id for lk in t.links if lk.fictitious]
    assert fict == [1, 3, 6, 7, 9, 10, 13, 15]
    for i in fict:
        lk = t.link(i)
        assert lk.mass == 0.0 and not np.any(lk.J)
        assert all(np.linalg.norm(r) == pytest.approx(1e-4) for r in lk.r.values())
    # multi-DOF joints: ankle 3-4, hips 6-8 and 9-11, swing ankle 13-14, trunk 15-16
    assert np.allclose(R0 @ t.link(3).axis, [1, 0, 0]) and np.allclose(R0 @ t.link(4).axis, [0, -1, 0])
    assert np.allclose(R0 @ t.link(15).axis, [0, -1, 0]) and np.allclose(R0 @ t.link(16).axis, [1, 0, 0])
    hip = np.array([R0 @ t.link(k).axis for k in (6, 7, 8)])
    assert abs(np.linalg.det(hip)) == pytest.approx(1.0)  # three independent hip axes
    assert t.link(7).axis_as_printed is not None and np.allclose(t.link(7).axis_as_printed, [1, 0, 0])


def test_mirror_rule_of_table_27_2_axes():
    """Stance joint k <-> swing joint 17-k: x and z axes keep their sign, y axes flip."""
    t = read_table("vukobratovic20")
    flip = np.array([1.0, -1.0, 1.0])
    for k in range(3, 9):
        assert np.allclose(t.link(17 - k).axis, flip * t.link(k).axis), k


def test_sole_in_one_place():
    s = read_table("vukobratovic14").sole
    assert (s.length, s.width) == (0.24, 0.10)
    assert read_table("vukobratovic20").sole == s
    c = s.corners()
    assert c[:, 0].min() == pytest.approx(-s.heel) and c[:, 0].max() == pytest.approx(s.length - s.heel)


def test_unknown_table():
    with pytest.raises(ModelError, match="no biped model"):
        read_table("asimo")
