"""Gait-lab trials in C3D format, read with ezc3d: force platforms and markers, SI units.

A C3D file stores analog channels (the force platforms' signals, ``ANALOG:RATE`` Hz) and 3D
marker trajectories (``POINT:RATE`` Hz), plus parameter groups that say how to read them. This
module reads both with `ezc3d <https://github.com/pyomeca/ezc3d>`_ (we never parse the binary
format ourselves) and turns the ``FORCE_PLATFORM`` group into one :class:`ForcePlatform` per
plate, with everything converted to SI (m, N, N·m, s):

* ``TYPE`` — 2 (six channels Fx, Fy, Fz, Mx, My, Mz already in N and N·length) or 4 (the same
  six channels, to be multiplied by the plate's 6×6 ``CAL_MATRIX``: ``[F; M] = C · channels``);
* ``CORNERS`` — the four corners of the plate's working surface in the lab (point units), in the
  C3D order: the plate axes are ``x ∥ c1 − c2``, ``y ⊥ x`` in the surface towards ``c1 − c4``,
  ``z = x × y`` (for most plates z points *down*, into the plate);
* ``ORIGIN`` — the offset between the transducer origin (where F and M are measured) and the
  centre of the working surface, in plate axes. Manufacturers disagree on its sign; as ezc3d
  does, a positive z is negated, so that here ``origin`` is always **the vector from the
  transducer origin to the surface centre** (its z is −depth for a z-down plate:
  −59.4 mm and −53.0 mm in the bundled ``Gait.c3d``);
* ``CHANNEL`` — which analog channels (1-based) carry the plate's six signals; their units come
  from ``ANALOG:UNITS`` (``N``, ``Nmm``, ``Nm``...).

**Action or reaction.** Labs disagree on whether a plate's channels give the force the subject
exerts *on the plate* or the reaction *on the subject* (``Gait.c3d``: the reaction — its
vertical force is +800 N upwards in the lab; the scale factors of its channels are negative).
Weight can only push down, so :attr:`ForcePlatform.reaction_sign` is read from the data: +1
when the largest normal force of the recording points up (out of the plate), −1 otherwise; the
ground reaction on the foot is ``reaction_sign · R · F``. The CoP does not depend on it.

The plate's surface centre is the mean of its corners (C3D convention, ezc3d's too), so the
transducer origin lies at ``centre − R · origin`` in the lab. Nothing is filtered or zeroed:
``FORCE_PLATFORM:ZERO`` (the frames of an unloaded baseline) is reported, not applied, as in
ezc3d.

Errors are :class:`~screwzmp.errors.RecordingFormatError` with a sentence saying what is wrong
(not a C3D file, no platform, parameters that contradict each other, too big).
"""

from __future__ import annotations

import os
import pathlib
import tempfile
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from screwzmp.errors import RecordingFormatError

__all__ = [
    "BUNDLED_C3D",
    "MAX_ANALOG_SAMPLES",
    "MAX_C3D_BYTES",
    "SUPPORTED_TYPES",
    "C3dTrial",
    "ForcePlatform",
    "read_c3d",
]

_DATA = pathlib.Path(__file__).resolve().parent.parent / "data" / "force_plate"
#: C3D trials shipped as package data (see ``screwzmp/data/force_plate/README.md``).
BUNDLED_C3D = {"Gait": _DATA / "Gait.c3d"}

#: Default bounds of :func:`read_c3d`: a file of at most 32 MB, at most 200 000 analog samples
#: per channel (200 s at 1 kHz).
MAX_C3D_BYTES = 32 * 1024 * 1024
MAX_ANALOG_SAMPLES = 200_000

#: The force-platform types understood (C3D manual, "FORCE_PLATFORM:TYPE").
SUPPORTED_TYPES = (2, 4)

_LENGTH = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}
_FORCE = {"n": 1.0, "kn": 1e3}
_MOMENT = {"nm": 1.0, "n.m": 1.0, "n*m": 1.0, "n·m": 1.0, "nmm": 1e-3, "n.mm": 1e-3,
           "n*mm": 1e-3, "n·mm": 1e-3, "knm": 1e3}


