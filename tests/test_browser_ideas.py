"""The ideas of issue 11 in Chromium: what a learner sees in the capture-point lab (lessons 4, 6),
the torsion lab (lesson 7), redrawn seed figures (lessons 2, 6, 8)."""

import pytest

pytestmark = pytest.mark.browser


def _seq(page, wid):
    return int(page.evaluate(f"() => Number(document.getElementById('widget-{wid}').dataset.updated || 0)"))


def _pick(page, wid, preset, select=".preset-select"):
    seq = _seq(page, wid)
    page.select_option(f"#widget-{wid} {select}", preset)
    page.wait_for_function(f"(s) => Number(document.getElementById('widget-{wid}').dataset.updated || 0) > s",
                           arg=seq, timeout=60000)
    return page.locator(f"#widget-{wid} .widget-status").inner_text()


def test_capture_point_inside_yet_falls_and_point_foot_stops(page):
    page.goto("/lessons/04-zmp-cop-and-the-imaginary-zmp", timeout=120000)
    page.wait_for_selector('[data-instance="push"][data-updated]', timeout=60000)
    msg = page.locator("#widget-push .widget-status").inner_text()
    assert "falls forward" in msg and "strictly inside the sole all the time" in msg
    msg = _pick(page, "push", "point")
    assert "comes to rest" in msg and "not strictly inside" in msg
    assert page.locator("#widget-push .widget-plots .js-plotly-plot").count() == 2


def test_lesson_7_the_gait_twists_its_foot(page):
    page.goto("/lessons/07-double-support-and-friction", timeout=240000)
    page.wait_for_selector('[data-instance="twist"][data-updated]', timeout=120000)
    msg = _pick(page, "twist", "gait")
    assert "spin" in msg
    # the plots that show why stay: the range against μ and the gait's least μ
    assert page.locator("#widget-twist .widget-plots .js-plotly-plot").count() == 2
    msg = _pick(page, "twist", "corners")
    assert "The sole holds" in msg


def test_lesson_2_figure_menu(page):
    page.goto("/lessons/02-decomposing-wrenches", timeout=120000)
    page.wait_for_selector('[data-instance="figs"][data-updated]', timeout=60000)
    assert "DEC1" in page.locator("#widget-figs .widget-status").inner_text()
    assert "DEC3" in _pick(page, "figs", "001-fig5", "select[name=figure]")


def test_lesson_6_the_seed_figures_of_the_five_laws(page):
    """Figs. 27.15-27.18 redrawn: three plots, the five laws compared in the status line; the seed's
    human synergy is a choice away and swings the trunk far more."""
    page.goto("/lessons/06-synthesising-a-gait", timeout=240000)
    page.wait_for_selector('[data-instance="laws"][data-updated]', timeout=240000)
    msg = page.locator("#widget-laws .widget-status").inner_text()
    assert "law II leans the trunk furthest forward" in msg and "sweeps 3.5°" in msg
    assert page.locator("#widget-laws .widget-plots .js-plotly-plot").count() == 3
    msg = _pick(page, "laws", "seed")
    assert "human joint angles" in msg and "sweeps 34.1°" in msg


def test_lesson_8_the_two_body_model_of_fig_27_20(page):
    page.goto("/lessons/08-keeping-the-zmp-where-it-belongs", timeout=240000)
    page.wait_for_selector('[data-instance="twobody"][data-updated]', timeout=120000)
    assert "by the hip" in page.locator("#widget-twobody .widget-status").inner_text()
    assert "by the ankle" in _pick(page, "twobody", "000-fig27.20b", "select[name=figure]")
    assert "0.920" in page.locator("#widget-twobody .widget-numbers").inner_text()
