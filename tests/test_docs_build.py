"""The documentation site builds with warnings as errors (as ``make docs`` does), and its API reference
documents every public function of ``subdivstudio.schemes`` and of the analysis modules, and every
subcommand of the CLI."""

import inspect
import subprocess
import sys
from pathlib import Path

import pytest

from subdivstudio import analysis, schemes

ROOT = Path(__file__).resolve().parents[1]
ANALYSIS_MODULES = [
    "basis",
    "certificates",
    "curves",
    "cycles",
    "estimate",
    "exact",
    "jsr",
    "kobbelt_conjecture",
    "mask_analysis",
    "regularity",
    "shrinkage",
    "tables",
    "transfer",
]


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs")
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "sphinx",
            "-W",
            "--keep-going",
            "-q",
            "-b",
            "html",
            "-d",
            str(out / "doctrees"),
            str(ROOT / "docs"),
            str(out / "html"),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr[-4000:]
    return out / "html"


def public_functions(module):
    """Functions and classes defined in ``module`` whose names do not start with an underscore."""
    return [
        name
        for name, obj in vars(module).items()
        if not name.startswith("_")
        and (inspect.isfunction(obj) or inspect.isclass(obj))
        and obj.__module__ == module.__name__
    ]


def test_the_site_builds_without_a_warning(site):
    for page in (
        "index",
        "quickstart",
        "architecture",
        "gallery",
        "performance",
        "notebooks",
        "api/schemes",
        "api/analysis",
        "api/cli",
    ):
        assert (site / f"{page}.html").is_file(), page


def test_every_public_name_of_the_engine_is_documented(site):
    html = (site / "api" / "schemes.html").read_text()
    for name in schemes.__all__:
        assert f'id="subdivstudio.schemes.{name}"' in html and inspect.getdoc(getattr(schemes, name)), name
    for method in ("subdivide", "step", "mask", "symbol", "check"):
        assert f'id="subdivstudio.schemes.Scheme.{method}"' in html, method


@pytest.mark.parametrize("module", ANALYSIS_MODULES)
def test_every_public_function_of_the_analysis_is_documented(site, module):
    html = (site / "api" / "analysis.html").read_text()
    mod = getattr(analysis, module)
    names = public_functions(mod)
    assert names, module
    missing = [n for n in names if f'id="{mod.__name__}.{n}"' not in html or not inspect.getdoc(getattr(mod, n))]
    assert not missing, f"{mod.__name__}: undocumented {missing}"


def test_the_cli_page_has_every_subcommand(site):
    html = (site / "api" / "cli.html").read_text()
    for command in ("studio", "figures", "render", "refine", "analyze"):
        assert f"<h3>{command}" in html, command
    assert "--levels" in html and "kobbelt-table1" in html


def test_the_gallery_shows_every_reference_figure(site):
    figures = sorted(p.name for p in (ROOT / "tests" / "app" / "reference" / "figures").glob("*.png"))
    assert len(figures) >= 12
    html = (site / "gallery.html").read_text()
    for name in figures:
        assert name in html and (site / "_images" / name).is_file(), name


@pytest.mark.parametrize("module", [schemes, analysis.curves])
def test_the_examples_in_the_docstrings_run(module):
    import doctest

    finder, runner = doctest.DocTestFinder(), doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    tests = [t for t in finder.find(module, module.__name__) if t.examples]
    assert tests
    for t in tests:
        runner.run(t)
    assert runner.failures == 0 and runner.tries >= 4
