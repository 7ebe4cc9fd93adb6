"""Glyphs of wrenches and screws (seed 001 Figs. 1-3): the drawn geometry carries the numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest
import umsgpack
from hypothesis import example, given, settings
from hypothesis import strategies as st

from screwzmp import scenes
from screwzmp.errors import InvalidInputError
from screwzmp.geometry import Screw, Wrench
from tests.helpers.scenes import transforms, visibility

vec = st.lists(st.floats(-50, 50, allow_nan=False, allow_infinity=False), min_size=3, max_size=3)
scales = st.builds(scenes.Scale, newton=st.floats(0.001, 0.1), newton_metre=st.floats(0.01, 1.0),
                   width=st.floats(0.002, 0.05))


def _dist_to_line(p, point, direction):
    d = direction / np.linalg.norm(direction)
    v = p - point
    return np.linalg.norm(v - (v @ d) * d)


@settings(deadline=None, max_examples=60)
@given(f=vec, m=vec, scale=scales, near=vec)
def test_layout_carries_force_moment_and_axis(f, m, scale, near):
    f, m, near = np.array(f), np.array(m), np.array(near)
    if np.linalg.norm(f) < 1e-3:
        return
    w = Wrench(f, m)
    lay = scenes.wrench_layout(w, scale, near)
    s = w.screw()
    # the arrow lies on the screw axis and is |f| long at the scale, along f
    assert _dist_to_line(lay.anchor, s.r, s.omega) < 1e-9 * (1 + np.linalg.norm(lay.anchor))
    assert _dist_to_line(lay.tip, s.r, s.omega) < 1e-8 * (1 + np.linalg.norm(lay.tip))
    np.testing.assert_allclose(lay.tip - lay.anchor, scale.newton * f, atol=1e-12)
    # the anchor is the axis point nearest to `near`
    assert abs((near - lay.anchor) @ s.omega) < 1e-8 * (1 + np.linalg.norm(near))
    # the discs are on the axis, |m_axis| apart at the scale, from large to small along m_axis
    m_axis = (f @ m) / (f @ f) * f
    d = lay.disc_small - lay.disc_large
    assert math.isclose(np.linalg.norm(d), scale.newton_metre * np.linalg.norm(m_axis),
                        rel_tol=1e-9, abs_tol=1e-12)
    if np.linalg.norm(m_axis) > 1e-9:
        assert d @ m_axis > 0
    for p in (lay.disc_large, lay.disc_small):
        assert _dist_to_line(p, s.r, s.omega) < 1e-8 * (1 + np.linalg.norm(p))
    assert math.isclose(lay.pitch, w.pitch, rel_tol=1e-12, abs_tol=1e-15)


@settings(deadline=None, max_examples=30)
@given(f=vec, m=vec, scale=scales)
@example(f=[0.0, 8.0, 0.0], m=[0.0, 5.960464477539063e-08, 0.0],
         scale=scenes.Scale(newton=0.0625, newton_metre=0.7809116893248524, width=0.03125))
def test_glyph_commands_place_the_parts_of_the_layout(f, m, scale):
    f, m = np.array(f), np.array(m)
    if np.linalg.norm(f) < 1e-3:
        return
    w = Wrench(f, m)
    lay = scenes.wrench_layout(w, scale)
    cmds = scenes.wrench_glyph("w", w, scale)
    T = transforms(cmds)
    vis = visibility(cmds)
    for name, c in (("disc_large", lay.disc_large), ("disc_small", lay.disc_small)):
        if vis[f"/meshcat/w/{name}"]:
            np.testing.assert_allclose(T[f"/meshcat/w/{name}"][:3, 3], c, atol=1e-9)
            # the disc's own axis (local y) is the screw axis
            y = T[f"/meshcat/w/{name}"][:3, 1]
            assert abs(abs(y @ lay.direction) - 1) < 1e-9 and abs(np.linalg.norm(y) - 1) < 1e-12
    if vis["/meshcat/w/disc_large"]:
        drawn = np.linalg.norm(T["/meshcat/w/disc_small"][:3, 3] - T["/meshcat/w/disc_large"][:3, 3])
        # absolute slack for a nearly pure force: the discs are then nanometres apart, and the
        # difference of two positions of ~0.1 m carries ~1e-17 m of round-off (as in the layout test)
        assert math.isclose(drawn, scale.newton_metre * abs(w.pitch) * np.linalg.norm(f), rel_tol=1e-9,
                            abs_tol=1e-12)
    # the head's tip is the layout's tip: centre + half its (scaled) height along its y axis
    H = T["/meshcat/w/head"]
    tip = H[:3, 3] + 0.5 * H[:3, 1]
    np.testing.assert_allclose(tip, lay.tip, atol=1e-9)
    # the drawn axis contains the anchor and runs along the screw axis
    A = T["/meshcat/w/axis"]
    assert _dist_to_line(lay.anchor, A[:3, 3], A[:3, 1]) < 1e-9 * (1 + np.linalg.norm(lay.anchor))


def test_seed_fig2_numbers():
    """Seed 001 Fig. 2: |F| = 35 N, |M| = 2.4 Nm, lambda = -0.07 m (the seed rounds -0.0686)."""
    s = scenes.Scale(newton=0.02, newton_metre=0.25)
    w = Wrench([0, 0, 35.0], [0, 0, -2.4])
    lay = scenes.wrench_layout(w, s)
    assert math.isclose(lay.pitch, -2.4 / 35, rel_tol=1e-12) and round(lay.pitch, 2) == -0.07
    assert math.isclose(np.linalg.norm(lay.tip - lay.anchor), 0.7)
    assert math.isclose(np.linalg.norm(lay.disc_small - lay.disc_large), 0.6)
    assert (lay.disc_small - lay.disc_large)[2] < 0  # large -> small: against the force


def test_pure_force_and_pure_moment_show_only_their_parts():
    s = scenes.Scale()
    vf = visibility(scenes.pure_force_glyph("f", [0, 10, 0], [1, 0, 0], s))
    assert vf["/meshcat/f/shaft"] and vf["/meshcat/f/head"]
    assert not vf["/meshcat/f/disc_large"] and not vf["/meshcat/f/disc_small"]
    cm = scenes.pure_moment_glyph("m", [0, 0, 3.0], [0.2, 0.1, 0], s)
    vm, T = visibility(cm), transforms(cm)
    assert not vm["/meshcat/m/shaft"] and not vm["/meshcat/m/head"]
    assert vm["/meshcat/m/disc_large"] and vm["/meshcat/m/disc_small"]
    d = T["/meshcat/m/disc_small"][:3, 3] - T["/meshcat/m/disc_large"][:3, 3]
    np.testing.assert_allclose(d, [0, 0, 0.3], atol=1e-12)  # 3 Nm at 0.1 m/Nm, along +z
    np.testing.assert_allclose((T["/meshcat/m/disc_small"][:3, 3] + T["/meshcat/m/disc_large"][:3, 3]) / 2,
                               [0.2, 0.1, 0], atol=1e-12)
    vz = visibility(scenes.wrench_glyph("z", Wrench(np.zeros(3), np.zeros(3))))
    assert not any(vz.values())


def test_screw_glyph_ticks_are_the_pitch_apart():
    s = scenes.Scale(width=0.01)
    for lam in (0.07, -0.07, 0.5):
        cmds = scenes.screw_glyph("s", Screw([0, 1, 0], [0.3, 0, 0], lam), s)
        T, vis = transforms(cmds), visibility(cmds)
        assert vis["/meshcat/s/tick_large"] and vis["/meshcat/s/tick_small"]
        d = T["/meshcat/s/tick_small"][:3, 3] - T["/meshcat/s/tick_large"][:3, 3]
        np.testing.assert_allclose(d, [0, lam, 0], atol=1e-12)
    vis = visibility(scenes.screw_glyph("s", Screw.pure_moment([0, 0, 1]), s))
    assert not vis["/meshcat/s/tick_large"]


def test_commands_pack_and_are_deterministic():
    w = Wrench([1, 2, 30], [0.3, -0.2, 1.0])
    a = [umsgpack.packb(c.lower()) for c in scenes.wrench_glyph("w", w)]
    b = [umsgpack.packb(c.lower()) for c in scenes.wrench_glyph("w", w)]
    assert a == b
    other = [umsgpack.packb(c.lower()) for c in scenes.wrench_glyph("other", w)]
    assert set(a).isdisjoint(other)  # the path is in every command (and in the uuids)


def test_paths_and_bad_input():
    assert scenes.node("a/b").lower() == "/meshcat/a/b"
    assert scenes.node("/Grid").lower() == "/Grid"
    with pytest.raises(InvalidInputError):
        scenes.node("")
    with pytest.raises(InvalidInputError):
        scenes.wrench_glyph("w", ([0, 0, float("nan")], [0, 0, 0]))
    with pytest.raises(InvalidInputError):
        scenes.wrench_glyph("w", "not a wrench")
    with pytest.raises(InvalidInputError):
        scenes.Scale(newton=-1)
    with pytest.raises(InvalidInputError):
        scenes.wrench_layout(Wrench([0, 0, 1]), discs="elsewhere")


def test_arrow_and_reference_scale():
    T = transforms(scenes.arrow_glyph("a", [1, 0, 0], [0, 0.5, 0], width=0.02))
    H = T["/meshcat/a/head"]
    np.testing.assert_allclose(H[:3, 3] + 0.5 * H[:3, 1], [1, 0.5, 0], atol=1e-12)
    s = scenes.Scale(newton=0.02, newton_metre=0.25)
    assert scenes.reference_values(s, 0.2) == (0.2, 10.0, 0.5)
    cmds = scenes.reference_scale("ref", s, origin=[0, 0, 0], length=0.2)
    T = transforms(cmds)
    head = T["/meshcat/ref/newton/head"]
    np.testing.assert_allclose(head[:3, 3] + 0.5 * head[:3, 1], [0.2, 0, T["/meshcat/ref/newton/head"][2, 3]],
                               atol=1e-12)  # 10 N at 0.02 m/N = 0.2 m along x
    d = T["/meshcat/ref/newton_metre/disc_small"][:3, 3] - T["/meshcat/ref/newton_metre/disc_large"][:3, 3]
    np.testing.assert_allclose(d, [0.125, 0, 0], atol=1e-12)  # 0.5 Nm at 0.25 m/Nm
    texts = [c.lower()["value"] for c in cmds if c.lower().get("property") == "label"]
    assert texts == ["0.2 m", "10 N", "0.5 Nm"]
    assert scenes.nice_number(0.3) == 0.2 and scenes.nice_number(7) == 5 and scenes.nice_number(1) == 1
