"""Safe parsing of a learner's formula into a sympy expression, and equivalence tests.

Learner text is NEVER given to ``eval``, ``sympify`` or ``parse_expr`` (those call ``eval``).
Instead :func:`parse_formula` parses it with :func:`ast.parse` (which only builds a syntax
tree; it runs nothing) and walks the tree over a whitelist:

* numbers (``int``/``float`` literals, bounded in size), the names the exercise declares plus
  ``pi`` and ``e``;
* ``+ - * / **`` (``^`` is accepted as a power, as people write it), unary ``+``/``-``;
* calls of ``sin cos tan asin acos atan atan2 sinh cosh tanh sqrt exp log ln abs`` with
  positional arguments only.

Anything else (attributes, subscripts, strings, comprehensions, lambdas, keywords, unknown
names) is refused with a message that says what was not understood. Exponents must be numbers
of modest size, so ``9**9**9`` cannot exhaust the server.

:func:`equivalent` compares two expressions at random numeric points (the decisive test) and
symbolically (``simplify(a - b) == 0``), and :func:`diagnose` recognises the usual mistakes
(a sign error, the reciprocal, a constant factor, a missing or extra variable).
"""

from __future__ import annotations

import ast
import cmath
import math
import random
import re
from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

import sympy as sp

from screwzmp.errors import InvalidInputError

from .limits import TimeLimitExceeded, cpu_time_limit

__all__ = ["Equivalence", "FormulaError", "diagnose", "equivalent", "parse_formula"]

MAX_LENGTH = 400
MAX_NODES = 200
MAX_EXPONENT = 12
MAX_NUMBER = 1e12
MAX_SIMPLIFY_OPS = 60  # larger differences are judged by the numeric test alone
#: CPU seconds ``simplify`` may spend on one comparison (it is only reported, never decisive:
#: ``m_x/f_z + tanh(f_x)**12 - ((exp(f_x)-exp(-f_x))/(exp(f_x)+exp(-f_x)))**12`` costs it minutes)
SIMPLIFY_SECONDS = 0.3
#: off the main thread no CPU limit can be armed: simplify then only tries small differences
MAX_UNLIMITED_SIMPLIFY_OPS = 12

_FUNCTIONS = {
    "sin": sp.sin,
    "cos": sp.cos,
    "tan": sp.tan,
    "asin": sp.asin,
    "acos": sp.acos,
    "atan": sp.atan,
    "atan2": sp.atan2,
    "sinh": sp.sinh,
    "cosh": sp.cosh,
    "tanh": sp.tanh,
    "sqrt": sp.sqrt,
    "exp": sp.exp,
    "log": sp.log,
    "ln": sp.log,
    "abs": sp.Abs,
}
_ARITY = {"atan2": 2}
_CONSTANTS = {"pi": sp.pi, "e": sp.E}
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


class FormulaError(InvalidInputError):
    """The learner's text is not a formula we can read (the message says why)."""


def _symbols(variables: Iterable[str]) -> dict[str, sp.Symbol]:
    out = {}
    for v in variables:
        if not _NAME.match(v) or v in _FUNCTIONS or v in _CONSTANTS:
            raise InvalidInputError(f"{v!r} cannot be used as a variable name", name=v)
        out[v] = sp.Symbol(v, real=True)
    return out


def parse_formula(text: str, variables: Iterable[str]) -> sp.Expr:
    """Parse ``text`` into a sympy expression over the given variable names, safely.

    Raises :class:`FormulaError` with a learner-readable message if the text is not a formula
    of the allowed form.
    """
    if not isinstance(text, str):
        raise FormulaError("the formula must be text")
    src = text.strip()
    if not src:
        raise FormulaError("the formula is empty")
    if len(src) > MAX_LENGTH:
        raise FormulaError(f"the formula is longer than {MAX_LENGTH} characters")
    src = src.replace("^", "**").replace("·", "*").replace("×", "*").replace("−", "-")
    syms = _symbols(variables)
    try:
        tree = ast.parse(src, mode="eval")
    except SyntaxError as exc:
        hint = ""
        if re.search(r"\d[A-Za-z(]|\)[A-Za-z0-9(]", src):
            hint = " (write products with *, e.g. 2*x rather than 2x)"
        where = ""
        if exc.offset and 0 < exc.offset <= len(src):
            where = f" near “{src[max(0, exc.offset - 6):exc.offset + 4]}”"
        elif src.rstrip()[-1:] in "+-*/^(":
            where = ": it ends in the middle of an operation"
        raise FormulaError(f"could not read the formula{where}{hint}") from None
    if sum(1 for _ in ast.walk(tree)) > MAX_NODES:
        raise FormulaError("the formula is too long")
    return _Builder(syms).build(tree.body)


