"""Modules imported at their first use instead of when a library imports them.

pyvista's plotting package imports ``matplotlib.pyplot`` when it is imported, and uses it only inside
functions (its colour cycler, its 2-D charts); pyplot in turn imports matplotlib's figure, axes and
projections (mplot3d included), a third of the viewport's import.  :func:`defer` puts a stand-in for such
a module in ``sys.modules``: an ``import`` of it returns the stand-in at once, and the first attribute
anyone reads from it imports the real module (in the thread that reads it) and answers from it from then
on.  ``sys.modules`` then holds the real module, so every later ``import`` gets it directly.

Only the studio's entry point defers anything (:func:`app.qt.process.prepare_start`); importing this
module changes nothing.  Python's own ``importlib.util.LazyLoader`` cannot do this job on Python 3.11:
the import system reads ``__spec__`` of a module already in ``sys.modules`` at every ``import`` of it,
which makes a lazy module load at the second ``import``, here at once."""

from __future__ import annotations

import importlib
import importlib.util
import sys
import threading
import types

_LOCK = threading.RLock()


class Deferred(types.ModuleType):
    """The stand-in for the module ``name`` until its first attribute is read (see the module's
    docstring); ``loaded()`` says whether that has happened."""

    def __init__(self, spec):
        super().__init__(spec.name)
        self.__spec__ = spec
        self.__loader__ = spec.loader
        self.__file__ = spec.origin
        self.__package__ = spec.parent

    def __getattr__(self, attr):
        if attr.startswith("__") and attr.endswith("__") and attr not in ("__all__", "__version__"):
            raise AttributeError(attr)  # copy/pickle/inspect probing a module: not a use of it
        return getattr(_real(self), attr)

    def __dir__(self):
        return dir(_real(self))

    def loaded(self) -> bool:
        return "_deferred_real" in self.__dict__


def _real(stub: Deferred) -> types.ModuleType:
    with _LOCK:  # two threads reading their first attribute at once import the module once
        real = stub.__dict__.get("_deferred_real")
        if real is None:
            name = stub.__name__
            if sys.modules.get(name) is stub:
                del sys.modules[name]
            parent, _, child = name.rpartition(".")
            if parent and getattr(sys.modules.get(parent), child, None) is stub:
                delattr(sys.modules[parent], child)
            real = importlib.import_module(name)
            stub.__dict__["_deferred_real"] = real
        return real


def defer(name: str) -> Deferred | None:
    """Put a stand-in for the module ``name`` in ``sys.modules`` (its parent package is imported now);
    None, and nothing changed, if the module is imported already or cannot be found."""
    if name in sys.modules:
        return None
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return None
    if spec is None:
        return None
    stub = Deferred(spec)
    sys.modules[name] = stub
    parent, _, child = name.rpartition(".")
    if parent:
        setattr(sys.modules[parent], child, stub)  # `import a.b as c` reads the parent's attribute
    return stub
