"""Everything a page loads comes from the app itself: the course works without internet.

Each page (the index, every lesson, ``/docs``, ``/redoc``) is opened in headless Chromium with
every request to another host answered by an abort and recorded; the test fails on any such
request. It also checks that the API documentation really renders (a blank page offline was the
symptom of a CDN), that the header's "REST API" link leads to it, and that the lessons' curl
snippets name the host and port the page was served from.
"""

from __future__ import annotations

from urllib.parse import urlsplit

import pytest

from app.lessons import all_lessons

pytestmark = pytest.mark.browser

PAGES = ["/"] + [f"/lessons/{l.slug}" for l in all_lessons()] + ["/docs", "/redoc"]


@pytest.fixture
def offline(browser, live_server):
    ctx = browser.new_context(viewport={"width": 1280, "height": 900}, base_url=live_server)
    own = urlsplit(live_server).netloc
    foreign: list[str] = []

    def route(r):
        u = urlsplit(r.request.url)
        if u.scheme in ("data", "blob") or u.netloc == own:
            r.continue_()
        else:
            foreign.append(r.request.url)
            r.abort()

    ctx.route("**/*", route)
    ctx.on("websocket", lambda ws: urlsplit(ws.url).netloc != own and foreign.append(ws.url))
    yield ctx, foreign
    ctx.close()


@pytest.mark.parametrize("path", PAGES)
def test_a_page_asks_no_other_host(offline, path):
    ctx, foreign = offline
    page = ctx.new_page()
    page.goto(path, wait_until="networkidle", timeout=120000)
    if path == "/docs":
        page.wait_for_selector("#swagger-ui .info .title", timeout=30000)
        assert "screwzmp" in page.inner_text("#swagger-ui .info .title")
        assert page.locator(".opblock").count() > 5, "the operations are listed"
    elif path == "/redoc":
        page.wait_for_selector("h1", timeout=30000)
        assert "screwzmp" in page.inner_text("h1")
    elif path.startswith("/lessons/"):
        page.wait_for_function(
            "() => Array.from(document.querySelectorAll('section.widget')).every("
            "(el) => Number(el.dataset.updated || 0) >= 1)", timeout=120000)
        page.wait_for_load_state("networkidle")
        origin = page.evaluate("location.origin")
        snippets = page.locator("code.language-shell").all_inner_texts()
        assert all("127.0.0.1:8000" not in s for s in snippets) or origin.endswith(":8000")
        assert any(origin in s for s in snippets if "curl" in s) or not any("curl" in s for s in snippets)
    assert foreign == [], f"{path} asked another host: {foreign[:5]}"


def test_the_header_rest_api_link_opens_the_documentation(offline):
    ctx, foreign = offline
    page = ctx.new_page()
    page.goto("/")
    page.click("header nav >> text=REST API")
    page.wait_for_selector("#swagger-ui .info .title", timeout=30000)
    assert urlsplit(page.url).path == "/docs"
    assert foreign == []
