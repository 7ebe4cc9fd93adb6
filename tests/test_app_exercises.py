"""app.exercises: every kind checks answers on the server and gives specific hints."""

from __future__ import annotations

import pytest

from app.exercises import ExerciseSpecError, exercise_from_spec


def ex(kind, **spec):
    spec.setdefault("prompt", "p")
    return exercise_from_spec("e", dict(kind=kind, **spec), "test.md")


def test_numeric_tolerance_and_hints():
    e = ex("numeric", answer=0.15, tolerance=0.001, hint="general",
           mistakes=[{"answer": 6.6667, "hint": "that is |f|/|m|"}])
    assert e.check(0.1504).correct and not e.check(0.152).correct
    assert "|f|/|m|" in e.check(6.667).hint          # the lesson's own mistake first
    assert "sign" in e.check(-0.15).hint              # automatic: sign
    assert "factor 10" in e.check(1.5).hint           # automatic: units
    assert "general" in e.check(0.3).hint             # otherwise the general hint
    assert not e.check("0.15").correct                # text is not a number
    assert not e.check(float("nan")).correct


def test_relative_tolerance():
    e = ex("numeric", answer=600.0, tolerance=0.0, rel_tolerance=0.01)
    assert e.check(605).correct and not e.check(610).correct


def test_vector_names_the_wrong_components():
    e = ex("vector", answer=[0.0, 7.5, 0.0], tolerance=0.01, labels=["x", "y", "z"])
    assert e.check([0, 7.5, 0]).correct
    assert "wrong sign" in e.check([0, -7.5, 0]).hint
    assert "Still wrong: y." in e.check([0, 7.0, 0]).message
    assert not e.check([0, 7.5]).correct  # wrong length: a hint, not an error


def test_point_by_distance_with_geometric_hints():
    e = ex("point", answer=[0.15, 0.02, 0.0], tolerance=0.003, labels=["x", "y", "z"],
           mistakes=[{"answer": [0.05, 0.02, 0.0], "hint": "moment about the wrong point"}])
    r = e.check([0.151, 0.021, 0.0])
    assert r.correct and r.distance < 0.003
    assert "wrong point" in e.check([0.05, 0.02, 0.0]).hint
    assert "swapped" in e.check([0.02, 0.15, 0.0]).hint
    assert "x has the wrong sign" in e.check([-0.15, 0.02, 0.0]).hint
    far = e.check([0.3, 0.3, 0.0])
    assert not far.correct and far.distance is None          # a wrong answer never says how far
    assert "x and y" in far.message and "other coordinate is right" in far.message
    assert "0.2" not in far.message and "away" not in far.message
    near = e.check([0.153, 0.023, 0.0])                        # 4.2 mm: within 5 tolerances
    assert not near.correct and "Close" in near.message
    assert "every coordinate" in e.check([0.3, 0.3, 0.3]).message


def test_formula_equivalence_and_hints():
    e = ex("formula", answer="-m_y/f_z", variables=["f_z", "m_y", "m_x"],
           mistakes=[{"answer": "m_x/f_z", "hint": "that is z_y"}])
    assert e.check("-(m_y)/f_z").correct
    assert e.check("-m_y*f_z^-1").correct
    assert "z_y" in e.check("m_x/f_z").hint
    assert "sign" in e.check("m_y/f_z").hint
    r = e.check("import os")
    assert not r.correct and not r.counts and "could not read" in r.message
    assert e.check("-m_y/f_z").echo.startswith("<math")


def test_choice():
    e = ex("choice", choices=["a", "b", "c"], answer=1, mistakes=[{"answer": 2, "hint": "not c"}])
    assert e.check(1).correct
    assert e.check(2).hint == "not c"
    assert not e.check(7).correct and not e.check(1.5).correct


def test_compute_blocks_take_answers_from_the_library():
    e = ex("point", tolerance=0.001, compute=(
        "from screwzmp.geometry import Wrench\n"
        "from screwzmp.zmp import explicit_zmp\n"
        "answer = explicit_zmp(Wrench([0, 0, 600], [12, -30, 0]))\n"
        "wrong = [-0.05, 0.02, 0.0]\n"),
        mistakes=[{"answer_var": "wrong", "hint": "sign"}])
    assert e.check([0.05, 0.02, 0.0]).correct
    assert e.check([-0.05, 0.02, 0.0]).hint == "sign"


def test_public_description_never_holds_the_answer():
    e = ex("numeric", answer=0.15, mistakes=[{"answer": 1.0, "hint": "h"}])
    pub = e.public()
    assert "answer" not in pub and "mistakes" not in pub and "0.15" not in str(pub)


