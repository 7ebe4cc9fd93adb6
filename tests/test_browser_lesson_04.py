"""Lesson 4 in Chromium: the biped lab draws the figure and its support, the examples switch
between a ZMP inside the polygon (= CoP) and an imaginary ZMP, and the numbers follow."""

import numpy as np
import pytest

from tests.helpers.browser import screenshot

pytestmark = pytest.mark.browser

SLUG = "04-zmp-cop-and-the-imaginary-zmp"


def _seq(page):
    return int(page.evaluate("() => Number(document.getElementById('widget-lab').dataset.updated || 0)"))


def _pick(page, preset):
    seq = _seq(page)
    page.select_option("#widget-lab .preset-select", preset)
    page.wait_for_function("(s) => Number(document.getElementById('widget-lab').dataset.updated || 0) > s",
                           arg=seq, timeout=20000)
    page.wait_for_timeout(400)  # let the viewer draw the pushed commands
    return page.locator("#widget-lab .widget-status").inner_text()


def _shot(page, name):
    import io

    from PIL import Image

    png = page.locator("#widget-lab").screenshot()
    (screenshot.__globals__["ARTIFACTS"]).mkdir(parents=True, exist_ok=True)
    path = screenshot.__globals__["ARTIFACTS"] / f"{name}.png"
    path.write_bytes(png)
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


def _pinkish(img):
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return int(np.sum((r > 190) & (b > 150) & (g < 150)))


def test_lesson_4_examples_inside_and_outside(page):
    page.goto(f"/lessons/{SLUG}")
    page.wait_for_selector('[data-instance="lab"][data-updated]', timeout=30000)
    msg = _pick(page, "stand")
    assert "Balanced" in msg
    numbers = page.locator("#widget-lab .widget-numbers").inner_text()
    assert "691.9" in numbers  # R_z = 70.53 kg * 9.81
    standing = _shot(page, f"lesson-{SLUG}-stand")

    msg = _pick(page, "one_foot")
    assert "imaginary ZMP" in msg and "8.5 cm" in msg
    assert "58.8" in page.locator("#widget-lab .widget-numbers").inner_text()  # R_z d
    one_foot = _shot(page, f"lesson-{SLUG}-one-foot")
    assert _pinkish(one_foot) > _pinkish(standing)  # the IZMP marker appears

    assert "Balanced" in _pick(page, "lean")
    assert "Not balanced" in _pick(page, "push")
    _shot(page, f"lesson-{SLUG}-push")
    assert "Balanced" in _pick(page, "step")
    _shot(page, f"lesson-{SLUG}-step")
    # the top-view plot and the sweep are drawn
    assert page.evaluate("() => document.querySelectorAll('#widget-lab .widget-plots .plot svg').length") >= 2
    # double support with a lifted foot: the library's sentence in the status line, no failure
    page.select_option("#widget-lab .preset-select", "one_foot")
    page.wait_for_timeout(300)
    seq = _seq(page)
    page.select_option("#widget-lab select[name=support]", "double")
    page.wait_for_function("(s) => Number(document.getElementById('widget-lab').dataset.updated || 0) > s",
                           arg=seq, timeout=20000)
    page.wait_for_timeout(300)
    assert "off the ground" in page.locator("#widget-lab").inner_text()
    screenshot(page, f"lesson-{SLUG}-full")
    assert page.console_errors == []
