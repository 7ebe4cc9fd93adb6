"""Lesson 10 in Chromium: the walk replays (play moves the time and the scene follows), the ZMP
marker in the 3D scene sits where the library puts it (between the two CoPs in double support),
and the robot lab shows an imaginary ZMP where the numbers say."""

import numpy as np
import pytest

from tests.helpers.browser import screenshot

pytestmark = pytest.mark.browser

SLUG = "10-a-real-walk"


def _seq(page, inst):
    return int(page.evaluate(f"() => Number(document.getElementById('widget-{inst}').dataset.updated || 0)"))


def _pick(page, inst, preset):
    seq = _seq(page, inst)
    page.select_option(f"#widget-{inst} .preset-select", preset)
    page.wait_for_function(f"(s) => Number(document.getElementById('widget-{inst}').dataset.updated || 0) > s",
                           arg=seq, timeout=60000)
    page.wait_for_timeout(800)


def _node(page, inst, path):
    """World position and visibility of a node of the widget's meshcat scene, as drawn."""
    return page.evaluate(
        """([inst, path]) => {
            const v = document.getElementById('widget-' + inst)._view.viewer;
            const n = v.scene_tree.find(path.split('/'));
            if (!n || !n.object) return null;
            n.object.updateWorldMatrix(true, false);
            const e = n.object.matrixWorld.elements;
            let vis = true;
            for (let o = n.object; o; o = o.parent) vis = vis && o.visible;
            // three.js is y-up: the world (x, y, z) of meshcat's z-up tree is (x, −z3, y3)
            return {p: [e[12], -e[14], e[13]], visible: vis};
        }""",
        [inst, path],
    )


def test_walk_replay_and_robot(page):
    from screwzmp.gaitlab import BUNDLED_C3D, read_c3d, trial_reactions, whole_body_zmp

    page.set_default_timeout(120000)
    page.goto(f"/lessons/{SLUG}")
    page.wait_for_selector('[data-instance="walk"][data-updated]', timeout=120000)
    _pick(page, "walk", "double")
    t = float(page.locator('#widget-walk [data-control="t"] input[type=range]').input_value())
    trial = read_c3d(BUNDLED_C3D["Gait"])
    rs = trial_reactions(trial)
    body = whole_body_zmp(rs)
    i = int(round(t * 1000))
    assert body.double_support[i]
    z = _node(page, "walk", "meshcat/walk/zmp/sphere")
    assert z is not None and z["visible"]
    np.testing.assert_allclose(z["p"][:2], body.zmp[i, :2], atol=1e-4)
    for k in (0, 1):
        c = _node(page, "walk", f"meshcat/walk/cop/p{k}/sphere")
        assert c["visible"]
        np.testing.assert_allclose(c["p"][:2], rs[k].cop[i, :2], atol=1e-4)
    assert "double support" in page.locator("#widget-walk .widget-status").inner_text()
    # the page started in single support (plate 1 unloaded): the numbers plate 1 gained since
    # are in their place, not appended at the end
    order = page.evaluate("() => [...document.querySelectorAll('#widget-walk .widget-numbers > [data-number]')]"
                          ".map(e => e.dataset.number)")
    assert order == ["time", "zmp", "fz1", "cop1", "tn1", "tilt1", "fz2", "cop2", "tn2", "tilt2"], order
    screenshot(page, f"lesson-{SLUG}-double")
    # play: the time advances by itself and the scene is redrawn
    seq = _seq(page, "walk")
    page.click("#widget-walk .replay-play")
    page.wait_for_timeout(2500)
    page.click("#widget-walk .replay-play")
    t2 = float(page.locator('#widget-walk [data-control="t"] input[type=range]').input_value())
    assert t2 > t + 0.1 and _seq(page, "walk") > seq + 1
    page.wait_for_timeout(1500)
    # the robot: on one foot, an imaginary ZMP drawn where the numbers put it
    page.locator("#widget-robot").scroll_into_view_if_needed()
    page.wait_for_selector('[data-instance="robot"][data-updated]', timeout=120000)
    _pick(page, "robot", "one_foot")
    assert "imaginary ZMP" in page.locator("#widget-robot .widget-status").inner_text()
    iz = _node(page, "robot", "meshcat/analysis/izmp/sphere")
    zm = _node(page, "robot", "meshcat/analysis/zmp/sphere")
    assert iz["visible"] and not zm["visible"]
    from app.widgets import get_widget
    from app.widgets.humanoid_lab import _state
    from screwzmp.humanoids import load_humanoid

    h = load_humanoid("talos")
    w = get_widget("humanoid_lab")
    q, v, a = _state(h, w.validate({"one_foot": True}, {}))
    np.testing.assert_allclose(iz["p"][:2], h.zmp(q).zmp[:2], atol=1e-4)
    screenshot(page, f"lesson-{SLUG}-robot")
    assert page.console_errors == []