class _Builder:
    def __init__(self, syms: Mapping[str, sp.Symbol]) -> None:
        self.syms = syms

    def build(self, node: ast.AST) -> sp.Expr:
        if isinstance(node, ast.Constant):
            v = node.value
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise FormulaError("only numbers and the given symbols may appear in a formula")
            if not math.isfinite(float(v)) or abs(v) > MAX_NUMBER:
                raise FormulaError("a number in the formula is too large")
            return sp.Integer(v) if isinstance(v, int) else sp.Float(v)
        if isinstance(node, ast.Name):
            if node.id in self.syms:
                return self.syms[node.id]
            if node.id in _CONSTANTS:
                return _CONSTANTS[node.id]
            if node.id in _FUNCTIONS:
                raise FormulaError(f"{node.id} is a function: write {node.id}(...)")
            allowed = ", ".join(sorted(self.syms)) or "none"
            raise FormulaError(f"unknown symbol {node.id!r}; the symbols here are: {allowed}")
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            x = self.build(node.operand)
            return -x if isinstance(node.op, ast.USub) else x
        if isinstance(node, ast.BinOp):
            a = self.build(node.left)
            b = self.build(node.right)
            op = node.op
            if isinstance(op, ast.Add):
                return a + b
            if isinstance(op, ast.Sub):
                return a - b
            if isinstance(op, ast.Mult):
                return a * b
            if isinstance(op, ast.Div):
                if b == 0:
                    raise FormulaError("the formula divides by zero")
                return a / b
            if isinstance(op, ast.Pow):
                if not b.is_number:
                    raise FormulaError("an exponent must be a number, e.g. x**2")
                if abs(complex(b)) > MAX_EXPONENT:
                    raise FormulaError(f"exponents larger than {MAX_EXPONENT} are not accepted")
                if a == 0 and complex(b).real < 0:
                    raise FormulaError("the formula divides by zero")
                if a.is_number and a != 0:
                    size = abs(complex(a))
                    if abs(math.log10(size)) * abs(complex(b)) > 100:
                        raise FormulaError("a number in the formula is too large")
                return a**b
            raise FormulaError("only + - * / and ** (or ^) are allowed as operators")
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in _FUNCTIONS:
                names = ", ".join(sorted(_FUNCTIONS))
                raise FormulaError(f"unknown function; the functions allowed are: {names}")
            if node.keywords:
                raise FormulaError("functions take plain arguments, e.g. sqrt(x)")
            name = node.func.id
            if len(node.args) != _ARITY.get(name, 1):
                raise FormulaError(f"{name} takes {_ARITY.get(name, 1)} argument(s)")
            return _FUNCTIONS[name](*(self.build(a) for a in node.args))
        if isinstance(node, ast.Compare):
            raise FormulaError("write only the right-hand side of the formula, without = or <")
        if isinstance(node, ast.Tuple):
            raise FormulaError("write one formula (no commas)")
        raise FormulaError("this formula uses something that is not arithmetic")


@dataclass
class Equivalence:
    """Whether two formulas are equal: ``equal``; ``symbolic`` when sympy proved it
    (``simplify(a - b) == 0``), else ``points`` numeric points agreed."""

    equal: bool
    symbolic: bool  # proven equal by simplify(a - b) == 0
    points: int  # number of numeric points compared


def _sample_points(
    symbols: Sequence[sp.Symbol], n: int, domain: Mapping[str, tuple[float, float]], seed: int
) -> list[dict]:
    rng = random.Random(seed)
    pts = []
    for _ in range(n):
        pt = {}
        for s in symbols:
            if s.name in domain:
                lo, hi = domain[s.name]
                pt[s] = rng.uniform(lo, hi)
            else:
                pt[s] = rng.choice((-1.0, 1.0)) * rng.uniform(0.4, 2.5)
        pts.append(pt)
    return pts


_CMATH = {
    sp.sin: cmath.sin, sp.cos: cmath.cos, sp.tan: cmath.tan, sp.asin: cmath.asin,
    sp.acos: cmath.acos, sp.atan: cmath.atan, sp.sinh: cmath.sinh, sp.cosh: cmath.cosh,
    sp.tanh: cmath.tanh, sp.exp: cmath.exp, sp.log: cmath.log,
}


def _fnum(expr: sp.Basic, pt: dict) -> complex:
    """Evaluate ``expr`` at ``pt`` in double precision (complex), walking the sympy tree.

    Deliberately not ``evalf``: arbitrary precision would happily try ``exp(exp(exp(exp(exp(x)))))``
    for minutes; doubles overflow at once (OverflowError), which makes the point unusable.
    """
    if expr.is_Symbol:
        return complex(pt[expr])
    if expr.is_Number or expr in (sp.pi, sp.E):
        return complex(float(expr))
    args = expr.args
    if expr.is_Add:
        return sum((_fnum(a, pt) for a in args), 0j)
    if expr.is_Mul:
        out = 1 + 0j
        for a in args:
            out *= _fnum(a, pt)
        return out
    if expr.is_Pow:
        base, ex = _fnum(args[0], pt), _fnum(args[1], pt)
        if base == 0 and ex.real < 0:
            raise ZeroDivisionError
        if ex.imag == 0 and ex.real == int(ex.real) and abs(ex.real) <= 64:
            return base ** int(ex.real)
        return base**ex
    if isinstance(expr, sp.Abs):
        return complex(abs(_fnum(args[0], pt)))
    if isinstance(expr, sp.atan2):
        y, x = _fnum(args[0], pt), _fnum(args[1], pt)
        if abs(y.imag) > 1e-12 or abs(x.imag) > 1e-12:
            raise ValueError("atan2 of complex numbers")
        return complex(math.atan2(y.real, x.real))
    fn = _CMATH.get(expr.func)
    if fn is not None and len(args) == 1:
        return fn(_fnum(args[0], pt))
    raise TypeError(f"cannot evaluate {expr.func}")


