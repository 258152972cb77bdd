"""The one piece of metadata setup.cfg cannot express: the package index's description.

It is README.md with its relative links resolved.  The index shows no files of the distribution, so a
relative image or link there is broken: with ``SUBDIV_SOURCE_URL`` set (the release's raw-file URL, e.g.
``https://raw.githubusercontent.com/OWNER/REPO/v0.2.0/``) they become absolute and the images render;
without it (an offline build) each becomes plain text naming the file in the source distribution."""
import os
import re
from pathlib import Path

from setuptools import setup

RELATIVE = re.compile(r"(!?)\[([^\]]*)\]\((?![a-z]+:|#)([^)\s]+)\)")


def index_description(text: str, base: str = "") -> str:
    def resolve(m):
        bang, label, target = m.groups()
        if base:
            return f"{bang}[{label}]({base.rstrip('/')}/{target})"
        if bang:
            return f"*[image{': ' + label if label else ''}: `{target}` in the source distribution]*"
        return f"{label} (`{target}` in the source distribution)" if label != target else f"`{target}`"
    return RELATIVE.sub(resolve, text)


setup(long_description=index_description((Path(__file__).parent / "README.md").read_text(encoding="utf-8"),
                                         os.environ.get("SUBDIV_SOURCE_URL", "")))
