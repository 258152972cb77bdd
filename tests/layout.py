"""The distribution's layout as setup.cfg declares it: which folder is which ``subdivstudio.*`` package, and
every module's one file (for tests/test_layout.py, tests/app/test_install.py and tests/lint_imports.py)."""

import configparser
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("schemes", "analysis", "app", "resources")


def package_dirs() -> dict[str, Path]:
    """setup.cfg's ``package_dir``: installed name -> folder of the repository."""
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "setup.cfg")
    lines = [ln.split("=") for ln in cfg["options"]["package_dir"].strip().splitlines()]
    return {name.strip(): ROOT / folder.strip() for name, folder in lines}


def module_files() -> dict[str, Path]:
    """Every module of the distribution: installed name -> its one file in the repository."""
    out = {}
    for package, folder in package_dirs().items():
        for f in sorted(folder.rglob("*.py")):
            rel = f.relative_to(folder).with_suffix("").parts
            if "__pycache__" in rel:
                continue
            parts = rel[:-1] if rel[-1] == "__init__" else rel
            if rel[-1] == "__main__":
                continue  # runs the CLI when imported
            out[".".join((package, *parts))] = f
    return out
