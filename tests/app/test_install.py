"""The installed product, used as a user would: the wheel (built from the sdist by ``python -m build``)
installed without ``-e`` into throw-away virtual environments (tests/app/wheelenv.py: cached under
build/wheeltest/), every command run from a folder outside the repository that holds the user's own
``analysis.py``, ``app.py``, ``schemes.py`` and ``resources.py`` (which fail loudly when imported), beside a
distribution on the same environment that ships top-level ``analysis``, ``app``, ``schemes`` and
``resources`` packages.  One environment has the ``app`` extra, one only the ``figures`` extra, one only
the required dependencies."""

import json
import os
import re
import stat
import subprocess
import tarfile
import zipfile

import numpy as np
import pytest

import subdivstudio
from subdivstudio import schemes
from tests.app.images import assert_matches, colormap_pixels
from tests.layout import module_files
from tests.app.wheelenv import GENERIC, ROOT, Env, build_dists, generic_names_wheel

pytestmark = pytest.mark.install


@pytest.fixture(scope="module")
def dists():
    return build_dists()


@pytest.fixture(scope="module")
def app_env(dists, tmp_path_factory):
    env = Env("venv-app", dists[0], [], with_deps=True)
    env.pip("install", "--no-deps", "--force-reinstall", generic_names_wheel(tmp_path_factory.mktemp("generic")))
    return env


@pytest.fixture(scope="module")
def core_env(dists):
    return Env("venv-core", dists[0], [], with_deps=True, extras="")


@pytest.fixture(scope="module")
def figures_env(dists):
    return Env("venv-figures", dists[0], [], with_deps=True, extras="figures")


@pytest.fixture
def user_dir(tmp_path):
    for name in GENERIC:
        (tmp_path / f"{name}.py").write_text(f"raise RuntimeError('the user\\'s own {name}.py was imported')\n")
    assert not tmp_path.resolve().is_relative_to(ROOT)
    return tmp_path


def strict(text):
    def refuse(const):
        raise AssertionError(f"not strict JSON: {const}")

    return json.loads(text, parse_constant=refuse)


def one_error_line(r, *needles):
    assert r.returncode != 0, r.stdout
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("subdiv: error: "), r.stderr
    for n in needles:
        assert n in lines[0], lines[0]
    return lines[0]


def unit_circle(n=8, seed=5):
    t = np.sort(np.random.default_rng(seed).random(n)) * 2 * np.pi
    return np.c_[np.cos(t), np.sin(t)]


def write_csv(path, P):
    path.write_text("x,y\n" + "".join(f"{float(x)!r},{float(y)!r}\n" for x, y in P))
    return path


def source_files() -> list[str]:
    """The repository's files (git's list; in a tree without git, a walk that leaves out what builds make)."""
    r = subprocess.run(["git", "ls-files", "-s"], cwd=ROOT, capture_output=True, text=True)
    if r.returncode == 0:
        return [ln.split("\t", 1)[1] for ln in r.stdout.splitlines()]
    made = {".git", ".venv", "build", "dist", "figures", "__pycache__", ".pytest_cache", ".hypothesis"}
    return [
        p.relative_to(ROOT).as_posix()
        for p in ROOT.rglob("*")
        if p.is_file()
        and not made & set(p.relative_to(ROOT).parts[:-1])
        and ".egg-info" not in str(p)
        and p.suffix != ".pyc"
    ]


# --- the archives --------------------------------------------------------------------------------------------
def test_wheel_holds_one_namespace_the_resources_and_the_license(dists):
    wheel, _ = dists
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        meta = z.read(next(n for n in names if n.endswith("dist-info/METADATA"))).decode()
    dist_info = f"subdivision_studio-{subdivstudio.__version__}.dist-info"
    assert {n.split("/")[0] for n in names} == {"subdivstudio", dist_info}
    resources = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "resources").rglob("*.json"))
    assert resources and all(f"subdivstudio/{r}" in names for r in resources)
    assert "subdivstudio/py.typed" in names  # PEP 561
    assert any(n.endswith("dist-info/licenses/LICENSE") for n in names)
    assert "\nLicense-Expression: MIT\n" in meta and "\nLicense: " not in meta  # PEP 639
    assert "Classifier: Programming Language :: Python :: 3.13" in meta and meta.count("\nClassifier: ") >= 8
    requires = [ln.split(": ", 1)[1] for ln in meta.splitlines() if ln.startswith("Requires-Dist: ")]
    runtime = {re.split(r"[<>=;]", r)[0] for r in requires if "extra ==" not in r}
    assert runtime == {"numpy", "scipy", "platformdirs", "filelock"}, runtime
    extras = {ln.split(": ", 1)[1] for ln in meta.splitlines() if ln.startswith("Provides-Extra: ")}
    assert {"figures", "vtk", "gui", "qt6", "fast", "exact", "app", "test", "dev"} <= extras
    for tool in ("build", "import-linter"):  # development only
        assert [r for r in requires if r.startswith(tool)] == [
            f'{tool}>=1.0; extra == "dev"' if tool == "build" else f'{tool}>=2.0; extra == "dev"'
        ]
    qt6 = [r for r in requires if 'extra == "qt6"' in r]
    assert any(r.startswith("PyQt6") for r in qt6) and not any("PyQt5" in r or "[gui" in r for r in qt6)
    body = meta.split("\n\n", 1)[1]
    assert "# Subdivision Studio" in body
    # the index shows no files of the distribution: no relative link or image may remain
    assert not re.findall(r"\]\((?![a-z]+:|#)", body)
    assert "`docs/screenshot.png` in the source distribution" in body


