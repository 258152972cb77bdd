"""``python -m tests.typecheck``: mypy on ``subdivstudio.schemes`` and ``subdivstudio.analysis`` (the options
in pyproject.toml's ``[tool.mypy]``).

mypy finds packages by their folders, and ``subdivstudio/`` holds only ``__init__.py``: setup.cfg's
``package_dir`` puts ``schemes/`` and ``analysis/`` under it.  So mypy runs on the copy of the installed
layout that ``tests.lint_imports`` stages in ``build/lint-imports/<pid>/`` (nothing imports it), and the paths
it reports are mapped back to the repository's files."""

import os
import shutil
import sys

from tests.layout import ROOT, package_dirs
from tests.lint_imports import stage

PACKAGES = ("subdivstudio.schemes", "subdivstudio.analysis")


def main() -> int:
    from mypy import api

    where = stage()
    here = os.getcwd()
    os.chdir(where)
    try:
        args = ["--config-file", str(ROOT / "pyproject.toml"), "--cache-dir", str(ROOT / "build" / "mypy-cache")]
        for p in PACKAGES:
            args += ["-p", p]
        out, err, status = api.run(args)
    finally:
        os.chdir(here)
        shutil.rmtree(where, ignore_errors=True)
    for name, folder in sorted(package_dirs().items(), key=lambda kv: -len(kv[0])):
        staged = name.replace(".", "/") + "/"
        out = out.replace(staged, os.path.relpath(folder, here) + "/" if name != "subdivstudio" else staged)
    sys.stdout.write(out)
    sys.stderr.write(err)
    return status


if __name__ == "__main__":
    raise SystemExit(main())
