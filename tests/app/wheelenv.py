"""Throw-away virtual environments holding the built wheel (no ``-e``), for tests of the installed product.

``python -m build`` makes the sdist and, from it, the wheel (as a user or a package index would).  The
environments live under ``build/wheeltest/`` and are reused between runs: one is created (and its
dependencies installed, from the pip cache where possible, pinned to this environment's versions) only
when missing or broken; the wheel is reinstalled into it only when its content changed (the key is the
hash of the wheel's RECORD, which lists every file's hash, so rebuilding unchanged sources costs nothing).
No ``--system-site-packages``: what the wheel does not declare is not there."""

from __future__ import annotations

import base64
import hashlib
import os
import shutil
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CACHE = ROOT / "build" / "wheeltest"


def run(cmd, timeout=900, **kw) -> subprocess.CompletedProcess:
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=timeout, **kw)
    if r.returncode:
        raise AssertionError(f"{' '.join(map(str, cmd))} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r


def build_dists() -> tuple[Path, Path]:
    """(wheel, sdist), freshly built from the working tree."""
    out = CACHE / "dist"
    shutil.rmtree(out, ignore_errors=True)
    run([sys.executable, "-m", "build", "--outdir", out, ROOT], cwd=ROOT)
    (wheel,) = out.glob("*.whl")
    (sdist,) = out.glob("*.tar.gz")
    return wheel, sdist


def wheel_key(wheel: Path) -> str:
    with zipfile.ZipFile(wheel) as z:
        record = next(n for n in z.namelist() if n.endswith(".dist-info/RECORD"))
        return hashlib.sha256(z.read(record)).hexdigest()[:16]


def requires_dist(wheel: Path) -> list[str]:
    with zipfile.ZipFile(wheel) as z:
        meta = z.read(next(n for n in z.namelist() if n.endswith(".dist-info/METADATA"))).decode()
    return [ln for ln in meta.splitlines() if ln.startswith("Requires-Dist:")]


def _constraints() -> Path:
    """This environment's versions as pip constraints: the throw-away ones get the same, from the cache."""
    frozen = run([sys.executable, "-m", "pip", "freeze", "--exclude-editable"]).stdout
    path = CACHE / "constraints.txt"
    path.write_text("".join(ln + "\n" for ln in frozen.splitlines() if "==" in ln and " @ " not in ln))
    return path


class Env:
    """A virtual environment under CACHE/name with ``requirements`` and the wheel installed (``with_deps``:
    with its dependencies and those of ``extras``)."""

    def __init__(self, name: str, wheel: Path, requirements: list[str], with_deps: bool, extras: str = "app"):
        self.dir = CACHE / name
        self.bin = self.dir / ("Scripts" if os.name == "nt" else "bin")
        self.python = self.bin / ("python.exe" if os.name == "nt" else "python")
        stamp = self.dir / ".deps"
        wanted = "\n".join(requirements + ([f"[{extras}]", *requires_dist(wheel)] if with_deps else []))
        if not (self.python.exists() and stamp.exists() and stamp.read_text() == wanted):
            shutil.rmtree(self.dir, ignore_errors=True)
            venv.create(self.dir, with_pip=True, system_site_packages=False)
            cons = ["-c", _constraints()]
            if requirements:
                self.pip("install", *cons, *requirements)
            if with_deps:  # the wheel with its dependencies and the extras'
                self.pip("install", *cons, f"{wheel}[{extras}]" if extras else wheel)
                (self.dir / ".wheel").write_text(wheel_key(wheel))
            stamp.write_text(wanted)
        key = self.dir / ".wheel"
        if not key.exists() or key.read_text() != wheel_key(wheel):
            self.pip("install", "--no-deps", "--force-reinstall", wheel)
            key.write_text(wheel_key(wheel))

    def site_packages(self) -> Path:
        return Path(
            self.python_c("import sysconfig; print(sysconfig.get_path('purelib'))", cwd=self.dir).stdout.strip()
        )

    def pip(self, *args) -> subprocess.CompletedProcess:
        return run([self.python, "-m", "pip", "--disable-pip-version-check", "-q", *args])

    def environ(self, **extra) -> dict:
        env = {
            k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV", "PYTHONSTARTUP")
        }
        env["PATH"] = f"{self.bin}{os.pathsep}{env.get('PATH', '')}"
        env.update(extra)
        return env

    def subdiv(self, *args, cwd, check=True, stdin=None, umask=None, **env) -> subprocess.CompletedProcess:
        """``subdiv ARGS`` (the console script) in ``cwd``; ``umask`` sets the process's umask first."""
        kw = {"preexec_fn": (lambda: os.umask(umask))} if umask is not None else {}
        r = subprocess.run(
            [str(self.bin / "subdiv"), *map(str, args)],
            cwd=cwd,
            env=self.environ(**env),
            input=stdin,
            capture_output=True,
            text=True,
            timeout=300,
            **kw,
        )
        if check and r.returncode:
            raise AssertionError(f"subdiv {' '.join(map(str, args))} exited {r.returncode}:\n{r.stderr}")
        return r

    def python_c(self, code: str, cwd, check=True) -> subprocess.CompletedProcess:
        r = subprocess.run(
            [str(self.python), "-c", code], cwd=cwd, env=self.environ(), capture_output=True, text=True, timeout=300
        )
        if check and r.returncode:
            raise AssertionError(r.stderr)
        return r


GENERIC = ("analysis", "app", "schemes", "resources")


def generic_names_wheel(folder: Path) -> Path:
    """A distribution as found on the package index under generic names: top-level ``analysis``, ``app``,
    ``schemes`` and ``resources`` packages, whose import fails loudly (so any use of them by ours shows)."""
    files = {
        f"{name}/__init__.py": f"raise RuntimeError('the generic-names distribution\\'s {name} was imported')\n"
        for name in GENERIC
    }
    info = "generic_names-1.0.dist-info"
    files[f"{info}/METADATA"] = "Metadata-Version: 2.1\nName: generic-names\nVersion: 1.0\n"
    files[f"{info}/WHEEL"] = "Wheel-Version: 1.0\nGenerator: tests\nRoot-Is-Purelib: true\nTag: py3-none-any\n"
    files[f"{info}/top_level.txt"] = "".join(n + "\n" for n in GENERIC)
    record = []
    for name, text in files.items():
        digest = base64.urlsafe_b64encode(hashlib.sha256(text.encode()).digest()).rstrip(b"=").decode()
        record.append(f"{name},sha256={digest},{len(text.encode())}")
    files[f"{info}/RECORD"] = "\n".join(record + [f"{info}/RECORD,,"]) + "\n"
    path = folder / "generic_names-1.0-py3-none-any.whl"
    with zipfile.ZipFile(path, "w") as z:
        for name, text in files.items():
            z.writestr(name, text)
    return path
