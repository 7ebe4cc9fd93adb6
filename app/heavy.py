"""How a heavy route runs: in a worker process, with its job, its limits and its client.

A heavy route is an ``async def`` that validates its (small) body, then::

    return await run_heavy(request, "app.routes.synthesis:synthesis_task", body, job=job)

:func:`run_heavy`

* registers the job ``job`` (if given) for the request's client (:mod:`app.jobs`), so that the
  worker's progress reports reach ``/api/jobs/{job}`` and its event stream, and ``DELETE``
  reaches the worker;
* submits the task to the executor (:func:`app.workers.get_pool`) — which may answer
  :class:`app.workers.ServerBusy` (503 with ``Retry-After``, see :mod:`app.main`);
* waits for the result *or* for the client to go away (the connection closed: the page was
  closed or reloaded), in which case the computation is cancelled;
* answers the worker's rendered JSON bytes as they are.

A route whose body may be large (a batch of 200,000 rows) does not let FastAPI parse it in the
server process: it declares the model with :func:`json_body` (for the OpenAPI schema) and passes
the raw bytes to a task that validates them with :func:`validate_json` in the worker, so even
a body of invalid rows costs the event loop nothing but the reading.
"""

from __future__ import annotations

import asyncio
import json
import math
from typing import Any, Optional

import numpy as np
from fastapi import Request
from fastapi.responses import Response
from pydantic import BaseModel, ValidationError

from screwzmp.errors import Cancelled

from .clients import client_id
from .jobs import registry
from .workers import TaskError, TaskTimeLimit, WorkerLost, get_pool, render_json

__all__ = ["MAX_ERRORS", "ClientGone", "InvalidBody", "json_body", "run_heavy", "validate_json"]

#: a 422 lists at most this many validation errors (and says how many there were)
MAX_ERRORS = 5


class ClientGone(Exception):
    """The client closed the connection while its computation ran (it was cancelled)."""


async def _disconnected(request: Request) -> None:
    """Return once the client has closed the connection (the body was already read)."""
    while True:
        message = await request.receive()
        if message["type"] == "http.disconnect":
            return


def time_limit_body(seconds: float) -> bytes:
    return render_json({
        "detail": f"the computation needed more than the server's limit of {seconds:g} s of CPU "
                  "time: ask for less (fewer samples, a shorter motion, a smaller batch)",
        "error": "time_limit", "values": {"cpu_seconds": seconds}})


async def run_heavy(request: Request, fn: str, payload: Any, *, job: Optional[str] = None,
                    cpu_limit: Optional[float] = None, raw: bool = False) -> Any:
    """Run task ``fn(payload, progress)`` in a worker for this request (see the module text).

    Returns a :class:`Response` with the task's bytes, or the task's Python result when
    ``raw`` is true (the route finishes the answer itself, e.g. a widget pushing its scene).
    """
    owner = client_id(request)
    pool = get_pool()
    holder: dict = {}

    def on_cancel() -> None:
        h = holder.get("handle")
        if h is not None:
            h.cancel("cancelled")

    on_progress = None
    if job is not None:
        registry.start(job, owner, on_cancel=on_cancel)  # Cancelled if a DELETE came first

        def on_progress(fraction: float, message: str) -> None:
            registry.update(job, owner, fraction=fraction, message=message, state="running")

    try:
        handle = await pool.run(fn, payload, owner=owner, cpu_limit=cpu_limit, on_progress=on_progress)
    except BaseException:
        if job is not None:
            registry.discard(job, owner)  # it never started: a retry may use the same id
        raise
    holder["handle"] = handle
    if job is not None:
        j = registry.find(job, owner)
        if j is not None and j.cancel_requested:
            handle.cancel("cancelled")
        registry.update(job, owner, message="started")

    result_f = asyncio.ensure_future(handle.result())
    gone_f = asyncio.ensure_future(_disconnected(request))
    try:
        done, _ = await asyncio.wait({result_f, gone_f}, return_when=asyncio.FIRST_COMPLETED)
    except asyncio.CancelledError:  # the server cancelled this request (shutdown, disconnect)
        handle.cancel("abandoned: the page went away")
        raise
    finally:
        gone_f.cancel()
    if result_f not in done:
        handle.cancel("abandoned: the page went away")
        try:
            await result_f
        except BaseException:
            pass
        if job is not None:
            registry.update(job, owner, state="cancelled", message="cancelled: the page went away")
        raise ClientGone()
    try:
        result = result_f.result()
    except Cancelled:
        if job is not None:
            registry.update(job, owner, state="cancelled", message="cancelled")
        raise
    except TaskError as exc:
        if job is not None:
            registry.update(job, owner, state="failed", message=exc.message[:200])
        return Response(exc.body, status_code=exc.status, media_type="application/json")
    except TaskTimeLimit as exc:
        if job is not None:
            registry.update(job, owner, state="failed", message="time limit")
        if raw:
            raise
        return Response(time_limit_body(exc.seconds), status_code=422, media_type="application/json")
    except WorkerLost:
        if job is not None:
            registry.update(job, owner, state="failed", message="the computation failed")
        raise
    if job is not None:
        registry.update(job, owner, state="done", fraction=1.0, message="done")
    if raw:
        return result
    if isinstance(result, (bytes, bytearray)):
        return Response(bytes(result), media_type="application/json")
    return Response(render_json(result), media_type="application/json")


# -- raw JSON bodies validated in the worker -------------------------------------------------------
class InvalidBody(Exception):
    """Validation of a raw body failed (in the worker): the app's 422 body, already rendered."""


