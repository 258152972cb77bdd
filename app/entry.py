"""The ``subdiv`` program's first lines: until the command line has set up its own signal handling
(:mod:`exits`), Ctrl-C or SIGTERM during the imports ends the program with one line and the shell's
code (130, 143) instead of a traceback from inside an import.  Nothing has been written yet then."""
import os
import signal
import sys


def _early(signum, frame):
    os.write(2, b"subdiv: interrupted\n" if signum == signal.SIGINT else b"subdiv: terminated\n")
    os._exit(128 + signum)


def main():
    for sig in (signal.SIGINT, signal.SIGTERM):
        if signal.getsignal(sig) is not signal.SIG_IGN:
            signal.signal(sig, _early)
    from .cli import main as cli_main
    return cli_main()


if __name__ == "__main__":
    sys.exit(main())
