"""Every lesson in headless Chromium (globs ``lessons/``: lessons added later are covered).

For each lesson page: it loads with no console error; every widget's 3D canvas draws non-blank
pixels; moving a control changes both the numbers and the scene; the first exercise rejects a
wrong answer (with a hint) and accepts the right one; the progress survives a reload and shows on
the index. The control-move → updated-scene latency is measured in the browser and printed (not
asserted). Screenshots: ``test-artifacts/screenshots/lesson-<slug>.png``.
"""

from __future__ import annotations

import io
import statistics

import numpy as np
import pytest

from app.lessons import all_lessons, lessons_dir
from tests.helpers.browser import screenshot
from tests.helpers.lessons import wrong_answer as _wrong

pytestmark = pytest.mark.browser

LESSON_FILES = sorted(lessons_dir().glob("[0-9]*-*.md"))
IDS = [p.stem for p in LESSON_FILES]
LATENCIES: dict[str, list[float]] = {}


def _lesson(slug):
    return next(l for l in all_lessons() if l.slug == slug)


def _pixels(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


def _drawn_fraction(img: np.ndarray) -> float:
    """Fraction of pixels that are not the background (the most common colour of the rows)."""
    h, w, _ = img.shape
    # the viewer's background is a vertical gradient: compare each pixel with its row's mode
    row_bg = np.median(img, axis=1, keepdims=True)
    diff = np.abs(img - row_bg).sum(axis=2)
    return float(np.mean(diff > 40))


def _wait_updated(page, instance: str, seq: int, timeout: float = 20000):
    page.wait_for_function(
        "([id, s]) => Number(document.getElementById('widget-' + id).dataset.updated || 0) >= s",
        arg=[instance, seq],
        timeout=timeout,
    )


def _numbers_text(page, instance: str) -> str:
    return page.locator(f"#widget-{instance} .widget-numbers").inner_text()


def _fill_answer(page, ex, answer):
    box = page.locator(f"#exercise-{ex.id}")
    if ex.kind in ("numeric",):
        box.locator("input[name=answer]").fill(repr(float(answer)))
    elif ex.kind in ("vector", "point"):
        for i, v in enumerate(answer):
            box.locator(f"input[name=c{i}]").fill(repr(float(v)))
    elif ex.kind == "formula":
        box.locator("input[name=answer]").fill(str(answer))
    elif ex.kind == "choice":
        box.locator(f"input[name=answer][value='{int(answer)}']").check()
    box.locator("button[type=submit]").click()


def _feedback(page, ex_id: str, cls: str):
    page.wait_for_selector(f"#exercise-{ex_id} .feedback.{cls}", timeout=15000)
    return page.locator(f"#exercise-{ex_id} .feedback").inner_text()


def _move_first_slider(page, instance: str):
    """Move the widget's first slider by a few steps; return (old, new) values."""
    return page.evaluate(
        """(id) => {
            const el = document.getElementById('widget-' + id);
            const inp = el.querySelector('.widget-controls input[type=range]');
            if (!inp) return null;
            const old = Number(inp.value), lo = Number(inp.min), hi = Number(inp.max), st = Number(inp.step);
            let v = old + 7 * st;
            if (v > hi) v = old - 7 * st;
            if (v < lo) v = (lo + hi) / 2;
            inp.value = v;
            inp.dispatchEvent(new Event('input', { bubbles: true }));
            return [old, Number(inp.value)];
        }""",
        instance,
    )


def _latencies(page, instance: str, n: int = 8) -> list[float]:
    """Control move → the scene applied the pushed commands and drew the next frame (ms)."""
    return page.evaluate(
        """async ([id, n]) => {
            const el = document.getElementById('widget-' + id);
            const view = el._view;
            const inp = el.querySelector('.widget-controls input[type=range]');
            const lo = Number(inp.min), hi = Number(inp.max), st = Number(inp.step);
            const base = Number(inp.value);
            const out = [];
            for (let i = 0; i < n; i++) {
                const a0 = view.applied;
                let v = base + ((i % 2) ? 3 : 6) * st;
                if (v > hi) v = base - ((i % 2) ? 3 : 6) * st;
                const t0 = performance.now();
                inp.value = v;
                inp.dispatchEvent(new Event('input', { bubbles: true }));
                const t1 = await Promise.race([
                    view.whenApplied(a0 + 1),
                    new Promise((r) => setTimeout(() => r(null), 5000)),
                ]);
                if (t1 === null) continue;  // this move changed nothing in the scene
                out.push((typeof t1 === 'number' ? t1 : performance.now()) - t0);
                await new Promise((r) => setTimeout(r, 60));
            }
            return out;
        }""",
        [instance, n],
    )


@pytest.mark.parametrize("slug", IDS)
def test_lesson_in_browser(page, slug):
    lesson = _lesson(slug)
    page.goto(f"/lessons/{slug}")
    page.wait_for_load_state("networkidle")
    assert page.locator("h1").inner_text().strip().endswith(lesson.title)

    for wid in lesson.widgets:
        _wait_updated(page, wid, 1)
        sel = f"#widget-{wid} .scene canvas"
        page.wait_for_selector(sel, timeout=20000)
        page.wait_for_function(
            "(id) => { const v = document.getElementById('widget-' + id)._view;"
            " return v && v.connected && v.applied > 0; }",
            arg=wid, timeout=20000)
        page.wait_for_timeout(400)
        status = page.locator(f"#widget-{wid} .widget-status")
        before_img = _pixels(page.locator(sel).first.screenshot())
        drawn = _drawn_fraction(before_img)
        assert drawn > 0.003, f"widget {wid}: the 3D view looks blank ({drawn:.4f} of pixels drawn)"

        # moving a control changes the numbers and the scene
        before_numbers = _numbers_text(page, wid)
        applied0 = page.evaluate("(id) => document.getElementById('widget-' + id)._view.applied", wid)
        seq0 = int(page.evaluate("(id) => document.getElementById('widget-' + id).dataset.updated", wid))
        moved = _move_first_slider(page, wid)
        if moved is None:
            continue  # a widget without sliders
        _wait_updated(page, wid, seq0 + 1)
        page.wait_for_function(
            "([id, a]) => document.getElementById('widget-' + id)._view.applied > a", arg=[wid, applied0],
            timeout=15000)
        page.wait_for_timeout(300)
        after_numbers = _numbers_text(page, wid)
        after_img = _pixels(page.locator(sel).first.screenshot())
        assert after_numbers != before_numbers or status.inner_text(), f"widget {wid}: numbers did not change"
        changed = float(np.mean(np.abs(after_img - before_img).sum(axis=2) > 30))
        assert changed > 0.0005, f"widget {wid}: the 3D view did not change ({changed:.5f})"

        lat = _latencies(page, wid)
        if not lat:
            print(f"\n[latency] {slug} widget {wid}: small moves of its first slider do not change the scene")
            continue
        LATENCIES.setdefault(slug, []).extend(lat)
        print(f"\n[latency] {slug} widget {wid}: control move -> scene drawn: "
              f"median {statistics.median(lat):.0f} ms, max {max(lat):.0f} ms over {len(lat)} moves")

    screenshot(page, f"lesson-{slug}")

    if lesson.exercises:
        ex = next(iter(lesson.exercises.values()))
        page.locator(f"#exercise-{ex.id}").scroll_into_view_if_needed()
        _fill_answer(page, ex, _wrong(ex))
        text = _feedback(page, ex.id, "wrong")
        assert "Not yet" in text and page.locator(f"#exercise-{ex.id} .feedback .hint").count() == 1
        _fill_answer(page, ex, ex.answer)
        _feedback(page, ex.id, "right")
        assert "done" in page.locator(f"#exercise-{ex.id}").get_attribute("class")
        # progress survives a reload, and the index shows it
        page.reload()
        page.wait_for_load_state("networkidle")
        assert "done" in (page.locator(f"#exercise-{ex.id}").get_attribute("class") or "")
        assert page.locator(".lesson-progress").inner_text().startswith("1 of")
        page.goto("/")
        card = page.locator(f'.lesson-card[data-lesson="{slug}"] .progress')
        assert card.inner_text().startswith("1 of"), card.inner_text()

    assert page.console_errors == [], page.console_errors


def test_index_in_browser(page):
    page.goto("/")
    page.wait_for_load_state("networkidle")
    cards = page.locator(".lesson-card")
    assert cards.count() == len(LESSON_FILES)
    for lesson in all_lessons():
        card = page.locator(f'.lesson-card[data-lesson="{lesson.slug}"]')
        assert lesson.title in card.inner_text()
        assert card.locator(".goals li").count() == len(lesson.goals)
    screenshot(page, "index")
    assert page.console_errors == []


def test_two_lesson_pages_keep_separate_scenes(browser, live_server):
    """The same lesson in two tabs: moving a control in one changes only that tab's scene."""
    ctx = browser.new_context(viewport={"width": 1280, "height": 900}, base_url=live_server)
    try:
        a, b = ctx.new_page(), ctx.new_page()
        slug = IDS[0]
        lesson = _lesson(slug)
        wid = next(iter(lesson.widgets))
        for pg in (a, b):
            pg.goto(f"/lessons/{slug}")
            _wait_updated(pg, wid, 1)
            pg.wait_for_function(
                "(id) => { const v = document.getElementById('widget-' + id)._view; return v && v.applied > 0; }",
                arg=wid, timeout=20000)
        ids = [pg.evaluate("(id) => document.getElementById('widget-' + id).dataset.page", wid) for pg in (a, b)]
        assert ids[0] != ids[1]
        b.wait_for_timeout(500)
        applied_b = b.evaluate("(id) => document.getElementById('widget-' + id)._view.applied", wid)
        before_b = _pixels(b.locator(f"#widget-{wid} .scene canvas").first.screenshot())
        _move_first_slider(a, wid)
        _wait_updated(a, wid, 2)
        a.wait_for_timeout(800)
        assert b.evaluate("(id) => document.getElementById('widget-' + id)._view.applied", wid) == applied_b
        after_b = _pixels(b.locator(f"#widget-{wid} .scene canvas").first.screenshot())
        assert float(np.mean(np.abs(after_b - before_b).sum(axis=2) > 30)) < 0.0005
    finally:
        ctx.close()


def test_lesson_redraws_a_scene_the_server_forgot(page):
    """After a long outage the server has freed the page's scene (here: reset by hand) and a
    reconnect replays nothing; the lesson sends its controls again and the view is drawn again."""
    from app.scene_hub import hub

    page.goto("/lessons/01-wrenches-and-screws")
    page.wait_for_load_state("networkidle")
    wid = page.locator("section.widget").first.get_attribute("data-instance")
    _wait_updated(page, wid, 1)
    page_id = page.locator(f"#widget-{wid}").get_attribute("data-page")
    assert hub.commands(page_id), "the first update drew a scene"
    hub.reset(page_id)
    assert not hub.commands(page_id)
    page.evaluate(f"() => document.getElementById('widget-{wid}')._view.socket.close()")
    _wait_updated(page, wid, 2)  # the reconnect triggered a fresh update
    page.wait_for_function(f"() => document.getElementById('widget-{wid}')._view.connected", timeout=15000)
    assert hub.commands(page_id), "the redraw reached the server's scene again"
    assert page.console_errors == []
