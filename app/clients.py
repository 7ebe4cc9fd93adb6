"""Who is asking: the client identity that owns jobs and is counted by admission control.

A browser gets an opaque random token in the cookie ``screwzmp_client`` on its first answer
(``HttpOnly``, ``SameSite=Strict``, path ``/``); every later request of that browser — page
loads, widget updates, event streams, websockets — carries it, so its jobs are its own and its
share of the heavy work is counted together. A script may send the header
``X-Screwzmp-Client: <token>`` instead (a script that neither keeps cookies nor sends the
header is a new client at every request: it gets its results, but cannot follow its jobs by
id). A websocket without either is known by its address.

The token is ``w<k>-<random>``: ``k`` is the index of the server process that issued it. With
several server processes (:mod:`app.multiworker`) the front process sends each connection to
process ``k`` of its token, so a browser always lands on the process that holds its jobs and
its scenes.
"""

from __future__ import annotations

import re
import secrets

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .settings import settings

__all__ = ["COOKIE", "HEADER", "ClientCookieMiddleware", "client_id", "new_token", "worker_index"]

COOKIE = "screwzmp_client"
HEADER = "x-screwzmp-client"
_TOKEN = re.compile(r"^[A-Za-z0-9_-]{8,64}$")
_SCOPE_KEY = "screwzmp.client"


def worker_index() -> int:
    """This server process's index among ``SCREWZMP_WORKERS`` (0 when alone)."""
    return settings.worker_index


def new_token() -> str:
    """A fresh client token ``w<worker>-<22 url-safe characters>`` (the worker index tells
    which server process issued it)."""
    return f"w{worker_index()}-{secrets.token_urlsafe(16)}"


def _from_headers(scope: Scope) -> tuple[str | None, bool]:
    """(identity, from_cookie) of the request's headers."""
    header_value = None
    for k, v in scope.get("headers", ()):
        if k == b"cookie":
            for part in v.decode("latin-1").split(";"):
                name, _, value = part.strip().partition("=")
                if name == COOKIE and _TOKEN.match(value):
                    return value, True
        elif k == HEADER.encode():
            value = v.decode("latin-1").strip()
            if _TOKEN.match(value):
                header_value = "h:" + value
    return header_value, False


def client_id(scope_or_request) -> str:
    """The identity of the request's client (see the module docstring)."""
    scope = getattr(scope_or_request, "scope", scope_or_request)
    cached = scope.get(_SCOPE_KEY)
    if cached:
        return cached
    ident, _ = _from_headers(scope)
    if ident is None:
        client = scope.get("client") or ("unknown", 0)
        ident = f"ip:{client[0]}"
    scope[_SCOPE_KEY] = ident
    return ident


class ClientCookieMiddleware:
    """Gives a browser without the cookie a fresh token (on the answer of this request; the
    request itself already counts under that token)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """ASGI entry: read the client cookie of an HTTP or WebSocket request, or issue one on
        the HTTP answer when it is missing."""
        if scope["type"] not in ("http", "websocket"):
            return await self.app(scope, receive, send)
        ident, from_cookie = _from_headers(scope)
        if ident is not None or scope["type"] != "http":
            if ident is not None:
                scope[_SCOPE_KEY] = ident
            return await self.app(scope, receive, send)
        token = new_token()  # this request and the browser's next ones (it keeps the cookie)
        scope[_SCOPE_KEY] = token
        cookie = f"{COOKIE}={token}; Path=/; HttpOnly; SameSite=Strict".encode()

        async def send_with_cookie(message: Message) -> None:
            if message["type"] == "http.response.start":
                message = dict(message)
                message["headers"] = list(message.get("headers", ())) + [(b"set-cookie", cookie)]
            await send(message)

        await self.app(scope, receive, send_with_cookie)
