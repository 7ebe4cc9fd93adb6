"""The widget framework (re-exported by :mod:`app.widgets`, whose docstring describes a widget
module): controls and their validation, the ``Output`` of ``update``, the registry that finds
the widget modules of this package.
"""

from __future__ import annotations

import importlib
import inspect
import math
import pkgutil
import threading
from collections import OrderedDict
from dataclasses import asdict, dataclass, field
from types import ModuleType
from typing import Any, Callable, Optional

from screwzmp.errors import InvalidInputError

__all__ = [
    "Control",
    "LegendItem",
    "Number",
    "Output",
    "Plot",
    "Widget",
    "checkbox",
    "get_widget",
    "registry",
    "select",
    "slider",
    "steps",
]


@dataclass
class Control:
    """One control. ``kind`` is slider | select | checkbox | steps.

    slider: ``min``, ``max``, ``step``, ``value`` (float), ``unit``;
    select / steps: ``options`` = list of (value, label) and ``value`` (str);
    checkbox: ``value`` (bool). ``label`` may contain ``$math$``; ``group`` puts controls
    under a common heading.

    ``play`` (sliders; seconds, 0 = none): the slider is a time axis and gets a play / pause
    button. Playing moves it from its value to ``max`` in ``play * (max - value) / (max - min)``
    seconds of wall-clock time (each new value is sent when the previous update has been
    answered, so a slow widget shows fewer frames, never a backlog), and the learner can scrub
    it by hand at any time. The widget draws its 3D scene and its plots' time cursor for the
    slider's value, so both move together. Opt in with ``slider(..., play=3.0)``.
    """

    id: str
    kind: str
    label: str
    value: Any
    min: float | None = None
    max: float | None = None
    step: float | None = None
    unit: str = ""
    options: list[tuple[str, str]] = field(default_factory=list)
    group: str = ""
    help: str = ""
    play: float = 0.0

    def validate(self, raw: Any) -> Any:
        """``raw`` checked and converted for this control (a finite number within [min, max] for
        a slider, one of the options for a select, a bool for a checkbox), else
        :class:`~screwzmp.errors.InvalidInputError`."""
        if self.kind == "slider":
            if isinstance(raw, bool) or not isinstance(raw, (int, float)) or not math.isfinite(raw):
                raise InvalidInputError(f"control {self.id!r} needs a finite number", value=raw)
            lo, hi = self.min, self.max
            if (lo is not None and raw < lo - 1e-9) or (hi is not None and raw > hi + 1e-9):
                raise InvalidInputError(
                    f"control {self.id!r} must lie between {lo} and {hi}", value=raw
                )
            return float(raw)
        if self.kind in ("select", "steps"):
            allowed = [str(v) for v, _ in self.options]
            if str(raw) not in allowed:
                raise InvalidInputError(
                    f"control {self.id!r} must be one of {', '.join(allowed)}", value=raw
                )
            return str(raw)
        if self.kind == "checkbox":
            if not isinstance(raw, bool):
                raise InvalidInputError(f"control {self.id!r} needs true or false", value=raw)
            return raw
        raise InvalidInputError(f"unknown control kind {self.kind!r}")


def slider(id, label, lo, hi, value, step=None, unit="", group="", help="", play: float = 0.0) -> Control:
    """A slider control from ``lo`` to ``hi`` (``step`` default (hi - lo)/100), with its
    ``unit``; ``play`` > 0 adds a play button running it over that many seconds."""
    step = step if step is not None else (hi - lo) / 100.0
    return Control(id, "slider", label, float(value), float(lo), float(hi), float(step), unit,
                   group=group, help=help, play=float(play))


def select(id, label, options, value, group="", help="") -> Control:
    """A drop-down control; ``options`` is a list of (value, label)."""
    return Control(id, "select", label, str(value), options=[(str(v), l) for v, l in options],
                   group=group, help=help)


def steps(id, label, options, value, group="", help="") -> Control:
    """A row of radio buttons (a step-by-step control); ``options`` is a list of (value, label)."""
    return Control(id, "steps", label, str(value), options=[(str(v), l) for v, l in options],
                   group=group, help=help)


def checkbox(id, label, value=False, group="", help="") -> Control:
    """A check-box control."""
    return Control(id, "checkbox", label, bool(value), group=group, help=help)


@dataclass
class Number:
    """A number shown under the widget: ``value`` a float or a short list; ``label`` may
    contain ``$math$``; ``id`` is stable (tests and hooks find it by ``data-number``)."""

    id: str
    label: str
    value: Any
    unit: str = ""
    digits: int = 3


