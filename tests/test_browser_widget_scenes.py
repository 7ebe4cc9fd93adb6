"""What a learner sees in every lesson's 3D views, compared object by object with a fresh view.

For every widget of every lesson, in headless Chromium: open the lesson, then walk the widget's
example menu in order (each example as the learner picks it), and then each option of its
menus and step buttons in turn. After each choice, the objects the page's three.js scene shows
(every visible mesh under ``/meshcat`` with its world matrix, geometry type and colour; every
shown label with its world position) must be those of a *fresh* view: a new ``/scene-test``
page into which the widget route draws the same values once. A view that kept an object an
earlier state drew, or lost one the state needs (a group hidden by an earlier state), fails.

The snapshot is taken by this file's own script from the meshcat viewer's scene tree (not by
the app's code), so the test runs unchanged against older versions of the app.
"""

from __future__ import annotations

import json
import time
import uuid

import numpy as np
import pytest

from app.lessons import all_lessons

pytestmark = pytest.mark.browser

SNAPSHOT_JS = r"""
(view) => {
  const root = view.viewer.scene_tree.children["meshcat"];
  const out = [];
  if (!root) return out;
  view.viewer.scene.updateMatrixWorld(true);
  const walk = (node, path) => {
    if (!node.object.visible) return;
    for (const name of Object.keys(node.children)) {
      const child = node.children[name];
      const p = path + "/" + name;
      if (name === "<object>") {
        const o = child.object;
        if (!o.visible || o.type === "Group") continue;
        const m = o.material && !Array.isArray(o.material) ? o.material : null;
        out.push({path: p, kind: "object", type: o.type, geometry: o.geometry ? o.geometry.type : "",
                  color: m && m.color ? m.color.getHexString() : "",
                  matrix: Array.from(o.matrixWorld.elements)});
      } else {
        walk(child, p);
      }
    }
  };
  walk(root, "/meshcat");
  for (const [path, e] of (view._labels || new Map())) {
    if (!e.div.textContent || !path.startsWith("/meshcat/")) continue;
    let shown = true;
    for (let o = e.node.object; o && shown; o = o.parent) shown = o.visible;
    if (!shown) continue;
    const v = new MeshCat.THREE.Vector3().setFromMatrixPosition(e.node.object.matrixWorld);
    out.push({path: path + "#label", kind: "label", text: e.div.textContent, matrix: [v.x, v.y, v.z]});
  }
  out.sort((a, b) => (a.path < b.path ? -1 : a.path > b.path ? 1 : 0));
  return out;
}
"""

LESSONS = [l for l in all_lessons() if l.widgets]


def _differences(seen: list[dict], want: list[dict], atol=1e-5) -> list[str]:
    a = {o["path"]: o for o in seen}
    b = {o["path"]: o for o in want}
    out = []
    for k in sorted(set(a) | set(b)):
        if k not in a:
            out.append(f"{k} is missing")
        elif k not in b:
            out.append(f"{k} should not be there")
        else:
            x, y = a[k], b[k]
            for f in ("type", "geometry", "color", "text"):
                if x.get(f) != y.get(f):
                    out.append(f"{k}: {f} {x.get(f)!r} instead of {y.get(f)!r}")
            if not np.allclose(x["matrix"], y["matrix"], atol=atol):
                out.append(f"{k} is placed elsewhere")
    return out


def _settled(get, timeout=15.0, want=None):
    """Poll ``get()`` until it equals ``want`` (or, without ``want``, stops changing)."""
    t_end = time.monotonic() + timeout
    last, same_since = get(), time.monotonic()
    while time.monotonic() < t_end:
        time.sleep(0.15)
        now = get()
        if want is not None and not _differences(now, want):
            return now
        if now != last:
            same_since = time.monotonic()
        # a large scene (a humanoid's meshes) arrives in several messages: "settled" means
        # unchanged for a whole second, not between two polls
        if want is None and now and time.monotonic() - same_since >= 1.0:
            return now
        last = now
    return last


def _menu_walk(page, inst: str) -> list[tuple[str, str, object]]:
    """The learner's walk: ("preset", option value, None) for each example in menu order, then
    ("control", control id, option) for each option of each select / step control."""
    return page.evaluate(
        """(inst) => {
          const el = document.querySelector(`section.widget[data-instance="${inst}"]`);
          const out = [];
          const sel = el.querySelector(".preset-select");
          if (sel) for (const o of sel.options) if (o.dataset.values) out.push(["preset", o.value, null]);
          for (const c of el.querySelectorAll("[data-control]")) {
            if (c.classList.contains("select"))
              for (const o of c.querySelector("select").options) out.push(["control", c.dataset.control, o.value]);
            if (c.classList.contains("steps"))
              for (const r of c.querySelectorAll("input[type=radio]"))
                out.push(["control", c.dataset.control, r.value]);
          }
          return out;
        }""", inst)


def _choose(page, inst, kind, key, value) -> dict:
    """Make the choice as the learner does and return the values the widget answered for."""
    return page.evaluate(
        """async ([inst, kind, key, value]) => {
          const el = document.querySelector(`section.widget[data-instance="${inst}"]`);
          const before = Number(el.dataset.updated || 0);
          const done = new Promise((res) => {
            const on = (ev) => {
              if (Number(el.dataset.updated) > before) {
                el.removeEventListener("widget-updated", on); res(ev.detail.values);
              }
            };
            el.addEventListener("widget-updated", on);
          });
          if (kind === "preset") {
            const sel = el.querySelector(".preset-select");
            sel.value = key;
            sel.dispatchEvent(new Event("change", {bubbles: true}));
          } else {
            const c = el.querySelector(`[data-control="${key}"]`);
            if (c.classList.contains("select")) {
              const s = c.querySelector("select"); s.value = value;
              s.dispatchEvent(new Event("change", {bubbles: true}));
            } else {
              const r = Array.from(c.querySelectorAll("input[type=radio]")).find((x) => x.value === value);
              r.checked = true; r.dispatchEvent(new Event("change", {bubbles: true}));
            }
          }
          return await done;
        }""", [inst, kind, key, value])


