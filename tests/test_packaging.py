"""The package installs anywhere: a wheel built from the repository, installed in a fresh virtual
environment outside it, serves the whole course with ``screwzmp serve``; no generic top-level
``app`` module; inside ``app/`` no absolute ``app.`` import (it is installed as ``screwzmp.app``).

The fresh venv gets the wheel with ``--no-deps --no-index``. Its dependencies (pinocchio,
example-robot-data's 400 MB of meshes, ...) come from the environment running the tests: a
``.pth`` line adds this interpreter's site-packages *after* the venv's own (a path line in a
``.pth`` file does not run that directory's own ``.pth`` files, so the editable install of the
repository stays out; cmeel's hook that finds pinocchio is run explicitly); this default mode took
~2 minutes. A full install from the registry took 19 minutes (a 1.5 GB venv) on the shared
2-core machine; set ``SCREWZMP_WHEEL_FULL_INSTALL=1`` to install the dependencies from the index
instead (CI with a fast registry). Since the default mode borrows the packages, a separate test
checks that every third-party import is a declared dependency.

The wheel is built from a clean copy of the repository's files (what a fresh clone holds), not in
the working tree, where setuptools would reuse a stale ``build/lib``.
"""

from __future__ import annotations

import ast
import os
import pathlib
import re
import shutil
import signal
import site
import socket
import subprocess
import sys
import time
import urllib.request
import venv
import zipfile

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _app_modules():
    return sorted((ROOT / "app").rglob("*.py"))


def test_no_absolute_app_imports_inside_app():
    """Every import of the app by the app is relative (``from .widgets import ...``), so the
    same files work as ``app`` (the repository) and as ``screwzmp.app`` (a wheel)."""
    bad = []
    for path in _app_modules():
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module and (
                    node.module == "app" or node.module.startswith("app.")):
                bad.append(f"{path.relative_to(ROOT)}:{node.lineno}: from {node.module} import ...")
            elif isinstance(node, ast.Import):
                for a in node.names:
                    if a.name == "app" or a.name.startswith("app."):
                        bad.append(f"{path.relative_to(ROOT)}:{node.lineno}: import {a.name}")
            elif isinstance(node, ast.Constant) and isinstance(node.value, str) and re.fullmatch(
                    r"app(\.[A-Za-z_]\w*)+(:\w+)?", node.value):
                bad.append(f"{path.relative_to(ROOT)}:{node.lineno}: the string {node.value!r}")
    assert not bad, "absolute imports of the app inside app/ (use relative imports):\n" + "\n".join(bad)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _get(url: str, timeout: float = 120.0) -> tuple[int, bytes]:
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return r.status, r.read()


def _post_json(url: str, body: dict, timeout: float = 300.0) -> tuple[int, dict]:
    import json

    req = urllib.request.Request(url, data=json.dumps(body).encode(), method="POST",
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=timeout) as r:
        return r.status, json.loads(r.read())


def _source_files() -> list[str]:
    """The files a fresh clone has (tracked, plus new files not ignored), relative to ROOT; without
    git (an unpacked archive): every file outside the ignored build, cache and venv folders."""
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-co", "--exclude-standard", "-z"],
                             check=True, capture_output=True, timeout=60).stdout.decode()
        return [f for f in out.split("\0") if f and (ROOT / f).is_file()]
    except (OSError, subprocess.CalledProcessError):
        skip = {".git", ".venv", "build", "dist", "test-artifacts", ".pytest_cache", ".hypothesis", "__pycache__"}
        return [p.relative_to(ROOT).as_posix() for p in ROOT.rglob("*") if p.is_file()
                and not skip.intersection(p.relative_to(ROOT).parts) and ".egg-info" not in p.as_posix()]


