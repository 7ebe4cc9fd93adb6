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
    assert "y" in e.check([0, 7.0, 0]).hint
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
    assert not far.correct and "away" in far.hint and far.distance > 0.3


def test_formula_equivalence_and_hints():
    e = ex("formula", answer="-m_y/f_z", variables=["f_z", "m_y", "m_x"],
           mistakes=[{"answer": "m_x/f_z", "hint": "that is z_y"}])
    assert e.check("-(m_y)/f_z").correct
    assert e.check("-m_y*f_z^-1").correct
    assert "z_y" in e.check("m_x/f_z").hint
    assert "sign" in e.check("m_y/f_z").hint
    r = e.check("import os")
    assert not r.correct and r.hint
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
    assert e.check([-0.05, 0.02, 0.0]).hint.startswith("sign (You are 0.1 m away")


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
