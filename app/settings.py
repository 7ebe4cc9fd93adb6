"""The server's settings, read once from the environment (``SCREWZMP_*``).

Every limit of the server lives here, with its unit, so that an operator changes one variable
instead of code. Defaults suit ``make serve`` on a laptop or a small classroom server.

==============================  ===========================================================
``SCREWZMP_HOST`` / ``_PORT``   where ``python -m app`` listens (127.0.0.1:8000)
``SCREWZMP_WORKERS``            server processes (event loops); 1 by default, see
                                :mod:`app.multiworker`
``SCREWZMP_POOL``               heavy-work processes per server process (default: the
                                number of cores divided by the server processes, at least 1)
``SCREWZMP_QUICK_WORKERS``      heavy-work processes per server process kept for quick
                                tasks only (CPU limit ≤ 2 s: formula checks), the fast
                                lane; default 1, 0 to turn it off
``SCREWZMP_RECYCLE_IDLE``       seconds a heavy-work process that ran tasks may stay idle
                                before a fresh one replaces it (45; 0: never), so that
                                the memory its work left goes back after a class
``SCREWZMP_IDLE_TRIM``          seconds without a request after which the server process
                                collects and trims its heap once (45; 0: never)
``SCREWZMP_QUEUE``              ``local`` (the in-process pool, default) or ``rq`` (Redis
                                Queue: heavy work goes to ``rq worker`` processes anywhere)
``SCREWZMP_REDIS_URL``          for ``rq`` (``redis://127.0.0.1:6379/0``)
``SCREWZMP_CPU_LIMIT``          CPU seconds one heavy computation may use (60)
``SCREWZMP_FORMULA_LIMIT``      CPU seconds one formula check may use (1.0)
``SCREWZMP_QUEUE_LIMIT``        heavy computations waiting for a worker, per server
                                process (default 4 per pool process); beyond: 503
``SCREWZMP_PER_CLIENT``         heavy computations one client (browser) may have queued or
                                running (3); beyond: 503
``SCREWZMP_ALLOWED_HOSTS``      comma-separated Host names accepted when serving beyond
                                loopback (default: none besides loopback names)
``SCREWZMP_BODY_TIMEOUT``       seconds a client may take to send a request body (20)
``SCREWZMP_PRELOAD``            1 (default): a heavy-work process imports the library and
                                reads the lessons before it takes work; 0: on first use
``SCREWZMP_WORKER_NICE``        how much lower the heavy-work processes' CPU priority is
                                than the server's (``nice``, 0-19; default 10): light
                                requests are scheduled first when the cores are busy
``SCREWZMP_LESSONS_DIR``        the folder of the lesson Markdown files (default: the
                                wheel's ``lessons_data``, else the repository's ``lessons/``)
``SCREWZMP_WORKER_INDEX``       this server process's index among ``SCREWZMP_WORKERS`` (0);
                                set by :mod:`app.multiworker` for the processes it starts
==============================  ===========================================================
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

__all__ = ["Settings", "reload", "settings"]


def _int(name: str, default: int) -> int:
    v = os.environ.get(name)
    return int(v) if v not in (None, "") else default


def _float(name: str, default: float) -> float:
    v = os.environ.get(name)
    return float(v) if v not in (None, "") else default


LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "::1", "[::1]", "testserver")


@dataclass
class Settings:
    """The server's settings, read once from the ``SCREWZMP_*`` environment variables
    (:meth:`from_env`): host, port, workers, pool size, queue backend, limits."""

    host: str = "127.0.0.1"
    port: int = 8000
    workers: int = 1
    pool: int = 1
    quick_workers: int = 1
    recycle_idle: float = 45.0
    idle_trim: float = 45.0
    queue: str = "local"
    redis_url: str = "redis://127.0.0.1:6379/0"
    cpu_limit: float = 60.0
    formula_limit: float = 1.0
    queue_limit: int = 8
    per_client: int = 3
    allowed_hosts: tuple[str, ...] = field(default_factory=tuple)
    body_timeout: float = 20.0
    preload: bool = True
    worker_nice: int = 10
    lessons_dir: str = ""
    worker_index: int = 0

    @classmethod
    def from_env(cls) -> "Settings":
        """The settings from the environment (defaults where a variable is unset or invalid)."""
        workers = max(1, _int("SCREWZMP_WORKERS", 1))
        cores = os.cpu_count() or 1
        pool = max(1, _int("SCREWZMP_POOL", max(1, cores // workers)))
        hosts = tuple(h.strip().lower() for h in os.environ.get("SCREWZMP_ALLOWED_HOSTS", "").split(",")
                      if h.strip())
        return cls(
            host=os.environ.get("SCREWZMP_HOST", "127.0.0.1"),
            port=_int("SCREWZMP_PORT", 8000),
            workers=workers,
            pool=pool,
            quick_workers=max(0, _int("SCREWZMP_QUICK_WORKERS", 1)),
            recycle_idle=max(0.0, _float("SCREWZMP_RECYCLE_IDLE", 45.0)),
            idle_trim=max(0.0, _float("SCREWZMP_IDLE_TRIM", 45.0)),
            queue=os.environ.get("SCREWZMP_QUEUE", "local").strip().lower() or "local",
            redis_url=os.environ.get("SCREWZMP_REDIS_URL", "redis://127.0.0.1:6379/0"),
            cpu_limit=_float("SCREWZMP_CPU_LIMIT", 60.0),
            formula_limit=_float("SCREWZMP_FORMULA_LIMIT", 1.0),
            queue_limit=max(0, _int("SCREWZMP_QUEUE_LIMIT", 4 * pool)),
            per_client=max(1, _int("SCREWZMP_PER_CLIENT", 3)),
            allowed_hosts=hosts,
            body_timeout=_float("SCREWZMP_BODY_TIMEOUT", 20.0),
            preload=os.environ.get("SCREWZMP_PRELOAD", "1").strip() not in ("0", "false", "no"),
            worker_nice=max(0, min(19, _int("SCREWZMP_WORKER_NICE", 10))),
            lessons_dir=os.environ.get("SCREWZMP_LESSONS_DIR", ""),
            worker_index=_int("SCREWZMP_WORKER_INDEX", 0),
        )


settings = Settings.from_env()


def reload() -> Settings:
    """Re-read the environment (tests change it); the module-level ``settings`` is updated in place."""
    fresh = Settings.from_env()
    for k, v in fresh.__dict__.items():
        setattr(settings, k, v)
    return settings