def validation_body(errors: list[dict], total: int) -> dict:
    """The app's 422 for request validation: ``detail`` (one sentence, the first few errors),
    ``error`` = "invalid_request", ``errors`` (at most MAX_ERRORS of ``{loc, msg}``) and
    ``error_count`` (how many there were in all)."""
    shown = errors[:MAX_ERRORS]
    parts = []
    for err in shown:
        loc = [str(p) for p in err.get("loc", ()) if p not in ("body", "query", "path")]
        where = ".".join(loc) if loc else "request"
        msg = err.get("msg", "is not valid")
        if err.get("type") == "finite_number":
            msg = "must be a finite number (NaN and infinity are not allowed)"
        parts.append(f"{where}: {msg}")
    detail = "; ".join(parts) or "the request is not valid"
    if total > len(shown):
        detail += f" (and {total - len(shown)} more errors)"
    return {
        "detail": detail,
        "error": "invalid_request",
        "errors": [{"loc": [p if isinstance(p, (int, str)) else str(p) for p in e.get("loc", ())],
                    "msg": str(e.get("msg", ""))} for e in shown],
        "error_count": total,
    }


def _invalid(errors: list[dict], total: int):
    body = validation_body(errors, total)
    return TaskError(422, render_json(body), "invalid_request", body["detail"])


def numeric_rows(value: Any, name: str, width: Optional[int], max_rows: int,
                 errors: list[dict]) -> Optional[np.ndarray]:
    """A JSON list of rows of numbers as an (N, width) float array, checked by type (a bool or a
    string is not a number), length and finiteness; problems are appended to ``errors`` (the
    first MAX_ERRORS only; the return is then None). ``width`` None: rows of any one length."""
    def err(loc, msg, typ):
        errors.append({"loc": ("body", name) + tuple(loc), "msg": msg, "type": typ})

    if not isinstance(value, list):
        err((), "Input should be a valid list", "list_type")
        return None
    if not 1 <= len(value) <= max_rows:
        err((), f"List should have between 1 and {max_rows} rows, not {len(value)}", "too_long")
        return None
    before = len(errors)
    w = width if width is not None else (len(value[0]) if isinstance(value[0], list) else -1)
    for i, row in enumerate(value):
        if type(row) is not list or len(row) != w:
            err((i,), f"every row of {name} must be a list of {w} numbers" if w >= 0
                else f"every row of {name} must be a list of numbers", "row_type")
        else:
            for j, x in enumerate(row):
                t = type(x)
                if (t is not float and t is not int) or (t is float and not math.isfinite(x)):
                    if t is float:
                        err((i, j), "must be a finite number (NaN and infinity are not allowed)", "finite_number")
                    else:
                        err((i, j), "Input should be a valid number", "float_type")
                    if len(errors) - before >= MAX_ERRORS:
                        break
        if len(errors) - before >= MAX_ERRORS:
            break
    if len(errors) > before:
        return None
    return np.asarray(value, dtype=float)


def validate_json(model: type[BaseModel], raw: bytes, arrays: Optional[dict[str, tuple]] = None) -> BaseModel:
    """``model`` from the raw JSON body, for a heavy route (runs in the worker); a failure raises
    :class:`app.workers.TaskError` (422 with the app's validation body, the first MAX_ERRORS
    errors only, and ``error_count``).

    ``arrays`` names the large fields: ``{field: (width or None, max_rows, placeholder)}``.
    Those are checked by :func:`numeric_rows` (a type scan and one numpy conversion — pydantic
    takes seconds on 200,000 rows and builds a million error objects when all are wrong), the
    rest by the model, with the placeholder standing in; the model then holds the arrays.
    """
    arrays = arrays or {}
    try:
        data = json.loads(raw)
    except (ValueError, UnicodeDecodeError) as exc:
        raise _invalid([{"loc": ("body",), "msg": f"JSON decode error: {exc}"[:200], "type": "json_invalid"}],
                       1) from None
    if not isinstance(data, dict):
        raise _invalid([{"loc": ("body",), "msg": "Input should be a JSON object", "type": "dict_type"}], 1)
    unknown = [k for k in data if k not in model.model_fields]
    if unknown:
        errs = [{"loc": ("body", k[:100]), "msg": "Extra inputs are not permitted", "type": "extra_forbidden"}
                for k in unknown[:MAX_ERRORS]]
        raise _invalid(errs, len(unknown))
    errors: list[dict] = []
    found = {}
    for name, (width, max_rows, placeholder) in arrays.items():
        if name in data and data[name] is not None:
            found[name] = numeric_rows(data[name], name, width, max_rows, errors)
            data[name] = placeholder
    try:
        obj = model.model_validate(data)
    except ValidationError as exc:
        for e in exc.errors(include_url=False, include_input=False, include_context=False)[:MAX_ERRORS]:
            errors.append({"loc": ("body",) + tuple(e["loc"]), "msg": e["msg"], "type": e["type"]})
        raise _invalid(errors, exc.error_count() + len(errors)) from None
    if errors:
        raise _invalid(errors, len(errors))
    for name, arr in found.items():
        object.__setattr__(obj, name, arr)
    return obj


def json_body(model: type[BaseModel]) -> dict:
    """``openapi_extra`` documenting a raw JSON body as ``model`` (its nested models go to the
    schema's components; see :func:`app.main.create_app`)."""
    schema = model.model_json_schema(ref_template="#/components/schemas/{model}")
    defs = schema.pop("$defs", {})
    return {
        "requestBody": {"required": True, "content": {"application/json": {"schema": schema}}},
        "x-screwzmp-components": {**defs, model.__name__: schema},
    }
