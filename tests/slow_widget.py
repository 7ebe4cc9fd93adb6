"""A long test widget (its ``update`` takes ``progress``), importable by the worker processes.

``n`` steps, each reporting progress; the numbers answer ``n`` and the process that computed it.
"""

from __future__ import annotations

import os

from app import widgets as W
from screwzmp.progress import report

TITLE = "slow"


def controls(params):
    return [W.slider("n", "n", 1, 10, 3, step=1)]


def update(values, params, progress=None):
    for i in range(int(values["n"])):
        report(progress, (i + 1) / values["n"], f"step {i + 1}")
    return W.Output(numbers=[W.Number("n", "n", values["n"]), W.Number("pid", "pid", os.getpid())])
