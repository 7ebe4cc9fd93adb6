"""Giving memory back after a class: the server process trims its heap when it has been idle.

A class leaves the server process with a larger heap than it started with: the scenes of closed
pages are freed (:mod:`app.scene_hub`, 30 s after the page closed), but CPython keeps freed
blocks in its own pools and glibc keeps freed pages in its arenas, so the resident size stays
at the peak. When no HTTP request has arrived for ``idle`` seconds, :func:`trim` runs one full
garbage collection and glibc's ``malloc_trim(0)``, which returns the free pages at the top and
inside the arenas to the system. It runs only when the server is idle, so the pause of the
collection (tens to hundreds of ms) is nobody's wait. The heavy-work processes give theirs
back by being replaced (:class:`app.workers.Pool`, ``recycle_idle``).

The bounded caches stay (a widget's :class:`~app.widgets.ResultCache`, the lessons): they are
what makes the next class fast, and their size is fixed.
"""

from __future__ import annotations

import asyncio
import ctypes
import ctypes.util
import gc
import time

__all__ = ["idle_trimmer", "note_request", "trim"]

_last_request = time.monotonic()
_trimmed_after = -1.0  # the _last_request value the last trim followed


def note_request() -> None:
    """Called for every HTTP request (by :class:`app.middleware.SecurityHeadersMiddleware`)."""
    global _last_request
    _last_request = time.monotonic()


def _malloc_trim() -> bool:
    name = ctypes.util.find_library("c")
    if not name:
        return False
    try:
        return bool(ctypes.CDLL(name).malloc_trim(0))
    except (OSError, AttributeError):  # not glibc
        return False


def trim() -> dict:
    """One full collection and ``malloc_trim(0)``: ``{"collected", "trimmed"}``."""
    collected = gc.collect()
    return {"collected": collected, "trimmed": _malloc_trim()}


async def idle_trimmer(idle: float = 45.0, every: float = 5.0) -> None:
    """Run :func:`trim` once after each stretch of ``idle`` seconds without a request (a task
    of the server's lifespan; cancelled at shutdown)."""
    global _trimmed_after
    while True:
        await asyncio.sleep(every)
        last = _last_request
        if idle > 0 and last != _trimmed_after and time.monotonic() - last >= idle:
            _trimmed_after = last
            trim()
