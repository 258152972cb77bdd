"""The ``subdiv`` program's first lines: until the command line has set up its own signal handling
(:mod:`exits`), Ctrl-C or SIGTERM during the imports ends the program with one line and the shell's
code (130, 143) instead of a traceback from inside an import.  Nothing has been written yet then.  Once
the command has honoured a signal, a second one (Ctrl-C pressed twice) is ignored while Python ends."""

import os
import signal
import sys


def _early(signum, frame):
    try:
        os.write(2, b"subdiv: interrupted\n" if signum == signal.SIGINT else b"subdiv: terminated\n")
    finally:
        os._exit(128 + signum)


def main():
    for sig in (signal.SIGINT, signal.SIGTERM, getattr(signal, "SIGHUP", None)):
        if sig is not None and signal.getsignal(sig) is not signal.SIG_IGN:
            signal.signal(sig, _early)
    from . import exits
    from .cli import main as cli_main

    rc = cli_main()
    if exits.received() is not None:  # the command honoured a signal: a second one changes nothing
        for sig in exits.HANDLED:
            signal.signal(sig, signal.SIG_IGN)
    return rc


if __name__ == "__main__":
    sys.exit(main())
