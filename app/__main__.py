"""``python -m app``: serve the app with uvicorn on SCREWZMP_HOST:SCREWZMP_PORT (127.0.0.1:8000).

With ``SCREWZMP_WORKERS=N`` (``make serve WORKERS=N``) N server processes share the port behind
a front that keeps every browser on one of them (:mod:`app.multiworker`). Every server process
runs its heavy work in ``SCREWZMP_POOL`` worker processes (:mod:`app.workers`; see
:mod:`app.settings` for every limit).
"""

from __future__ import annotations

import uvicorn

from .settings import settings


def uvicorn_options() -> dict:
    """uvicorn's settings for one server process: idle keep-alive connections closed after 5 s,
    at most 2000 connections at once (beyond: 503), a request head of at most 16 KiB."""
    return dict(host=settings.host, port=settings.port, log_level="info", timeout_keep_alive=5,
                limit_concurrency=2000, h11_max_incomplete_event_size=16 * 1024,
                timeout_graceful_shutdown=10)


def main() -> None:
    """Serve the app (``python -m app``): one uvicorn process, or the multi-worker front when
    ``SCREWZMP_WORKERS`` > 1 (:mod:`app.multiworker`)."""
    if settings.workers > 1:
        from .multiworker import main as front

        front(settings.workers, settings.host, settings.port)
        return
    print(f"screwzmp: serving on http://{settings.host}:{settings.port}  (API docs at /docs)")
    uvicorn.run(f"{__package__}.main:app", **uvicorn_options())


if __name__ == "__main__":
    main()
