"""Progress reporting and cancellation for long analyses (the app runs them off the GUI thread)."""


class Cancelled(Exception):
    """Raised inside an analysis when its ``cancel`` callback returns True."""


def check(cancel, what: str = "analysis") -> None:
    if cancel is not None and cancel():
        raise Cancelled(f"{what} cancelled")


def report(progress, fraction: float, message: str) -> None:
    if progress is not None:
        progress(float(fraction), message)