def _err(msg: str, **values: Any) -> RecordingFormatError:
    return RecordingFormatError(msg, **values)


@dataclass(frozen=True)
class ForcePlatform:
    """One force platform of a C3D trial, SI units.

    ``index`` 0-based; ``type`` 2 or 4; ``corners`` (4, 3) m, lab frame, C3D order;
    ``rotation`` (3, 3): columns = the plate axes in the lab (plate → lab); ``centre`` (3,) m,
    lab: the centre of the working surface; ``origin`` (3,) m, plate axes: from the transducer
    origin to the surface centre (see the module doc); ``channels`` (6,) 0-based analog
    indices; ``cal_matrix`` (6, 6) (type 4) or None; ``forces`` (N, 3) N and ``moments`` (N, 3)
    N·m: what the subject exerts **on the plate**, plate axes, the moments about the transducer
    origin; ``zero`` the ``FORCE_PLATFORM:ZERO`` frame range (1-based, reported only);
    ``reaction_sign`` ±1: the recorded ``(F, M)`` times it is the ground reaction on the subject
    (see the module doc). ``forces``/``moments`` are what the channels say (after calibration
    and units), unchanged.
    """

    index: int
    type: int
    corners: np.ndarray
    rotation: np.ndarray
    centre: np.ndarray
    origin: np.ndarray
    channels: tuple[int, ...]
    cal_matrix: np.ndarray | None
    forces: np.ndarray
    moments: np.ndarray
    zero: tuple[int, int] | None = None
    reaction_sign: float = 1.0

    @property
    def depth(self) -> float:
        """How far the transducer origin lies below the working surface (m), ≥ 0."""
        return float(abs(self.origin[2]))

    @property
    def transducer_origin(self) -> np.ndarray:
        """The transducer origin in the lab (3,) m: ``centre − R · origin``."""
        return self.centre - self.rotation @ self.origin

    @property
    def normal(self) -> np.ndarray:
        """The unit normal of the working surface pointing *out of* the plate, up into the lab."""
        z = self.rotation[:, 2]
        return -z if z[2] < 0 else z


@dataclass(frozen=True)
class C3dTrial:
    """A C3D trial: force platforms at ``analog_rate`` Hz, markers at ``marker_rate`` Hz.

    ``time`` (N,) s of the analog samples (0 at the first); ``marker_labels`` (K,);
    ``markers`` (F, K, 3) m, lab frame, NaN where a marker is missing; ``marker_time`` (F,) s.
    """

    analog_rate: float
    time: np.ndarray
    platforms: tuple[ForcePlatform, ...]
    marker_rate: float
    marker_labels: tuple[str, ...]
    markers: np.ndarray
    marker_time: np.ndarray
    source: str = ""
    point_units: str = "mm"
    extra: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.time.shape[0])


def _plate_frame(corners: np.ndarray) -> np.ndarray:
    """Plate axes from the corners (C3D manual; ezc3d ``computePfReferenceFrame``):
    ``x = c1 − c2``, ``z = x × (c1 − c4)``, ``y = z × x``, normalised; columns of the result."""
    x = corners[0] - corners[1]
    y0 = corners[0] - corners[3]
    z = np.cross(x, y0)
    y = np.cross(z, x)
    n = [np.linalg.norm(v) for v in (x, y, z)]
    if min(n) < 1e-9:
        raise _err("the plate's CORNERS are degenerate (two corners coincide or all four are on "
                   "a line), so its axes cannot be found", corners=corners.tolist())
    return np.column_stack([x / n[0], y / n[1], z / n[2]])


def _value(group: dict, name: str, gname: str, required: bool = True) -> Any:
    if name not in group:
        if required:
            raise _err(f"the C3D file has no {gname}:{name} parameter, which a force platform "
                       "needs", parameter=f"{gname}:{name}")
        return None
    return group[name]["value"]


def _unit_scale(unit: str, table: dict[str, float], what: str, channel: int) -> float:
    u = str(unit).strip().lower().replace(" ", "")
    if u in table:
        return table[u]
    raise _err(f"analog channel {channel + 1} ({what}) has the unit {unit!r}, which is not "
               f"understood; expected one of {sorted(table)}", channel=channel + 1, unit=str(unit))


