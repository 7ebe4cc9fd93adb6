"""Lesson 9 in Chromium: both widgets draw; on our model the aggregation test of law 1 says NOT
PROVEN with cond(H_i) and the obstruction beside it, prints no β, and the 3D arrows point the
way the rows of G·V_o say (up: the row passes; down: it fails)."""

import pytest

from tests.helpers.browser import screenshot

pytestmark = pytest.mark.browser

SLUG = "09-is-it-stable"

_BOX = """([inst, path]) => {
  const el = document.querySelector(`[data-instance="${inst}"]`);
  const THREE = MeshCat.THREE, tree = el._view.viewer.scene_tree;
  const root = tree.find(["meshcat"]).object;
  root.updateWorldMatrix(true, true);
  const box = new THREE.Box3().setFromObject(tree.find(["meshcat", ...path]).object);
  box.applyMatrix4(new THREE.Matrix4().copy(root.matrixWorld).invert());
  return [box.min.x, box.min.y, box.min.z, box.max.x, box.max.y, box.max.z];
}"""


def _widget_shot(page, inst):
    """The whole page, and the widget alone (what a reviewer looks at)."""
    path = screenshot(page, f"lesson-{SLUG}-{inst}")
    page.locator(f'[data-instance="{inst}"]').screenshot(path=str(path.with_name(path.stem + "-widget.png")))


def _pick(page, inst, preset):
    seq = int(page.locator(f'[data-instance="{inst}"]').get_attribute("data-updated") or 0)
    page.locator(f'[data-instance="{inst}"] .preset-select').select_option(preset)
    page.wait_for_function(
        "([i, s]) => Number(document.querySelector(`[data-instance=\"${i}\"]`).dataset.updated || 0) > s",
        arg=[inst, seq], timeout=120000)


def test_lesson_9_model_law_1_not_proven_with_conditioning(page):
    page.goto(f"/lessons/{SLUG}", timeout=180000)  # the first lesson render warms every lesson
    for inst in ("region", "test"):
        page.wait_for_selector(f'[data-instance="{inst}"][data-updated]', timeout=120000)
    region_numbers = page.locator('[data-instance="region"] .widget-numbers').inner_text()
    assert "cond" in region_numbers and "rad/s" in region_numbers
    _widget_shot(page, "region")

    _pick(page, "test", "model1")
    status = page.locator('[data-instance="test"] .widget-status').inner_text()
    assert "NOT PROVEN" in status and "cond(H_i)" in status and "whatever H is chosen" in status
    assert "linearised closed loop is stable" in status
    numbers = page.locator('[data-instance="test"] .widget-numbers').inner_text()
    assert "no result" in numbers  # no β for a failed test
    page.wait_for_timeout(1500)  # let the scene apply
    s1 = page.evaluate(_BOX, ["test", ["rows", "beta1"]])
    s8 = page.evaluate(_BOX, ["test", ["rows", "beta8"]])
    knee = page.evaluate(_BOX, ["test", ["rows", "q5"]])
    ankle = page.evaluate(_BOX, ["test", ["rows", "q4"]])
    knee_z, ankle_z = (knee[2] + knee[5]) / 2, (ankle[2] + ankle[5]) / 2
    # S1's row passes: its arrow starts at the knee's height and points up
    assert s1[2] == pytest.approx(knee_z, abs=0.03) and s1[5] > knee_z + 0.05
    # S8*'s row fails by far: from the ankle's height, down, at the 400 1/s cap (0.96 m)
    assert s8[5] == pytest.approx(ankle_z, abs=0.03) and s8[2] < ankle_z - 0.9
    _widget_shot(page, "test")
    assert page.console_errors == []


def test_lesson_9_grouped_model_proves_law_1(page):
    """The widget's third source, the analysis's default (the stance chain grouped): law 1 is
    proven, β is printed, cond(H_i) of the four subsystems beside the verdict, S4's arrow up."""
    page.goto(f"/lessons/{SLUG}", timeout=180000)
    page.wait_for_selector('[data-instance="test"][data-updated]', timeout=120000)
    _pick(page, "test", "grouped1")
    status = page.locator('[data-instance="test"] .widget-status').inner_text()
    assert "NOT PROVEN" not in status and "asymptotically stable" in status and "cond(H_i)" in status
    numbers = page.locator('[data-instance="test"] .widget-numbers').inner_text()
    assert "no result" not in numbers and "yes" in numbers
    page.wait_for_timeout(1500)  # let the scene apply
    s4 = page.evaluate(_BOX, ["test", ["rows", "beta2"]])
    knee = page.evaluate(_BOX, ["test", ["rows", "q12"]])
    knee_z = (knee[2] + knee[5]) / 2
    assert s4[2] == pytest.approx(knee_z, abs=0.03) and s4[5] > knee_z + 0.05
    screenshot(page, f"lesson-{SLUG}-test-grouped")
    assert page.console_errors == []