def _value(expr: sp.Expr, pt: dict) -> complex | None:
    try:
        v = _fnum(expr, pt)
    except (TypeError, ValueError, ZeroDivisionError, OverflowError, KeyError):
        return None
    if not (math.isfinite(v.real) and math.isfinite(v.imag)):
        return None
    return v


def _numeric_pairs(a, b, symbols, domain, n=12, seed=7):
    pairs = []
    for pt in _sample_points(symbols, n, domain, seed):
        va, vb = _value(a, pt), _value(b, pt)
        if va is None or vb is None or abs(va.imag) > 1e-9 or abs(vb.imag) > 1e-9:
            continue
        pairs.append((va.real, vb.real))
    return pairs


def _close(x: float, y: float, rtol: float = 1e-7) -> bool:
    return abs(x - y) <= rtol * max(1.0, abs(x), abs(y))


def equivalent(
    given: sp.Expr,
    expected: sp.Expr,
    variables: Iterable[str] = (),
    domain: Mapping[str, tuple[float, float]] | None = None,
) -> Equivalence:
    """Are two expressions equal as functions of the variables?

    Decided at 12 random points (each variable uniform in ±[0.4, 2.5], or in its ``domain``
    interval), evaluated in double precision, with relative tolerance 1e-7; at least 4 points
    must be comparable (both real and finite). The symbolic test ``simplify(given - expected)
    == 0`` is reported alongside (skipped for differences of more than ``MAX_SIMPLIFY_OPS``
    operations, and given up after ``SIMPLIFY_SECONDS`` of CPU time: ``symbolic`` is then
    False, "not proven", never "different").
    """
    domain = dict(domain or {})
    symbols = sorted(given.free_symbols | expected.free_symbols, key=lambda s: s.name)
    pairs = _numeric_pairs(given, expected, symbols, domain)
    numeric_equal = len(pairs) >= 4 and all(_close(x, y) for x, y in pairs)
    symbolic = False
    ops = sp.count_ops(given - expected) if numeric_equal else MAX_SIMPLIFY_OPS + 1
    if ops <= MAX_SIMPLIFY_OPS:
        with cpu_time_limit(SIMPLIFY_SECONDS) as token:
            if token is not None or ops <= MAX_UNLIMITED_SIMPLIFY_OPS:
                try:
                    symbolic = sp.simplify(given - expected) == 0
                except TimeLimitExceeded as exc:
                    if exc.token is not token:
                        raise  # an enclosing limit (the whole check's): not ours to swallow
                    symbolic = False  # undecided symbolically; the numeric test stands
                except Exception:  # pragma: no cover - simplify can fail on odd input
                    symbolic = False
    return Equivalence(equal=numeric_equal, symbolic=bool(symbolic), points=len(pairs))


def diagnose(
    given: sp.Expr,
    expected: sp.Expr,
    domain: Mapping[str, tuple[float, float]] | None = None,
) -> str | None:
    """A hint for the usual mistakes, or ``None``: wrong sign, reciprocal, constant factor,
    missing or extra variables."""
    domain = dict(domain or {})
    gs = {s.name for s in given.free_symbols}
    es = {s.name for s in expected.free_symbols}
    missing, extra = sorted(es - gs), sorted(gs - es)
    if equivalent(given, -expected, domain=domain).equal:
        return ("Your formula has the right size but the wrong sign: check the direction of a cross product"
                " or of an axis.")
    if given != 0 and equivalent(given, 1 / expected, domain=domain).equal:
        return "Your formula is upside down: it is the reciprocal of the answer."
    symbols = sorted(given.free_symbols | expected.free_symbols, key=lambda s: s.name)
    pairs = _numeric_pairs(given, expected, symbols, domain)
    ratios = [x / y for x, y in pairs if abs(y) > 1e-12]
    if len(ratios) >= 4 and all(_close(r, ratios[0], 1e-6) for r in ratios) and not missing and not extra:
        k = ratios[0]
        return f"Your formula is off by a constant factor (about {k:.4g}): check the numbers in it."
    if missing:
        return "The answer depends on " + ", ".join(missing) + ", which your formula does not use."
    if extra:
        return "Your formula uses " + ", ".join(extra) + ", which the answer does not need."
    return None