def _as_path(src: Any, max_bytes: int) -> tuple[str, str, bool]:
    """A file path ezc3d can open: (path, source name, is_temporary)."""
    if isinstance(src, (bytes, bytearray, memoryview)):
        data = bytes(src)
        _check_bytes(data, max_bytes)
        fd, path = tempfile.mkstemp(suffix=".c3d", prefix="screwzmp-")
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        return path, "upload", True
    if isinstance(src, (str, pathlib.Path)):
        p = pathlib.Path(src)
        if not p.is_file():
            raise _err(f"no such C3D file: {p}", path=str(p))
        size = p.stat().st_size
        if size > max_bytes:
            raise _err(f"the C3D file is {size / 1e6:.1f} MB; at most {max_bytes / 1e6:.1f} MB "
                       "are accepted", size=size, limit=max_bytes)
        with p.open("rb") as fh:
            _check_bytes(fh.read(512), max_bytes, full=False)
        return str(p), str(p), False
    raise _err("a C3D trial must be given as a path or as the file's bytes")


def _check_bytes(data: bytes, max_bytes: int, full: bool = True) -> None:
    if len(data) > max_bytes:
        raise _err(f"the C3D file is {len(data) / 1e6:.1f} MB; at most {max_bytes / 1e6:.1f} MB "
                   "are accepted", size=len(data), limit=max_bytes)
    # A C3D file starts with a 512-byte header whose second byte is 0x50 (the C3D "key").
    if len(data) < 512 or data[1] != 0x50:
        raise _err("this is not a C3D file (a C3D file starts with a 512-byte header whose "
                   "second byte is 0x50); upload a .c3d file from a motion-capture system",
                   size=len(data))


def read_c3d(src: Any, *, max_bytes: int = MAX_C3D_BYTES,
             max_samples: int = MAX_ANALOG_SAMPLES) -> C3dTrial:
    """Read a C3D trial (a path, or the bytes of an upload) into SI units.

    Raises :class:`~screwzmp.errors.RecordingFormatError` if the file is not C3D, is larger
    than ``max_bytes`` or has more than ``max_samples`` analog samples, has no force platform,
    or its FORCE_PLATFORM / ANALOG parameters contradict each other.
    """
    import ezc3d

    if isinstance(src, str) and src in BUNDLED_C3D:
        src = BUNDLED_C3D[src]
    path, source, temporary = _as_path(src, max_bytes)
    try:
        try:
            c = ezc3d.c3d(path, extract_forceplat_data=False)
        except Exception as e:  # ezc3d raises RuntimeError/IOError with C++ messages
            raise _err(f"ezc3d could not read this C3D file ({str(e)[:200]}); it is damaged or "
                       "not a C3D file", reason=str(e)[:200]) from None
        _check_complete(c, path)
    finally:
        if temporary:
            os.unlink(path)
    return _trial(c, source, max_samples)


def _check_complete(c: Any, path: str) -> None:
    """A truncated file is read by ezc3d without complaint (it keeps the frames it found and
    rewrites its header). So compare the frame count the file's own header announces (C3D
    header words 4-5 (bytes 6-9): first and last frame, in the byte order of the processor type stored in
    the parameter section's 4th byte: 84 Intel / 85 DEC little-endian, 86 MIPS big-endian)
    with the frames ezc3d read."""
    import struct

    with open(path, "rb") as fh:
        head = fh.read(512)
        fh.seek(max(head[0] - 1, 0) * 512)
        ph = fh.read(4)
    if len(head) < 10 or len(ph) < 4:
        raise _err("the C3D file is truncated: it ends inside its header")
    order = ">" if ph[3] == 86 else "<"
    first, last = struct.unpack(order + "HH", head[6:10])
    announced = int(last) - int(first) + 1
    h = c["header"]["points"]
    got = int(h["last_frame"]) - int(h["first_frame"]) + 1
    if announced > 0 and got < announced:
        raise _err(f"the C3D file is truncated: its header announces {announced} frames but "
                   f"only {got} are in the file", announced=announced, frames=got)


