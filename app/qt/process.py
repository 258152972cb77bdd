"""The studio's settings of the whole process, made by its entry point only.

``subdiv studio`` (``app.qt.main_window.run``) calls :func:`install` once before it builds the window;
importing any module of the package, or building a window in a notebook or a test, changes nothing of
the process.  What ``install`` sets:

* Python's thread switch interval, ``GIL_SWITCH_S`` instead of the default 5 ms: the GUI thread gets the
  GIL back from a busy worker (a panel render, an analysis) within that time, and VTK releases the GIL
  in each call, so a frame makes hundreds of hand-overs.
* matplotlib's long layout and drawing steps (``figure_view.YIELDING_STEPS``) step aside while the GUI
  thread draws a frame (``workers.yield_to_gui``; outside a render job that is a no-op).  These are
  methods of matplotlib's classes, hence of every figure in the process; they are wrapped at the first
  panel figure (``figure_view.new_figure``) of an installed process, so that matplotlib is not imported
  before the window's first frame.
* the warning "constrained_layout not applied" (a panel in a hidden tab has no room yet) is silenced.

The collector's tuning (``heap.settle`` before the window shows, ``heap.thaw`` at exit) belongs to the
same start: ``main_window.show_at_start`` and ``run``.

:func:`prepare_start` runs before the studio's imports (``subdiv studio``, app/cli.py), for a sooner first
frame (docs/performance.md): the collector paused until the window is built (``heap.pause``, resumed by
``heap.settle``), and ``DEFERRED`` imported at their first use instead of when pyvista imports them
(app/qt/deferred.py)."""

from __future__ import annotations

import sys
import warnings

#: the thread switch interval of the studio's process, in seconds (Python's default: 0.005)
GIL_SWITCH_S = 0.0005

_installed = False

#: modules that pyvista's plotting package imports but that the viewport never uses: imported when
#: something first reads from them (pyvista's colour cycler, its charts; the studio's own figures import
#: matplotlib's figure and Agg canvas themselves, after the first frame)
DEFERRED = ("matplotlib.pyplot",)


def prepare_start() -> None:
    """Before the studio's first import of Qt, VTK or pyvista: pause the collector until the window is
    built and defer ``DEFERRED`` (imports matplotlib's core package, which pyvista imports anyway)."""
    from . import deferred, heap

    heap.pause()
    for name in DEFERRED:
        deferred.defer(name)


def install() -> None:
    """Make the studio's process-wide settings (once; later calls do nothing)."""
    global _installed
    if _installed:
        return
    sys.setswitchinterval(GIL_SWITCH_S)
    warnings.filterwarnings("ignore", message="constrained_layout not applied")
    _installed = True


def installed() -> bool:
    """Whether :func:`install` has run in this process."""
    return _installed