def _clean_copy(dest: pathlib.Path) -> pathlib.Path:
    """The repository's source files copied to ``dest`` — what a fresh clone holds. Building the
    wheel in the working tree would let setuptools reuse ``build/lib`` (a module deleted from the
    repository, or a lesson renamed, would still be shipped) and would leave ``build/`` behind."""
    for f in _source_files():
        target = dest / f
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / f, target)
    return dest


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> pathlib.Path:
    src = _clean_copy(tmp_path_factory.mktemp("src"))
    out = tmp_path_factory.mktemp("dist")
    # with this environment's setuptools and wheel (dev dependencies): no download
    subprocess.run([sys.executable, "-m", "pip", "wheel", str(src), "--no-deps", "--no-build-isolation",
                    "-q", "-w", str(out)], check=True, cwd=out, timeout=600, capture_output=True)
    (whl,) = out.glob("screwzmp-*.whl")
    return whl


def test_wheel_is_built_from_the_sources_only(wheel):
    """Nothing but the repository's own files goes into the wheel (no stale ``build/lib`` copy):
    every module in it has its source file in the repository."""
    names = zipfile.ZipFile(wheel).namelist()
    sources = set(_source_files())
    for n in names:
        if not n.endswith(".py"):
            continue
        rel = n[len("screwzmp/"):]
        src = ("app/" + rel[len("app/"):]) if rel.startswith("app/") else "screwzmp/" + rel
        assert src in sources, f"{n} is in the wheel but {src} is not in the repository"