@pytest.mark.parametrize("spec,msg", [
    (dict(kind="bogus", prompt="p", answer=1), "kind"),
    (dict(kind="numeric", prompt="p"), "no answer"),
    (dict(kind="numeric", answer=1), "no prompt"),
    (dict(kind="numeric", prompt="p", answer=1, typo=3), "unknown keys"),
    (dict(kind="formula", prompt="p", answer="__import__('os')", variables=["x"]), "unknown function"),
    (dict(kind="choice", prompt="p", choices=["a"], answer=3), "choice index"),
    (dict(kind="numeric", prompt="p", answer=1, mistakes=[{"answer": 2}]), "no hint"),
    (dict(kind="numeric", prompt="p", compute="raise ValueError('x')"), "compute"),
])
def test_bad_specs_are_refused(spec, msg):
    with pytest.raises(ExerciseSpecError, match=msg):
        exercise_from_spec("e", spec, "t.md")


def test_hints_escalate_and_the_mistake_specific_hint_stays():
    e = ex("numeric", answer=0.15, tolerance=0.001, explanation="because",
           hints=["nudge", "more", "nearly the answer"],
           mistakes=[{"answer": 6.6667, "hint": "that is |f|/|m|"}])
    r1, r2, r3, r4 = (e.check(0.3, n) for n in (1, 2, 3, 4))
    assert (r1.hint, r1.level) == ("nudge", 1) and not r1.solution_available
    assert (r2.hint, r2.level) == ("more", 2) and not r2.solution_available
    assert (r3.hint, r3.level) == ("nearly the answer", 3) and not r3.solution_available
    assert r4.level == 3 and r4.solution_available and e.solution_after == 4
    # a recognised mistake: its own hint first, then the ladder's rung, at every attempt
    m1, m2 = e.check(6.667, 1), e.check(6.667, 2)
    assert m1.hint == "that is |f|/|m| nudge" and m1.level == 1
    assert m2.hint == "that is |f|/|m| more" and m2.level == 2
    # unreadable input is not an attempt
    bad = e.check("abc", 3)
    assert not bad.counts and bad.hint is None and not bad.solution_available
    # the right answer: the explanation, never a ladder
    ok = e.check(0.15, 7)
    assert ok.correct and "because" in ok.message and ok.level == 0


def test_a_single_hint_is_a_ladder_of_one_and_the_solution_follows():
    e = ex("numeric", answer=0.15, hint="only", unit="m")
    assert e.check(0.3, 1).hint == "only" and e.check(0.3, 5).hint == "only"
    assert e.solution_after == 2 and not e.check(0.3, 1).solution_available
    assert e.check(0.3, 2).solution_available
    assert "0.15" in e.solution_html()


def test_solutions_show_the_answer_of_every_kind():
    assert "0.2" in ex("vector", answer=[0.0, 0.2], labels=["a", "b"]).solution_html()
    assert "<math" in ex("formula", answer="m_x/f_z", variables=["m_x", "f_z"]).solution_html()
    assert "second" in ex("choice", answer=1, choices=["first", "second"]).solution_html()
    assert ex("numeric", answer=1, solution="Do *this*.").solution_html().startswith("<p>Do <em>this</em>")


def _design(**kw):
    spec = dict(kind="design", prompt="p", widget="lab", fields=["push_x", "push_y"],
                fixed={"support": "single", "lift": 0.05, "trunk_roll": 0.8},
                check="app.design_checks:push_to_edge", goal={"tol": 0.005},
                solution_values={"push_x": 80.0, "push_y": 0.0}, hints=["a", "b"])
    spec.update(kw)
    return exercise_from_spec("d", spec, "t.md", {"lab": "biped_zmp"})


def test_design_tasks_compute_the_outcome_of_the_learners_design():
    e = _design()
    right = e.check({"push_x": 80.0, "push_y": 0.0}, 1)
    assert right.correct and right.criteria and all(c["met"] for c in right.criteria)
    wrong = e.check({"push_x": 0.0, "push_y": 0.0}, 1)
    assert not wrong.correct and wrong.criteria[0]["met"] is False
    assert "Nobody pushes" in wrong.hint                      # the check's own diagnosis
    assert wrong.hint.endswith(" a") and wrong.level == 1      # then the ladder's rung
    assert e.check({"push_x": 0.0, "push_y": 0.0}, 2).hint.endswith(" b")
    # out of the control's range, or not the task's fields: not an attempt, a reason
    r = e.check({"push_x": 900.0, "push_y": 0.0}, 1)
    assert not r.correct and not r.counts and "push_x" in r.message
    assert not e.check({"push_x": 1.0}, 1).counts
    assert not e.check({"push_x": 1.0, "push_y": 0, "lift": 0.0}, 1).counts
    assert "One design" in e.solution_html() and "80" in e.solution_html()
    assert "answer" not in e.public()


@pytest.mark.parametrize("kw,msg", [
    (dict(widget="nope"), "does not declare"),
    (dict(fields=["nope"]), "no control"),
    (dict(check="app.design_checks:nope"), "does not exist"),
    (dict(solution_values={"push_x": 80.0}), "every field"),
    (dict(solution_values={"push_x": 9000.0, "push_y": 0.0}), "solution_values"),
    (dict(fixed={"push_x": 1.0}), "both a field and fixed"),
])
def test_bad_design_specs_are_refused(kw, msg):
    with pytest.raises(ExerciseSpecError, match=msg):
        _design(**kw)
