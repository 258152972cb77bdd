"""``python -m tests.lint_imports``: import-linter's contracts (setup.cfg) over the installed layout.

import-linter (grimp) finds a package's modules by walking the folder of its top-level package, and
``subdivstudio/`` holds only ``__init__.py``: setup.cfg's ``package_dir`` puts ``schemes/``, ``analysis/``,
``app/`` and ``resources/`` under it.  This copies the modules into ``build/lint-imports/<pid>/subdivstudio/``
as a wheel would lay them out (a copy for the static check only; nothing imports it; one folder per
process, so that checks running at once in parallel test workers do not share it) and runs the contracts
on that tree."""

import os
import shutil
from pathlib import Path

from tests.layout import ROOT, module_files

STAGE = ROOT / "build" / "lint-imports"


def stage() -> Path:
    """A fresh copy of the installed layout for this process; returns its folder (holding ``subdivstudio/``)."""
    where = STAGE / str(os.getpid())
    shutil.rmtree(where, ignore_errors=True)
    for name, f in module_files().items():
        parts = name.split(".")
        rel = (*parts, "__init__.py") if f.name == "__init__.py" else (*parts[:-1], f.name)
        dest = where.joinpath(*rel)
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(f, dest)
    return where


def main() -> int:
    where = stage()
    os.chdir(where)  # import-linter puts the working directory first on sys.path
    try:
        from importlinter.cli import lint_imports

        return lint_imports(config_filename=str(ROOT / "setup.cfg"), no_cache=True)
    finally:
        os.chdir(ROOT)
        shutil.rmtree(where, ignore_errors=True)


if __name__ == "__main__":
    raise SystemExit(main())
