"""Subdivision Studio: a laboratory for univariate subdivision schemes.

The public packages live under this namespace::

    from subdivstudio import schemes
    from subdivstudio.analysis import curves, basis, regularity, shrinkage

``subdivstudio.schemes`` is the engine (numpy/scipy), ``subdivstudio.analysis`` the measurements
(numpy/scipy), ``subdivstudio.app`` the studio, the CLI and the figures (Qt, VTK, matplotlib: the ``app``
extra).  In the repository they are the top-level folders ``schemes/``, ``analysis/``, ``app/`` and
``resources/``; ``setup.cfg`` maps them under this package (``package_dir`` alone, one copy of every
module), for the wheel and for the editable install (``pip install -e .``, ``make venv``).  Imported by
their folders' names (``import schemes`` from the repository root) they refuse with an ImportError.
"""

from __future__ import annotations

__version__ = "0.2.0"


def __getattr__(name):  # ``import subdivstudio; subdivstudio.schemes`` without importing Qt
    if name in ("schemes", "analysis", "app"):
        import importlib

        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
