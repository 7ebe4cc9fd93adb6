"""Property-based API test over the WHOLE OpenAPI schema of ``app.main:app`` (every area's routes).

Schemathesis generates requests from ``/openapi.json`` (valid and invalid bodies, paths and
queries) and sends them in-process (ASGI). The property: **no request is answered with a server
error** (5xx); bad input must be a 4xx with a message. Bounded so that the whole module stays well
under 60 s on the shared machine: a few examples per operation, no shrinking, and a global time
budget after which the remaining operations are skipped (and reported).

Excluded: ``GET /api/jobs/{job_id}/events`` — a server-sent-event stream that by design stays
open until its job ends (a client opens it before starting the job); it is tested in
``tests/test_app_main.py``.
"""

from __future__ import annotations

import time

import pytest
import schemathesis
from hypothesis import HealthCheck, Phase, settings

from app.main import app

BUDGET_S = 40.0
EXAMPLES = 6
_START: list[float] = []

schema = schemathesis.openapi.from_asgi("/openapi.json", app).exclude(
    path_regex=r"^/api/jobs/\{job_id\}/events$"
)


@pytest.fixture(scope="module", autouse=True)
def _clock():
    _START.append(time.monotonic())
    yield


@schema.parametrize()
@settings(
    max_examples=EXAMPLES,
    deadline=None,
    phases=[Phase.explicit, Phase.generate],
    suppress_health_check=list(HealthCheck),
    derandomize=True,
)
def test_no_server_error(case):
    if _START and time.monotonic() - _START[0] > BUDGET_S:
        pytest.skip(f"time budget of {BUDGET_S:.0f} s used up")
    response = case.call()
    assert response.status_code < 500, (
        f"{case.method} {case.formatted_path} -> {response.status_code}: {response.text[:400]}"
    )
    ctype = str(response.headers.get("content-type", ""))
    if 400 <= response.status_code < 500 and "application/json" in ctype:
        body = response.json()
        assert isinstance(body, dict) and body.get("detail"), "a 4xx answer must carry a message"
