"""Lesson 5 in Chromium: the widgets draw, and the recording upload plots a good file and
explains a bad one."""

import pytest

from tests.helpers.browser import screenshot

pytestmark = pytest.mark.browser

SLUG = "05-measuring-the-zmp"
GOOD = b"Time[s]\tFx[N]\tFy[N]\tFz[N]\tMx[Nm]\tMy[Nm]\tMz[Nm]\n" + b"".join(
    f"{i / 100:.2f}\t1.0\t-2.0\t{500 + i}\t{5 + 0.01 * i}\t{-20 - 0.02 * i}\t0.1\n".encode() for i in range(200)
)
BAD = b"Fx,Fy,Fz,Mx,My,Mz\n1,2,3,4,5,6\n1,2,abc,4,5,6\n"


def test_lesson_5_widgets_and_upload(page):
    page.goto(f"/lessons/{SLUG}")
    for inst in ("contacts", "sensors", "plate"):
        page.wait_for_selector(f'[data-instance="{inst}"][data-updated]', timeout=30000)
    plate = page.locator('[data-instance="plate"]')
    plate.locator(".upload-file").wait_for(timeout=10000)
    page.wait_for_function("() => document.querySelectorAll('[data-instance=plate] .widget-plots .plot svg')"
                           ".length > 0",
                           timeout=20000)

    plate.locator(".upload-file").set_input_files({"name": "bad.csv", "mimeType": "text/csv", "buffer": BAD})
    page.wait_for_function("() => document.querySelector('.upload-box').dataset.state === 'error'", timeout=15000)
    msg = plate.locator(".upload-status").inner_text()
    assert "line 3, column 'Fz': 'abc' is not a number" in msg

    plate.locator(".upload-file").set_input_files({"name": "mine.txt", "mimeType": "text/plain", "buffer": GOOD})
    page.wait_for_function("() => document.querySelector('.upload-box').dataset.state === 'ok'", timeout=15000)
    assert "200 samples" in plate.locator(".upload-status").inner_text()
    page.wait_for_function("() => document.querySelectorAll('.upload-plot svg').length > 0", timeout=15000)

    sensors = page.locator('[data-instance="sensors"]')
    assert "0.0300" in sensors.locator(".widget-numbers").inner_text()
    screenshot(page, f"lesson-{SLUG}-upload")
    # the refused upload is a 422 by design; Chromium logs every non-2xx resource as an error
    assert [e for e in page.console_errors if "status of 422" not in e] == []
