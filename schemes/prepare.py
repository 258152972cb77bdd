"""``python -m subdivstudio.schemes.prepare``: compile the kernels into the disk cache and print what is in
use as JSON.  The studio runs it in a child process after its window is on screen (the child loads no GUI
toolkit, so the compile cannot meet a render) and loads the result once it has exited (docs/kernels.md).

The first line says what the child is about to do, before any compile, so that the studio can say it at
once: ``{"state": S, "cache": DIR}`` with S ``"cached"`` (every kernel is in the cache: it only loads),
``"compiling"``, ``"uncached"`` (no cache directory, or one that cannot be written: compiling here would
keep nothing, so the child stops) or ``"off"`` (no numba, or it is disabled).  The last line is
``kernels.status()``."""

import json
import sys


def say(obj) -> None:
    try:
        print(json.dumps(obj), flush=True)
    except (BrokenPipeError, ValueError, OSError):  # the studio has closed its end: the cache still fills
        pass


def main() -> int:
    from . import jit, kernels

    cache = kernels.cache_dir()
    if not kernels.AVAILABLE:
        state = "off"
    elif cache is None or not jit._writable(cache):
        state = "uncached"
    else:
        state = "cached" if kernels.cached() else "compiling"
    say({"state": state, "cache": None if cache is None else str(cache)})
    if state in ("cached", "compiling"):
        say(kernels.warm_up())
    return 0


if __name__ == "__main__":
    sys.exit(main())