def test_sdist_holds_the_whole_tree(dists):
    _, sdist = dists
    with tarfile.open(sdist) as t:
        names = {n.split("/", 1)[1] for n in t.getnames() if "/" in n}
    missing = [f for f in source_files() if f not in names and f != ".gitignore"]
    assert not missing, missing
    for f in ("LICENSE", "CHANGELOG.md", "docs/screenshot.png", "docs/boundary-rules.md", "tests/conftest.py"):
        assert f in names
    for target in re.findall(r"\]\(([^)#:]+)\)", (ROOT / "README.md").read_text(encoding="utf-8")):
        assert target in names, f"README links {target}, which the sdist lacks"


def test_the_wheel_built_from_the_sdist_holds_every_module_once(dists, core_env, user_dir):
    """``python -m build`` builds the sdist and the wheel from the unpacked sdist (no symlinks to lose):
    every module of the repository's folders is in the wheel, under ``subdivstudio/``, once, and the
    installed engine imports and runs from a folder outside the repository."""
    wheel, _ = dists
    with zipfile.ZipFile(wheel) as z:
        names = [n for n in z.namelist() if n.endswith(".py")]
    assert len(names) == len(set(names))
    want = {
        f"subdivstudio/{f.relative_to(ROOT).as_posix()}"
        if not f.is_relative_to(ROOT / "subdivstudio")
        else f.relative_to(ROOT).as_posix()
        for f in module_files().values()
    }
    assert want | {"subdivstudio/__main__.py"} == set(names)
    code = (
        "import numpy as np, subdivstudio.schemes as s, subdivstudio.analysis.curves as c; "
        "Q = s.make('L', k=1).subdivide(np.array([[0, 0], [2, 0], [2, 2], [0, 2.]]), levels=1, closed=True); "
        "print(s.__file__); print(c.edge_lengths(Q, closed=True).tolist())"
    )
    where, lengths = core_env.python_c(code, cwd=user_dir).stdout.splitlines()
    assert where == str(core_env.site_packages() / "subdivstudio" / "schemes" / "__init__.py")
    assert json.loads(lengths) == [1.0, 0.5 * 2**0.5] * 4  # Chaikin's square: 1/4 and 3/4 of each edge