@pytest.mark.timeout(900)  # lesson 6 walks two long widgets' menus: 17 choices, several syntheses
@pytest.mark.parametrize("lesson", LESSONS, ids=[l.slug[:2] for l in LESSONS])
def test_every_example_shows_what_a_fresh_view_shows(browser, live_server, lesson):
    ctx = browser.new_context(viewport={"width": 1280, "height": 900}, base_url=live_server)
    try:
        page, fresh = ctx.new_page(), ctx.new_page()
        page.set_default_timeout(120000)
        page.goto(f"/lessons/{lesson.slug}")
        page.wait_for_function(
            "() => Array.from(document.querySelectorAll('section.widget')).every("
            "(el) => Number(el.dataset.updated || 0) >= 1 && el._view && el._view.connected)",
            timeout=120000)
        failures = []
        compared = 0
        for inst, use in lesson.widgets.items():
            for kind, key, value in _menu_walk(page, inst):
                values = _choose(page, inst, kind, key, value)
                pid = "fresh" + uuid.uuid4().hex[:16]
                fresh.goto(f"/scene-test?page={pid}")
                fresh.wait_for_function("() => window.scene && window.scene.connected", timeout=15000)
                r = fresh.request.post(f"/api/widgets/{use.type}", data=json.dumps(
                    {"values": values, "lesson": lesson.slug, "instance": inst, "page": pid, "seq": 2}),
                    headers={"content-type": "application/json"}, timeout=120000)
                assert r.ok, r.text()
                want = _settled(lambda: fresh.evaluate(SNAPSHOT_JS.join(["(", ")(window.scene)"])))
                seen = _settled(lambda: page.evaluate(
                    f"() => ({SNAPSHOT_JS})(document.querySelector('section.widget[data-instance=\"{inst}\"]')._view)"),
                    want=want)
                assert want, f"{inst}, {kind} {key}: the fresh view shows nothing"
                compared += 1
                diffs = _differences(seen, want)
                if diffs:
                    failures.append(f"{inst}, {kind} {key}{'=' + str(value) if value is not None else ''}: "
                                    f"{len(diffs)} differences, e.g. " + "; ".join(diffs[:4]))
        assert compared >= len(lesson.widgets), "every widget had a choice to walk"
        assert not failures, "\n".join(failures)
    finally:
        ctx.close()


def test_the_player_moves_time_and_the_view_together(browser, live_server):
    """Lesson 8's biped view: "play" runs the time slider to its end; the 3D figure moves on the
    way, and the view it ends on is the fresh view of the final values."""
    lesson = next(l for l in LESSONS if l.slug.startswith("08"))
    inst, use = next((i, u) for i, u in lesson.widgets.items() if u.type == "zmp_feedback")
    ctx = browser.new_context(viewport={"width": 1280, "height": 900}, base_url=live_server)
    try:
        page, fresh = ctx.new_page(), ctx.new_page()
        page.goto(f"/lessons/{lesson.slug}")
        sel = f'section.widget[data-instance="{inst}"]'
        page.wait_for_function(f"() => Number(document.querySelector('{sel}').dataset.updated || 0) >= 1",
                               timeout=120000)
        snap = f"() => ({SNAPSHOT_JS})(document.querySelector('{sel}')._view)"
        start = _settled(lambda: page.evaluate(snap))
        n0 = int(page.get_attribute(sel, "data-updated"))
        page.click(f"{sel} .control[data-control=time] button.play")
        page.wait_for_function(f"() => document.querySelector('{sel}').dataset.playing === 'false'",
                               timeout=120000)
        page.wait_for_function(f"() => !document.querySelector('{sel}').classList.contains('busy')")
        n1 = int(page.get_attribute(sel, "data-updated"))
        value = float(page.input_value(f"{sel} .control[data-control=time] input"))
        ctrl = {c.id: c for c in get_controls(use)}["time"]
        assert abs(value - ctrl.max) < 1e-9, "the player ran to the end"
        assert n1 - n0 >= 2, f"only {n1 - n0} frames were drawn"  # a busy machine draws fewer
        values = page.evaluate(f"() => Object.fromEntries(new FormData(document.querySelector('{sel} form')))")
        pid = "fresh" + uuid.uuid4().hex[:16]
        fresh.goto(f"/scene-test?page={pid}")
        fresh.wait_for_function("() => window.scene && window.scene.connected", timeout=15000)
        vals = {c.id: (float(values[c.id]) if c.kind == "slider" else
                       (c.id in values) if c.kind == "checkbox" else values[c.id])
                for c in get_controls(use)}
        r = fresh.request.post(f"/api/widgets/{use.type}", data=json.dumps(
            {"values": vals, "lesson": lesson.slug, "instance": inst, "page": pid, "seq": 2}),
            headers={"content-type": "application/json"}, timeout=120000)
        assert r.ok, r.text()
        want = _settled(lambda: fresh.evaluate(SNAPSHOT_JS.join(["(", ")(window.scene)"])))
        end = _settled(lambda: page.evaluate(snap), want=want)
        assert not _differences(end, want)
        assert _differences(start, end), "the figure moved"
    finally:
        ctx.close()


def get_controls(use):
    from app.widgets import get_widget

    return get_widget(use.type).controls(use.params)
