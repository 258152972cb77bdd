"""The studio's first start on a machine: the compiled kernels are built with a message on screen.

On a warm cache the kernels load in a fraction of a second, synchronously, before any window exists.  On a
cold cache (the first start after installing, a new version) compiling takes 5-40 s: a small splash says
so and counts the seconds while a child process (``python -m subdivstudio.schemes.prepare``, no GUI
toolkit loaded) compiles them into the cache; then this process loads them.  Nothing compiles beside a
render in this process (docs/kernels.md).  If the child fails or the cache cannot be written, this process
compiles them itself (the splash stays up, without the counter), or, if that fails too, the engine uses
its numpy forms."""
from __future__ import annotations

import os
import subprocess
import sys
import time

from qtpy.QtCore import QEventLoop, Qt
from qtpy.QtGui import QColor, QPixmap
from qtpy.QtWidgets import QSplashScreen

MESSAGE = "Subdivision Studio\n\nPreparing the fast kernels for this machine\n({when}) ... {s} s"
ONCE, EVERY = "first start of this version only", "at every start: the kernel cache is off or read-only"
CHILD = [sys.executable, "-m", "subdivstudio.schemes.prepare"]


def notice(cache) -> str:
    """The line said on stderr before compiling: once per version, or at every start when there is no
    cache to keep the kernels in (or it cannot be written)."""
    if _keeps(cache):
        return f"subdiv: preparing the fast kernels for this machine ({ONCE}; 5-40 s)\n"
    where = "is off (SUBDIV_KERNEL_CACHE)" if cache is None else f"cannot be written ({cache})"
    return (f"subdiv: preparing the fast kernels for this machine (5-40 s); the kernel cache {where}, so this "
            f"happens at every start: set SUBDIV_KERNEL_CACHE to a writable folder to keep them\n")


def _keeps(cache) -> bool:
    """Whether compiled kernels will be kept for the next start."""
    return cache is not None and _writable(cache)


def _writable(cache) -> bool:
    """Whether the cache folder exists writable or can be made (its nearest existing parent is writable)."""
    p = cache
    while not p.exists() and p != p.parent:
        p = p.parent
    return os.access(p, os.W_OK)


def splash(app, when: str = ONCE) -> QSplashScreen:
    pm = QPixmap(460, 150)
    pm.fill(QColor(app.palette().window().color()))
    sp = QSplashScreen(pm, Qt.WindowStaysOnTopHint)
    sp.setObjectName("kernel-splash")
    sp.showMessage(MESSAGE.format(when=when, s=0), Qt.AlignCenter, QColor(app.palette().windowText().color()))
    sp.show()
    app.processEvents()
    return sp


def prepare_kernels(app, command=None, timeout: float = 300.0) -> dict:
    """Compile or load every kernel, then freeze them; returns ``kernels.status()``.  ``command`` is the
    child's argv (tests)."""
    from subdivstudio.schemes import kernels
    if not kernels.AVAILABLE or kernels.cached():
        st = kernels.warm_up()
        kernels.freeze()
        return st
    cache = kernels.cache_dir()             # (names the kernels' sources by their hash: once)
    sys.stderr.write(notice(cache))
    when = ONCE if _keeps(cache) else EVERY
    sp = splash(app, when)
    t0 = time.monotonic()
    try:
        if cache is not None:
            try:
                child = subprocess.Popen(command or CHILD, stdin=subprocess.DEVNULL,
                                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                         env=dict(os.environ))
            except OSError:
                child = None
            while child is not None and child.poll() is None:
                if time.monotonic() - t0 > timeout:
                    child.kill()
                    child.wait()
                    break
                app.processEvents(QEventLoop.AllEvents, 50)
                sp.showMessage(MESSAGE.format(when=when, s=int(time.monotonic() - t0)), Qt.AlignCenter,
                               QColor(app.palette().windowText().color()))
                time.sleep(0.05)
        st = kernels.warm_up()        # from the cache the child wrote, or compiled here if it could not
        kernels.freeze()
        return st
    finally:
        sp.close()
        app.processEvents()
