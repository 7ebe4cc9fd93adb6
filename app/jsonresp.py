"""JSON responses that understand numpy and never emit NaN.

FastAPI runs a route's plain return value through ``jsonable_encoder``, which does not know
numpy: a route that computes with numpy returns ``NumpyJSONResponse(content)`` (or
``to_jsonable(...)``). Arrays and numpy scalars become lists and numbers; a non-finite float
(NaN, ±inf) has no JSON spelling and becomes ``null``, so a response never fails to serialise
(which would be a 500). The app also uses this class for its error answers.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
from fastapi.responses import JSONResponse

__all__ = ["NumpyJSONResponse", "dumps", "to_jsonable"]


def to_jsonable(obj: Any) -> Any:
    """Turn numpy arrays/scalars, tuples, dicts and dataclass-free containers into JSON types."""
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "fc":
            arr = np.where(np.isfinite(obj), obj, np.nan).astype(float)
            return _clean(arr.tolist())
        return obj.tolist()
    if isinstance(obj, (np.floating, float)):
        f = float(obj)
        return f if math.isfinite(f) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    return obj


def _clean(x: Any) -> Any:
    if isinstance(x, list):
        return [_clean(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def _numpy_default(obj: Any) -> Any:
    # what the C encoder cannot write itself; non-finite floats raise ValueError (allow_nan
    # False), which sends the whole answer down the slow path that writes them as null
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    raise TypeError(f"{type(obj).__name__} is not JSON serialisable")


def dumps(content: Any) -> bytes:
    """``content`` as compact UTF-8 JSON with numpy arrays and scalars converted and every
    non-finite float written as ``null``. Fast path: the C encoder with numpy handled by
    ``default`` (a widget answer with long plot arrays: several times faster than walking it
    in Python); if a NaN or an infinity (or a non-string key) is met, :func:`to_jsonable` cleans the
    content first."""
    try:
        return json.dumps(content, ensure_ascii=False, allow_nan=False, separators=(",", ":"),
                          default=_numpy_default).encode("utf-8")
    except (ValueError, TypeError):  # a NaN, or a key or object the fast path does not write
        return json.dumps(
            to_jsonable(content), ensure_ascii=False, allow_nan=False, separators=(",", ":")
        ).encode("utf-8")


class NumpyJSONResponse(JSONResponse):
    """The app's default response class (see :mod:`app.main`)."""

    def render(self, content: Any) -> bytes:
        """``content`` as compact UTF-8 JSON (:func:`dumps`): numpy arrays and scalars
        converted, NaN and infinity as ``null``."""
        return dumps(content)
