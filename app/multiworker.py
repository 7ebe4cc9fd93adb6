"""Several server processes behind one port, each browser always on the same one.

``make serve WORKERS=4`` (``SCREWZMP_WORKERS=4 python -m app``) starts one small *front* process
and four server processes (each a uvicorn with the whole app and its own heavy-work pool of
``SCREWZMP_POOL`` processes, by default cores / 4).

Why sticky, and by what
    A page's state lives in one process: its scene (the hub keeps what each open view shows and
    pushes to its websocket), its jobs (progress, cancel, event stream) and its admission count.
    Sharing that between processes would need a store and a fan-out for every scene message; a
    page's requests are instead all sent to the process that holds its state. The key is the
    client token of :mod:`app.clients`: process ``k`` issues tokens ``w<k>-…`` in the cookie
    ``screwzmp_client``, which the browser sends on every request, event stream and websocket of
    the page, so the front sends every connection carrying ``w<k>-`` to process ``k``. A
    connection without the cookie (a browser's first page load, a script) goes to the next
    process in turn; the cookie it gets back names that process from then on.

    If a process dies it is restarted; its pages reconnect their scene websockets (to the new
    process of the same index) and, finding an empty scene, send their controls again
    (``course.js``, on ``screwzmp-scene-connected`` with ``reconnect``) — the state is rebuilt
    from what the page shows. A job that was running there is lost; the page's request fails
    and the learner presses the button again.

How connections move
    The front accepts a TCP connection, *peeks* (``MSG_PEEK``, nothing is consumed) at the
    request head until it has the headers (at most 16 KiB, 10 s: a client that trickles its
    headers slower is dropped here, before it reaches any server), picks the process, and hands
    the socket itself over a Unix socket pair (``SCM_RIGHTS``, :func:`socket.send_fds`). The
    server process adopts it with ``loop.connect_accepted_socket`` into uvicorn's own protocol:
    after the hand-over the front is out of the way (no proxying of bytes, no extra hop, the
    websocket is served directly). Keep-alive connections stay with their process, which is
    right: a browser's connections all carry the same cookie.
"""

from __future__ import annotations

import asyncio
import os
import re
import signal
import socket
import subprocess
import sys
import time

__all__ = ["main", "pick_worker", "serve_worker"]

_COOKIE = re.compile(rb"(?im)^cookie:.*?\bscrewzmp_client=w(\d+)-")
_HEAD_LIMIT = 16 * 1024
_HEAD_TIMEOUT = 10.0


def pick_worker(head: bytes, n: int, fallback: int) -> int:
    """The process index for a connection whose first bytes are ``head``."""
    m = _COOKIE.search(head.split(b"\r\n\r\n", 1)[0])
    if m:
        return int(m.group(1)) % n
    return fallback % n


# -- a server process --------------------------------------------------------------------------------
def serve_worker(index: int, ctl_fd: int) -> None:  # pragma: no cover - a child process
    """Run the app in this process, serving the connections the front hands over on ``ctl_fd``."""
    import importlib

    import uvicorn

    uvicorn_options = importlib.import_module(f"{__package__}.__main__").uvicorn_options

    os.environ["SCREWZMP_WORKER_INDEX"] = str(index)
    importlib.import_module(f"{__package__}.settings").reload()
    ctl = socket.socket(fileno=ctl_fd)
    ctl.setblocking(False)

    class HandedServer(uvicorn.Server):
        async def startup(self, sockets=None):
            # a listening socket nobody connects to (uvicorn wants one); the real connections come
            # from the front
            dummy = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            dummy.bind(("127.0.0.1", 0))
            dummy.listen(1)
            await super().startup(sockets=[dummy])
            loop = asyncio.get_running_loop()
            config = self.config

            def create_protocol(_loop=None):
                return config.http_protocol_class(config=config, server_state=self.server_state,
                                                  app_state=self.lifespan.state, _loop=_loop)

            def readable() -> None:
                while True:
                    try:
                        msg, fds, _, _ = socket.recv_fds(ctl, 256, 64)
                    except (BlockingIOError, InterruptedError):
                        return
                    except OSError:
                        loop.remove_reader(ctl.fileno())
                        self.should_exit = True
                        return
                    if not msg and not fds:  # the front is gone
                        loop.remove_reader(ctl.fileno())
                        self.should_exit = True
                        return
                    for fd in fds:
                        sock = socket.socket(fileno=fd)
                        sock.setblocking(False)
                        loop.create_task(loop.connect_accepted_socket(create_protocol, sock))

            loop.add_reader(ctl.fileno(), readable)

    config = uvicorn.Config(f"{__package__}.main:app", **uvicorn_options())
    HandedServer(config).run()


