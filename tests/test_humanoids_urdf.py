"""Any humanoid URDF (issue 14): :func:`screwzmp.humanoids.load_urdf_humanoid` on a URDF that is not
in the library's list — example-robot-data's Romeo by its path, and a small biped written here with
its meshes beside it (relative and ``package://`` paths) — gives the same analysis as Talos: two
routes to the ground wrench, the support polygon from the feet's collision geometry, the ZMP / CoP /
imaginary ZMP and the margin, in double and single support, and a posed 3D view."""

from __future__ import annotations

import pathlib

import numpy as np
import pinocchio as pin
import pytest

from screwzmp.errors import InvalidInputError, ModelError
from screwzmp.humanoids import load_urdf_humanoid, robots_dir
from screwzmp.humanoids.postures import lean, one_foot, squat
from screwzmp.models import push

FOOT = (0.22, 0.10, 0.03)  # the little biped's foot boxes (m)


def _biped_urdf(folder: pathlib.Path) -> pathlib.Path:
    """A 7-link biped: pelvis, per leg thigh (hip pitch), shank (knee), foot (ankle pitch) whose
    collision box has its bottom face 0.7 m below the hips; a fixed ``*_sole`` link on that face.
    The pelvis is drawn with a mesh by a relative path, the feet with one by ``package://``."""
    import trimesh

    pkg = folder / "little_biped"
    (pkg / "meshes").mkdir(parents=True)
    trimesh.creation.box(extents=(0.2, 0.3, 0.15)).export(pkg / "meshes" / "pelvis.stl")
    trimesh.creation.box(extents=FOOT).export(pkg / "meshes" / "foot.stl")
    (pkg / "urdf").mkdir()

    def inertial(m, z=0.0):
        return (f'<inertial><origin xyz="0 0 {z}"/><mass value="{m}"/>'
                f'<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>')

    def joint(name, parent, child_, xyz, lo, hi):
        return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child_}"/>'
                f'<origin xyz="{xyz}"/><axis xyz="0 1 0"/>'
                f'<limit lower="{lo}" upper="{hi}" effort="100" velocity="5"/></joint>')

    links = [f'<link name="pelvis">{inertial(10.0)}<visual><geometry><mesh filename="../meshes/pelvis.stl"/>'
             '</geometry></visual></link>']
    for side, y in (("left", 0.1), ("right", -0.1)):
        s = side[0]
        links += [
            f'<link name="{s}_thigh">{inertial(3.0, -0.17)}</link>',
            f'<link name="{s}_shank">{inertial(2.0, -0.17)}</link>',
            f'<link name="{s}_foot">{inertial(1.0, -0.03)}'
            f'<visual><origin xyz="0.04 0 -0.045"/><geometry><mesh filename="package://little_biped/meshes/foot.stl"/>'
            f'</geometry></visual><collision><origin xyz="0.04 0 -0.045"/><geometry><box size="{FOOT[0]} {FOOT[1]} '
            f'{FOOT[2]}"/></geometry></collision></link>',
            f'<link name="{s}_sole"/>',
            joint(f"{s}_hip", "pelvis", f"{s}_thigh", f"0 {y} 0", -1.5, 1.5),
            joint(f"{s}_knee", f"{s}_thigh", f"{s}_shank", "0 0 -0.34", 0, 2),
            joint(f"{s}_ankle", f"{s}_shank", f"{s}_foot", "0 0 -0.3", -1, 1),
            f'<joint name="{s}_sole_joint" type="fixed"><parent link="{s}_foot"/><child link="{s}_sole"/>'
            f'<origin xyz="0 0 -0.06"/></joint>',
        ]
    path = pkg / "urdf" / "little_biped.urdf"
    path.write_text('<?xml version="1.0"?>\n<robot name="little_biped">\n' + "\n".join(links) + "\n</robot>\n")
    return path


@pytest.fixture(scope="module")
def little(tmp_path_factory):
    path = _biped_urdf(tmp_path_factory.mktemp("urdf"))
    return load_urdf_humanoid(path, "l_sole", "r_sole", name="little",
                              pitch_joints={s: (f"{s[0]}_hip", f"{s[0]}_knee", f"{s[0]}_ankle")
                                            for s in ("left", "right")})


@pytest.fixture(scope="module")
def romeo():
    root = robots_dir()
    return load_urdf_humanoid(root / "romeo_description/urdf/romeo.urdf", "l_sole", "r_sole",
                              srdf=root / "romeo_description/srdf/romeo.srdf", posture="half_sitting")


def test_little_biped_model_and_soles(little):
    assert little.model.joints[1].shortname() == "JointModelFreeFlyer"
    assert little.nq == 7 + 6 and little.total_mass == pytest.approx(22.0)
    assert little.foot_links == {"left": "l_foot", "right": "r_foot"}  # found above the sole frames
    for side in ("left", "right"):
        P = little.sole_patches[side]
        # the box's bottom face, in the sole frame (its origin 1.5 cm in front of the box's middle)
        np.testing.assert_allclose(np.ptp(P[:, :2], axis=0), FOOT[:2], atol=1e-12)
        np.testing.assert_allclose(P[:, 2], 0.0, atol=1e-12)
        np.testing.assert_allclose(P[:, :2].mean(axis=0), [0.04, 0.0], atol=1e-12)
    assert little.soles_on_ground(little.reference, tol=1e-9) == {"left": True, "right": True}
    poly = little.support_polygon(little.reference)
    assert poly.mode == "double" and poly.area == pytest.approx(FOOT[0] * (0.2 + FOOT[1]))


