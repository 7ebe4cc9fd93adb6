"""Ground plane, support polygon, markers: drawn where the geometry says."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp import scenes
from screwzmp.errors import InvalidInputError
from screwzmp.geometry import Plane
from tests.helpers.scenes import transforms, visibility

unit = st.lists(st.floats(-1, 1, allow_nan=False), min_size=3, max_size=3).filter(
    lambda v: np.linalg.norm(v) > 0.1)
pt = st.lists(st.floats(-2, 2, allow_nan=False), min_size=3, max_size=3)


@settings(deadline=None, max_examples=40)
@given(n=unit, p=pt, size=st.floats(0.1, 5))
def test_plane_glyph_normal_and_top_face_are_the_planes(n, p, size):
    pl = Plane(p, n)
    T = transforms(scenes.ground_plane("g", pl, size=size, thickness=0.004, normal_arrow=0.2))
    S = T["/meshcat/g/slab"]
    R = S[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(R[:, 2], pl.normal, atol=1e-12)  # the glyph's normal
    top = S[:3, 3] + 0.002 * R[:, 2]  # the slab's top face centre
    assert abs(pl.signed_distance(top)) < 1e-12
    # the normal arrow starts on the plane and points along the normal
    H = T["/meshcat/g/normal/head"]
    tip = H[:3, 3] + 0.5 * H[:3, 1]
    np.testing.assert_allclose(tip - S[:3, 3] - 0.002 * R[:, 2], 0.2 * pl.normal, atol=1e-9)


def test_plane_centre_is_projected():
    pl = Plane([0, 0, 1], [0, 0, 1])
    T = transforms(scenes.ground_plane("g", pl, size=1, center=[0.3, 0.2, 5.0]))
    np.testing.assert_allclose(T["/meshcat/g/slab"][:3, 3] + [0, 0, 0.002], [0.3, 0.2, 1.0], atol=1e-12)


def _mesh_vertices(cmds, path):
    for c in cmds:
        d = c.lower()
        if d["type"] == "set_object" and d["path"] == path:
            geo = d["object"]["geometries"][0]
            arr = geo["data"]["attributes"]["position"]["array"]
            return np.frombuffer(arr.data, dtype=np.float32).reshape(-1, 3)
    raise KeyError(path)


def test_support_polygon_lies_on_its_ground():
    verts = np.array([[0.0, 0.0], [0.24, 0.0], [0.24, 0.1], [0.0, 0.1]])
    cmds = scenes.support_polygon("s", verts)
    v = _mesh_vertices(cmds, "/meshcat/s/fill")
    np.testing.assert_allclose(v[:, :2], verts, atol=1e-6)
    assert np.all((v[:, 2] > 0) & (v[:, 2] < 0.01))  # lifted a hair above z = 0
    # a tilted ground: (m, 3) points on it
    pl = Plane([0, 0, 0], [0.2, 0, 1])
    pts = np.array([pl.project(np.array([x, y, 0.0])) for x, y in verts])
    v = _mesh_vertices(scenes.support_polygon("s", pts, plane=pl), "/meshcat/s/fill")
    d = pl.signed_distance(v.astype(float))
    assert np.all((d > 0) & (d < 0.01))
    with pytest.raises(InvalidInputError):
        scenes.support_polygon("s", [[0, 0], [1, 1]])


def test_support_polygon_from_the_model():
    from screwzmp.models import load_biped

    b = load_biped("vukobratovic14")
    sp = b.support_polygon(b.neutral())
    v = _mesh_vertices(scenes.support_polygon("s", sp), "/meshcat/s/fill")
    np.testing.assert_allclose(v[:, :2], sp.vertices, atol=1e-6)


def test_markers_sit_on_the_ground_at_their_point():
    p = np.array([0.1, -0.05, 0.0])
    T = transforms(scenes.zmp_marker("z", p, radius=0.01))
    c = T["/meshcat/z/sphere"][:3, 3]
    np.testing.assert_allclose(c[:2], p[:2], atol=1e-12)
    assert 0.01 <= c[2] <= 0.012  # resting on the ground
    cmds = scenes.cop_marker("c", p, radius=0.02)
    T, vis = transforms(cmds), visibility(cmds)
    assert vis["/meshcat/c/disc"]
    np.testing.assert_allclose(T["/meshcat/c/disc"][:3, 3][:2], p[:2], atol=1e-12)
    vis = visibility(scenes.izmp_marker("i", p, visible=False))
    assert not vis["/meshcat/i/sphere"]
    line = scenes.polyline("traj", np.random.default_rng(0).normal(size=(20, 3)))
    assert line[0].lower()["object"]["object"]["type"] == "Line"
