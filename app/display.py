"""Whether the studio can open a window here, found out before Qt is asked (Qt aborts the process,
SIGABRT, when its platform plugin cannot start).  Probed like Qt would connect: the platform from
``QT_QPA_PLATFORM`` (a ``;`` list is tried in order) or Qt's default; its plugin file; and for ``xcb`` a
connection to the X server of ``DISPLAY`` (libxcb, else the X socket), for ``wayland`` a connection to
the compositor's socket.  ``minimal`` and ``offscreen`` are refused for the studio: VTK cannot create
its OpenGL window there, and a screenshot would be blank.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import re
import socket
import sys
from pathlib import Path

#: platforms where Qt starts but VTK cannot render into the window
NO_OPENGL = ("minimal", "offscreen", "minimalegl")


def _plugin_dirs() -> list[Path]:
    dirs = [Path(p) / "platforms" for p in os.environ.get("QT_PLUGIN_PATH", "").split(os.pathsep) if p]
    if os.environ.get("QT_QPA_PLATFORM_PLUGIN_PATH"):
        dirs.insert(0, Path(os.environ["QT_QPA_PLATFORM_PLUGIN_PATH"]))
    try:
        from qtpy.QtCore import QLibraryInfo

        try:
            base = QLibraryInfo.location(QLibraryInfo.PluginsPath)
        except AttributeError:  # Qt 6
            base = QLibraryInfo.path(QLibraryInfo.LibraryPath.PluginsPath)
        dirs.append(Path(base) / "platforms")
    except Exception:  # noqa: BLE001 - no Qt: the import fails later
        pass
    return dirs


def plugins() -> set[str]:
    """The names of the Qt platform plugins installed (``xcb``, ``wayland``, ``offscreen`` ...)."""
    names = set()
    for d in _plugin_dirs():
        try:
            for f in d.iterdir():
                m = re.match(r"^(?:lib)?q(.+?)\.(?:so|dylib|dll)$", f.name)
                if m:
                    names.add("wayland" if m.group(1) == "wayland-generic" else m.group(1))
        except OSError:
            continue
    return names


def _x_socket(display: str) -> str | None:
    """None if the X server of ``display`` accepts a connection, else why not."""
    m = re.match(r"^(?P<host>[^:]*):(?P<n>\d+)(?:\.\d+)?$", display)
    if not m:
        return f"DISPLAY={display!r} is not a display name like :0"
    host, n = m.group("host"), int(m.group("n"))
    try:
        if host in ("", "unix"):
            s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            s.settimeout(3)
            try:
                s.connect(f"/tmp/.X11-unix/X{n}")
            except OSError:
                s.close()  # Linux: the abstract socket as well
                s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                s.settimeout(3)
                s.connect(f"\0/tmp/.X11-unix/X{n}")
        else:
            s = socket.create_connection((host, 6000 + n), timeout=3)
        s.close()
        return None
    except OSError as exc:
        return f"no X server answers at DISPLAY={display} ({exc.strerror or exc})"


def _x_server() -> str | None:
    display = os.environ.get("DISPLAY", "")
    if not display:
        return "DISPLAY is not set"
    lib = ctypes.util.find_library("xcb")
    if lib:
        try:
            xcb = ctypes.CDLL(lib)
            xcb.xcb_connect.restype = ctypes.c_void_p
            xcb.xcb_connect.argtypes = [ctypes.c_char_p, ctypes.c_void_p]
            xcb.xcb_connection_has_error.argtypes = [ctypes.c_void_p]
            xcb.xcb_disconnect.argtypes = [ctypes.c_void_p]
            conn = xcb.xcb_connect(display.encode(), None)
            err = xcb.xcb_connection_has_error(conn)
            xcb.xcb_disconnect(conn)
            return None if err == 0 else f"no X server answers at DISPLAY={display}"
        except (OSError, AttributeError):
            pass
    return _x_socket(display)


def _wayland() -> str | None:
    name = os.environ.get("WAYLAND_DISPLAY", "")
    if not name:
        return "WAYLAND_DISPLAY is not set"
    path = name if name.startswith("/") else os.path.join(os.environ.get("XDG_RUNTIME_DIR", ""), name)
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.settimeout(3)
    try:
        s.connect(path)
        return None
    except OSError as exc:
        return f"no Wayland compositor answers at WAYLAND_DISPLAY={name} ({exc.strerror or exc})"
    finally:
        s.close()


def problem() -> str | None:
    """Why the studio's window cannot open here (one line), or None."""
    if sys.platform in ("win32", "darwin"):
        return None
    raw = os.environ.get("QT_QPA_PLATFORM", "").strip()
    names = [p.split(":")[0].strip() for p in raw.split(";") if p.strip()] or ["xcb"]
    installed = plugins()
    why = []
    for name in names:
        if name in NO_OPENGL:
            why.append(f"QT_QPA_PLATFORM={name} has no OpenGL window for VTK (the studio would be blank)")
            continue
        if installed and name not in installed:
            why.append(
                f"QT_QPA_PLATFORM={name}: no such Qt platform plugin (installed: {', '.join(sorted(installed))})"
            )
            continue
        if name == "xcb":
            reason = _x_server()
        elif name.startswith("wayland"):
            reason = _wayland()
        else:
            reason = None
        if reason is None:
            return None
        why.append(reason)
    return "; ".join(why)
