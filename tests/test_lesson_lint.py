"""The lesson linter: what every lesson file must have beyond loading (``tests/test_app_lessons.py``).

* every exercise has an id, a title, a hint ladder of at least two rungs (the hints escalate)
  and an explanation; a design task's known solution meets its goal (checked with the
  library) and the lab's starting state does not;
* every widget instance is referenced in the prose — the body or an exercise's prompt links to
  it, ``[the lab](#widget-<id>)`` — so the learner is told what it is for, even far below it;
* every seed figure, table or equation cited by number ("Fig. 27.16", "eqs. 27.2-27.7",
  "(27.39)", "seed 001, eq. 15", "Fig. 3a", "(A)") exists in the seed's text. The seeds are
  read from ``<repo>/../shared/seeds`` (the workspace layout, also in CI; for a git worktree,
  beside the main checkout; ``SCREWZMP_SEEDS`` overrides); without them that one check is
  skipped, saying so;
* prerequisites that name a lesson name an earlier one; every lesson says how long it takes.
"""

from __future__ import annotations

import os
import pathlib
import re

import pytest

from app.lessons import all_lessons, lessons_dir

REPO = pathlib.Path(__file__).resolve().parents[1]


def _seeds_dir() -> pathlib.Path:
    """``<repo>/../shared/seeds``; in a git worktree (``.git`` is a file naming the main
    repository's ``.git/worktrees/<name>``) the main checkout's ``../shared/seeds``."""
    env = os.environ.get("SCREWZMP_SEEDS")
    if env:
        return pathlib.Path(env)
    candidates = [REPO.parent / "shared" / "seeds"]
    git = REPO / ".git"
    if git.is_file():
        m = re.match(r"gitdir:\s*(.+)", git.read_text().strip())
        if m:
            common = pathlib.Path(m.group(1)).resolve().parents[1]  # <main>/.git
            candidates.append(common.parent.parent / "shared" / "seeds")
    return next((c for c in candidates if c.is_dir()), candidates[0])


SEEDS = _seeds_dir()

LESSONS = all_lessons()
IDS = [l.slug for l in LESSONS]


def _by_slug(slug):
    return next(l for l in LESSONS if l.slug == slug)


# -- exercises ---------------------------------------------------------------------------------


@pytest.mark.parametrize("slug", IDS)
def test_every_exercise_has_a_title_an_escalating_hint_and_an_explanation(slug):
    lesson = _by_slug(slug)
    problems = []
    for eid, ex in lesson.exercises.items():
        if not re.fullmatch(r"[a-z][a-z0-9_]*", eid):
            problems.append(f"{eid}: the id should be lower_case")
        if not ex.title.strip():
            problems.append(f"{eid}: no title")
        if len(ex.ladder) < 2:
            problems.append(f"{eid}: {len(ex.ladder)} hint(s); a ladder needs a nudge and a stronger hint")
        if len(set(ex.ladder)) != len(ex.ladder):
            problems.append(f"{eid}: two rungs of the hint ladder are the same")
        if not ex.explanation.strip():
            problems.append(f"{eid}: no explanation")
        if not ex.number.startswith(f"{lesson.number}."):
            problems.append(f"{eid}: numbered {ex.number!r}")
    assert not problems, f"{lesson.path.name}: " + "; ".join(problems)
    numbers = sorted(int(e.number.split(".")[1]) for e in lesson.exercises.values())
    assert numbers == list(range(1, len(numbers) + 1))


def test_every_lesson_has_a_design_task_and_the_required_derivations():
    """Issue 11: a design task in every lesson; derivations (formula kind) in 1, 3, 5 and 9."""
    for lesson in LESSONS:
        kinds = [e.kind for e in lesson.exercises.values()]
        assert "design" in kinds, f"{lesson.slug} has no design task"
        if lesson.number in (1, 3, 5, 9):
            assert "formula" in kinds, f"{lesson.slug} has no derivation"


DESIGNS = [(l.slug, e.id) for l in LESSONS for e in l.exercises.values() if e.kind == "design"]


@pytest.mark.parametrize("slug,eid", DESIGNS, ids=[f"{s[:2]}-{e}" for s, e in DESIGNS])
def test_design_tasks_have_a_working_solution_and_a_real_goal(slug, eid):
    """The known solution meets the goal, computed by the library; the lab's starting state for
    the task (the widget's values, the task's fixed ones) does not — the learner has to design."""
    lesson = _by_slug(slug)
    ex = lesson.exercises[eid]
    verdict = ex.run_check(ex.design_values(ex.solution_values))
    assert verdict.met, (eid, verdict.criteria)
    start = lesson.widgets[ex.widget].params.get("values", {})
    from app.widgets import get_widget

    ctrls = get_widget(ex.widget_type).control_map({})
    initial = {f: start.get(f, ctrls[f].value) for f in ex.fields}
    res = ex.check(initial, 1)
    assert not res.correct and res.criteria and not all(c["met"] for c in res.criteria), (eid, res)
    assert res.hint, f"{eid}: the starting state must get a hint"


# -- widgets are referenced ------------------------------------------------------------------


@pytest.mark.parametrize("slug", IDS)
def test_every_widget_is_referenced_in_the_prose(slug):
    lesson = _by_slug(slug)
    texts = [lesson.body] + [e.prompt for e in lesson.exercises.values()]
    prose = "\n".join(texts)
    missing = [wid for wid in lesson.widgets if f"(#widget-{wid})" not in prose]
    assert not missing, (f"{lesson.path.name}: no link [...](#widget-<id>) in the body or an exercise "
                         f"prompt refers to widget(s) {missing}")


# -- seed citations --------------------------------------------------------------------------

