"""Pydantic building blocks shared by the routes: finite numbers and fixed-length vectors.

JSON from Python's parser may carry ``NaN`` and ``Infinity``; :data:`Finite` refuses them, so a
route never sees a non-finite number. Numbers are strict: ``true``/``false`` and ``"1.5"`` are
not numbers (an integer is a valid float); request bodies (:class:`Strict`) are strict in every
field (no bool for an int, no number for a string). Shapes are checked here; meaning is checked by the library
(which raises :class:`screwzmp.errors.ScrewZmpError`, turned into 422 by :mod:`app.main`).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["Finite", "Matrix", "Strict", "Vec2", "Vec3", "Vector"]

Finite = Annotated[float, Field(allow_inf_nan=False, strict=True)]
Vec2 = Annotated[list[Finite], Field(min_length=2, max_length=2)]
Vec3 = Annotated[list[Finite], Field(min_length=3, max_length=3)]
Vector = list[Finite]
Matrix = list[list[Finite]]


class Strict(BaseModel):
    """Base for request bodies: unknown fields are an error (a typo is not silently ignored),
    and no value is coerced (a boolean is not a number)."""

    model_config = ConfigDict(extra="forbid", strict=True)
