"""The idle trim of the server process (app.memory): once after each idle stretch, never
while requests come."""

from __future__ import annotations

import asyncio
import time

import app.memory as memory
from tests.helpers.asyncio_run import run as run_in_thread


def test_the_trim_runs_once_after_an_idle_stretch_and_not_while_requests_come(monkeypatch):
    calls = []
    monkeypatch.setattr(memory, "trim", lambda: calls.append(time.monotonic()) or {})
    monkeypatch.setattr(memory, "_trimmed_after", -1.0)

    async def main():
        task = asyncio.ensure_future(memory.idle_trimmer(idle=0.3, every=0.05))
        for _ in range(8):  # requests every 0.1 s: never idle for 0.3 s
            memory.note_request()
            await asyncio.sleep(0.1)
        busy = len(calls)
        await asyncio.sleep(0.8)  # idle: one trim, not one per check
        idle = len(calls)
        memory.note_request()
        await asyncio.sleep(0.6)  # a new idle stretch: one more
        task.cancel()
        return busy, idle, len(calls)

    assert run_in_thread(main()) == (0, 1, 2)


def test_trim_collects_and_asks_glibc():
    out = memory.trim()
    assert out["collected"] >= 0 and isinstance(out["trimmed"], bool)
