"""``python -m app``: serve the app with uvicorn on SCREWZMP_HOST:SCREWZMP_PORT (127.0.0.1:8000)."""

from __future__ import annotations

import os

import uvicorn


def main() -> None:
    host = os.environ.get("SCREWZMP_HOST", "127.0.0.1")
    port = int(os.environ.get("SCREWZMP_PORT", "8000"))
    print(f"screwzmp: serving on http://{host}:{port}  (API docs at /docs)")
    uvicorn.run(f"{__package__}.main:app", host=host, port=port, log_level="info")


if __name__ == "__main__":
    main()
