"""One copy of every module: the repository's folders ``schemes/``, ``analysis/``, ``app/`` and ``resources/``
are the packages ``subdivstudio.schemes`` etc. through setup.cfg's ``package_dir`` alone (no symlinks), and
none of them can be imported a second time under its folder's name."""

import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.layout import FOLDERS, ROOT, module_files, package_dirs


def test_the_mapping_covers_the_folders_and_the_tree_has_no_symlinks():
    dirs = package_dirs()
    assert dirs == {"subdivstudio": ROOT / "subdivstudio", **{f"subdivstudio.{f}": ROOT / f for f in FOLDERS}}
    r = subprocess.run(["git", "ls-files", "-s"], cwd=ROOT, capture_output=True, text=True)
    if r.returncode == 0:  # an unpacked sdist has no git: its own check below
        links = [ln.split("\t", 1)[1] for ln in r.stdout.splitlines() if ln.startswith("120000")]
        assert not links, links
    links = [p for p in ROOT.joinpath("subdivstudio").iterdir() if p.is_symlink()]
    assert not links and {"__init__.py", "__main__.py"} <= {p.name for p in (ROOT / "subdivstudio").glob("*.py")}
    assert not [p for p in (ROOT / "subdivstudio").iterdir() if p.is_dir() and p.name != "__pycache__"]


@pytest.mark.parametrize("folder", FOLDERS)
def test_a_folder_cannot_be_imported_by_its_own_name(folder):
    sys.path.insert(0, str(ROOT))
    try:
        with pytest.raises(ImportError, match=rf"{folder}/ is the package subdivstudio\.{folder}; import it by"):
            importlib.import_module(folder)
    finally:
        sys.path.remove(str(ROOT))
    assert folder not in sys.modules
    # `python -c` from the repository root puts the root first on sys.path, as a user's shell would
    r = subprocess.run([sys.executable, "-c", f"import {folder}"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 1 and f"ImportError: {folder}/ is the package subdivstudio.{folder}" in r.stderr


def test_every_module_is_its_one_file():
    """Every module imported in one process (with the repository root first on sys.path, as under pytest):
    each ``subdivstudio.*`` module's ``__file__`` is the repository's file itself (no symlink on its path),
    and no module of any other name was loaded from the package folders."""
    files = module_files()
    assert len(files) > 60 and "subdivstudio.app.qt.main_window" in files
    code = (
        "import importlib, json, sys\n"
        f"sys.path.insert(0, {str(ROOT)!r})\n"
        f"for name in {sorted(files)!r}:\n"
        "    importlib.import_module(name)\n"
        "print(json.dumps({n: getattr(m, '__file__', None) for n, m in list(sys.modules.items())}))\n"
    )
    r = subprocess.run(
        [sys.executable, "-c", code],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "QT_QPA_PLATFORM": "offscreen"},
    )
    assert r.returncode == 0, r.stderr
    loaded = json.loads(r.stdout.splitlines()[-1])
    for name, f in files.items():
        assert loaded.get(name) == str(f), (name, loaded.get(name), f)
        assert Path(loaded[name]).resolve() == f.resolve() == f  # no symlink on the way
    inside = {
        n: f
        for n, f in loaded.items()
        if f and any(Path(f).is_relative_to(ROOT / d) for d in (*FOLDERS, "subdivstudio"))
    }
    strays = {n: f for n, f in inside.items() if n not in files and n != "__main__"}
    assert not strays, strays


def test_this_process_imports_the_repository_and_nothing_twice():
    import subdivstudio
    from subdivstudio import schemes

    assert Path(subdivstudio.__file__) == ROOT / "subdivstudio" / "__init__.py"
    assert Path(schemes.__file__) == ROOT / "schemes" / "__init__.py"
    for folder in FOLDERS:
        m = sys.modules.get(folder)
        assert m is None or not str(getattr(m, "__file__", "") or "").startswith(str(ROOT)), m
    # the state of the engine is one: a budget set here is the budget the engine's validation reads
    from subdivstudio.schemes import validate

    old = validate._budget
    try:
        schemes.set_memory_budget(12345678)
        assert validate.memory_budget() == 12345678
    finally:
        schemes.set_memory_budget(old)


#: import name -> distribution, for optional packages this environment may not have installed whose
#: distribution is not named like the module (the others are looked up under the module's name)
NOT_INSTALLED = {"flint": "python-flint"}


def imported_top_level_names() -> dict[str, str]:
    """Every third-party top-level module the distribution's code imports -> one file that imports it."""
    import ast

    found = {}
    for f in module_files().values():
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                tops = [a.name.split(".")[0] for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                tops = [node.module.split(".")[0]]
            else:
                continue
            for top in tops:
                if top not in sys.stdlib_module_names and top != "subdivstudio" and top != "__future__":
                    found.setdefault(top, str(f.relative_to(ROOT)))
    return found


def test_every_imported_package_is_declared():
    from importlib import metadata
    import re

    declared = {
        re.split(r"[\s<>=!~;\[]", r, maxsplit=1)[0].lower().replace("_", "-")
        for r in metadata.requires("subdivision-studio")
    }
    owners = metadata.packages_distributions()
    names = imported_top_level_names()
    assert {"numpy", "scipy", "matplotlib", "PIL", "pyvista", "qtpy", "psygnal"} <= set(names)
    undeclared = {}
    for top, where in names.items():
        dists = owners.get(top) or [NOT_INSTALLED.get(top, top)]
        if not any(d.lower().replace("_", "-") in declared for d in dists):
            undeclared[top] = (dists, where)
    assert not undeclared, f"imported but not declared in pyproject.toml: {undeclared}"
