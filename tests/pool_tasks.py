"""Tasks for the worker-pool tests (module-level, so the worker processes import them by name)."""

from __future__ import annotations

import os
import time

from screwzmp.errors import InvalidInputError


def echo(payload, progress=None):
    return {"payload": payload, "pid": os.getpid()}


def niceness(_, progress=None):
    """This process' nice value (its CPU priority: higher is lower priority)."""
    return os.nice(0)


def steps(n, progress=None):
    """``n`` steps of ~20 ms of CPU, each reporting progress; the pid that ran them."""
    for i in range(n):
        t = time.process_time()
        while time.process_time() - t < 0.02:
            pass
        progress((i + 1) / n, f"step {i + 1}")
    return os.getpid()


def spin_python(_, progress=None):
    """Pure-Python busy loop that never reports progress (the SIGPROF limit interrupts it)."""
    x = 0
    while True:
        x += 1


def spin_in_c(_, progress=None):
    """One long C call (no bytecode boundary for a signal handler): only a kill stops it."""
    return sum(range(10**12))


def refuse(_, progress=None):
    raise InvalidInputError("the payload is wrong", payload=_)


def swallow_time_limit(_, progress=None):
    """Catches ``Exception`` around a busy loop, as library code might: the limit still ends it."""
    while True:
        try:
            x = 0
            for _ in range(10**9):
                x += 1
        except Exception:
            pass
