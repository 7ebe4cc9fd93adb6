"""The ``screwzmp`` console script: ``screwzmp serve [--host H] [--port P]`` serves the course.

Installed from a wheel, the app is the package ``screwzmp.app`` (the repository's ``app/``
folder, mapped by setuptools); run from the repository it is ``app``. The uvicorn target is
derived from this module's own package, so both work.
"""

from __future__ import annotations

import argparse
import os
import sys


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="screwzmp", description="screwzmp: the ZMP course and its REST API")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("serve", help="serve the course and the API (uvicorn)")
    s.add_argument("--host", default=os.environ.get("SCREWZMP_HOST", "127.0.0.1"),
                   help="address to listen on (default 127.0.0.1; 0.0.0.0 for every interface)")
    s.add_argument("--port", type=int, default=int(os.environ.get("SCREWZMP_PORT", "8000")),
                   help="port (default 8000)")
    s.add_argument("--log-level", default="info", choices=["critical", "error", "warning", "info", "debug"])
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "serve":
        import uvicorn

        if not 0 < args.port < 65536:
            print(f"screwzmp: --port must be 1..65535, not {args.port}", file=sys.stderr)
            return 2
        target = f"{__package__}.main:app"
        print(f"screwzmp: serving on http://{args.host}:{args.port}  (API docs at /docs)", flush=True)
        uvicorn.run(target, host=args.host, port=args.port, log_level=args.log_level)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