_CITE = re.compile(
    r"\b(?P<what>Figs?\.|Figures?|Tables?|eqs?\.|Eqs?\.)\s*"
    r"(?P<first>\d+(?:\.\d+)?)(?P<letter>[a-e])?"
    r"(?:\s*(?:-|–|and|,)\s*(?P<last>\d+(?:\.\d+)?)[a-e]?)?")
_PAREN = re.compile(r"\((?P<n>27\.\d+)\)")
_SEED = re.compile(r"seed\s+(00[0-9])", re.I)


def _citations(lesson):
    """(seed, kind, number) for every numbered citation of the lesson (its body and the texts of
    its front matter), the seed taken from the number (27.x: seed 000), else from the nearest
    "seed NNN" before it in the same paragraph, else from the lesson's own ``seed``."""
    raw = lesson.path.read_text(encoding="utf-8")
    raw = re.sub(r"```.*?```", "", raw, flags=re.S)  # code is not prose
    out = []
    for para in re.split(r"\n\s*\n", raw):
        def seed_at(pos, number):
            if number.startswith("27."):
                return "000"
            named = _SEED.findall(para[:pos])
            return named[-1] if named else lesson.seed

        for m in _CITE.finditer(para):
            kind = {"F": "fig", "T": "table", "e": "eq", "E": "eq"}[m.group("what")[0]]
            first, last = m.group("first"), m.group("last")
            nums = [first]
            if last and "." in first and "." in last and first.split(".")[0] == last.split(".")[0]:
                lo, hi = int(first.split(".")[1]), int(last.split(".")[1])
                if kind == "eq" and 0 < hi - lo <= 20:  # every equation of a range
                    nums = [f"{first.split('.')[0]}.{k}" for k in range(lo, hi + 1)]
                else:
                    nums = [first, last]
            elif last:
                nums = [first, last]
            for n in nums:
                if n.count(".") > 1:
                    continue
                out.append((seed_at(m.start(), n), kind, n, m.group(0)))
        for m in _PAREN.finditer(para):
            out.append(("000", "eq", m.group("n"), m.group(0)))
        for m in re.finditer(r"\((A|B)\)", para):
            if lesson.seed == "002" or "seed 002" in para:
                out.append(("002", "eq", m.group(1), m.group(0)))
    return out


def _seed_text(seed: str) -> str:
    files = sorted(SEEDS.glob(f"{seed}_*.txt"))
    assert files, f"no text of seed {seed} in {SEEDS}"
    return files[0].read_text(encoding="utf-8")


def _exists(text: str, seed: str, kind: str, n: str) -> bool:
    e = re.escape(n)
    if kind == "fig":
        return re.search(rf"(Fig\.|Figure|FIGURE|Figures)\s*{e}(?![\d.]\d)", text) is not None
    if kind == "table":
        return re.search(rf"(Table|TABLE)\s*{e}(?![\d.]\d)", text) is not None
    return re.search(rf"(\\tag\{{{e}\}}|\({e}\))", text) is not None


@pytest.mark.parametrize("slug", IDS)
def test_cited_seed_figures_and_equations_exist(slug):
    if not SEEDS.is_dir():
        pytest.skip(f"the seed texts are not at {SEEDS} (the workspace's shared/ beside the "
                    "clone): the citations cannot be checked here")
    lesson = _by_slug(slug)
    cites = _citations(lesson)
    missing = sorted({f"seed {s} {k} {n} (cited as “{w}”)" for s, k, n, w in cites
                      if not _exists(_seed_text(s), s, k, n)})
    assert not missing, f"{lesson.path.name} cites what its seed does not have: " + "; ".join(missing)


def test_the_citation_reader_finds_what_lessons_write():
    """The linter's own reader, on sentences the lessons use."""
    text = ("See Figs. 27.2-27.4 and eqs. 27.32-27.33, then (27.39).\n\n"
            "In seed 002 the formula (A). Seed 001, eq. 15, and Fig. 3a.\n")
    import types

    fake = types.SimpleNamespace(seed="001", path=types.SimpleNamespace(read_text=lambda encoding: text))
    got = {(s, k, n) for s, k, n, _ in _citations(fake)}
    assert {("000", "fig", "27.2"), ("000", "fig", "27.4"), ("000", "eq", "27.32"), ("000", "eq", "27.33"),
            ("000", "eq", "27.39"), ("002", "eq", "A"), ("001", "eq", "15"), ("001", "fig", "3")} <= got
    if SEEDS.is_dir():
        assert not _exists(_seed_text("000"), "000", "fig", "27.99")
        assert _exists(_seed_text("001"), "001", "eq", "15")


# -- front matter ----------------------------------------------------------------------------


@pytest.mark.parametrize("slug", IDS)
def test_lesson_states_its_time_and_its_prerequisites(slug, client):
    lesson = _by_slug(slug)
    assert 5 <= lesson.minutes <= 240, f"{lesson.path.name}: minutes = {lesson.minutes}"
    for p in lesson.prerequisite_lessons():
        other = next((l for l in LESSONS if l.slug == p), None)
        assert other is not None, f"{lesson.path.name}: prerequisite {p!r} is no lesson"
        assert other.number < lesson.number, f"{lesson.path.name}: prerequisite {p!r} comes later"
    html = client.get(f"/lessons/{slug}").text
    assert f"About {lesson.minutes} min" in html
    for p in lesson.prerequisite_lessons():
        assert f'href="/lessons/{p}"' in html
    for ex in lesson.exercises.values():
        assert f"Exercise {ex.number}</span> — " in html
    card = client.get("/").text.split(f'data-lesson="{slug}"')[1].split("</li>")[0]
    assert f"About {lesson.minutes} min" in card


def test_lessons_dir_is_the_one_linted():
    assert {p.stem for p in lessons_dir().glob("[0-9]*-*.md")} == set(IDS)
