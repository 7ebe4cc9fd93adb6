"""The server's guards, through HTTP: jobs owned by their client, only started jobs kept, the
formula check's time limit, bounded bodies and 422s, 503 with Retry-After, security headers, the
Host check, strict numbers, the OpenAPI 422 schema, a slow body timed out, and a computation
cancelled when its client goes away."""

from __future__ import annotations

import json
import socket
import time

import pytest

from app.jobs import registry

SYNTH = {"model": "vukobratovic14", "zmp_law": "II"}
TANH = ("m_x/f_z + tanh(f_x)**12 - ((exp(f_x)-exp(-f_x))/(exp(f_x)+exp(-f_x)))**12 + tanh(f_y)**12"
        " - ((exp(f_y)-exp(-f_y))/(exp(f_y)+exp(-f_y)))**12")
CHECK = "/api/lessons/03-zmp-by-construction/exercises/zy_formula/check"


def _as(client_token):
    return {"x-screwzmp-client": client_token}


@pytest.fixture
def anon(client):
    """Requests of another client: no cookie, its own header."""
    from fastapi.testclient import TestClient

    from app.main import app

    c = TestClient(app)  # no lifespan: the session's pool serves it
    c.headers.update(_as("other-client-0001"))
    return c


def test_a_job_belongs_to_the_client_that_started_it(client, anon):
    r = client.post("/api/synthesis?job=own-1", json={**SYNTH, "rate": 20})
    assert r.status_code == 200
    assert client.get("/api/jobs/own-1").json()["state"] == "done"
    assert anon.get("/api/jobs/own-1").status_code == 404
    before = len(registry)
    assert anon.get("/api/jobs/never-started-1").status_code == 404
    assert len(registry) == before  # reading unknown ids creates nothing
    # the other client's cancel does not reach this client's job of the same id
    anon.delete("/api/jobs/own-2")
    r = client.post("/api/synthesis?job=own-2", json={**SYNTH, "rate": 20})
    assert r.status_code == 200, r.text


def test_event_stream_waits_for_the_job_and_follows_it(client):
    import threading

    out = {}
    t = threading.Thread(target=lambda: out.setdefault("ev", client.get("/api/jobs/sse-1/events").text))
    t.start()
    time.sleep(0.3)
    r = client.post("/api/synthesis?job=sse-1", json={**SYNTH, "rate": 20})
    assert r.status_code == 200
    t.join(30)
    events = [json.loads(line[6:]) for line in out["ev"].splitlines() if line.startswith("data: ")]
    assert events[-1]["state"] == "done" and events[-1]["fraction"] == 1.0
    assert any(0 < e["fraction"] < 1 for e in events)  # progress came through while it ran


def test_delete_stops_a_running_synthesis(client, monkeypatch):
    from tests.job_helpers import cancel_while_running

    r, after, first = cancel_while_running(client, monkeypatch, "/api/synthesis", SYNTH, "srv-del-1")
    assert r.status_code == 422 and r.json()["error"] == "cancelled", r.text
    assert after == [] and first < 1.0


def test_the_costly_formula_is_answered_within_its_time_limit(client, monkeypatch):
    from app.settings import settings

    t0 = time.monotonic()
    r = client.post(CHECK, json={"answer": TANH})
    assert r.status_code == 200 and time.monotonic() - t0 < 30  # was 272 s of CPU
    assert r.json()["correct"] is True  # numerically equal (tanh written out); simplify gave up
    monkeypatch.setattr(settings, "formula_limit", 0.001)
    r = client.post(CHECK, json={"answer": TANH})
    assert r.status_code == 200 and r.json()["correct"] is False
    assert "could not decide" in r.json()["message"] and "simpler" in r.json()["hint"]


def test_bodies_are_bounded_before_they_are_read(client):
    big = b"[" + b"1," * 200_000 + b"1]"
    r = client.post("/api/zmp", content=big, headers={"content-type": "application/json"})
    # refused from its Content-Length by Starlette's limiter, answered in the app's JSON all the same
    assert r.status_code == 413 and r.headers["content-type"] == "application/json"
    assert r.json() == {"detail": "the request body is larger than this route accepts", "error": "http_413"}

    def chunks():  # no Content-Length: cut off at the limit
        for _ in range(1000):
            yield b" " * 10_000

    r = client.post("/api/zmp", content=chunks(), headers={"content-type": "application/json"})
    assert r.status_code == 413 and "larger" in r.json()["detail"]
    r = client.post("/api/recordings/cop", files={"file": ("big.csv", b"0" * (21 * 1024 * 1024))})
    assert r.status_code == 413 and "larger" in r.json()["detail"]


def test_invalid_batch_gets_a_short_422(client):
    rows = [["a", "b", "c"]] * 200_000
    t0 = time.monotonic()
    r = client.post("/api/zmp/sensor/batch", json={"forces": rows, "moments": rows})
    assert r.status_code == 422 and len(r.content) < 2000, len(r.content)
    body = r.json()
    assert len(body["errors"]) == 5 and body["errors"][0]["loc"] == ["body", "forces", 0, 0]
    assert time.monotonic() - t0 < 60
    r = client.post("/api/zmp/sensor/batch", json={"forces": [[1, 2, 500]], "moments": [[0, 0, 0]], "x": 1})
    assert r.status_code == 422 and body["error"] == "invalid_request"
    r = client.post("/api/zmp/sensor/batch", json={"forces": [[1.0, 2.0, 500.0]], "moments": [[0.0, -5.0, 0.0]]})
    assert r.status_code == 200 and r.json()["cop"][0][0] == pytest.approx(0.01)


