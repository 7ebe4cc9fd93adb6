"""Browser tests of the 3D scenes: the served meshcat viewer draws what the hub sends.

Each test opens ``/scene-test?page=<id>`` (one full-window view attached to scene ``<id>``) in
headless Chromium, draws into that scene with :data:`app.scene_hub.hub` (the live server runs in
this process), and checks the pixels of a screenshot. Screenshots are kept in
``test-artifacts/screenshots/scene_*.png``.
"""

from __future__ import annotations

import time
import uuid

import numpy as np
import pytest

from app.scene_hub import hub
from screwzmp import scenes
from screwzmp.geometry.wrench import Wrench
from tests.helpers.browser import screenshot

pytestmark = pytest.mark.browser

# seed 001 Fig. 2: |F| = 35 N, |M| = 2.4 Nm along the axis, lambda = -0.07 m (M against F)
FIG2 = Wrench(force=[0.0, 0.0, 35.0], moment=[0.0, 0.0, -2.4])
SCALE = scenes.Scale(newton=0.02, newton_metre=0.25, width=0.03)


def _pixels(path) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"), dtype=int)


def _reddish(img: np.ndarray) -> int:
    """Pixels of the wrench colour family (red clearly above green and blue)."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return int(np.sum((r > 120) & (r > g + 50) & (r > b + 50)))


def _purplish(img: np.ndarray) -> int:
    """Pixels of the pure-moment colour (0x9467BD: red and blue above green)."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return int(np.sum((b > g + 40) & (r > g + 20)))


def _open(page, pid: str):
    page.goto(f"/scene-test?page={pid}")
    page.wait_for_function("() => window.scene && window.scene.connected", timeout=15000)


def _applied(page) -> int:
    return page.evaluate("() => window.scene.applied")


def _wait_applied(page, n: int, timeout=15000) -> float:
    return page.evaluate(f"() => window.scene.whenApplied({n})")


def _fig1b(pid: str) -> int:
    cmds = (scenes.viewer_style(grid=True)
            + scenes.wrench_glyph("wrench", FIG2, SCALE)
            + scenes.camera_look_at([1.1, -1.3, 0.55], [0.0, 0.0, 0.2]))
    return hub.send(pid, cmds)


def test_canvas_draws_the_wrench_glyph(page):
    pid = "t" + uuid.uuid4().hex[:12]
    _open(page, pid)
    before = _pixels(screenshot(page, "scene_empty"))
    base = _applied(page)
    n = _fig1b(pid)
    _wait_applied(page, base + n)
    img = _pixels(screenshot(page, "scene_fig1b_wrench"))
    assert _reddish(img) > 500, "the wrench glyph is not drawn"
    assert np.mean(np.any(img != before, axis=-1)) > 0.01
    assert page.console_errors == []


def test_two_pages_keep_separate_scenes(browser, live_server):
    ctx = browser.new_context(viewport={"width": 800, "height": 600}, base_url=live_server)
    try:
        a, b = ctx.new_page(), ctx.new_page()
        pa, pb = "a" + uuid.uuid4().hex[:10], "b" + uuid.uuid4().hex[:10]
        _open(a, pa)
        _open(b, pb)
        base_a, base_b = _applied(a), _applied(b)
        b_before = _pixels(screenshot(b, "scene_two_pages_b_before"))
        n = _fig1b(pa)
        _wait_applied(a, base_a + n)
        time.sleep(0.3)
        assert _applied(b) == base_b  # b received nothing
        img_a = _pixels(screenshot(a, "scene_two_pages_a"))
        img_b = _pixels(screenshot(b, "scene_two_pages_b"))
        assert _reddish(img_a) > 300
        assert np.array_equal(img_b, b_before)  # b's view did not change at all
        # a pure moment (purple discs) into b only: a keeps its wrench, b shows no red
        base_a = _applied(a)
        m = hub.send(pb, scenes.viewer_style() + scenes.pure_moment_glyph("m", [0, 0, 2.0], scale=SCALE)
                     + scenes.camera_look_at([1.0, -1.0, 0.6], [0, 0, 0]))
        _wait_applied(b, base_b + m)
        img_b = _pixels(screenshot(b, "scene_two_pages_b_moment"))
        assert _purplish(img_b) > 200 and _reddish(img_b) == 0
        assert _applied(a) == base_a
        assert not any(c["path"].startswith("/meshcat/wrench") for c in hub.commands(pb))
        assert not any(c["path"].startswith("/meshcat/m/") for c in hub.commands(pa))
    finally:
        ctx.close()


