"""Every lesson file: it loads, renders, its snippets run, its exercises check.

Globs ``lessons/`` so lessons added later are covered without editing this file.
"""

from __future__ import annotations

import contextlib
import io
import pathlib
import re

import pytest

from app.lessons import LessonError, all_lessons, lessons_dir, parse_lesson
from tests.helpers.lessons import right_answer as _right
from tests.helpers.lessons import wrong_answer as _wrong

LESSON_FILES = sorted(lessons_dir().glob("[0-9]*-*.md"))
IDS = [p.stem for p in LESSON_FILES]


def _lesson(path: pathlib.Path):
    return next(l for l in all_lessons() if l.slug == path.stem)


def test_there_are_lessons():
    assert len(LESSON_FILES) >= 1
    numbers = [l.number for l in all_lessons()]
    assert numbers == sorted(numbers) and len(set(numbers)) == len(numbers), "lesson numbers repeat"


@pytest.mark.parametrize("path", LESSON_FILES, ids=IDS)
def test_lesson_loads_and_renders(path, client):
    lesson = parse_lesson(path)
    assert lesson.title and lesson.goals
    r = client.get(f"/lessons/{lesson.slug}")
    assert r.status_code == 200
    html = r.text
    assert lesson.title.split()[0] in html
    assert "<math" in html or "$" not in lesson.body, "math did not render"
    for wid in lesson.widgets:
        assert f'data-instance="{wid}"' in html
    for eid, ex in lesson.exercises.items():
        assert f'data-exercise="{eid}"' in html
    # the answers never reach the page
    detail = client.get(f"/api/lessons/{lesson.slug}").json()
    for ex in detail["exercises"]:
        assert "answer" not in ex and "mistakes" not in ex
    assert lesson.slug in client.get("/").text


@pytest.mark.parametrize("path", LESSON_FILES, ids=IDS)
def test_lesson_python_snippet_runs(path):
    lesson = _lesson(path)
    if not lesson.python:
        pytest.skip("this lesson has no Python snippet")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(lesson.python, f"<{lesson.slug} python snippet>", "exec"), {"__name__": "__snippet__"})
    assert out.getvalue().strip(), "the snippet should print its result"


@pytest.mark.parametrize("path", LESSON_FILES, ids=IDS)
def test_lesson_rest_snippets_run(path, client):
    lesson = _lesson(path)
    if not lesson.rest:
        pytest.skip("this lesson has no REST snippet")
    for r in lesson.rest:
        resp = client.request(r.method, r.path, json=r.json)
        assert 200 <= resp.status_code < 300, f"{r.method} {r.path}: {resp.status_code} {resp.text[:300]}"
        assert "curl" in r.curl()


@pytest.mark.parametrize("path", LESSON_FILES, ids=IDS)
def test_lesson_exercises_accept_right_reject_wrong(path, client):
    lesson = _lesson(path)
    for eid, ex in lesson.exercises.items():
        url = f"/api/lessons/{lesson.slug}/exercises/{eid}/check"
        right = client.post(url, json={"answer": _right(ex)})
        assert right.status_code == 200 and right.json()["correct"] is True, (eid, right.text)
        wrong = client.post(url, json={"answer": _wrong(ex, lesson), "attempt": 1})
        body = wrong.json()
        assert wrong.status_code == 200 and body["correct"] is False, (eid, wrong.text)
        assert body["hint"], f"exercise {eid}: a wrong answer must get a hint"
        assert body["distance"] is None, f"{eid}: a wrong answer must not say how far it is"
        for m in ex.mistakes:
            if "answer" in m:
                r = client.post(url, json={"answer": m["answer"]}).json()
                assert r["correct"] is False, f"{eid}: a listed mistake is accepted as right"
        # the solution: refused before the ladder is through, given after
        sol = f"/api/lessons/{lesson.slug}/exercises/{eid}/solution"
        early = client.post(sol, json={"attempts": ex.solution_after - 1})
        assert early.status_code == 422 and "more time" in early.json()["detail"]
        late = client.post(sol, json={"attempts": ex.solution_after})
        assert late.status_code == 200 and late.json()["solution"], (eid, late.text)


def test_hints_escalate_through_the_api(client):
    """The rungs change with the attempt, and the answer says when the solution may be shown."""
    lesson = next(l for l in all_lessons() if l.number == 1)
    ex = lesson.exercises["pitch"]
    url = f"/api/lessons/{lesson.slug}/exercises/pitch/check"
    rs = [client.post(url, json={"answer": 1.234, "attempt": n}).json() for n in (1, 2, 3)]
    assert [r["level"] for r in rs] == [1, 2, 2]
    assert rs[0]["hint"] != rs[1]["hint"]
    assert [r["solution_available"] for r in rs] == [False, False, True] and ex.solution_after == 3
    assert client.post(url, json={"answer": 1.0, "attempt": 0}).status_code == 422


