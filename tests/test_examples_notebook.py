"""The notebook of examples/ runs top to bottom (nbclient, no browser) and stops meshcat's server."""

from __future__ import annotations

import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "examples").glob("*.ipynb"))


def test_there_is_a_notebook():
    assert NOTEBOOKS


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs(path, tmp_path):
    import nbformat
    import psutil
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    before = {p.pid for p in psutil.process_iter()}
    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
    assert "commands sent" in outputs and "Talos: ZMP" in outputs
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors
    # the meshcat server the notebook started is gone
    left = [p for p in psutil.process_iter(["cmdline"]) if p.pid not in before
            and any("meshcat" in a for a in (p.info["cmdline"] or []))]
    assert not left, [p.info["cmdline"] for p in left]
