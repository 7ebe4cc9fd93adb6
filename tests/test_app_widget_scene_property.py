"""Every widget's 3D view depends only on its control values, never on the way there.

For every widget of every lesson, hypothesis draws a sequence of control moves (random values
of any subset of the controls, or one of the widget's example presets) and sends them through
the widget route into one page, as the course page does. A model of the meshcat viewer
(tests/scene_model.py) applies every message the page's websocket would have received. After
the sequence, what that view shows (every visible object, its world placement, every label)
must equal what a fresh page shows after one update with the final values; and the hub's
stored scene (what a reconnect replays) must equal the fresh page's.
"""

from __future__ import annotations

import uuid

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.lessons import all_lessons
from app.scene_hub import hub
from app.widgets import get_widget
from tests.scene_model import ViewerModel, same_view

CASES = [(l.slug, inst, use.type) for l in all_lessons() for inst, use in l.widgets.items()]
#: widgets whose update runs for seconds on new values: fewer, shorter sequences
SLOW = {"gait_synthesis", "lyapunov_region", "aggregation_test", "zmp_feedback", "double_support",
        "biped_zmp", "zmp_laws"}


class _Recorder:
    """Stands for a browser's websocket on the page: keeps every message pushed to it."""

    closed = False

    def __init__(self) -> None:
        self.messages: list = []

    def push(self, messages, max_queue=None) -> None:
        self.messages.extend(messages)


def _attach(page: str) -> _Recorder:
    rec = _Recorder()
    with hub._lock:
        hub._page_locked(page).connections.append(rec)
    return rec


def _detach(page: str, rec: _Recorder) -> None:
    with hub._lock:
        p = hub._pages.get(page)
        if p is not None and rec in p.connections:
            p.connections.remove(rec)
        hub._pages.pop(page, None)


def _value_strategy(c):
    if c.kind == "slider":
        n = max(1, int(round((c.max - c.min) / c.step)))
        return st.integers(0, n).map(lambda i, c=c: min(c.max, c.min + i * c.step))
    if c.kind in ("select", "steps"):
        return st.sampled_from([v for v, _ in c.options])
    return st.booleans()


def _moves(slug, inst, name):
    lesson = next(l for l in all_lessons() if l.slug == slug)
    params = lesson.widgets[inst].params
    w = get_widget(name)
    ctrls = w.controls(params)
    presets = w.preset_list(params)
    move = st.fixed_dictionaries({}, optional={c.id: _value_strategy(c) for c in ctrls})
    if presets:
        move = st.one_of(move, st.sampled_from([p["values"] for p in presets]))
    longest = 3 if name in SLOW else 5
    return st.lists(move, min_size=1, max_size=longest)


def _update(client, slug, inst, name, values, page, seq):
    r = client.post(f"/api/widgets/{name}", json={"values": values, "lesson": slug, "instance": inst,
                                                    "page": page, "seq": seq})
    assert r.status_code == 200, r.text
    return r.json()


def _scene_keys(page):
    return {k: d for k, d in hub.scene_state(page).items()}


@pytest.mark.parametrize("slug,inst,name", CASES, ids=[f"{s[:2]}-{i}" for s, i, _ in CASES])
def test_the_view_after_any_moves_is_the_fresh_view_of_the_last_values(client, slug, inst, name):
    examples = 4 if name in SLOW else 25

    @settings(max_examples=examples, deadline=None, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                     HealthCheck.data_too_large])
    @given(moves=_moves(slug, inst, name))
    def check(moves):
        page = "prop" + uuid.uuid4().hex[:16]
        fresh = "fresh" + uuid.uuid4().hex[:16]
        rec = _attach(page)
        rec_fresh = _attach(fresh)
        try:
            values = {}
            for seq, m in enumerate(moves, start=1):
                values.update(m)
                _update(client, slug, inst, name, values, page, seq)
            _update(client, slug, inst, name, values, fresh, 1)
            seen = ViewerModel().apply_all(rec.messages).visible()
            want = ViewerModel().apply_all(rec_fresh.messages).visible()
            diffs = same_view(seen, want)
            assert not diffs, f"after {moves}: " + "; ".join(diffs[:8])
            assert seen, "the fresh view shows something"
            # what a reconnect replays is the fresh scene too
            assert _scene_keys(page) == _scene_keys(fresh)
            with hub._lock:
                replay = hub._pages[page].replay()
            assert not same_view(ViewerModel().apply_all(replay).visible(), want)
        finally:
            _detach(page, rec)
            _detach(fresh, rec_fresh)

    check()