def test_bad_lesson_files_are_refused(tmp_path):
    bad = tmp_path / "01-bad.md"
    bad.write_text("no front matter")
    with pytest.raises(LessonError, match="front matter"):
        parse_lesson(bad)
    bad.write_text('+++\ntitle = "x"\ngoals = []\n[exercises.a]\nkind = "numeric"\nprompt = "p"\n'
                   'answer = 1\n+++\nbody\n')
    with pytest.raises(LessonError, match="never placed"):
        parse_lesson(bad)
    bad.write_text('+++\ntitle = "x"\ngoals = []\n+++\n::: widget nope\n')
    with pytest.raises(LessonError, match="refers to nothing"):
        parse_lesson(bad)
    bad.write_text('+++\ntitle = "x"\ngoals = []\n[widgets.a]\ntype = "no_such_widget"\n+++\n::: widget a\n')
    with pytest.raises(LessonError, match="no widget"):
        parse_lesson(bad)
    bad.write_text('+++\ntitle = "x"\ngoals = []\n+++\nbroken math $\\frac{a}{$ here\n')
    with pytest.raises(LessonError):
        parse_lesson(bad)


def test_lesson_routes_bad_input(client):
    assert client.get("/lessons/99-nope").status_code == 404
    r = client.get("/api/lessons/99-nope")
    assert r.status_code == 422 and "no lesson" in r.json()["detail"]
    r = client.get("/api/lessons/..%2F..%2Fetc")
    assert r.status_code in (404, 422)
    slug = IDS[0]
    r = client.post(f"/api/lessons/{slug}/exercises/nope/check", json={"answer": 1})
    assert r.status_code == 422 and "no exercise" in r.json()["detail"]
    r = client.post(f"/api/lessons/{slug}/exercises/nope/check", json={})
    assert r.status_code == 422 and r.json()["detail"]
    r = client.post(f"/api/lessons/{slug}/exercises/nope/check", json={"answer": 1, "extra": 2})
    assert r.status_code == 422


def test_index_lists_lessons_with_goals(client):
    html = client.get("/").text
    for lesson in all_lessons():
        assert f'href="/lessons/{lesson.slug}"' in html
    assert client.get("/vendor/plotly.min.js").status_code == 200
    assert client.get("/static/js/course.js").status_code == 200
    assert client.get("/static/css/course.css").status_code == 200


def test_readme_widget_example_runs():
    """The worked widget example of lessons/README.md is real code."""
    import re
    import types

    from app.widgets import Widget

    src = (lessons_dir() / "README.md").read_text()
    code = re.search(r"```python\n(# app/widgets/cop_demo.py.*?)```", src, re.S).group(1)
    mod = types.ModuleType("cop_demo")
    exec(compile(code, "README.md", "exec"), mod.__dict__)
    w = Widget("cop_demo", mod.TITLE, mod, mod.controls, mod.update, False, False, mod.presets)
    assert w.preset_list({})[0]["values"]["load"] == 800.0
    out = w.update(w.validate({}, {}), {})
    assert out.scene and out.numbers and out.plots and out.camera


def test_range_max_keeps_the_top_grid_point_reachable():
    """Chromium snaps a range value to min + k·step in decimal on the attribute strings and
    steps down when that lands above max: the rendered max must not be below the top grid
    point, or a preset of exactly max (ψ = π/2 in lesson 2) arrives one step short."""
    import math
    from decimal import Decimal

    from app.lessons import _range_max

    lo, hi, step = -math.pi / 2, math.pi / 2, math.pi / 200
    top = Decimal(repr(lo)) + 200 * Decimal(repr(step))
    assert Decimal(_range_max(lo, hi, step)) >= top
    assert float(_range_max(lo, hi, step)) - hi < 1e-12       # and the server still accepts it
    assert _range_max(0.0, 40.0, 1.0) == "40.0" and _range_max(-0.4, 0.4, 0.01) == "0.4"
    assert _range_max(0, 600, 10) == "600"


def test_client_font_is_served(client):
    assert client.get("/static/fonts/NotoSansMath-Regular.woff2").status_code == 200


@pytest.mark.parametrize("path", LESSON_FILES, ids=IDS)
def test_lesson_images_are_served(path, client):
    """Every image a lesson shows (e.g. seed 000's Fig. 27.21, drawn as SVG) is served by the app."""
    html = client.get(f"/lessons/{parse_lesson(path).slug}").text
    for src in re.findall(r'<img[^>]* src="([^"]+)"', html):
        r = client.get(src)
        assert r.status_code == 200 and r.headers["content-type"].startswith("image/"), src


def test_fig_27_21_is_in_lesson_8(client):
    html = client.get("/lessons/08-keeping-the-zmp-where-it-belongs").text
    assert 'src="/static/img/fig27_21.svg"' in html
    svg = client.get("/static/img/fig27_21.svg").text
    for label in ("local control", "global ZMP feedback", "unpowered", "force sensors A, B, C", "eq. 27.45"):
        assert label in svg


@pytest.mark.parametrize("path", LESSON_FILES, ids=IDS)
def test_lesson_text_has_no_control_characters(path):
    r"""A backslash lost in a Python string (``"\a"`` is the bell) must not reach the learner:
    no control character but newline and tab in a lesson file."""
    bad = [(n, line) for n, line in enumerate(path.read_text().splitlines(), 1)
           if re.search(r"[\x00-\x08\x0b-\x1f\x7f]", line)]
    assert not bad, bad
