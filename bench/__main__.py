"""``python -m bench``: run every ``bench/bench_*.py`` module's ``main()`` and print a summary.

Each benchmark measures a ratio against a baseline computed in the same run (never absolute
seconds compared with a constant) and returns a list of result dicts; the summary goes to
stdout and ``bench/results/latest.json``.
"""

from __future__ import annotations

import importlib
import json
import pathlib
import pkgutil
import sys

import bench


def main(argv: list[str]) -> int:
    """Run every ``bench_*`` module (or those named in ``argv``), print and save their rows;
    returns the exit code."""
    wanted = set(argv)
    results = []
    for mod in sorted(pkgutil.iter_modules(bench.__path__), key=lambda m: m.name):
        if not mod.name.startswith("bench_"):
            continue
        if wanted and mod.name not in wanted and mod.name[6:] not in wanted:
            continue
        module = importlib.import_module(f"bench.{mod.name}")
        print(f"== {mod.name}", flush=True)
        for res in module.main() or []:
            res.setdefault("bench", mod.name)
            results.append(res)
            print("   " + json.dumps(res), flush=True)
    out = pathlib.Path(bench.__file__).parent / "results"
    out.mkdir(exist_ok=True)
    (out / "latest.json").write_text(json.dumps(results, indent=2))
    failed = [r for r in results if r.get("ok") is False]
    print(f"{len(results)} measurements, {len(failed)} below target")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
