"""The app skeleton: health, index, error mapping (422 with a message, never 500)."""

from __future__ import annotations

import pytest

from app.jsonresp import to_jsonable
from screwzmp.errors import InvalidInputError, ScrewZmpError


def test_health(client):
    r = client.get("/api/health")
    assert r.status_code == 200
    body = r.json()
    assert body["status"] == "ok" and body["screwzmp"]


def test_index_page(client):
    r = client.get("/")
    assert r.status_code == 200 and "screwzmp" in r.text


def test_openapi_docs(client):
    assert client.get("/docs").status_code == 200
    assert "/api/health" in client.get("/openapi.json").json()["paths"]


def test_error_family_is_value_error_with_values():
    err = InvalidInputError("the normal must not be zero", normal=[0, 0, 0])
    assert isinstance(err, ScrewZmpError) and isinstance(err, ValueError)
    assert str(err) == "the normal must not be zero" and err.values["normal"] == [0, 0, 0]


def test_non_finite_floats_become_null():
    import numpy as np

    assert to_jsonable(np.array([1.0, np.nan, np.inf])) == [1.0, None, None]
    assert to_jsonable({"a": np.float64("nan"), "b": np.int64(3)}) == {"a": None, "b": 3}


def _content():
    """Answers as the routes build them: dicts of lists, tuples, numpy arrays and scalars,
    sometimes with a NaN or an infinity."""
    import numpy as np
    from hypothesis import strategies as st
    from hypothesis.extra.numpy import arrays

    leaf = st.one_of(
        st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6), st.booleans(),
        st.none(), st.text(max_size=5),
        st.floats(allow_nan=True, allow_infinity=True).map(np.float64),
        st.integers(-100, 100).map(np.int64), st.booleans().map(np.bool_),
        arrays(np.float64, st.integers(0, 6), elements=st.floats(allow_nan=True, allow_infinity=True)),
        arrays(np.int64, st.integers(0, 4), elements=st.integers(-5, 5)),
    )
    return st.recursive(leaf, lambda kids: st.one_of(
        st.lists(kids, max_size=4), st.tuples(kids, kids),
        st.dictionaries(st.text(max_size=4), kids, max_size=4)), max_leaves=20)


from hypothesis import given  # noqa: E402


@given(_content())
def test_the_fast_json_path_writes_what_the_careful_one_does(content):
    """The answers' encoder (C encoder, numpy by ``default``, a slow path on NaN) gives the
    same JSON as converting everything first with to_jsonable (non-finite floats as null)."""
    import json

    from app.jsonresp import dumps

    assert json.loads(dumps(content)) == json.loads(json.dumps(to_jsonable(content), allow_nan=False))


def test_job_progress_and_cancel_in_process(client):
    """The in-process job API (library callers): progress, cancel, event stream."""
    from app.jobs import ANY_OWNER, progress_callback, registry
    from screwzmp.errors import Cancelled

    cb = progress_callback("t-1")
    cb(0.5, "half way")
    assert registry.get("t-1").fraction == 0.5
    assert registry.cancel("t-1")["id"] == "t-1"
    with pytest.raises(Cancelled):
        cb(0.6, "more")
    assert client.get("/api/jobs/bad id!").status_code == 422
    registry.update("t-1", ANY_OWNER, state="done")
    assert registry.get("t-1").state == "done"


def test_a_finished_job_id_can_be_reused():
    from app.jobs import ANY_OWNER, progress_callback, registry, run_with_job
    from screwzmp.errors import Cancelled

    def work(progress=None):
        progress(0.5, "half")
        return 42

    cb = progress_callback("reuse-1")
    registry.cancel("reuse-1")
    with pytest.raises(Cancelled):
        cb(0.1, "x")
    registry.update("reuse-1", ANY_OWNER, state="cancelled")
    assert run_with_job("reuse-1", work) == 42  # the old cancel does not leak into a new run
    assert registry.get("reuse-1").state == "done"
    registry.cancel("fresh-1")  # cancelled before it ever started: the run is refused
    with pytest.raises(Cancelled):
        run_with_job("fresh-1", work)



def test_the_lessons_are_read_at_start_up_not_by_the_first_request(monkeypatch):
    """Reading and rendering the lessons takes seconds of CPU: the server does it while it
    starts, so that the first learner's page does not hold every other client."""
    from fastapi.testclient import TestClient

    import app.lessons as lessons
    from app.main import app

    monkeypatch.setattr(lessons, "_cache", {})
    with TestClient(app):
        assert len(lessons._cache) == len(list(lessons.lessons_dir().glob("[0-9]*-*.md"))) >= 10