# -- the front -------------------------------------------------------------------------------------
class Front:
    def __init__(self, n: int, host: str, port: int) -> None:
        self.n, self.host, self.port = n, host, port
        self.procs: list = [None] * n
        self.ctls: list = [None] * n
        self._next = 0
        self._stopping = False

    def spawn(self, k: int) -> None:
        mine, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        env = dict(os.environ, SCREWZMP_WORKER_INDEX=str(k))
        proc = subprocess.Popen([sys.executable, "-m", f"{__package__}.multiworker", "serve", str(k),
                                 str(theirs.fileno())],
                                pass_fds=[theirs.fileno()], env=env)
        theirs.close()
        mine.setblocking(True)
        old = self.ctls[k]
        self.procs[k], self.ctls[k] = proc, mine
        if old is not None:
            old.close()

    async def handle(self, conn: socket.socket) -> None:
        loop = asyncio.get_running_loop()
        deadline = loop.time() + _HEAD_TIMEOUT
        head = b""
        try:
            while b"\r\n\r\n" not in head and len(head) < _HEAD_LIMIT:
                fut = loop.create_future()
                loop.add_reader(conn.fileno(), lambda: fut.done() or fut.set_result(None))
                try:
                    await asyncio.wait_for(fut, max(0.01, deadline - loop.time()))
                finally:
                    loop.remove_reader(conn.fileno())
                new = conn.recv(_HEAD_LIMIT, socket.MSG_PEEK)
                if not new:
                    conn.close()
                    return
                if new == head:  # nothing new yet: do not spin on a half head
                    await asyncio.sleep(0.005)
                head = new
        except (asyncio.TimeoutError, OSError):
            conn.close()
            return
        k = pick_worker(head, self.n, self._next)
        if not _COOKIE.search(head):
            self._next += 1
        try:
            socket.send_fds(self.ctls[k], [b"c"], [conn.fileno()])
        except OSError:
            pass
        conn.close()

    async def run(self) -> None:
        for k in range(self.n):
            self.spawn(k)
        lsock = socket.create_server((self.host, self.port), backlog=2048)
        lsock.setblocking(False)
        loop = asyncio.get_running_loop()
        stop = asyncio.Event()
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, stop.set)

        def accept() -> None:
            while True:
                try:
                    conn, _ = lsock.accept()
                except (BlockingIOError, InterruptedError):
                    return
                except OSError:
                    return
                conn.setblocking(False)
                loop.create_task(self.handle(conn))

        loop.add_reader(lsock.fileno(), accept)
        print(f"screwzmp: {self.n} server processes on http://{self.host}:{self.port} "
              f"(front pid {os.getpid()})", flush=True)
        while not stop.is_set():
            try:
                await asyncio.wait_for(stop.wait(), 1.0)
            except asyncio.TimeoutError:
                pass
            for k, p in enumerate(self.procs):
                if p is not None and p.poll() is not None and not stop.is_set():
                    print(f"screwzmp: server process {k} ended ({p.returncode}); restarting", flush=True)
                    self.spawn(k)
        loop.remove_reader(lsock.fileno())
        lsock.close()
        for p in self.procs:
            if p is not None and p.poll() is None:
                p.send_signal(signal.SIGTERM)
        t0 = time.monotonic()
        for p in self.procs:
            if p is not None:
                try:
                    p.wait(max(0.1, 15 - (time.monotonic() - t0)))
                except subprocess.TimeoutExpired:
                    p.kill()


def main(n: int, host: str, port: int) -> None:
    """Run the multi-worker front: ``n`` server processes behind one listening socket on
    ``host:port`` (blocks until stopped)."""
    asyncio.run(Front(n, host, port).run())


if __name__ == "__main__":  # pragma: no cover
    if sys.argv[1:2] == ["serve"]:
        serve_worker(int(sys.argv[2]), int(sys.argv[3]))
    else:
        from .settings import settings

        main(settings.workers, settings.host, settings.port)