def test_reload_replays_the_scene(page):
    pid = "r" + uuid.uuid4().hex[:12]
    _open(page, pid)
    n = _fig1b(pid)
    _wait_applied(page, n)
    first = _pixels(screenshot(page, "scene_before_reload"))
    page.reload()
    page.wait_for_function("() => window.scene && window.scene.connected")
    # the replay: delete /meshcat + the stored state
    stored = len(hub.commands(pid))
    _wait_applied(page, 1 + stored)
    again = _pixels(screenshot(page, "scene_after_reload"))
    assert _reddish(again) > 500
    assert np.mean(np.abs(again - first)) < 2.0  # same picture


def test_dropped_connection_reconnects_and_replays(page):
    pid = "c" + uuid.uuid4().hex[:12]
    _open(page, pid)
    n = _fig1b(pid)
    _wait_applied(page, n)
    before = _pixels(screenshot(page, "scene_before_drop"))
    applied = _applied(page)
    page.evaluate("""() => { window.reconnects = [];
        document.getElementById("view").addEventListener("screwzmp-scene-connected",
            (e) => window.reconnects.push(e.detail.reconnect)); }""")
    page.evaluate("() => window.scene.socket.close()")
    page.wait_for_function(f"() => window.scene.connected && window.scene.applied > {applied}",
                           timeout=15000)
    stored = len(hub.commands(pid))
    _wait_applied(page, applied + 1 + stored)  # delete /meshcat + the stored scene, once
    time.sleep(0.2)
    assert _applied(page) == applied + 1 + stored
    assert page.evaluate("() => window.reconnects") == [True]
    after = _pixels(screenshot(page, "scene_after_reconnect"))
    assert np.mean(np.abs(after - before)) < 2.0
    # and the page goes on receiving new commands
    m = hub.send(pid, scenes.zmp_marker("z", [0.2, 0.0, 0.0]))
    _wait_applied(page, applied + 1 + stored + m)
    assert page.console_errors == []


def test_command_to_drawn_latency(page):
    """Control move -> updated scene: a REST call that redraws the glyph, timed in the page: until
    the answer, until the commands are applied, until the render that includes them, until the
    next frame. Printed, not asserted (headless Chromium rasterises WebGL in software here)."""
    pid = "l" + uuid.uuid4().hex[:12]
    _open(page, pid)
    n = _fig1b(pid)
    _wait_applied(page, n)
    rows = page.evaluate(
        """async (pid) => {
            const out = [];
            for (let i = 0; i < 20; i++) {
                const m = 2.4 * (1 + i / 10);
                const before = window.scene.applied;
                const t0 = performance.now();
                const r = await fetch(`/api/scene/${pid}/wrench`, {method: "POST",
                    headers: {"content-type": "application/json"},
                    body: JSON.stringify({force: [0, 0, 35], moment: [0, 0, -m], path: "wrench",
                                          scale: {newton: 0.02, newton_metre: 0.25, width: 0.03}})});
                const tAnswer = performance.now();
                const sent = (await r.json()).messages;
                const tApplied = await new Promise((res) => {
                    const poll = () => window.scene.applied >= before + sent ? res(performance.now())
                                                                              : setTimeout(poll, 0);
                    poll();
                });
                const tRendered = await window.scene.whenApplied(before + sent);
                const tFrame = await new Promise((res) => requestAnimationFrame(res));
                out.push([tAnswer - t0, tApplied - t0, tRendered - t0, tFrame - t0]);
            }
            return out;
        }""",
        pid,
    )
    a = np.array(rows)
    names = ("REST answer", "commands applied", "rendered", "next frame")
    print("\nscene latency, control -> scene (ms, 20 moves): "
          + "; ".join(f"{k} median {np.median(a[:, i]):.0f} p95 {np.percentile(a[:, i], 95):.0f}"
                      for i, k in enumerate(names)))
    screenshot(page, "scene_after_latency")
    assert page.console_errors == []


