"""Lesson 6 in Chromium: a new law is computed on the server while the page shows progress."""

import pytest

from tests.helpers.browser import screenshot


@pytest.mark.browser
def test_lesson6_shows_progress_while_synthesising(page):
    # the live server runs in this process: forget the syntheses other tests left in its cache
    # (a cached gait is answered at once, without a job, and shows no progress)
    from app.widgets.gait_synthesis import CACHE

    CACHE.clear()
    page.goto("/lessons/06-synthesising-a-gait")
    page.wait_for_load_state("networkidle")
    page.wait_for_function("() => { const e = document.getElementById('widget-gait'); "
                           "return e && Number(e.dataset.updated || 0) >= 1; }", timeout=30000)
    seen = page.evaluate("""async () => {
        const el = document.getElementById('widget-gait');
        const box = el.querySelector('.widget-progress');
        const seen = [];
        const obs = new MutationObserver(() => {
            const bar = box.querySelector('progress');
            if (!box.hidden) seen.push([bar.value, box.querySelector('span').textContent]);
        });
        obs.observe(box, {attributes: true, subtree: true, childList: true, characterData: true});
        const selects = el.querySelectorAll('.widget-controls select');
        const law = [...selects].find((x) => [...x.options].some((o) => o.value === 'V'));
        const u0 = Number(el.dataset.updated);
        law.value = 'V';
        law.dispatchEvent(new Event('change', { bubbles: true }));
        law.dispatchEvent(new Event('input', { bubbles: true }));
        for (let i = 0; i < 300 && Number(el.dataset.updated) <= u0; i++) {
            await new Promise((r) => setTimeout(r, 50));
        }
        obs.disconnect();
        return seen;
    }""")
    print("progress seen:", seen[:12])
    assert seen, "the progress bar never showed"
    assert any("Newton" in m or "synthesis" in m or "preview" in m for _, m in seen), seen
    status = page.locator("#widget-gait .widget-status").inner_text()
    assert "Law V" in status, status
    screenshot(page, "lesson-06-law-V")
    assert page.console_errors == [], page.console_errors
