"""Issue 16's "each once, on its floor", checked on the source so that it stays so: one gravity
constant (no 9.81 typed in the code outside ``screwzmp/constants.py``), one cross-product matrix and
one rotation-about-an-axis helper (``screwzmp/geometry/frames.py``), no import of the deprecated
``screwzmp.geometry._checks``, and no moment transported by hand into a Wrench
(``Wrench(f, m + np.cross(p, f))``: ``Wrench.from_moment_about(f, m, p)`` says it)."""

import ast
import io
import pathlib
import tokenize

ROOT = pathlib.Path(__file__).resolve().parents[1]
SOURCES = sorted([*(ROOT / "screwzmp").rglob("*.py"), *(ROOT / "app").rglob("*.py")])


def _rel(path: pathlib.Path) -> str:
    return path.relative_to(ROOT).as_posix()


def test_gravity_is_typed_once():
    bad = []
    for path in SOURCES:
        if _rel(path) == "screwzmp/constants.py":
            continue
        for tok in tokenize.generate_tokens(io.StringIO(path.read_text(encoding="utf-8")).readline):
            if tok.type == tokenize.NUMBER and tok.string in ("9.81", "9.8", "9.80665"):
                bad.append(f"{_rel(path)}:{tok.start[0]}: {tok.string} (use screwzmp.constants.G / GRAVITY)")
    assert not bad, "\n".join(bad)


def test_one_skew_and_one_axis_rotation_helper():
    defs = {}
    for path in SOURCES:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.FunctionDef) and node.name.lower() in ("skew", "axis_rotation", "rodrigues"):
                defs.setdefault(node.name, []).append(_rel(path))
    assert defs == {"skew": ["screwzmp/geometry/frames.py"], "axis_rotation": ["screwzmp/geometry/frames.py"]}


def test_nobody_imports_the_deprecated_checks_module():
    bad = []
    for path in SOURCES:
        if _rel(path) == "screwzmp/geometry/_checks.py":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            mods = ([node.module or ""] if isinstance(node, ast.ImportFrom)
                    else [a.name for a in node.names] if isinstance(node, ast.Import) else [])
            if any(m.endswith("geometry._checks") or m == "_checks" for m in mods):
                bad.append(f"{_rel(path)}:{node.lineno}")
    assert not bad, "import screwzmp.checks instead:\n" + "\n".join(bad)


def _is_cross(node) -> bool:
    return isinstance(node, ast.Call) and (
        (isinstance(node.func, ast.Attribute) and node.func.attr in ("cross", "cross3"))
        or (isinstance(node.func, ast.Name) and node.func.id in ("cross", "cross3")))


#: the seed's construction itself (W'_n = (f_n, P × f_n + m'_n), step by step, its inputs checked
#: finite just before): Wrench.from_moment_about's validation would cost POST /api/zmp ~14 %
HAND_WRITTEN_ON_PURPOSE = {"screwzmp/zmp/construction.py"}


def test_no_moment_transported_by_hand_into_a_wrench():
    bad = []
    for path in SOURCES:
        if _rel(path) in HAND_WRITTEN_ON_PURPOSE:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "Wrench"
                    and len(node.args) >= 2 and isinstance(node.args[1], ast.BinOp)
                    and isinstance(node.args[1].op, ast.Add)
                    and (_is_cross(node.args[1].left) or _is_cross(node.args[1].right))):
                bad.append(f"{_rel(path)}:{node.lineno}")
    assert not bad, "use Wrench.from_moment_about(force, moment, point):\n" + "\n".join(bad)
