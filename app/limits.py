"""CPU-time limits for computations run in a process's main thread (the heavy-work workers).

:func:`cpu_time_limit` arms the process's profiling timer (``setitimer(ITIMER_PROF)``, which
counts the CPU time the process spends, user + system, not the wall time a busy machine adds)
and makes the ``SIGPROF`` handler raise :class:`TimeLimitExceeded` in the computation. That is
a :class:`BaseException`, like ``KeyboardInterrupt``, so the ``except Exception`` clauses deep in
sympy or scipy do not swallow it; and the timer keeps firing every 50 ms after the limit, so a
computation that does catch it once is interrupted again. Python code is interrupted between
two bytecodes; a long C call (one LAPACK solve) finishes first — the worker pool's own watchdog
(:mod:`app.workers`) kills a worker whose CPU time runs far past its limit.

Outside the main thread (a signal can only be handled there) the limit cannot be armed:
:func:`cpu_time_limit` then yields ``False`` and the caller decides (e.g. the formula check skips
its optional symbolic step).
"""

from __future__ import annotations

import contextlib
import signal
import threading
from typing import Iterator

__all__ = ["TimeLimitExceeded", "can_limit", "cpu_time_limit"]


class TimeLimitExceeded(BaseException):
    """A computation used more CPU time than it was allowed (seconds in ``args[0]``)."""

    def __init__(self, seconds: float, token: object = None) -> None:
        super().__init__(seconds)
        self.seconds = float(seconds)
        self.token = token  # the object :func:`cpu_time_limit` yielded, to tell limits apart


def can_limit() -> bool:
    """True in the main thread of a POSIX process (where ``SIGPROF`` can be handled)."""
    return hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()


@contextlib.contextmanager
def cpu_time_limit(seconds: float | None) -> Iterator[object | None]:
    """Raise :class:`TimeLimitExceeded` in the block once it used ``seconds`` of CPU time.

    Yields a token (``exc.token is token`` tells this limit's exception from an enclosing
    one's), or ``None`` when no limit can be armed here (not the main thread). Nests: an inner
    limit never extends an outer one (the earlier deadline wins, and the outer timer is re-armed
    with what is left of it on exit).
    """
    if seconds is None or not can_limit():
        yield None
        return
    token = object()
    seconds = max(1e-3, float(seconds))
    outer_left, outer_interval = signal.getitimer(signal.ITIMER_PROF)
    if outer_left and outer_left < seconds:
        yield token  # the enclosing limit comes first (it is armed; its exception is not ours)
        return

    def _fire(signum, frame):
        raise TimeLimitExceeded(seconds, token)

    old = signal.signal(signal.SIGPROF, _fire)
    signal.setitimer(signal.ITIMER_PROF, seconds, 0.05)
    used_before = outer_left
    try:
        yield token
    finally:
        left, _ = signal.setitimer(signal.ITIMER_PROF, 0.0, 0.0)
        signal.signal(signal.SIGPROF, old)
        if used_before:
            spent = seconds - left if left else seconds
            signal.setitimer(signal.ITIMER_PROF, max(1e-3, used_before - spent), outer_interval)
