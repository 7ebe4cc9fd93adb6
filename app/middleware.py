"""The app's HTTP guards (pure ASGI middlewares, no per-request threads):

* :class:`SecurityHeadersMiddleware` — every answer carries a Content-Security-Policy that lets
  a page load scripts, styles, images and connections only from this app's own origin
  (``'self'``; the 3D viewer's textures and workers from ``blob:``/``data:``), refuses framing
  (``frame-ancestors 'none'``, and ``X-Frame-Options: DENY`` for old browsers),
  ``X-Content-Type-Options: nosniff``, ``Referrer-Policy: same-origin`` and
  ``Cross-Origin-Opener-Policy: same-origin``. Styles allow ``'unsafe-inline'``: plotly.js
  and the meshcat viewer set ``style`` attributes; no inline script runs on the course pages.
  The API documentation pages (``/docs``, ``/redoc``) start their viewer with one inline
  script, which their policy allows.
* :class:`HostCheckMiddleware` — when the server listens beyond loopback, a request whose
  ``Host`` is not in ``SCREWZMP_ALLOWED_HOSTS`` (or a loopback name) is answered 400 (DNS
  rebinding: another site's page cannot talk to the server under its own name).
* :class:`JsonTooLargeMiddleware` — a body over a route's limit is refused by Starlette's own body
  limiter with a plain-text "Content Too Large" before the app's handlers run; this rewrites that
  413 into the app's JSON refusal (``detail`` a sentence, ``error`` ``http_413``), as every other
  refusal is.
* :class:`BodyTimeoutMiddleware` — a client has ``SCREWZMP_BODY_TIMEOUT`` seconds (20) to send
  its request body; a slower one gets 408 and is disconnected (uvicorn already times out idle
  keep-alive connections, ``timeout_keep_alive``, and a slow header, ``h11_max_incomplete_event_size``).
"""

from __future__ import annotations

import asyncio
import json

from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .memory import note_request
from .settings import LOOPBACK_HOSTS, settings

__all__ = [
    "CSP",
    "DOCS_CSP",
    "BodyTimeoutMiddleware",
    "HostCheckMiddleware",
    "JsonTooLargeMiddleware",
    "SecurityHeadersMiddleware",
]

CSP = ("default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
       "img-src 'self' data: blob:; font-src 'self' data:; connect-src 'self'; "
       "worker-src 'self' blob:; object-src 'none'; base-uri 'self'; form-action 'self'; "
       "frame-ancestors 'none'")
DOCS_CSP = CSP.replace("script-src 'self'", "script-src 'self' 'unsafe-inline'")
_DOCS = ("/docs", "/redoc")

_COMMON = [
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"same-origin"),
    (b"x-frame-options", b"DENY"),
    (b"cross-origin-opener-policy", b"same-origin"),
]


class SecurityHeadersMiddleware:
    """Adds the security headers (CSP, nosniff, frame and referrer policies) to every HTTP
    answer; the API docs pages get the looser CSP they need."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app
        self._headers = _COMMON + [(b"content-security-policy", CSP.encode())]
        self._docs_headers = _COMMON + [(b"content-security-policy", DOCS_CSP.encode())]

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """ASGI entry: pass the request on and add the headers to the answer's start message."""
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        note_request()  # for the idle trim of app.memory
        extra = self._docs_headers if scope.get("path", "").startswith(_DOCS) else self._headers

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                message = dict(message)
                have = {k.lower() for k, _ in message.get("headers", ())}
                message["headers"] = list(message.get("headers", ())) + [h for h in extra if h[0] not in have]
            await send(message)

        await self.app(scope, receive, send_with_headers)


def _host_name(scope: Scope) -> str:
    for k, v in scope.get("headers", ()):
        if k == b"host":
            host = v.decode("latin-1").strip().lower()
            if host.startswith("["):
                return host[: host.find("]") + 1]
            return host.rsplit(":", 1)[0] if host.count(":") == 1 else host
    return ""


def serving_beyond_loopback(bind_host: str) -> bool:
    return bind_host not in ("127.0.0.1", "localhost", "::1")


