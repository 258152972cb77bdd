"""``python -m subdivstudio``: the ``subdiv`` command line."""

from subdivstudio.app.entry import main

if __name__ == "__main__":
    raise SystemExit(main())