@dataclass
class Plot:
    """A plotly figure: ``data`` (list of traces) and ``layout`` (dict)."""

    id: str
    data: list
    layout: dict = field(default_factory=dict)


@dataclass
class LegendItem:
    """One line of a widget's legend: a CSS colour and a label (may contain ``$math$``)."""

    color: str
    label: str  # may contain $math$


@dataclass
class Output:
    """What ``update`` returns.

    ``scene``: the WHOLE scene (under ``/meshcat``) the widget wants for these control values,
    as meshcat commands from :mod:`screwzmp.scenes` — a declarative description, not a list of
    changes: draw every object the values call for, and simply leave out what they do not (no
    ``show(parent, False)`` to undo an earlier state, no ``delete``). The hub
    (:meth:`app.scene_hub.SceneHub.render`) compares it with what the page shows and sends only
    the difference (new or changed commands; deletions; visibility, transforms and labels
    back to their defaults where the new scene does not set them), so the same values always
    give the same view whatever came before, and a slider move costs only what moved.
    ``visible=False`` parts are fine (a glyph hides the parts a case does not use) as long as
    they depend on the values only. ``camera``: commands sent only on a page's first update
    (the camera, the viewer's grid/background: paths outside ``/meshcat``), so that a learner
    who orbits the view keeps it; ``frame``: a name for what the camera is framed on (e.g.
    ``"step 4"``): when it differs from the page's previous update, ``camera`` is sent again
    (the view re-frames when the step changes, not when a slider moves); ``message``:
    one sentence of status (may contain $math$); ``error``: a sentence shown in red when the
    situation has no answer although the drawing is still meaningful (e.g. "DEC1 does not
    apply: the axes do not meet").
    """

    scene: list = field(default_factory=list)
    numbers: list[Number] = field(default_factory=list)
    plots: list[Plot] = field(default_factory=list)
    legend: list[LegendItem] = field(default_factory=list)
    message: str = ""
    error: str = ""
    camera: list = field(default_factory=list)
    frame: str = ""
    error_kind: str = ""

    @classmethod
    def no_answer(cls, exc: Any, scene: list | None = None) -> "Output":
        """The library says this state has no answer (``exc``, a
        :class:`~screwzmp.errors.ScrewZmpError`): its sentence in the status line (``error``, of
        kind ``exc.kind``), the ``scene`` that still makes sense (e.g. the wrench without its
        ZMP), no numbers, plots or legend — the one way a widget says "no answer"."""
        return cls(scene=list(scene or []), error=exc.message, error_kind=exc.kind)


class ResultCache:
    """The results of a long widget's heavy part, by key (bounded: the least recently used
    leave first).

    A long widget's update runs in a worker process, where its cache fills; the route then
    copies the entries that update used into the server process's cache (:meth:`export` in the
    worker, :meth:`absorb` in the server). A later move whose heavy part is cached here (the
    time slider, a display option) is answered in a thread of the server in milliseconds,
    without the round trip through the pool. A widget module that uses one sets
    ``CACHE = ResultCache()`` and ``cache_keys(values, params) -> list`` (the keys its update
    for ``values`` reads; see :meth:`Widget.is_cached`)."""

    def __init__(self, size: int = 32) -> None:
        self.size = int(size)
        self._items: "OrderedDict[Any, Any]" = OrderedDict()
        self._lock = threading.Lock()

    def get(self, key: Any, compute: Callable[[], Any]) -> Any:
        """The result for ``key``, computed by ``compute()`` (and kept) when absent."""
        with self._lock:
            if key in self._items:
                self._items.move_to_end(key)
                return self._items[key]
        value = compute()
        self.put(key, value)
        return value

    def put(self, key: Any, value: Any) -> None:
        """Keep ``value`` for ``key``."""
        with self._lock:
            self._items[key] = value
            self._items.move_to_end(key)
            while len(self._items) > self.size:
                self._items.popitem(last=False)

    def __contains__(self, key: Any) -> bool:
        with self._lock:
            return key in self._items

    def export(self, keys) -> dict:
        """The entries for ``keys`` that are present (to send to another process)."""
        with self._lock:
            return {k: self._items[k] for k in keys if k in self._items}

    def absorb(self, entries: dict | None) -> None:
        """Keep every entry of ``entries`` (from :meth:`export` in another process)."""
        for k, v in (entries or {}).items():
            self.put(k, v)

    def clear(self) -> None:
        """Forget every result."""
        with self._lock:
            self._items.clear()


