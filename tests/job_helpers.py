"""Test helper: cancel a long route through ``DELETE /api/jobs/{id}`` while it is running.

The route is called in a thread with ``?job=ID``; it runs in a worker process
(:mod:`app.workers`). Once the job has reported progress past 0 (seen through the job registry,
which the worker's reports update), the main thread sends the DELETE through the HTTP API. The
route must then answer 422 "cancelled" — had the computation gone on to its end, it would have
answered 200 — and the job must end in state "cancelled". ``after`` lists the progress fractions
the registry still recorded once the DELETE was answered (the pool drops a cancelled task's
reports, so it must be empty).
"""

from __future__ import annotations

import threading
import time

from app import jobs


def cancel_while_running(client, monkeypatch, path: str, body: dict, job: str, timeout: float = 120.0):
    """POST ``body`` to ``path?job=job``, DELETE the job mid-run; return (response, reports
    after the DELETE, first fraction reported)."""
    reached, deleted = threading.Event(), threading.Event()
    seen: list[float] = []
    after: list[float] = []
    original = jobs.registry.update

    def update(job_id, owner=jobs.ANY_OWNER, **changes):
        original(job_id, owner, **changes)
        if job_id != job or "fraction" not in changes or changes.get("state") != "running":
            return
        if deleted.is_set():
            after.append(changes["fraction"])
        elif changes["fraction"] > 0:
            seen.append(changes["fraction"])
            reached.set()

    monkeypatch.setattr(jobs.registry, "update", update)
    out = {}
    worker = threading.Thread(target=lambda: out.setdefault("r", client.post(f"{path}?job={job}", json=body)))
    worker.start()
    t0 = time.monotonic()
    while not reached.wait(0.05):
        assert worker.is_alive(), f"the route ended before reporting progress: {out['r'].text[:300]}"
        assert time.monotonic() - t0 < timeout, "the route never reported progress"
    d = client.delete(f"/api/jobs/{job}")
    assert d.status_code == 200 and d.json()["message"] == "cancelling", d.text
    deleted.set()
    worker.join(timeout)
    assert not worker.is_alive()
    state = client.get(f"/api/jobs/{job}").json()
    assert state["state"] == "cancelled", state
    return out["r"], after, seen[0]
