"""``python -m tests.lint_imports``: import-linter's contracts (setup.cfg) over the installed layout.

import-linter (grimp) finds a package's modules by walking the folder of its top-level package, and
``subdivstudio/`` holds only ``__init__.py``: setup.cfg's ``package_dir`` puts ``schemes/``, ``analysis/``,
``app/`` and ``resources/`` under it.  This copies the modules into ``build/lint-imports/subdivstudio/`` as
a wheel would lay them out (a copy for the static check only; nothing imports it) and runs the contracts on
that tree."""
import os
import shutil

from tests.layout import ROOT, module_files

STAGE = ROOT / "build" / "lint-imports"


def stage() -> None:
    shutil.rmtree(STAGE, ignore_errors=True)
    for name, f in module_files().items():
        parts = name.split(".")
        rel = (*parts, "__init__.py") if f.name == "__init__.py" else (*parts[:-1], f.name)
        dest = STAGE.joinpath(*rel)
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(f, dest)


def main() -> int:
    stage()
    os.chdir(STAGE)                  # import-linter puts the working directory first on sys.path
    from importlinter.cli import lint_imports
    return lint_imports(config_filename=str(ROOT / "setup.cfg"), no_cache=True)


if __name__ == "__main__":
    raise SystemExit(main())
