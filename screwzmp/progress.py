"""Progress reporting for long computations (synthesis, simulation, stability estimation).

A long-running library function takes ``progress: ProgressCallback | None`` and calls
``progress(fraction, message)`` now and then, with ``0 <= fraction <= 1``. The callback may
raise :class:`screwzmp.errors.Cancelled` to stop the computation; the function lets it
propagate. Library code never does I/O for progress: the app turns the calls into events.
"""

from __future__ import annotations

from typing import Callable, Optional

__all__ = ["ProgressCallback", "report"]

ProgressCallback = Callable[[float, str], None]


def report(progress: Optional[ProgressCallback], fraction: float, message: str = "") -> None:
    """Call ``progress(fraction, message)`` if a callback was given (clipping to [0, 1])."""
    if progress is not None:
        progress(min(1.0, max(0.0, float(fraction))), message)
