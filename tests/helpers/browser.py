"""Browser-test helpers: screenshots kept in ``test-artifacts/screenshots/`` (the ``browser`` and
``page`` fixtures are in ``tests/conftest.py``)."""

from __future__ import annotations

import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "test-artifacts" / "screenshots"


def screenshot(page, name: str) -> pathlib.Path:
    """Save a full-page screenshot as test-artifacts/screenshots/<name>.png and return its path."""
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    path = ARTIFACTS / f"{name}.png"
    page.screenshot(path=str(path), full_page=True)
    return path