def _trial(c: Any, source: str, max_samples: int) -> C3dTrial:
    par = c["parameters"]
    point = par.get("POINT", {})
    analog = par.get("ANALOG", {})
    units = _value(point, "UNITS", "POINT", required=False)
    unit = str(units[0]).strip() if units is not None and len(units) else "mm"
    if unit.lower() not in _LENGTH:
        raise _err(f"POINT:UNITS is {unit!r}; expected m, cm or mm", unit=unit)
    length = _LENGTH[unit.lower()]

    analogs = np.asarray(c["data"]["analogs"], dtype=float)
    if analogs.ndim != 3 or analogs.shape[0] != 1:
        raise _err("the analog data block of this C3D file has an unexpected shape",
                   shape=list(analogs.shape))
    analogs = analogs[0]  # (channels, samples)
    n_ch, n = analogs.shape
    if n > max_samples:
        raise _err(f"the trial has {n} analog samples; at most {max_samples} are accepted",
                   samples=n, limit=max_samples)
    if n < 2:
        raise _err("the trial has no analog samples, so it has no force-platform data",
                   samples=n)
    arate = float(np.ravel(_value(analog, "RATE", "ANALOG"))[0])
    prate = float(np.ravel(_value(point, "RATE", "POINT"))[0])
    if not (np.isfinite(arate) and arate > 0 and np.isfinite(prate) and prate > 0):
        raise _err("ANALOG:RATE and POINT:RATE must be positive sample rates (Hz)",
                   analog_rate=arate, point_rate=prate)

    fp = par.get("FORCE_PLATFORM")
    used = 0 if fp is None or "USED" not in fp else int(np.ravel(fp["USED"]["value"])[0])
    if used < 1:
        raise _err("this C3D file has no force platform (FORCE_PLATFORM:USED is 0 or missing), "
                   "so there is no ground reaction to compute a CoP or ZMP from", used=used)

    types = np.ravel(_value(fp, "TYPE", "FORCE_PLATFORM")).astype(int)
    corners = np.asarray(_value(fp, "CORNERS", "FORCE_PLATFORM"), dtype=float)
    origins = np.asarray(_value(fp, "ORIGIN", "FORCE_PLATFORM"), dtype=float)
    channels = np.asarray(_value(fp, "CHANNEL", "FORCE_PLATFORM"), dtype=int)
    cal = fp.get("CAL_MATRIX", {}).get("value")
    cal = None if cal is None else np.asarray(cal, dtype=float)
    zero = fp.get("ZERO", {}).get("value")
    aunits = list(_value(analog, "UNITS", "ANALOG", required=False) or [])

    def need(cond: bool, what: str, **values: Any) -> None:
        if not cond:
            raise _err(f"the FORCE_PLATFORM parameters are inconsistent: {what}", used=used, **values)

    need(types.size >= used, f"USED says {used} platforms but TYPE lists {types.size}",
         types=types.tolist())
    corners = corners.reshape(3, 4, -1) if corners.size % 12 == 0 and corners.size else corners
    need(corners.ndim == 3 and corners.shape[:2] == (3, 4) and corners.shape[2] >= used,
         f"CORNERS must hold 4 corners (x, y, z) for each of the {used} platforms",
         corners=list(corners.shape))
    origins = origins.reshape(3, -1) if origins.size % 3 == 0 and origins.size else origins
    need(origins.ndim == 2 and origins.shape[0] == 3 and origins.shape[1] >= used,
         f"ORIGIN must hold one (x, y, z) offset for each of the {used} platforms",
         origin=list(origins.shape))
    need(channels.ndim == 2 and channels.shape[0] >= 6 and channels.shape[1] >= used,
         f"CHANNEL must list 6 analog channels for each of the {used} platforms",
         channel=list(channels.shape))

    plates = []
    for i in range(used):
        t = int(types[i])
        if t not in SUPPORTED_TYPES:
            raise _err(f"force platform {i + 1} is of type {t}; this library reads types "
                       f"{', '.join(map(str, SUPPORTED_TYPES))} (six channels Fx..Mz)",
                       platform=i + 1, type=t)
        ch = channels[:6, i] - 1
        need(bool(np.all((ch >= 0) & (ch < n_ch))),
             f"platform {i + 1} reads analog channels {(ch + 1).tolist()} but the file has "
             f"{n_ch} analog channels", platform=i + 1)
        need(len(set(ch.tolist())) == 6, f"platform {i + 1} uses the same analog channel twice",
             platform=i + 1)
        raw = analogs[ch]  # (6, N)
        C = None
        if t == 4:
            need(cal is not None and cal.ndim == 3 and cal.shape[:2] == (6, 6) and cal.shape[2] > i,
                 f"platform {i + 1} is of type 4 but CAL_MATRIX has no 6×6 matrix for it",
                 platform=i + 1)
            C = cal[:, :, i].copy()
            need(bool(np.all(np.isfinite(C))), f"platform {i + 1}'s CAL_MATRIX is not finite")
            raw = C @ raw
        # units: forces then moments, from the first channel's ANALOG:UNITS of each kind
        fs = ms = 1.0
        if aunits:
            need(len(aunits) >= max(ch) + 1,
                 f"ANALOG:UNITS lists {len(aunits)} units but platform {i + 1} reads channel "
                 f"{max(ch) + 1}", platform=i + 1)
            fu = {str(aunits[k]).strip() for k in ch[:3]}
            mu = {str(aunits[k]).strip() for k in ch[3:]}
            need(len(fu) == 1 and len(mu) == 1,
                 f"platform {i + 1}'s force channels (or moment channels) have different units",
                 forces=sorted(fu), moments=sorted(mu))
            fs = _unit_scale(fu.pop(), _FORCE, "force", int(ch[0]))
            ms = _unit_scale(mu.pop(), _MOMENT, "moment", int(ch[3]))
        if not np.all(np.isfinite(raw)):
            raise _err(f"platform {i + 1}'s analog data contain NaN or infinity", platform=i + 1)
        cor = corners[:, :, i].T * length  # (4, 3) m, lab
        need(bool(np.all(np.isfinite(cor))), f"platform {i + 1}'s CORNERS are not finite",
             platform=i + 1)
        R = _plate_frame(cor)
        o = origins[:, i] * length
        need(bool(np.all(np.isfinite(o))), f"platform {i + 1}'s ORIGIN is not finite",
             platform=i + 1)
        if o[2] > 0:  # the sign convention ezc3d uses for types 1-4 (see the module doc)
            o = -o
        z = None
        if zero is not None and np.size(zero) >= 2:
            zz = np.ravel(zero).astype(int)
            z = (int(zz[0]), int(zz[1]))
        up = -R[:, 2] if R[2, 2] < 0 else R[:, 2]  # the surface normal, out of the plate
        fn = (raw[:3].T * fs) @ (R.T @ up)            # recorded force along it, (N,)
        sign = 1.0 if fn[int(np.argmax(np.abs(fn)))] >= 0 else -1.0
        plates.append(ForcePlatform(
            index=i, type=t, corners=cor, rotation=R, centre=cor.mean(axis=0), origin=o,
            channels=tuple(int(k) for k in ch), cal_matrix=C,
            forces=np.ascontiguousarray((raw[:3] * fs).T),
            moments=np.ascontiguousarray((raw[3:] * ms).T), zero=z, reaction_sign=sign,
        ))

    pts = np.asarray(c["data"]["points"], dtype=float)  # (4, K, F)
    labels = tuple(str(s) for s in (_value(point, "LABELS", "POINT", required=False) or []))
    if pts.ndim == 3 and pts.shape[1] > 0:
        markers = np.transpose(pts[:3], (2, 1, 0)) * length  # (F, K, 3)
    else:
        markers = np.zeros((0, 0, 3))
    if labels and markers.shape[1] != len(labels):
        labels = labels[: markers.shape[1]] + tuple(
            f"marker{k + 1}" for k in range(len(labels), markers.shape[1]))
    if not labels:
        labels = tuple(f"marker{k + 1}" for k in range(markers.shape[1]))
    return C3dTrial(
        analog_rate=arate, time=np.arange(n) / arate, platforms=tuple(plates),
        marker_rate=prate, marker_labels=labels, markers=markers,
        marker_time=np.arange(markers.shape[0]) / prate, source=source, point_units=unit,
    )
