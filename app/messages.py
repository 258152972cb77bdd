"""Why the studio cannot show a curve, in a user's words (what is wrong, what to do), not in API terms."""
from __future__ import annotations

import re


def scheme_words(name: str, params: dict) -> str:
    """'C-scheme', 'κ-scheme', 'Dubuc–Deslauriers 6-point scheme', 'variational E3 scheme', …"""
    if name in ("L", "C"):
        return f"{name}-scheme"
    if name == "kappa":
        return "κ-scheme"
    if name == "DD":
        return f"Dubuc–Deslauriers {2 * int(params.get('n', 2))}-point scheme"
    if name == "variational":
        local = f", local window {params['window']}" if params.get("window") is not None else ""
        return f"variational E{params.get('order', '?')} scheme{local}"
    if name == "implicit":
        return "implicit (β) scheme"
    return f"{name} scheme"


def too_few_points(name, params, closed, n, need) -> str:
    kind = "closed" if closed else "open"
    what = scheme_words(name, params)
    article = "An" if kind == "open" else "A"
    fix = "Add a point or open the polygon." if closed else "Add a point."
    if need - n > 1:
        fix = f"Add {need - n} points" + (" or open the polygon." if closed else ".")
    return f"{article} {kind} {what} polygon needs at least {need} points; this one has {n}. {fix}"


_API = re.compile(r"schemes\.make\('([A-Za-z]+)'((?:, \w+=[^,)]+(?:\[[^\]]*\])?)*)\)")


def explain(session, message: str) -> str:
    """The engine's ``ValueError`` message for this session, said for a user of the window."""
    name, params = session.scheme_name, session.scheme_params
    try:
        from subdivstudio import schemes
        s = schemes.make(name, **params)
        need, n = s.min_points(session.closed), len(session.points)
        if n < need:
            return too_few_points(name, params, session.closed, n, need)
    except ValueError:
        pass
    text = _API.sub(lambda m: "the " + scheme_words(name, params), message)
    text = text[:1].upper() + text[1:]
    return text if text.endswith(".") else text + "."
