"""Running a coroutine to its end from a test, whatever runs in the test's thread.

Playwright's sync API (the session's browser fixture) keeps an asyncio event loop running in
the main thread once a browser test has started, and ``asyncio.run`` refuses to start inside a
running loop. :func:`run` runs the coroutine in a fresh thread with its own loop instead.
"""

from __future__ import annotations

import asyncio
import threading
from typing import Any, Coroutine


def run(coro: Coroutine) -> Any:
    """``asyncio.run(coro)`` in a thread of its own; its result, or its exception re-raised."""
    box: dict[str, Any] = {}

    def main() -> None:
        try:
            box["value"] = asyncio.run(coro)
        except BaseException as exc:  # noqa: BLE001 - handed to the caller
            box["error"] = exc

    t = threading.Thread(target=main, name="test-asyncio")
    t.start()
    t.join()
    if "error" in box:
        raise box["error"]
    return box.get("value")
