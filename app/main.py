"""The FastAPI application object, ``app.main:app``.

* Mounts every ``router`` found in the modules of :mod:`app.routes` (one area per module, so
  that adding an area needs no edit here).
* Turns every :class:`screwzmp.errors.ScrewZmpError` into HTTP 422 with its message, and
  request-validation errors into 422 with a readable sentence naming the first few errors
  (:func:`app.heavy.validation_body`; the OpenAPI schema describes exactly that body). Anything
  else is a bug: it is logged and answered 500 with a short text (never a stack trace).
* Heavy work goes to worker processes (:mod:`app.workers`, started with the app and stopped
  with it); too much of it answers 503 with ``Retry-After`` (:class:`app.workers.ServerBusy`).
* Guards (:mod:`app.middleware`, :mod:`app.clients`): a request body limit (``MAX_BODY``
  unless a route says otherwise, refused before it is read when ``Content-Length`` says so, cut
  off at the limit otherwise), a timeout for slow bodies, security headers, the Host check
  beyond loopback, and the client cookie that owns jobs.
"""

from __future__ import annotations

import asyncio
import contextlib
import importlib
import logging
import pkgutil
import threading

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import Response
from starlette.exceptions import HTTPException as StarletteHTTPException

from screwzmp import __version__
from screwzmp.errors import ScrewZmpError

from . import routes as routes_pkg
from .clients import ClientCookieMiddleware
from .heavy import ClientGone, validation_body
from .jsonresp import NumpyJSONResponse, to_jsonable
from .memory import idle_trimmer
from .middleware import (
    BodyTimeoutMiddleware,
    HostCheckMiddleware,
    JsonTooLargeMiddleware,
    SecurityHeadersMiddleware,
)
from .settings import settings
from .workers import ServerBusy, TaskTimeLimit, WorkerLost, get_pool

__all__ = ["app", "create_app"]

log = logging.getLogger("screwzmp.app")


#: default request-body limit (bytes); heavy routes with large bodies set their own
MAX_BODY = 256 * 1024

_VALIDATION_SCHEMA = {
    "title": "ValidationErrorAnswer",
    "type": "object",
    "required": ["detail", "error", "errors", "error_count"],
    "properties": {
        "detail": {"type": "string", "description": "one sentence naming the first few errors"},
        "error": {"type": "string", "enum": ["invalid_request"]},
        "errors": {"type": "array", "maxItems": 5, "items": {
            "type": "object", "required": ["loc", "msg"],
            "properties": {"loc": {"type": "array", "items": {"anyOf": [{"type": "string"}, {"type": "integer"}]}},
                           "msg": {"type": "string"}}}},
        "error_count": {"type": "integer", "description": "how many errors the request had (at least)"},
    },
}
_ERROR_SCHEMA = {
    "title": "ErrorAnswer",
    "type": "object",
    "required": ["detail", "error"],
    "properties": {
        "detail": {"type": "string", "description": "what is wrong, in one sentence"},
        "error": {"type": "string", "description": "kind of error (invalid_request, invalid_input, "
                  "zmp_undefined, cancelled, time_limit, ...)"},
        "values": {"type": "object", "description": "the offending values"},
        "errors": _VALIDATION_SCHEMA["properties"]["errors"],
        "error_count": {"type": "integer"},
    },
}

_lifespans = 0
_lifespan_lock = threading.Lock()


def _warm_lessons() -> None:
    """Parse every lesson (cached by :func:`app.lessons.all_lessons`); a lesson that fails is
    reported when it is asked for, as before."""
    from .lessons import all_lessons

    try:
        all_lessons()
    except Exception:  # pragma: no cover - a broken lesson file: its page says so
        logging.getLogger("screwzmp.app").exception("the lessons could not be read at start-up")


@contextlib.asynccontextmanager
async def _lifespan(application: FastAPI):
    """Start the heavy-work executor with the (first) server of this process; stop it with the last."""
    global _lifespans
    pool = get_pool()
    with _lifespan_lock:
        _lifespans += 1
        if _lifespans == 1:
            pool.start()
    # read and render the lessons before the first request (2-4 s of CPU): done lazily, the first
    # lesson request held the event loop, and every other client, for that long
    await asyncio.to_thread(_warm_lessons)
    trimmer = asyncio.ensure_future(idle_trimmer(settings.idle_trim))
    try:
        yield
    finally:
        trimmer.cancel()
        with _lifespan_lock:
            _lifespans -= 1
            last = _lifespans == 0
        if last:
            pool.close()


