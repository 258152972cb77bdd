"""Measurements of curves and schemes (numpy/scipy; imports schemes, never app).

from subdivstudio.analysis import curves, basis, regularity, shrinkage
from subdivstudio.analysis import transfer, cycles, kobbelt_conjecture, certificates, estimate
"""

if __name__ != "subdivstudio.analysis":  # one copy of every module: this folder is subdivstudio.analysis
    raise ImportError(
        "analysis/ is the package subdivstudio.analysis; import it by that name "
        f"(after pip install -e .), not as {__name__!r}"
    )

from . import basis, curves, jsr, regularity, shrinkage, tables  # noqa: F401
from . import certificates, cycles, estimate, exact, kobbelt_conjecture, mask_analysis, transfer  # noqa: F401
from .progress import Cancelled  # noqa: F401
