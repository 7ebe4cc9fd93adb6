"""Force-plate / F/T-sensor recordings: load them, and compute their centre of pressure.

Two text formats are read (auto-detected from the header line):

* the BDS tab-separated format (``Time[s]  Fx[N] ... Mz[Nm]  COPx[cm]  COPy[cm]``), and
* CSV (comma or semicolon separated) with columns ``Fx, Fy, Fz, Mx, My, Mz`` and optionally
  ``Time``/``t``, ``COPx``, ``COPy``.

A column's unit may follow its name in brackets or parentheses (``Fz[N]``, ``My (N.mm)``,
``COPx[cm]``); without one, SI units are assumed. Everything is converted to SI (N, N·m, m, s).
A file that cannot be read raises :class:`~screwzmp.errors.RecordingFormatError` with a sentence
that says which line and column are wrong and what was expected.
"""

from __future__ import annotations

import pathlib
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from screwzmp.errors import InvalidInputError, RecordingFormatError
from screwzmp.zmp.sensors import sensor_cop

__all__ = ["BUNDLED", "Recording", "bundled_recording", "load_recording"]

_DATA = pathlib.Path(__file__).resolve().parent.parent / "data" / "force_plate"
#: Recordings shipped as package data (see ``screwzmp/data/force_plate/README.md``).
BUNDLED = {"BDS00001": _DATA / "BDS00001.txt"}

_REQUIRED = ("fx", "fy", "fz", "mx", "my", "mz")
_ALIASES = {"time": "time", "t": "time", "copx": "copx", "copy": "copy", "cop_x": "copx", "cop_y": "copy"}
_UNITS = {
    "force": {"n": 1.0, "kn": 1e3},
    "moment": {"nm": 1.0, "n.m": 1.0, "n*m": 1.0, "n·m": 1.0, "nmm": 1e-3, "n.mm": 1e-3, "n*mm": 1e-3, "n·mm": 1e-3},
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3},
    "time": {"s": 1.0, "ms": 1e-3},
}
_KIND = {"fx": "force", "fy": "force", "fz": "force", "mx": "moment", "my": "moment", "mz": "moment",
         "copx": "length", "copy": "length", "time": "time"}
_HEADER = re.compile(r"^\s*([A-Za-z_]+)\s*(?:[\[(]\s*([^\])]*)\s*[\])])?\s*$")


@dataclass(frozen=True)
class Recording:
    """A loaded recording, SI units, sensor/plate axes.

    ``forces``, ``moments``: (N, 3), the moments about the sensor origin; ``time`` (N,) or None;
    ``cop_lab`` (N, 2) — the file's own CoP columns in metres — or None; ``dz`` the sensor origin
    height above the surface used by :meth:`cop` by default.
    """

    forces: np.ndarray
    moments: np.ndarray
    time: np.ndarray | None = None
    cop_lab: np.ndarray | None = None
    source: str = ""
    columns: tuple[str, ...] = field(default_factory=tuple)
    dz: float = 0.0

    def __len__(self) -> int:
        return int(self.forces.shape[0])

    @property
    def rate_hz(self) -> float | None:
        """The sampling rate (Hz) from the median time step; None without at least two times."""
        if self.time is None or len(self.time) < 2:
            return None
        return float(1.0 / np.median(np.diff(self.time)))

    def cop(self, dz: float | None = None, min_fz: float = 1.0, invalid: str = "nan") -> np.ndarray:
        """The library's CoP (N, 3) in plate axes from Fx..Mz (see
        :func:`screwzmp.zmp.sensors.sensor_cop`); samples with |Fz| ≤ ``min_fz`` N are NaN."""
        return sensor_cop(self.forces, self.moments, self.dz if dz is None else dz, min_fz, invalid)

    def cop_series(self, dz: float | None = None, step: int = 1) -> dict:
        """The CoP series for a plot, one sample in ``step`` (samples 0, ``step``, 2 ``step``, ...).

        ``time`` (M,) s or None; ``cop`` (M, 2) the library's CoP (:meth:`cop`, plate axes, m,
        NaN where |F_z| ≤ 1 N); and, when the file has its own CoP columns, ``cop_lab`` (M, 2)
        and ``max_difference``, the largest |library - lab| coordinate difference over *all*
        samples, not only the ones kept (m; None when no sample has both). M = ceil(N / step).
        """
        if isinstance(step, bool) or not isinstance(step, (int, np.integer)) or step < 1:
            raise InvalidInputError("step must be a positive integer", step=repr(step))
        cop = self.cop(dz=dz)
        out = {"time": None if self.time is None else self.time[::step], "cop": cop[::step, :2]}
        if self.cop_lab is not None:
            d = cop[:, :2] - self.cop_lab
            out["cop_lab"] = self.cop_lab[::step]
            out["max_difference"] = float(np.nanmax(np.abs(d))) if np.isfinite(d).any() else None
        return out


def _err(msg: str, **values: Any) -> RecordingFormatError:
    return RecordingFormatError(msg, **values)


