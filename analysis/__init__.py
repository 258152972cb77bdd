"""Measurements of curves and schemes (numpy/scipy; imports schemes, never app).

from subdivstudio.analysis import curves, basis, regularity, shrinkage
from subdivstudio.analysis import transfer, cycles, kobbelt_conjecture, certificates, estimate
"""

if __name__ != "subdivstudio.analysis":  # one copy of every module: this folder is subdivstudio.analysis
    raise ImportError(
        "analysis/ is the package subdivstudio.analysis; import it by that name "
        f"(after pip install -e .), not as {__name__!r}"
    )

import importlib

from .progress import Cancelled  # noqa: F401

#: the modules ``subdivstudio.analysis.NAME`` gives without an import of its own: each is imported at its
#: first use (PEP 562), so that a caller pays only for what it uses (the studio's first frame needs
#: ``curves``, not the certificates and python-flint)
SUBMODULES = (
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
)


def __getattr__(name: str):
    if name in SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted({*globals(), *SUBMODULES})