def test_wheel_contents(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert "app" not in tops and not any(n.startswith("app/") for n in names)
    assert {t for t in tops if not t.endswith(".dist-info")} == {"screwzmp"}
    lessons = sorted(p.name for p in ROOT.glob("lessons/[0-9]*-*.md"))
    packaged = sorted(n.rsplit("/", 1)[1] for n in names if n.startswith("screwzmp/app/lessons_data/")
                      and re.match(r".*/\d+-.*\.md$", n))
    assert packaged == lessons
    for f in ROOT.glob("urdf/*.urdf"):
        assert f"screwzmp/data/urdf/{f.name}" in names
    for f in (ROOT / "app" / "static").rglob("*"):
        if f.is_file():
            assert "screwzmp/app/static/" + f.relative_to(ROOT / "app" / "static").as_posix() in names
    for sub in (p.parent for p in (ROOT / "screwzmp").rglob("__init__.py")):
        assert sub.relative_to(ROOT).as_posix() + "/__init__.py" in names
    entry = [n for n in names if n.endswith("entry_points.txt")][0]
    assert "screwzmp = screwzmp.app.cli:main" in zipfile.ZipFile(wheel).read(entry).decode()


@pytest.mark.slow
@pytest.mark.timeout(1800)  # a fresh process renders every lesson once (the compute blocks run)
def test_wheel_in_a_fresh_venv_serves_every_lesson(wheel, tmp_path):
    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True, clear=True).create(env_dir)
    py = env_dir / "bin" / "python"
    full = os.environ.get("SCREWZMP_WHEEL_FULL_INSTALL") == "1"
    cmd = [str(py), "-m", "pip", "install", "-q", str(wheel)]
    if not full:
        cmd[4:4] = ["--no-deps", "--no-index"]
    subprocess.run(cmd, check=True, cwd=tmp_path, timeout=3000 if full else 600)
    sp = pathlib.Path(subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                                     check=True, capture_output=True, text=True).stdout.strip())
    assert not (sp / "app").exists() and not (sp / "app.py").exists()
    assert (sp / "screwzmp" / "app" / "lessons_data").is_dir()
    if not full:
        ours = [p for p in site.getsitepackages() if pathlib.Path(p).is_dir()]
        lines = ours + (["import cmeel_pth"] if any((pathlib.Path(p) / "cmeel_pth.py").exists() for p in ours) else [])
        (sp / "zz_test_dependencies.pth").write_text("\n".join(lines) + "\n")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "SCREWZMP_LESSONS_DIR")}
    where = subprocess.run([str(py), "-c", "import screwzmp, screwzmp.app.main, importlib.util as u; "
                            "from screwzmp.models import load_biped; from screwzmp.app.lessons import lessons_dir; "
                            "print(screwzmp.__file__); print(u.find_spec('app')); "
                            "print(load_biped('vukobratovic14').urdf_path); print(lessons_dir())"],
                           check=True, capture_output=True, text=True, cwd=tmp_path, env=env, timeout=600)
    lib, app_spec, urdf, lessons = where.stdout.split()[-4:]
    assert pathlib.Path(lib).is_relative_to(env_dir), lib  # the wheel's copy, not the repository
    assert app_spec == "None"  # no top-level app
    assert pathlib.Path(urdf).is_relative_to(sp) and pathlib.Path(lessons).is_relative_to(sp)
    port = _free_port()
    exe = env_dir / "bin" / "screwzmp"
    proc = subprocess.Popen([str(exe), "serve", "--host", "127.0.0.1", "--port", str(port), "--log-level", "warning"],
                            cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            start_new_session=True)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 300
        while True:
            try:
                status, index = _get(base + "/", timeout=60)
                break
            except OSError:
                if proc.poll() is not None or time.monotonic() > deadline:
                    out = proc.stdout.read().decode(errors="replace") if proc.poll() is not None else ""
                    pytest.fail(f"screwzmp serve did not answer: {out[-2000:]}")
                time.sleep(0.5)
        assert status == 200
        slugs = [p.stem for p in sorted(ROOT.glob("lessons/[0-9]*-*.md"))]
        html = index.decode()
        for slug in slugs:
            assert f"/lessons/{slug}" in html
            status, body = _get(f"{base}/lessons/{slug}")
            assert status == 200 and b'class="lesson' in body and b"widget" in body, slug
        for path in ("/static/js/course.js", "/static/js/scene.js", "/api/models",
                     "/api/models/vukobratovic14/urdf", "/api/recordings/c3d/Gait?step=100"):
            status, body = _get(base + path)
            assert status == 200 and body, path
        # the widgets compute from the installed package: the bundled C3D trial, a seed biped,
        # Talos from example-robot-data (its meshes decimated for the view)
        for name, values in (("gait_replay", {"t": 2.6}), ("humanoid_lab", {"lean": 0.1}),
                             ("biped_zmp", {})):
            status, out = _post_json(f"{base}/api/widgets/{name}", {"values": values, "params": {}})
            assert status == 200 and out.get("numbers"), (name, out)
        status, out = _post_json(f"{base}/api/models/talos/zmp", {"joints": {"leg_left_4_joint": 1.0}})
        assert status == 200 and "zmp" in out
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(30)


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def test_every_import_is_a_declared_dependency():
    """The fresh-venv test borrows this environment's packages (``--no-deps``), so it would not
    notice a module the code imports but the wheel does not declare: every third-party import of
    ``screwzmp/`` and ``app/`` must come from a declared dependency (the optional ``queue`` extra
    counts, the ``dev`` one — test tools — does not), or from a dependency of one."""
    import importlib.metadata as md

    def names(dist: str, skip_extra: str = r"[^\"']+") -> list[str]:
        """The distributions ``dist`` requires, but those only of an extra matching ``skip_extra``
        (for our dependencies: every extra — only what they always install counts)."""
        try:
            reqs = md.requires(dist) or []
        except md.PackageNotFoundError:
            return []
        return [_norm(re.match(r"[A-Za-z0-9_.-]+", r).group(0)) for r in reqs
                if not re.search(r"""extra\s*==\s*["'](""" + skip_extra + r""")["']""", r)]

    declared = set(names("screwzmp", skip_extra="dev"))
    closure, todo = set(declared), list(declared)
    while todo:
        for n in names(todo.pop()):
            if n not in closure:
                closure.add(n)
                todo.append(n)
    where = md.packages_distributions()
    extra = {"pinocchio": ["pin"]}  # cmeel's layout: the module is not in the file list's top level
    missing = []
    for root in ("screwzmp", "app"):
        for path in (ROOT / root).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(), str(path))):
                if isinstance(node, ast.Import):
                    mods = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    mods = [node.module]
                else:
                    continue
                for m in (x.split(".")[0] for x in mods):
                    if m in sys.stdlib_module_names or m in ("screwzmp", "app", "__future__"):
                        continue
                    dists = {_norm(d) for d in where.get(m, []) + extra.get(m, [])}
                    if not dists & closure:
                        missing.append(f"{path.relative_to(ROOT)}: {m} (from {sorted(dists) or '?'})")
    assert not missing, "imports not covered by the declared dependencies:\n" + "\n".join(sorted(set(missing)))
