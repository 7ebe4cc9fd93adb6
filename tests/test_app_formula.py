"""app.formula: the learner's formula is parsed safely (never eval) and compared correctly."""

from __future__ import annotations

import builtins

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from app.formula import FormulaError, diagnose, equivalent, parse_formula

V = ["f_x", "f_y", "f_z", "m_x", "m_y", "m_z", "lam"]


def p(text):
    return parse_formula(text, V)


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os').system('echo hacked')",
        "().__class__.__bases__",
        "f_x.real",
        "(lambda: 1)()",
        "[x for x in (1, 2)]",
        "'abc'",
        "open('/etc/passwd')",
        "f_z if 1 else 2",
        "f_x[0]",
        "sqrt(x=1)",
        "exec('1')",
        "eval('1')",
        "globals()",
        "9**9**9",
        "f_x**f_y",
        "1e400",
        "f_x = 1",
        "f_x < 2",
        "f_x, f_y",
        "unknown_symbol + 1",
        "sin",
        "2f_x",
        "",
        "1/0",
        "x" * 500,
        "True + f_x",
        "{1: 2}",
        "f_x @ f_y",
        "f_x // 2",
        "~f_x",
    ],
)
def test_refuses_anything_that_is_not_arithmetic(text):
    with pytest.raises(FormulaError) as exc:
        p(text)
    assert exc.value.message  # a sentence the learner can read


def test_never_calls_eval(monkeypatch):
    def boom(*a, **k):
        raise AssertionError("eval was called on learner text")

    import sympy.parsing.sympy_parser as spp

    text = "-m_y/f_z + sqrt(f_x^2 + f_y**2)*sin(pi/6) - abs(lam)"
    p(text)  # sympy's own lazy imports happen here, outside the check
    monkeypatch.setattr(builtins, "eval", boom)
    monkeypatch.setattr(sp, "sympify", boom)
    monkeypatch.setattr(spp, "parse_expr", boom)
    monkeypatch.setattr(spp, "eval_expr", boom)
    e = p(text)
    assert e.free_symbols == {sp.Symbol(n, real=True) for n in ("m_y", "f_z", "f_x", "f_y", "lam")}


def test_accepts_usual_notation():
    f_z, m_y = sp.symbols("f_z m_y", real=True)
    assert p("-m_y/f_z") == -m_y / f_z
    assert p("m_y^2") == m_y**2
    assert p("2·m_y − 1") == 2 * m_y - 1  # typographic product and minus
    assert p("ln(e)") == 1


def test_error_messages_say_what_is_wrong():
    with pytest.raises(FormulaError, match="write products with"):
        p("2f_z")
    with pytest.raises(FormulaError, match="unknown symbol 'q'"):
        p("q + 1")
    with pytest.raises(FormulaError, match="is a function"):
        p("sqrt + 1")
    with pytest.raises(FormulaError, match="right-hand side"):
        p("f_z == 1")


@pytest.mark.parametrize(
    "a,b",
    [
        ("-m_y/f_z", "-(m_y/f_z)"),
        ("(m_x*f_x + m_y*f_y + m_z*f_z)/(f_x^2+f_y^2+f_z^2)", "(f_x*m_x+f_y*m_y+f_z*m_z)/(f_x**2+f_y**2+f_z**2)"),
        ("sin(lam)^2 + cos(lam)^2", "1"),
        ("sqrt(f_x^2)", "abs(f_x)"),
        ("lam*(f_x + f_y)", "lam*f_x + lam*f_y"),
    ],
)
def test_equivalent_forms_are_equal(a, b):
    eq = equivalent(p(a), p(b), V)
    assert eq.equal and eq.points >= 4


@pytest.mark.parametrize(
    "a,b",
    [("m_y/f_z", "-m_y/f_z"), ("sqrt(f_x^2)", "f_x"), ("f_x + 1e-3", "f_x"), ("m_x/f_z", "m_x/f_y")],
)
def test_different_forms_are_not_equal(a, b):
    assert not equivalent(p(a), p(b), V).equal


def test_diagnoses_common_mistakes():
    ans = p("-m_y/f_z")
    assert "sign" in diagnose(p("m_y/f_z"), ans)
    assert "reciprocal" in diagnose(p("-f_z/m_y"), ans)
    assert "factor" in diagnose(p("-2*m_y/f_z"), ans)
    assert "depends on f_z" in diagnose(p("-m_y"), ans)
    assert "m_x" in diagnose(p("-m_y/f_z + m_x"), ans)


_leaf = st.sampled_from(V[:4] + ["2", "3", "0.5"])


def _expr():
    return st.recursive(
        _leaf,
        lambda inner: st.one_of(
            st.tuples(inner, st.sampled_from(["+", "-", "*"]), inner).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
            inner.map(lambda x: f"sin({x})"),
        ),
        max_leaves=6,
    )


@settings(deadline=None, max_examples=25)
@given(_expr(), _expr())
def test_algebraic_identities_hold(a, b):
    """a*b - b*a and (a+b)**2 - (a**2 + 2ab + b**2) are zero for any formulas a, b."""
    A, B = p(a), p(b)
    assert equivalent(A * B, B * A).equal
    assert equivalent((A + B) ** 2, A**2 + 2 * A * B + B**2).equal
    if not equivalent(A, sp.Integer(0)).equal:
        assert not equivalent(A + B, B + A + 1).equal


def test_hostile_but_valid_formulas_are_answered_fast():
    """Numbers are compared in double precision: an exponential tower overflows at once instead
    of keeping the server busy (arbitrary precision would take minutes)."""
    import time

    from app.exercises import exercise_from_spec

    e = exercise_from_spec("e", dict(kind="formula", prompt="p", answer="m_x/f_z", variables=V[:6]), "t")
    for text in ["exp(exp(exp(exp(exp(f_x)))))", "exp(exp(exp(exp(exp(f_x)))))*0 + m_x/f_z",
                 "(f_x+f_y+f_z+m_x+m_y+m_z)^12 - (f_x+f_y+f_z+m_x+m_y+m_z)^12 + m_x/f_z",
                 "m_x/f_z*" + "*".join(["(sin(f_y)^2+cos(f_y)^2)"] * 8), "m_x/f_z*"]:
        t0 = time.perf_counter()
        e.check(text)
        assert time.perf_counter() - t0 < 3.0, text
