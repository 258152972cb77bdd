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
    if name == "mask":
        return "custom-mask scheme"
    return OTHER_WORDS.get(name, f"{name} scheme")


#: the words of the families beyond the papers' (issue 29)
OTHER_WORDS = {
    "family": "mask with parameters",
    "ternary-bspline": "ternary B-spline",
    "ternary-4point": "ternary four-point scheme",
    "exp-bspline": "exponential B-spline (non-stationary)",
    "exp-4point": "exponential four-point scheme (non-stationary)",
}


def too_few_points(name, params, closed, n, need) -> str:
    kind = "closed" if closed else "open"
    what = scheme_words(name, params)
    article = "An" if kind == "open" else "A"
    fix = "Add a point or open the polygon." if closed else "Add a point."
    if need - n > 1:
        fix = f"Add {need - n} points" + (" or open the polygon." if closed else ".")
    return f"{article} {kind} {what} polygon needs at least {need} points; this one has {n}. {fix}"


_API = re.compile(r"schemes\.make\('([A-Za-z]+)'((?:, \w+=(?:\[[^\]]*\]|[^,)]+))*)\)")

#: the engine's API terms and the words the window says instead (applied in this order)
_WORDS = [
    (
        re.compile(r"(?:schemes\.)?make\('variational', order=(\w+)\)"),
        r"the family “Variational (Kobbelt E_k)” with order \1",
    ),
    (re.compile(r"np\.float64\(([^)]*)\)"), r"\1"),
    (re.compile(r"\bbeta_-k \.\. beta_k \(odd length >= 3\)"), "β₋ₖ … βₖ: an odd number of values, at least 3"),
    (re.compile(r"\bbeta_-i = beta_i\b"), "β₋ᵢ = βᵢ"),
    (re.compile(r"\bbeta's\b"), "β’s"),
    (re.compile(r"\bbeta\b"), "β"),
    (re.compile(r"\balpha\b"), "α"),
    (re.compile(r"\(Section (\d+)\)"), r"(Kobbelt, Section \1)"),
    (re.compile(r"\(Theorem (\d+)\)"), r"(Kobbelt, Theorem \1)"),
    (
        re.compile(r"a scheme given by its mask has no boundary rules: refine a closed polygon"),
        "a custom mask has no rules for the ends of an open polygon: close the polygon",
    ),
    (
        re.compile(
            r"schemes\.make\('(ternary|exp)-(bspline|4point)'[^)]*\) has no boundary rules: refine a closed polygon"
        ),
        "this scheme has no rules for the ends of an open polygon: close the polygon",
    ),
    (re.compile(r" >= "), " ≥ "),
    (re.compile(r" <= "), " ≤ "),
]


def in_words(message: str, capital: bool = True) -> str:
    """An engine message with its API terms said as the window says them, as a sentence (``capital``:
    starting with a capital letter)."""
    text = message.strip()
    for pattern, words in _WORDS:
        text = pattern.sub(words, text)
    if capital and text[:1].isascii():  # never "Β" (capital beta) for "β"
        text = text[:1].upper() + text[1:]
    return text if text.endswith((".", "?", "!")) else text + "."


def not_applied(what: str, message: str, kept: str = "") -> str:
    """Why an edit in the scheme panel was refused, and what the curve shows instead."""
    tail = f" The curve keeps {kept}." if kept else " The curve keeps the previous setting."
    return f"{what} was not applied: {in_words(message, capital=False)}{tail}"


def not_opened(message: str, instead: str = "The window keeps the session it had.") -> str:
    """Why a session file was not opened (the reader's message names the file and the field), and what
    the window shows instead."""
    return f"The session was not opened: {in_words(message, capital=False)} {instead}"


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
    return about_scheme(name, params, message)


def about_scheme(name: str, params: dict, message: str) -> str:
    """An engine message about the scheme ``name`` with its ``schemes.make(...)`` call (which lists every
    coefficient of a mask) said as the scheme's name in words."""
    return in_words(_API.sub(lambda m: "the " + scheme_words(name, params), message))


def short(message: str, limit: int = 44) -> str:
    """The start of a message for the status bar, which points to the banner that says it in full."""
    first = message.split(". ")[0].rstrip(".")
    if len(first) > limit:
        first = first[:limit].rsplit(" ", 1)[0] + "…"
    return f"{first} (in full above the view)"
