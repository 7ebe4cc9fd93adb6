"""The ``screwzmp`` console script: ``screwzmp serve [--host H] [--port P] [--workers N]`` serves
the course (``--workers``: several server processes, see ``app/multiworker.py``).

Installed from a wheel, the app is the package ``screwzmp.app`` (the repository's ``app/``
folder, mapped by setuptools); run from the repository it is ``app``. The uvicorn target is
derived from this module's own package, so both work.
"""

from __future__ import annotations

import argparse
import os
import sys

from .settings import Settings


def _parser() -> argparse.ArgumentParser:
    env = Settings.from_env()  # the defaults: SCREWZMP_HOST, SCREWZMP_PORT, SCREWZMP_WORKERS
    p = argparse.ArgumentParser(prog="screwzmp", description="screwzmp: the ZMP course and its REST API")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("serve", help="serve the course and the API (uvicorn)")
    s.add_argument("--host", default=env.host,
                   help="address to listen on (default 127.0.0.1; 0.0.0.0 for every interface)")
    s.add_argument("--port", type=int, default=env.port,
                   help="port (default 8000)")
    s.add_argument("--workers", type=int, default=env.workers,
                   help="server processes sharing the port, each browser kept on one (default 1)")
    s.add_argument("--log-level", default="info", choices=["critical", "error", "warning", "info", "debug"])
    return p


def main(argv: list[str] | None = None) -> int:
    """The ``screwzmp`` command line: parse ``argv`` (default ``sys.argv[1:]``), run the
    subcommand, return the process exit code."""
    args = _parser().parse_args(argv)
    if args.command == "serve":
        import uvicorn

        if not 0 < args.port < 65536:
            print(f"screwzmp: --port must be 1..65535, not {args.port}", file=sys.stderr)
            return 2
        if args.workers > 1:
            import importlib

            os.environ.update(SCREWZMP_WORKERS=str(args.workers), SCREWZMP_HOST=args.host,
                              SCREWZMP_PORT=str(args.port))
            importlib.import_module(f"{__package__}.settings").reload()
            importlib.import_module(f"{__package__}.multiworker").main(args.workers, args.host, args.port)
            return 0
        target = f"{__package__}.main:app"
        print(f"screwzmp: serving on http://{args.host}:{args.port}  (API docs at /docs)", flush=True)
        from .__main__ import uvicorn_options

        uvicorn.run(target, **{**uvicorn_options(), "host": args.host, "port": args.port,
                               "log_level": args.log_level})
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