def _post(page, url, body=None):
    return page.evaluate(
        """async ([url, body]) => {
            const r = await fetch(url, {method: "POST", headers: {"content-type": "application/json"},
                                        body: JSON.stringify(body || {})});
            return [r.status, await r.json()];
        }""",
        [url, body],
    )


def _background_share(img: np.ndarray) -> float:
    """Share of pixels that look like the light background (near-grey, bright)."""
    spread = img.max(axis=-1) - img.min(axis=-1)
    return float(np.mean((spread < 12) & (img.min(axis=-1) > 200)))


@pytest.mark.parametrize("figure", ["fig1a", "fig2", "fig3a", "fig3b", "fig6:1", "fig6:2", "fig6:3", "fig6"])
def test_seed_figures_draw_with_labels(page, figure):
    name, _, step = figure.partition(":")
    pid = "f" + uuid.uuid4().hex[:12]
    _open(page, pid)
    base = _applied(page)
    status, body = _post(page, f"/api/scene/{pid}/figure/{name}" + (f"?step={step}" if step else ""))
    assert status == 200, body
    _wait_applied(page, base + 1 + body["messages"])  # the reset's delete + the figure
    img = _pixels(screenshot(page, f"scene_{figure.replace(':', '_step')}"))
    assert _background_share(img) < 0.995, "nothing drawn"
    labels = page.eval_on_selector_all(".screwzmp-scene-label",
                                       "els => els.filter(e => e.style.display !== 'none').map(e => e.textContent)")
    if name == "fig2":
        assert {"0.2 m", "10 N", "0.5 Nm"} <= set(labels)
        assert _reddish(img) > 300
    if name == "fig6":
        want = {"1": {"P"}, "2": {"P", "W′ₙ", "W′⊥"}, "3": {"P", "l"}, "": {"ZMP", "l", "P"}}[step]
        assert want <= set(labels), labels
        if step in ("1", "2"):
            assert "ZMP" not in labels
    assert page.console_errors == []


def test_biped_posture_and_animation(page):
    pid = "b" + uuid.uuid4().hex[:12]
    _open(page, pid)
    from screwzmp.models import load_biped

    b = load_biped("vukobratovic14")
    t = np.linspace(0, 2.0, 41)
    q = np.zeros((len(t), b.n))
    q[:, 2] = 0.25 * np.sin(2 * np.pi * t / 2.0)   # stance ankle: the figure sways
    q[:, 6] = -0.6 * (1 - np.cos(2 * np.pi * t / 2.0)) / 2  # swing knee bends
    base = _applied(page)
    status, body = _post(page, f"/api/scene/{pid}/biped",
                         {"model": "vukobratovic14", "trajectory": {"times": t.tolist(), "q": q.tolist()}})
    assert status == 200, body
    _wait_applied(page, base + 1 + body["messages"])
    first = _pixels(screenshot(page, "scene_biped_animation_a"))
    time.sleep(0.5)
    second = _pixels(screenshot(page, "scene_biped_animation_b"))
    assert _background_share(first) < 0.9  # the figure and the ground fill the view
    assert np.mean(np.any(first != second, axis=-1)) > 0.002, "the animation does not play"
    # stopped: back to a static posture
    base = _applied(page)
    m = hub.send(pid, scenes.stop_animation() + scenes.biped_posture("biped", b, b.neutral()))
    _wait_applied(page, base + m)
    time.sleep(0.2)
    still_a = _pixels(screenshot(page, "scene_biped_stopped_a"))
    time.sleep(0.4)
    still_b = _pixels(screenshot(page, "scene_biped_stopped_b"))
    assert np.array_equal(still_a, still_b), "the figure still moves after stop_animation"
    assert page.console_errors == []
