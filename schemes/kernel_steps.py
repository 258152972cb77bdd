"""The kernels' load from the disk cache as a sequence of short steps, for a caller that must not stop for
long (the studio's GUI thread: app/qt/kernel_start.py runs one step or a few at each idle moment).

Loaded at once (:func:`schemes.kernels.load_cached` right after the import), the switch held the studio's GUI
thread twice for 0.35 s and 0.5 s of CPU: numba's import, then the first load, which sets up numba's runtime
and imports and registers numba's implementations (``CPUContext.refresh``, scipy's BLAS check included)
before it reads the cached code.  :func:`steps` cuts the same work into the pieces it is made of, in the
order numba does it: llvmlite, numba, the kernels' module (and :func:`schemes.jit.freeze`: nothing compiles
from then on), numba's runtime, each module of ``REGISTRY_MODULES``, the registries, and last the load
itself (a load, never a compile).  The longest piece is numba's own import (about 0.12 s here).

Nothing here imports numba until a step runs; every step is something numba does anyway, in its order."""

from __future__ import annotations

import functools

import importlib
from collections.abc import Callable

#: the modules numba 0.6x imports at its first compile or load (``numba.core.cpu.CPUContext``'s
#: ``load_additional_registries``), in its order, scipy.linalg's own big imports before it; one missing in
#: another version is skipped (numba's own refresh then does what that version needs)
REGISTRY_MODULES = (
    "numba.cpython.builtins",
    "numba.cpython.charseq",
    "numba.cpython.enumimpl",
    "numba.cpython.hashing",
    "numba.cpython.heapq",
    "numba.cpython.iterators",
    "numba.cpython.listobj",
    "numba.cpython.numbers",
    "numba.cpython.rangeobj",
    "numba.cpython.setobj",
    "numba.cpython.slicing",
    "numba.cpython.tupleobj",
    "numba.cpython.unicode",
    "numba.core.optional",
    "numba.core.inline_closurecall",
    "numba.misc.gdb_hook",
    "numba.misc.literal",
    "numpy.ma",  # numba.np.arraymath's BLAS check imports scipy.linalg.cython_blas: scipy.linalg, in pieces
    "numpy.testing",
    "numpy.f2py",
    "scipy._lib._util",
    "scipy.linalg",
    "numba.np.linalg",
    "numba.np.arraymath",
    "numba.np.arrayobj",
    "numba.np.random.generator_core",
    "numba.np.random.generator_methods",
    "numba.np.random.legacy",
    "numba.np.polynomial.polynomial_core",
    "numba.np.polynomial.polynomial_functions",
    "numba.typed.typeddict",
    "numba.typed.dictimpl",
    "numba.typed.typedlist",
    "numba.typed.listobject",
    "numba.typed.typedset",
    "numba.typed.setobject",
    "numba.experimental.jitclass",
    "numba.experimental.function_type",
    "numba.np.types.datetime_registry",
    "numba.np.npdatetime",
    "numba.np.npyimpl",
    "numba.cpython.cmathimpl",
    "numba.cpython.mathimpl",
    "numba.cpython.printimpl",
    "numba.cpython.randomimpl",
)


def _import(name: str) -> None:
    importlib.import_module(name)


def _import_if_there(name: str) -> None:
    try:
        importlib.import_module(name)
    except ImportError:
        pass


def _numba() -> None:
    from . import jit

    if not jit.AVAILABLE:  # the kernels' module could not import numba (disabled, missing, broken)
        raise ImportError("numba is not available")


def _kernels_frozen() -> None:
    from . import kernels

    kernels.freeze()  # from here on, nothing compiles in this process


def _runtime() -> None:
    from numba.core.registry import cpu_target
    from numba.core.runtime import rtsys

    rtsys.initialize(cpu_target.target_context)


def _registries() -> None:
    from numba.core.registry import cpu_target

    cpu_target.target_context.refresh()


def _load() -> bool:
    from . import kernels

    return kernels.load_cached()


def steps() -> list[tuple[str, Callable[[], object]]]:
    """The load in order, as ``[(what, call)]``; the last call's value says whether every kernel loaded
    (:func:`schemes.kernels.load_cached`).  A step that raises ends the load: the kernels stay on their
    numpy forms (nothing is half switched: the engine uses the kernels only once the caller says so)."""
    out: list[tuple[str, Callable[[], object]]] = [
        ("import llvmlite.binding", lambda: _import("llvmlite.binding")),
        ("import numba", _numba),
        ("import the kernels' module and freeze compiling", _kernels_frozen),
        ("numba's runtime", _runtime),
    ]
    out += [(f"import {name}", functools.partial(_import_if_there, name)) for name in REGISTRY_MODULES]
    out += [("numba's registries", _registries), ("load the kernels from the cache", _load)]
    return out
