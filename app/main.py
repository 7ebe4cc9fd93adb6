"""The FastAPI application object, ``app.main:app``.

* Mounts every ``router`` found in the modules of :mod:`app.routes` (one area per module, so
  that adding an area needs no edit here).
* Turns every :class:`screwzmp.errors.ScrewZmpError` into HTTP 422 with its message, and
  request-validation errors into 422 with a readable sentence. Anything else is a bug: it is
  logged and answered 500 with a short text (never a stack trace).
"""

from __future__ import annotations

import importlib
import logging
import pkgutil

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError

from . import routes as routes_pkg
from .jsonresp import NumpyJSONResponse, to_jsonable
from screwzmp import __version__
from screwzmp.errors import ScrewZmpError

__all__ = ["app", "create_app"]

log = logging.getLogger("screwzmp.app")


def _describe_validation(exc: RequestValidationError) -> str:
    parts = []
    for err in exc.errors():
        loc = [str(p) for p in err.get("loc", ()) if p not in ("body", "query", "path")]
        where = ".".join(loc) if loc else "request"
        msg = err.get("msg", "is not valid")
        if err.get("type") == "finite_number":
            msg = "must be a finite number (NaN and infinity are not allowed)"
        parts.append(f"{where}: {msg}")
    return "; ".join(parts) or "the request is not valid"


def create_app() -> FastAPI:
    application = FastAPI(
        title="screwzmp",
        version=__version__,
        description=(
            "The Zero-Moment Point of biped robots, done geometrically with screws and "
            "wrenches (van Oort & Stramigioli; Vukobratović et al.). SI units; angles in "
            "radians; every 6-vector states its order: Plücker `(m; f)` or pinocchio `[f; τ]`."
        ),
        default_response_class=NumpyJSONResponse,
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
        return NumpyJSONResponse(
            status_code=422,
            content={
                "detail": _describe_validation(exc),
                "error": "invalid_request",
                "errors": to_jsonable(
                    [{"loc": list(e.get("loc", ())), "msg": e.get("msg", "")} for e in exc.errors()]
                ),
            },
        )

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
        if router is not None:
            application.include_router(router)
        setup = getattr(module, "setup", None)
        if callable(setup):  # e.g. static mounts
            setup(application)
    return application


app = create_app()
