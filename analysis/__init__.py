"""Measurements of curves and schemes (numpy/scipy; imports schemes, never app).

    from subdivstudio.analysis import curves, basis, regularity, shrinkage
"""
from . import basis, curves, jsr, regularity, shrinkage, tables  # noqa: F401
from .progress import Cancelled  # noqa: F401
