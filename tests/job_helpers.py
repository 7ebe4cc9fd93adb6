"""Test helper: cancel a long route through ``DELETE /api/jobs/{id}`` while it is running.

The route is called in a thread with ``?job=ID``. At its first progress report past 0 the
worker is paused (inside the job registry's update), the main thread sends the DELETE through
the HTTP API, and the worker resumes: its next progress call must raise ``Cancelled``, so the
route answers 422 "cancelled" and the job ends in state "cancelled" before the computation
finishes. Deterministic: no sleeps, no race with a fast computation.
"""

from __future__ import annotations

import threading

from app import jobs


def cancel_while_running(client, monkeypatch, path: str, body: dict, job: str, timeout: float = 120.0):
    """POST ``body`` to ``path?job=job``, DELETE the job mid-run; return (response, reports
    after the DELETE, last fraction reported)."""
    reached, deleted = threading.Event(), threading.Event()
    seen: list[float] = []
    after: list[float] = []
    original = jobs.registry.update

    def update(job_id, **changes):
        original(job_id, **changes)
        if job_id != job or changes.get("state") != "running" or "fraction" not in changes:
            return
        if deleted.is_set():
            after.append(changes["fraction"])
        elif changes["fraction"] > 0 and not reached.is_set():
            seen.append(changes["fraction"])
            reached.set()
            assert deleted.wait(timeout), "the DELETE never came"

    monkeypatch.setattr(jobs.registry, "update", update)
    out = {}
    worker = threading.Thread(target=lambda: out.setdefault("r", client.post(f"{path}?job={job}", json=body)))
    worker.start()
    assert reached.wait(timeout), "the route never reported progress"
    d = client.delete(f"/api/jobs/{job}")
    assert d.status_code == 200 and d.json()["message"] == "cancelling"
    deleted.set()
    worker.join(timeout)
    assert not worker.is_alive()
    state = client.get(f"/api/jobs/{job}").json()
    assert state["state"] == "cancelled", state
    return out["r"], after, seen[0]