class HostCheckMiddleware:
    """Refuse a ``Host`` outside the configured list (only when bound beyond loopback, unless
    ``enforce`` is given)."""

    def __init__(self, app: ASGIApp, enforce: bool | None = None) -> None:
        self.app = app
        self.enforce = enforce

    def _active(self) -> bool:
        return self.enforce if self.enforce is not None else serving_beyond_loopback(settings.host)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """ASGI entry: let loopback and allowed hosts through, answer 400 to any other Host header."""
        if scope["type"] not in ("http", "websocket") or not self._active():
            return await self.app(scope, receive, send)
        host = _host_name(scope)
        if host in LOOPBACK_HOSTS or host in settings.allowed_hosts:
            return await self.app(scope, receive, send)
        if scope["type"] == "websocket":
            await send({"type": "websocket.close", "code": 1008, "reason": "host not allowed"})
            return
        body = json.dumps({"detail": f"this server does not answer for the host {host[:100]!r}",
                           "error": "host_not_allowed"}).encode()
        await send({"type": "http.response.start", "status": 400,
                    "headers": [(b"content-type", b"application/json"),
                                (b"content-length", str(len(body)).encode())]})
        await send({"type": "http.response.body", "body": body})


class BodyTimeoutMiddleware:
    """408 for a client that takes longer than ``timeout`` seconds to send its body."""

    def __init__(self, app: ASGIApp, timeout: float | None = None) -> None:
        self.app = app
        self.timeout = timeout

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """ASGI entry: pass the request on, answering 408 when its body does not arrive within the
        timeout."""
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        timeout = self.timeout if self.timeout is not None else settings.body_timeout
        loop = asyncio.get_running_loop()
        deadline = loop.time() + timeout
        body_done = False
        started = False

        async def timed_receive() -> Message:
            nonlocal body_done
            if body_done:
                return await receive()  # after the body: only the disconnect, whenever it comes
            left = deadline - loop.time()
            try:
                message = await asyncio.wait_for(receive(), max(0.001, left))
            except asyncio.TimeoutError:
                raise _SlowClient() from None
            if message["type"] != "http.request" or not message.get("more_body", False):
                body_done = True
            return message

        async def tracking_send(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, timed_receive, tracking_send)
        except _SlowClient:
            if started:
                raise
            body = b'{"detail":"the request body came too slowly","error":"timeout"}'
            await send({"type": "http.response.start", "status": 408,
                        "headers": [(b"content-type", b"application/json"), (b"connection", b"close"),
                                    (b"content-length", str(len(body)).encode())]})
            await send({"type": "http.response.body", "body": body})


TOO_LARGE_BODY = json.dumps({"detail": "the request body is larger than this route accepts",
                             "error": "http_413"}).encode()


class JsonTooLargeMiddleware:
    """Answer a 413 that is not JSON (Starlette's body limiter's plain text) with the app's JSON
    sentence; every other answer passes untouched."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """ASGI entry: pass the request on, rewriting a plain-text 413 into JSON."""
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        rewriting = False

        async def rewriting_send(message: Message) -> None:
            nonlocal rewriting
            if message["type"] == "http.response.start" and message["status"] == 413:
                headers = dict(message.get("headers", []))
                if not headers.get(b"content-type", b"").startswith(b"application/json"):
                    rewriting = True
                    kept = [(k, v) for k, v in message.get("headers", [])
                            if k not in (b"content-type", b"content-length")]
                    await send({**message, "headers": kept + [
                        (b"content-type", b"application/json"),
                        (b"content-length", str(len(TOO_LARGE_BODY)).encode())]})
                    return
            if rewriting and message["type"] == "http.response.body":
                if not message.get("more_body", False):
                    await send({"type": "http.response.body", "body": TOO_LARGE_BODY})
                return
            await send(message)

        await self.app(scope, receive, rewriting_send)


class _SlowClient(HTTPException):
    """An HTTPException, so that FastAPI's body reading passes it on (answered 408)."""

    def __init__(self) -> None:
        super().__init__(status_code=408, detail="the request body came too slowly")
