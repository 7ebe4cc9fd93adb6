"""The course's scenes in a Jupyter notebook: send :mod:`screwzmp.scenes` commands to a meshcat
``Visualizer`` (meshcat's own zmq server, started as a subprocess), and stop it afterwards.

>>> vis = start_visualizer()               # doctest: +SKIP
>>> send(vis, scenes.viewer_style() + scenes.wrench_glyph("w", Wrench([0, 0, 35], [0, 0, -2.4])))
>>> vis.jupyter_cell()                     # the viewer inline in the notebook  # doctest: +SKIP
>>> stop_visualizer(vis)                   # doctest: +SKIP

The commands are the same objects the web app sends to its pages (``SetObject``,
``SetTransform``, ``SetProperty`` ... with their paths), so a notebook shows exactly what a
lesson shows. Everything is local (``tcp://127.0.0.1``): it works offline.
"""

from __future__ import annotations

from typing import Iterable

__all__ = ["send", "start_visualizer", "stop_visualizer"]


def start_visualizer():
    """A ``meshcat.Visualizer`` with its own zmq server on this machine."""
    import meshcat

    return meshcat.Visualizer()


def send(vis, commands: Iterable) -> int:
    """Send ``commands`` (from :mod:`screwzmp.scenes`) to ``vis``; returns how many."""
    n = 0
    for c in commands:
        vis.window.send(c)
        n += 1
    return n


def stop_visualizer(vis, timeout: float = 10.0) -> None:
    """Close ``vis``'s zmq socket and end the server subprocess it started (if any)."""
    w = vis.window
    sock = getattr(w, "zmq_socket", None)
    if sock is not None:
        sock.close(linger=0)
    proc = getattr(w, "server_proc", None)
    if proc is not None and proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout)
        except Exception:  # pragma: no cover - a server that ignores SIGTERM
            proc.kill()
            proc.wait(timeout)
