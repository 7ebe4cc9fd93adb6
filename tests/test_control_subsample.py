"""Thinning a simulation's time series for an answer (:func:`screwzmp.control.subsample_series`)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.control import subsample_series


def _series(n: int) -> dict:
    return {"t": np.arange(n) * 1e-3, "q": np.arange(3 * n, dtype=float).reshape(n, 3),
            "joints": ["q4", "q6"], "tipped": False, "short": np.zeros(n + 1), "parameters": {"a": 1}}


def test_keeps_one_in_every_and_the_last():
    d = _series(11)
    out = subsample_series(d, 11, 4)
    assert out["t"].tolist() == [0.0, 0.004, 0.008, 0.010]
    assert out["q"][:, 0].tolist() == [0.0, 12.0, 24.0, 30.0]
    # values that are not time series of length n are kept as they are
    assert out["joints"] is d["joints"] and out["parameters"] is d["parameters"] and out["tipped"] is False
    assert out["short"] is d["short"]
    # the input is not modified
    assert len(d["t"]) == 11


def test_every_one_keeps_everything():
    d = _series(7)
    out = subsample_series(d, 7, 1)
    assert out is not d and all(out[k] is d[k] for k in d)


@settings(deadline=None, max_examples=60)
@given(st.integers(1, 300), st.integers(1, 100))
def test_first_last_and_spacing(n, every):
    out = subsample_series(_series(n), n, every)
    idx = np.rint(out["t"] * 1e3).astype(int)
    assert idx[0] == 0 and idx[-1] == n - 1
    assert np.all(np.diff(idx) >= 1) and np.all(np.diff(idx) <= every)
    assert len(idx) == -(-n // every) + (0 if (n - 1) % every == 0 else 1)