def test_booleans_are_not_numbers(client):
    r = client.post("/api/zmp", json={"force": [True, 0, 1], "moment": [0, 0, 0]})
    assert r.status_code == 422 and "force.0" in r.json()["detail"]
    r = client.post("/api/zmp/sensor/batch", json={"forces": [[True, 0, 500]], "moments": [[0, 0, 0]]})
    assert r.status_code == 422


def test_validation_422_matches_the_openapi_schema(client):
    import jsonschema

    spec = client.get("/openapi.json").json()
    op = spec["paths"]["/api/zmp"]["post"]
    ref = op["responses"]["422"]["content"]["application/json"]["schema"]["$ref"]
    schema = spec["components"]["schemas"][ref.rsplit("/", 1)[1]]
    r = client.post("/api/zmp", json={"force": ["x"] * 3, "moment": ["y"] * 3, "ground": {"normal": ["z"] * 3}})
    assert r.status_code == 422
    body = r.json()
    jsonschema.validate(body, schema)
    assert body["error_count"] == 9 and len(body["errors"]) == 5 and "4 more" in body["detail"]
    assert "SensorBatchIn" in spec["components"]["schemas"]
    assert spec["paths"]["/api/zmp/sensor/batch"]["post"]["requestBody"]["content"]["application/json"]


def test_security_headers(client):
    for path in ("/", "/api/health", "/lessons/01-wrenches-and-screws", "/static/js/course.js"):
        h = client.get(path).headers
        csp = h["content-security-policy"]
        assert "default-src 'self'" in csp and "frame-ancestors 'none'" in csp and "script-src 'self';" in csp
        assert h["x-content-type-options"] == "nosniff" and h["referrer-policy"] == "same-origin"


def test_host_check_beyond_loopback(monkeypatch):
    from fastapi.testclient import TestClient

    from app.main import app
    from app.settings import settings

    monkeypatch.setattr(settings, "host", "0.0.0.0")
    monkeypatch.setattr(settings, "allowed_hosts", ("zmp.example.org",))
    c = TestClient(app)
    assert c.get("/api/health", headers={"host": "evil.example.com"}).status_code == 400
    assert c.get("/api/health", headers={"host": "zmp.example.org:8000"}).status_code == 200
    assert c.get("/api/health", headers={"host": "127.0.0.1:8000"}).status_code == 200
    monkeypatch.setattr(settings, "host", "127.0.0.1")
    assert c.get("/api/health", headers={"host": "evil.example.com"}).status_code == 200


def test_busy_server_answers_503_with_retry_after(client, monkeypatch):
    from app.settings import settings  # noqa: F401
    from app.workers import get_pool

    pool = get_pool()
    monkeypatch.setattr(pool, "per_owner", 1)
    import threading

    out = {}
    t = threading.Thread(target=lambda: out.setdefault("r", client.post("/api/synthesis?job=busy-1", json=SYNTH)))
    t.start()
    deadline = time.monotonic() + 30
    while registry.find("busy-1") is None and time.monotonic() < deadline:
        time.sleep(0.02)
    r = client.post("/api/synthesis", json=SYNTH)
    assert r.status_code == 503 and int(r.headers["retry-after"]) >= 1 and r.json()["error"] == "busy"
    client.delete("/api/jobs/busy-1")
    t.join(30)


def _raw(port, data: bytes) -> socket.socket:
    s = socket.create_connection(("127.0.0.1", port))
    s.sendall(data)
    return s


def test_a_client_that_goes_away_cancels_its_computation(live_server):
    port = int(live_server.rsplit(":", 1)[1])
    body = json.dumps(SYNTH).encode()
    s = _raw(port, b"POST /api/synthesis?job=gone-1 HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                   b"X-Screwzmp-Client: leaving-client-1\r\nContent-Type: application/json\r\n"
                   b"Content-Length: %d\r\n\r\n" % len(body) + body)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        job = registry.find("gone-1", "h:leaving-client-1")
        if job is not None and job.fraction > 0:
            break
        time.sleep(0.02)
    assert job is not None and job.state == "running"
    s.close()  # the page was closed
    deadline = time.monotonic() + 10
    while job.state == "running" and time.monotonic() < deadline:
        time.sleep(0.05)
    assert job.state == "cancelled" and "went away" in job.message


def test_a_slow_body_is_timed_out(live_server, monkeypatch):
    from app.settings import settings

    monkeypatch.setattr(settings, "body_timeout", 0.5)
    port = int(live_server.rsplit(":", 1)[1])
    s = _raw(port, b"POST /api/zmp HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                   b"Content-Length: 100\r\n\r\n{\"force\":")
    s.settimeout(10)
    t0 = time.monotonic()
    data = s.recv(4096)
    assert data.startswith(b"HTTP/1.1 408") and time.monotonic() - t0 < 5
    s.close()
