"""Lesson 8 in Chromium: the two widgets draw; picking examples in the biped widget changes who
tips over, as the simulation says."""

import pytest

from tests.conftest import screenshot

pytestmark = pytest.mark.browser

SLUG = "08-keeping-the-zmp-where-it-belongs"


def _status(page, inst):
    return page.locator(f'[data-instance="{inst}"] .widget-status').inner_text()


def _pick(page, inst, preset):
    seq = int(page.locator(f'[data-instance="{inst}"]').get_attribute("data-updated") or 0)
    page.locator(f'[data-instance="{inst}"] .preset-select').select_option(preset)
    page.wait_for_function(
        "([i, s]) => Number(document.querySelector(`[data-instance=\"${i}\"]`).dataset.updated || 0) > s",
        arg=[inst, seq], timeout=60000)


def test_lesson_8_phase_plane_and_tipping(page):
    page.goto(f"/lessons/{SLUG}")
    for inst in ("phase", "biped"):
        page.wait_for_selector(f'[data-instance="{inst}"][data-updated]', timeout=60000)
    page.wait_for_function("() => document.querySelectorAll('[data-instance=phase] .widget-plots .plot svg').length > 0",
                           timeout=20000)
    assert "0.400" in page.locator('[data-instance="phase"] .widget-numbers').inner_text()

    _pick(page, "biped", "gentle")
    text = _status(page, "biped")
    assert "Local control only: the biped keeps its foot flat" in text
    _pick(page, "biped", "hard")
    assert _status(page, "biped").count("tips over the heel") == 2
    _pick(page, "biped", "strong")
    text = _status(page, "biped")
    assert "With ZMP feedback: it keeps its foot flat" in text
    page.locator('[data-instance="biped"]').scroll_into_view_if_needed()
    screenshot(page, f"lesson-{SLUG}-biped")
    assert page.console_errors == []
