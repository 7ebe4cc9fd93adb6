"""Lesson widgets: one module per widget in this package, found automatically.

A widget is an interactive block of a lesson page: controls (sliders, selects, checkboxes, step
buttons) on one side, a 3D scene (meshcat, one per widget on the page) on the other, numbers
and plots below. The page sends the control values to ``POST /api/widgets/{name}``; the
server validates them against the widget's controls, calls the module's ``update``, makes that
page's scene the one ``update`` describes (``app.scene_hub.hub.render(page_id, out.scene)``:
only the difference travels) and answers
the numbers, plots, legend and a status message as JSON.

A widget module ``app/widgets/<name>.py`` defines (see ``lessons/README.md`` for a worked
example)::

    TITLE = "Wrench explorer"                       # shown above the widget
    def controls(params: dict) -> list[Control]     # what the learner can move
    def update(values: dict, params: dict) -> Output  # values: control id -> float/str/bool

and optionally ``presets(params) -> [(id, label, values), ...]`` (examples the learner picks
from a menu above the controls: the page sets those control values and updates), and
``update(values, params, progress=None)`` — a widget whose ``update`` accepts
``progress`` is *long*: the page shows a progress bar fed by ``app.jobs`` (SSE) while it runs.
``params`` are the lesson's settings for this widget instance (from the lesson file), so one
widget can serve several lessons. A :class:`screwzmp.errors.ScrewZmpError` raised by
``update`` (e.g. "the ZMP does not exist") is not a failure of the page: the framework answers
200 with ``{"error": message}`` and the page shows it in the widget's status line, over an
empty view. To keep a drawing that still makes sense (e.g. the wrench without its ZMP), catch
it and ``return Output.no_answer(exc, scene)``; an ``Output`` with ``error`` set and its
numbers and plots says "no answer here" while showing what there is.

A module may set ``NAME`` to register under another type name than its own (``aggregation_lab``
is the lessons' ``aggregation_test``). The framework itself (controls, ``Output``, the registry)
is in :mod:`app.widgets._base`, re-exported here.

A long widget may keep its heavy results in ``CACHE = ResultCache()`` with
``cache_keys(values, params)``: the results a worker computed are copied back to the server
process, and a move whose heavy part is cached there (a time slider) is answered in a thread of
the server without the pool (:class:`app.widgets._base.ResultCache`).

An optional client part ``app/static/js/widgets/<name>.js`` is loaded when present; it may
register ``ScrewzmpCourse.widgetHooks[name] = {afterUpdate(el, response) {...}}``.
"""

from __future__ import annotations

from ._base import (
    Control,
    LegendItem,
    Number,
    Output,
    Plot,
    ResultCache,
    Widget,
    checkbox,
    get_widget,
    registry,
    select,
    slider,
    steps,
)

__all__ = [
    "Control",
    "LegendItem",
    "Number",
    "Output",
    "Plot",
    "ResultCache",
    "Widget",
    "checkbox",
    "get_widget",
    "registry",
    "select",
    "slider",
    "steps",
]
