"""Lesson 8 in Chromium: the two widgets draw; picking examples in the biped widget changes who
tips over, as the simulation says."""

import pytest

from tests.helpers.browser import ARTIFACTS, screenshot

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
    page.wait_for_function("() => document.querySelectorAll('[data-instance=phase] .widget-plots .plot svg')"
                           ".length > 0",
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


def _choose(page, inst, name, value):
    seq = int(page.locator(f'[data-instance="{inst}"]').get_attribute("data-updated") or 0)
    page.locator(f'[data-instance="{inst}"] select[name={name}]').select_option(value)
    page.wait_for_function(
        "([i, s]) => Number(document.querySelector(`[data-instance=\"${i}\"]`).dataset.updated || 0) > s",
        arg=[inst, seq], timeout=90000)


def test_lesson_8_readings_and_the_gain_curve(page):
    """The learner picks a reading of eqs. 27.43-27.45: the runs change as the simulation says,
    the gain curve shows the seed's 1 cm star and, for the literal bang-bang, only tips."""
    page.goto(f"/lessons/{SLUG}")
    page.wait_for_selector('[data-instance="biped"][data-updated]', timeout=60000)
    box = page.locator('[data-instance="biped"]')
    box.scroll_into_view_if_needed()
    # three plots: joint deviations, ZMP along the foot, the gain curve
    page.wait_for_function(
        "() => document.querySelectorAll('[data-instance=biped] .widget-plots .plot svg').length >= 3",
        timeout=30000)
    text = box.locator(".widget-plots").inner_text()
    assert "seed: ≈ 1 cm" in text and "k_ZMP" in text
    _choose(page, "biped", "reading", "bang-bang")
    assert _status(page, "biped").count("tips over") == 2
    assert "reading: bang-bang" in box.locator(".widget-plots").inner_text()
    screenshot(page, f"lesson-{SLUG}-bang-bang")
    _choose(page, "biped", "reading", "commanded")
    assert "reading: commanded" in box.locator(".widget-plots").inner_text()
    _choose(page, "phase", "law", "bang-bang")
    assert "switches" in page.locator('[data-instance="phase"] .widget-numbers').inner_text()
    plots = page.locator('[data-instance="biped"] .widget-plots')
    plots.scroll_into_view_if_needed()
    screenshot(page, f"lesson-{SLUG}-curve")
    plots.screenshot(path=str(ARTIFACTS / f"lesson-{SLUG}-curve-plots.png"))
    page.locator('[data-instance="phase"]').screenshot(path=str(ARTIFACTS / f"lesson-{SLUG}-phase.png"))
    assert page.console_errors == []