@dataclass
class Widget:
    """A registered widget: its module's ``controls``, ``presets`` and ``update`` functions
    and metadata (see the module docstring)."""

    name: str
    title: str
    module: ModuleType
    controls: Callable[[dict], list[Control]]
    update: Callable[..., Output]
    long: bool
    has_client: bool
    presets: Callable[[dict], list] | None = None

    def preset_list(self, params: dict) -> list[dict]:
        """``[{"id", "label", "values"}]`` from the module's optional ``presets(params)``
        (a list of ``(id, label, values)``); each preset's values are validated."""
        if self.presets is None:
            return []
        out = []
        for pid, label, vals in self.presets(params):
            out.append({"id": str(pid), "label": label, "values": self.validate(vals, params)})
        return out

    # -- the heavy part's cache (long widgets; see ResultCache) ---------------------------------
    def _cache_keys(self, values: dict, params: dict):
        cache = getattr(self.module, "CACHE", None)
        keys_of = getattr(self.module, "cache_keys", None)
        if not isinstance(cache, ResultCache) or not callable(keys_of):
            return None, None
        return cache, list(keys_of(values, params))

    def is_cached(self, values: dict, params: dict) -> bool:
        """True when every heavy result the update for ``values`` needs is cached in this
        process (the route then answers in a thread of the server instead of the pool)."""
        cache, keys = self._cache_keys(values, params)
        return cache is not None and bool(keys) and all(k in cache for k in keys)

    def export_cache(self, values: dict, params: dict) -> dict | None:
        """The cached heavy results the update for ``values`` used (in the worker)."""
        cache, keys = self._cache_keys(values, params)
        return None if cache is None else cache.export(keys)

    def import_cache(self, entries: dict | None) -> None:
        """Keep the heavy results a worker computed (in the server process)."""
        cache = getattr(self.module, "CACHE", None)
        if isinstance(cache, ResultCache):
            cache.absorb(entries)

    def control_map(self, params: dict) -> dict[str, Control]:
        """The widget's controls for ``params``, by id."""
        return {c.id: c for c in self.controls(params)}

    def validate(self, values: dict, params: dict) -> dict:
        """Fill defaults, check every value against its control; unknown ids are an error."""
        ctrls = self.control_map(params)
        unknown = sorted(set(values) - set(ctrls))
        if unknown:
            raise InvalidInputError(
                f"widget {self.name!r} has no control {unknown[0]!r}", known=sorted(ctrls)
            )
        out = {}
        for cid, c in ctrls.items():
            out[cid] = c.validate(values[cid]) if cid in values else c.value
        return out

    def describe(self, params: dict) -> dict:
        """The widget as ``GET /api/widgets/{name}`` returns it: name, title, doc, controls,
        presets."""
        return {
            "name": self.name,
            "title": self.title,
            "long": self.long,
            "doc": inspect.getdoc(self.module) or "",
            "controls": [asdict(c) for c in self.controls(params)],
        }


_registry: Optional[dict[str, Widget]] = None


def _load() -> dict[str, Widget]:
    import pathlib

    static = pathlib.Path(__file__).resolve().parents[1] / "static" / "js" / "widgets"
    out: dict[str, Widget] = {}
    package = __name__.rpartition(".")[0]
    here = [str(pathlib.Path(__file__).resolve().parent)]
    for info in sorted(pkgutil.iter_modules(here), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{package}.{info.name}")
        if not (callable(getattr(mod, "controls", None)) and callable(getattr(mod, "update", None))):
            continue
        long = "progress" in inspect.signature(mod.update).parameters
        name = getattr(mod, "NAME", info.name)  # the type the lessons use (default: the module's name)
        out[name] = Widget(
            name=name,
            title=getattr(mod, "TITLE", name),
            module=mod,
            controls=mod.controls,
            update=mod.update,
            long=long,
            has_client=(static / f"{name}.js").exists(),
            presets=getattr(mod, "presets", None) if callable(getattr(mod, "presets", None)) else None,
        )
    return out


def registry() -> dict[str, Widget]:
    """All widgets, by module name (loaded once)."""
    global _registry
    if _registry is None:
        _registry = _load()
    return _registry


def get_widget(name: str) -> Widget:
    """The widget registered as ``name``; :class:`~screwzmp.errors.InvalidInputError` listing
    the known ones otherwise."""
    w = registry().get(name)
    if w is None:
        raise InvalidInputError(
            f"there is no widget called {name!r}", known=sorted(registry())
        )
    return w