def _text(src: Any) -> tuple[str, str]:
    if isinstance(src, (bytes, bytearray)):
        try:
            return bytes(src).decode("utf-8-sig"), "upload"
        except UnicodeDecodeError:
            raise _err("the file is not a text file (it is not UTF-8): upload a .txt or .csv "
                       "table of numbers") from None
    if isinstance(src, pathlib.Path) or (
        isinstance(src, str) and src and "\n" not in src and len(src) < 4096
        and (pathlib.Path(src).is_file() or not any(c in src for c in ",;\t"))
    ):
        p = pathlib.Path(src)
        if not p.exists():
            raise _err(f"no such recording file: {p}", path=str(p))
        return _text(p.read_bytes())[0], str(p)
    if isinstance(src, str):
        return src, "text"
    raise _err("a recording must be given as a path, text or bytes")


def _parse_header(line: str, sep: str) -> tuple[list[str], dict[str, tuple[int, float]]]:
    names = [c.strip() for c in line.split(sep)]
    cols: dict[str, tuple[int, float]] = {}
    for i, raw in enumerate(names):
        m = _HEADER.match(raw)
        if not m:
            raise _err(f"header column {i + 1} ({raw!r}) is not a column name like 'Fz[N]'",
                       column=i + 1, name=raw)
        key = m.group(1).lower()
        key = _ALIASES.get(key, key)
        if key not in _KIND:
            continue  # an extra column we do not use
        unit = (m.group(2) or "").strip().lower().replace(" ", "")
        table = _UNITS[_KIND[key]]
        if unit == "":
            scale = 1.0
        elif unit in table:
            scale = table[unit]
        else:
            raise _err(
                f"column {raw!r} has the unit {m.group(2)!r}, which is not understood; use one "
                f"of {sorted(table)}", column=raw, unit=m.group(2),
            )
        if key in cols:
            raise _err(f"the column {m.group(1)} appears twice in the header", column=raw)
        cols[key] = (i, scale)
    missing = [k for k in _REQUIRED if k not in cols]
    if missing:
        pretty = ", ".join(k[0].upper() + k[1:] for k in missing)
        raise _err(
            f"the header has no column for {pretty}; a recording needs Fx, Fy, Fz, Mx, My, Mz "
            f"(found: {', '.join(names)})", missing=missing, header=names,
        )
    return names, cols


def load_recording(src: Any, dz: float = 0.0) -> Recording:
    """Read a recording from a path, a text or bytes (an upload). See the module docstring."""
    text, source = _text(src)
    lines = text.splitlines()
    first = next((i for i, ln in enumerate(lines) if ln.strip() and not ln.lstrip().startswith("#")), None)
    if first is None:
        raise _err("the file is empty: it needs a header line and rows of numbers")
    head = lines[first]
    sep = "\t" if "\t" in head else (";" if head.count(";") > head.count(",") else ",")
    names, cols = _parse_header(head, sep)
    ncol = len(names)
    rows = [(k + 1, ln) for k, ln in enumerate(lines[first + 1:], start=first + 1) if ln.strip()]
    if not rows:
        raise _err("the file has a header but no rows of numbers")
    data = np.empty((len(rows), ncol))
    for r, (lineno, ln) in enumerate(rows):
        parts = ln.split(sep)
        if len(parts) != ncol:
            raise _err(f"line {lineno} has {len(parts)} values but the header has {ncol} columns",
                       line=lineno, values=len(parts), columns=ncol)
        try:
            data[r] = [float(p) for p in parts]
        except ValueError:
            bad = next(j for j, p in enumerate(parts) if not _isfloat(p))
            raise _err(f"line {lineno}, column {names[bad]!r}: {parts[bad].strip()!r} is not a number",
                       line=lineno, column=names[bad], value=parts[bad].strip()) from None
    if not np.all(np.isfinite(data)):
        r, j = np.argwhere(~np.isfinite(data))[0]
        raise _err(f"line {rows[r][0]}, column {names[j]!r}: NaN or infinity is not a measurement",
                   line=rows[r][0], column=names[j])

    def col(k: str) -> np.ndarray:
        i, s = cols[k]
        return data[:, i] * s

    F = np.column_stack([col("fx"), col("fy"), col("fz")])
    M = np.column_stack([col("mx"), col("my"), col("mz")])
    t = col("time") if "time" in cols else None
    cop = np.column_stack([col("copx"), col("copy")]) if ("copx" in cols and "copy" in cols) else None
    return Recording(F, M, t, cop, source, tuple(names), float(dz))


def _isfloat(s: str) -> bool:
    try:
        float(s)
        return True
    except ValueError:
        return False


def bundled_recording(name: str = "BDS00001") -> Recording:
    """A recording shipped with the library (see ``BUNDLED``)."""
    if name not in BUNDLED:
        raise _err(f"no bundled recording {name!r}; available: {sorted(BUNDLED)}", name=name)
    return load_recording(BUNDLED[name])
