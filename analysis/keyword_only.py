"""Flags passed by keyword, as numpy and the engine take them (``Scheme.subdivide(P, levels, *, closed=...)``).

The curve measurements (:mod:`analysis.curves`, :mod:`analysis.space_curves`) take ``closed`` (and the
comb its ``scale``) as keyword-only arguments: ``curvature(Q, True)`` says nothing a reader can check,
``curvature(Q, closed=True)`` does.  Scripts written when they were positional keep working for now:
:func:`keyword_only` maps the old positional form onto the keywords, with a ``DeprecationWarning`` that
names the keyword to write."""

from __future__ import annotations

import functools
import inspect
import warnings
from typing import Any, TypeVar, cast
from collections.abc import Callable

F = TypeVar("F", bound=Callable[..., Any])


def keyword_only(func: F) -> F:
    """``func(Q, *, a=..., b=...)`` that also accepts the deprecated ``func(Q, a, b)``.

    Parameters
    ----------
    func : callable
        A function of one positional argument followed by keyword-only ones.

    Returns
    -------
    callable
        The same function (its signature and docstring as ``func``'s); a call with more positional
        arguments than the first warns ``DeprecationWarning`` and passes them as the keywords, in the
        order of ``func``'s signature.  More positional arguments than keywords, or a keyword given both
        ways, raise ``TypeError`` as Python does.
    """
    params = list(inspect.signature(func).parameters.values())
    if not params or params[0].kind is not inspect.Parameter.POSITIONAL_OR_KEYWORD:
        raise TypeError(f"{func.__name__}: expected one positional argument first")
    names = [p.name for p in params[1:] if p.kind is inspect.Parameter.KEYWORD_ONLY]

    @functools.wraps(func)
    def call(first, *args, **kwargs):
        if args:
            if len(args) > len(names):
                raise TypeError(
                    f"{func.__name__}() takes 1 positional argument but {1 + len(args)} were given "
                    f"(pass {', '.join(names)} as keywords)"
                )
            given = ", ".join(f"{n}={v!r}" for n, v in zip(names, args))
            warnings.warn(
                f"{func.__name__}: {', '.join(names[: len(args)])} by position is deprecated; write "
                f"{func.__name__}(Q, {given})",
                DeprecationWarning,
                stacklevel=2,
            )
            for name, value in zip(names, args):
                if name in kwargs:
                    raise TypeError(f"{func.__name__}() got multiple values for argument {name!r}")
                kwargs[name] = value
        return func(first, **kwargs)

    return cast(F, call)