# --- the installed commands, with the app extra ---------------------------------------------------------------
def test_version_and_python_m(app_env, user_dir):
    want = f"subdiv {subdivstudio.__version__}\n"
    assert app_env.subdiv("--version", cwd=user_dir).stdout == want
    r = subprocess.run(
        [str(app_env.python), "-m", "subdivstudio", "--version"],
        cwd=user_dir,
        env=app_env.environ(),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0 and r.stdout == want, r.stderr
    where = app_env.python_c("import subdivstudio.app.cli as c; print(c.__file__)", cwd=user_dir).stdout.strip()
    assert where.startswith(str(app_env.dir)) and "site-packages" in where


def test_figures_glr_fig2(app_env, user_dir):
    r = app_env.subdiv("figures", "--out", "figs", "--only", "glr-fig2", cwd=user_dir)
    assert "wrote 2 files" in r.stdout
    png, pdf = user_dir / "figs" / "glr-fig2.png", user_dir / "figs" / "glr-fig2.pdf"
    assert pdf.read_bytes()[:5] == b"%PDF-" and pdf.stat().st_size > 5000
    from PIL import Image

    assert Image.open(png).width >= 1200
    assert_matches(png, "figures/glr-fig2")  # the very figure the source tree makes


def test_refine_files_stdin_stdout_and_the_umask(app_env, user_dir):
    P = unit_circle()
    write_csv(user_dir / "in.csv", P)
    app_env.subdiv(
        "refine", "--scheme", "kappa", "--k", 2, "--levels", 4, "in.csv", "-o", "out.csv", cwd=user_dir, umask=0o027
    )
    Q = np.loadtxt(user_dir / "out.csv", delimiter=",", skiprows=1)
    assert Q.shape == (8 * 16, 2) and np.abs(np.hypot(*Q.T) - 1).max() < 1e-12  # the circle is reproduced
    assert np.abs(Q - schemes.make("kappa", k=2).subdivide(P, levels=4, closed=True)).max() < 1e-12
    assert stat.S_IMODE((user_dir / "out.csv").stat().st_mode) == 0o640  # 0666 & ~027, not 0600
    app_env.subdiv(
        "refine", "--scheme", "kappa", "--k", 2, "--levels", 4, "in.csv", "-o", "out.vtp", cwd=user_dir, umask=0o022
    )
    import pyvista as pv

    mesh = pv.read(user_dir / "out.vtp")
    assert mesh.n_points == 128 and np.abs(mesh["curvature"] - 1).max() < 1e-6
    assert stat.S_IMODE((user_dir / "out.vtp").stat().st_mode) == 0o644
    r = app_env.subdiv(
        "refine",
        "--scheme",
        "C",
        "--k",
        1,
        "--levels",
        3,
        "--open",
        "-",
        "-o",
        "-",
        "--format",
        "json",
        cwd=user_dir,
        stdin=(user_dir / "in.csv").read_text(),
    )
    d = strict(r.stdout)
    ref = schemes.make("C", k=1).subdivide(P, levels=3, closed=False)
    assert d["closed"] is False and np.abs(np.array(d["points"]) - ref).max() < 1e-12
    r = app_env.subdiv(
        "refine", "--scheme", "L", "--k", 1, "--levels", 1, "-", "-o", "-", cwd=user_dir, stdin="0,0\n2,0\n2,2\n0,2\n"
    )
    # L, k = 1: the quadratic B-spline (Chaikin) of a square: points at 1/4 and 3/4 of each edge
    assert r.stdout.splitlines()[0] == "x,y"
    assert np.allclose(
        np.loadtxt(r.stdout.splitlines()[1:], delimiter=","),
        [[0.5, 0], [1.5, 0], [2, 0.5], [2, 1.5], [1.5, 2], [0.5, 2], [0, 1.5], [0, 0.5]],
    )


def test_analyze_holder_strict_json(app_env, user_dir):
    (row,) = strict(app_env.subdiv("analyze", "holder", "--scheme", "C", "--k", 1, "--json", cwd=user_dir).stdout)
    assert round(row["lower"], 4) == round(row["upper"], 4) == 2.6251 and row["certified"] is True
    # python -m puts the folder (with the user's analysis.py) first on sys.path: ours must not care
    r = subprocess.run(
        [
            str(app_env.python),
            "-m",
            "subdivstudio",
            "analyze",
            "support",
            "--scheme",
            "variational",
            "--order",
            "3",
            "--json",
        ],
        cwd=user_dir,
        env=app_env.environ(),
        capture_output=True,
        text=True,
        timeout=120,
    )
    (row,) = strict(r.stdout)
    assert row["support"] is None and row["null_because"]["support"].startswith("infinite")
    assert 0 < row["sigma(0.1)"] < row["sigma(0.01)"] < row["sigma(0.001)"]


def test_studio_screenshot_under_xvfb(app_env, user_dir):
    assert os.environ.get("DISPLAY"), "pytest-xvfb provides a display (Debian's xvfb: make sysdeps)"
    r = app_env.subdiv("studio", "--screenshot", "shot.png", cwd=user_dir)
    assert r.stdout.strip() == "saved shot.png"
    from PIL import Image

    img = np.asarray(Image.open(user_dir / "shot.png").convert("RGB")).astype(int)
    assert img.shape[1] > 1000 and colormap_pixels(img) > 500  # the curvature-coloured curve
    assert stat.S_IMODE((user_dir / "shot.png").stat().st_mode) & 0o044  # not 0600


def test_studio_failures_exit_nonzero(app_env, user_dir, tmp_path_factory):
    one_error_line(
        app_env.subdiv("studio", "missing.json", "--screenshot", "s.png", cwd=user_dir, check=False),
        "cannot read missing.json",
    )
    one_error_line(
        app_env.subdiv("studio", "--screenshot", "no/such/folder/s.png", cwd=user_dir, check=False), "does not exist"
    )
    runtime = tmp_path_factory.mktemp("xdg-runtime")
    runtime.chmod(0o700)  # else Qt says on stderr that it made one
    r = app_env.subdiv(
        "studio", "--screenshot", "shot.unknown-format", cwd=user_dir, check=False, XDG_RUNTIME_DIR=str(runtime)
    )
    one_error_line(r, "shot.unknown-format", "must end in .png")
    # a session whose curve the engine refuses (over a tiny memory budget): the window shows an error
    (user_dir / "big.json").write_text(
        json.dumps(
            {
                "format": "subdivision-studio-session",
                "version": 1,
                "points": unit_circle().tolist(),
                "levels": 14,
                "scheme": {"name": "C", "params": {"k": 1}},
            }
        )
    )
    r = app_env.subdiv(
        "studio",
        "big.json",
        "--screenshot",
        "big.png",
        cwd=user_dir,
        check=False,
        SUBDIV_MEMORY_BUDGET="100000",
        XDG_RUNTIME_DIR=str(runtime),
    )
    one_error_line(r, "the window shows an error (", "would have 131,072 points", "memory budget")
    assert not (user_dir / "s.png").exists()


# --- only numpy and scipy --------------------------------------------------------------------------------------
def test_without_the_app_extra(core_env, user_dir):
    for mod in ("matplotlib", "pyvista", "vtk", "qtpy", "PyQt5", "psygnal", "tqdm"):
        r = core_env.python_c(f"import {mod}", cwd=user_dir, check=False)
        assert "ModuleNotFoundError" in r.stderr, mod
    rows = strict(core_env.subdiv("analyze", "holder", "--scheme", "C", "--k", 1, 2, "--json", cwd=user_dir).stdout)
    assert [round(x["upper"], 4) for x in rows] == [2.6251, 3.2391]
    P = unit_circle()
    write_csv(user_dir / "in.csv", P)
    core_env.subdiv("refine", "--scheme", "kappa", "--k", 2, "--levels", 5, "in.csv", "-o", "o.json", cwd=user_dir)
    Q = np.array(strict((user_dir / "o.json").read_text())["points"])
    assert Q.shape == (256, 2) and np.abs(np.hypot(*Q.T) - 1).max() < 1e-12
    for args, missing, extra in (
        (["refine", "--scheme", "C", "in.csv", "-o", "o.vtp"], "vtk", "vtk"),
        (["figures", "--out", "f", "--only", "glr-fig2"], "matplotlib", "figures"),
        (["render", "o.json", "-o", "r.png"], "", "vtk"),
        (["studio", "--screenshot", "s.png"], "", "gui"),
    ):
        one_error_line(
            core_env.subdiv(*args, cwd=user_dir, check=False, DISPLAY=os.environ.get("DISPLAY", ":0")),
            f"needs the '{extra}' extra",
            f"pip install 'subdivision-studio[{extra}]'",
            missing,
        )
    assert not (user_dir / "o.vtp").exists()


# --- only the figures extra ------------------------------------------------------------------------------------
def test_figures_with_only_the_figures_extra(figures_env, user_dir):
    for mod in ("pyvista", "vtk", "qtpy", "PyQt5", "psygnal", "numba"):
        r = figures_env.python_c(f"import {mod}", cwd=user_dir, check=False)
        assert "ModuleNotFoundError" in r.stderr, mod
    r = figures_env.subdiv("figures", "--out", "figs", "--only", "glr-fig2", cwd=user_dir)
    assert "wrote 2 files" in r.stdout
    assert_matches(user_dir / "figs" / "glr-fig2.png", "figures/glr-fig2")  # the figure the source tree makes
    one_error_line(
        figures_env.subdiv("render", "--example", "square", "-o", "r.png", cwd=user_dir, check=False),
        "`subdiv render` needs the 'vtk' extra",
        "pip install 'subdivision-studio[vtk]'",
    )


# --- last: uninstalling the generic-names distribution leaves ours intact ----------------------------------
def test_generic_names_distribution_neither_shadows_nor_takes_ours_along(app_env, tmp_path):
    r = app_env.python_c("import analysis", cwd=tmp_path, check=False)
    assert "generic-names distribution's analysis was imported" in r.stderr  # it is there, and first
    app_env.pip("uninstall", "-y", "generic-names")
    (row,) = strict(app_env.subdiv("analyze", "holder", "--scheme", "C", "--k", 0, "--json", cwd=tmp_path).stdout)
    assert row["upper"] == pytest.approx(2.0, abs=1e-9)
    code = (
        "from importlib import resources; from importlib.metadata import files; "
        "import os, subdivstudio; "
        "missing = [str(f) for f in files('subdivision-studio') if not os.path.exists(f.locate())]; "
        "print(len(missing), resources.files('subdivstudio.resources').joinpath('default_session.json').is_file())"
    )
    assert app_env.python_c(code, cwd=tmp_path).stdout.split() == ["0", "True"]