def test_little_biped_zmp_routes_support(little):
    q = little.reference
    r = little.zmp(q)
    np.testing.assert_allclose(r.zmp[:2], little.com(q)[:2], atol=1e-12)  # standing still
    assert r.inside and r.normal_force == pytest.approx(22.0 * 9.81)
    rng = np.random.default_rng(3)
    v, a = rng.normal(size=little.nv), rng.normal(size=little.nv)
    w1, w2 = little.ground_wrench(q, v, a), little.ground_wrench_centroidal(q, v, a)
    np.testing.assert_allclose(w1.plucker(), w2.plucker(), atol=1e-10 * np.abs(w2.plucker()).max())
    # lean far forward: the ZMP leaves the polygon (an imaginary ZMP, the CoP on the toe edge)
    far = little.zmp(lean(little, 0.35))
    assert not far.inside and far.izmp and far.margin < 0
    assert far.cop[0] == pytest.approx(float(poly_front(little)), abs=1e-9)
    # on one foot: single support on the left sole
    q1 = one_foot(little, 0.5)
    assert little.soles_on_ground(q1) == {"left": True, "right": False}
    r1 = little.zmp(q1)
    assert r1.support.mode == "single" and not r1.inside  # the CoM is between the feet
    # a push at the pelvis moves the ZMP by F h / (m g)
    p = little.frame_placement(q, "pelvis").translation
    rp = little.zmp(q, external=[push("pelvis", [20.0, 0, 0], p)])
    assert rp.zmp[0] - r.zmp[0] == pytest.approx(20.0 * p[2] / (22.0 * 9.81), rel=1e-9)
    assert little.soles_on_ground(squat(little, 0.5), tol=1e-6) == {"left": True, "right": True}


def poly_front(h):
    return h.support_polygon(h.reference).vertices[:, 0].max()


def test_little_biped_posed_in_3d(little):
    """The view reads the meshes by their relative and package:// paths (resolved in a copy)."""
    from screwzmp.scenes.humanoid import humanoid, humanoid_zmp_scene

    text = little.urdf_path.read_text()
    assert "package://" not in text and "../meshes" not in text
    cmds = humanoid("robot", little, lean(little, 0.1)) + humanoid_zmp_scene(
        "analysis", little, little.reference, little.zmp(little.reference))
    paths = {c.path.lower() for c in cmds}
    assert "/meshcat/robot/pelvis/v0" in paths and "/meshcat/robot/l_foot/v0" in paths
    assert "/meshcat/analysis/zmp/sphere" in paths


def test_romeo_by_its_path(romeo):
    """example-robot-data's Romeo, not in the library's list: sole frames of its URDF, collision
    meshes of its ankle links, SRDF half-sitting posture."""
    assert romeo.foot_links == {"left": "l_ankle", "right": "r_ankle"}
    assert romeo.total_mass == pytest.approx(40.5, abs=0.1)
    for side in ("left", "right"):
        P = romeo.sole_patches[side]
        x, y = np.ptp(P[:, 0]), np.ptp(P[:, 1])
        assert 0.15 < x < 0.25 and 0.08 < y < 0.16
    assert romeo.soles_on_ground(romeo.reference, tol=1e-3) == {"left": True, "right": True}
    r = romeo.zmp(romeo.reference)
    assert r.support.mode == "double" and r.inside and r.margin > 0.05
    np.testing.assert_allclose(r.zmp[:2], romeo.com(romeo.reference)[:2], atol=1e-12)
    q = pin.randomConfiguration(romeo.model, np.maximum(romeo.model.lowerPositionLimit, -3),
                                np.minimum(romeo.model.upperPositionLimit, 3))
    v = np.random.default_rng(0).normal(size=romeo.nv)
    w1, w2 = romeo.ground_wrench(q, v, v), romeo.ground_wrench_centroidal(q, v, v)
    np.testing.assert_allclose(w1.plucker(), w2.plucker(), atol=1e-10 * np.abs(w2.plucker()).max())


def test_errors(tmp_path, little):
    with pytest.raises(ModelError, match="missing"):
        load_urdf_humanoid(tmp_path / "nope.urdf", "l", "r")
    with pytest.raises(ModelError, match="no sole frame"):
        load_urdf_humanoid(little.source_urdf, "left_heel", "r_sole")
    with pytest.raises(InvalidInputError, match="posture"):
        load_urdf_humanoid(little.source_urdf, "l_sole", "r_sole", srdf=tmp_path / "x.srdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint")
    with pytest.raises(ModelError):
        load_urdf_humanoid(bad, "a", "a")
    with pytest.raises(ModelError, match="postures|hips"):
        lean(load_urdf_humanoid(little.source_urdf, "l_sole", "r_sole"), 0.1)