def _openapi(application: FastAPI):
    """FastAPI's schema, with the app's real 422 body and the raw-body routes' components."""
    from fastapi.openapi.utils import get_openapi

    if application.openapi_schema:
        return application.openapi_schema
    schema = get_openapi(title=application.title, version=application.version,
                         description=application.description, routes=application.routes)
    comps = schema.setdefault("components", {}).setdefault("schemas", {})
    comps["HTTPValidationError"] = _VALIDATION_SCHEMA
    comps.pop("ValidationError", None)
    comps["ErrorAnswer"] = _ERROR_SCHEMA
    for path in schema.get("paths", {}).values():
        for op in path.values():
            if not isinstance(op, dict):
                continue
            extra = op.pop("x-screwzmp-components", None)
            if extra:
                comps.update(extra)
            responses = op.setdefault("responses", {})
            if "422" in responses or op.get("requestBody") or op.get("parameters"):
                responses["422"] = {"description": "The request is not valid, or the library says "
                                    "it has no answer (a sentence in `detail`)",
                                    "content": {"application/json": {
                                        "schema": {"$ref": "#/components/schemas/ErrorAnswer"}}}}
    application.openapi_schema = schema
    return schema


def create_app() -> FastAPI:
    """Build the FastAPI application: middleware, error handlers, the API routers, the pages
    and the OpenAPI schema with the common 422 answer."""
    application = FastAPI(
        title="screwzmp",
        version=__version__,
        description=(
            "The Zero-Moment Point of biped robots, done geometrically with screws and "
            "wrenches (van Oort & Stramigioli; Vukobratović et al.). SI units; angles in "
            "radians; every 6-vector states its order: Plücker `(m; f)` or pinocchio `[f; τ]`."
        ),
        default_response_class=NumpyJSONResponse,
        lifespan=_lifespan,
        docs_url=None,  # /docs and /redoc are served offline by app.routes.pages
        redoc_url=None,
    )

    @application.exception_handler(ScrewZmpError)
    async def _screwzmp_error(_: Request, exc: ScrewZmpError):
        return NumpyJSONResponse(
            status_code=422,
            content={"detail": exc.message, "error": exc.kind, "values": to_jsonable(exc.values)},
        )

    @application.exception_handler(RequestValidationError)
    async def _validation_error(_: Request, exc: RequestValidationError):
        errors = exc.errors()
        return NumpyJSONResponse(status_code=422, content=to_jsonable(validation_body(list(errors[:5]), len(errors))))

    @application.exception_handler(ServerBusy)
    async def _busy(_: Request, exc: ServerBusy):
        return NumpyJSONResponse(status_code=503, headers={"Retry-After": str(exc.retry_after)},
                                 content={"detail": exc.message, "error": "busy", "retry_after": exc.retry_after})

    @application.exception_handler(TaskTimeLimit)
    async def _time_limit(_: Request, exc: TaskTimeLimit):
        from .heavy import time_limit_body

        return Response(time_limit_body(exc.seconds), status_code=422, media_type="application/json")

    @application.exception_handler(ClientGone)
    async def _gone(_: Request, exc: ClientGone):
        return Response(status_code=499)  # nobody reads it: the client closed the connection

    @application.exception_handler(WorkerLost)
    async def _lost(_: Request, exc: WorkerLost):
        log.error("a heavy computation failed: %s", exc)
        return NumpyJSONResponse(status_code=500, content={
            "detail": "internal error: this is a bug in screwzmp (the computation failed)", "error": "bug"})

    @application.exception_handler(StarletteHTTPException)
    async def _http_error(_: Request, exc: StarletteHTTPException):
        if exc.status_code == 413:
            detail = "the request body is larger than this route accepts"
        else:
            detail = exc.detail if isinstance(exc.detail, str) else "the request was refused"
        return NumpyJSONResponse(status_code=exc.status_code, headers=getattr(exc, "headers", None),
                                 content={"detail": detail, "error": f"http_{exc.status_code}"})

    @application.exception_handler(Exception)
    async def _bug(_: Request, exc: Exception):  # pragma: no cover - only on bugs
        log.exception("unhandled error")
        return NumpyJSONResponse(
            status_code=500,
            content={"detail": "internal error: this is a bug in screwzmp", "error": "bug"},
        )

    for mod in sorted(pkgutil.iter_modules(routes_pkg.__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{routes_pkg.__name__}.{mod.name}")
        router = getattr(module, "router", None)
        if router is not None:  # the default body limit (a route may set its own, larger)
            application.include_router(router, max_body_size=MAX_BODY)
        setup = getattr(module, "setup", None)
        if callable(setup):  # e.g. static mounts
            setup(application)
    application.openapi = lambda: _openapi(application)
    # outermost last: host check, then headers, client cookie, body timeout
    application.add_middleware(JsonTooLargeMiddleware)
    application.add_middleware(BodyTimeoutMiddleware)
    application.add_middleware(ClientCookieMiddleware)
    application.add_middleware(SecurityHeadersMiddleware)
    application.add_middleware(HostCheckMiddleware)
    return application


app = create_app()
