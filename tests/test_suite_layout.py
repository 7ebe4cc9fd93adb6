"""The test suite's own conventions (issue 16), checked so that they stay: no test module imports
another test module or the conftest, test helpers are imported one way (``from tests.… import``),
and the browser tests are the ``test_browser_*.py`` modules."""

import ast
import pathlib
import re

import pytest

TESTS = pathlib.Path(__file__).resolve().parent
MODULES = sorted(TESTS.glob("test_*.py"))
#: the suite's support modules (tests/*.py that are not tests, tests/helpers/)
SUPPORT = {p.stem for p in TESTS.glob("*.py") if not p.name.startswith("test_")} | {"helpers"}


def _imports(path: pathlib.Path):
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.lineno, node.module
        elif isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_imports_no_other_test_module_and_one_style(path):
    bad = []
    for line, mod in _imports(path):
        top, _, rest = mod.partition(".")
        if top.startswith("test_") or top == "conftest" or mod.startswith(("tests.test_", "tests.conftest")):
            bad.append(f"{path.name}:{line}: imports {mod} (shared helpers go to tests/helpers/)")
        elif top in SUPPORT:
            bad.append(f"{path.name}:{line}: imports {mod}; write `from tests.{mod} import ...`")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_browser_tests_are_named_as_such(path):
    src = path.read_text(encoding="utf-8")
    tree = ast.parse(src)
    uses_page = any(isinstance(n, ast.FunctionDef) and n.name.startswith("test_")
                    and any(a.arg == "page" for a in n.args.args) for n in ast.walk(tree))
    marked = bool(re.search(r"^\s*(@pytest\.mark\.browser|pytestmark\s*=.*pytest\.mark\.browser)", src, re.M))
    if path.name.startswith("test_browser_"):
        assert marked, f"{path.name} is named a browser test but is not marked pytest.mark.browser"
    else:
        assert not (uses_page or marked), f"{path.name} drives the browser: name it test_browser_*.py"
