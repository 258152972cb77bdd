"""The two pieces of metadata that need code (pyproject.toml lists them as dynamic): the package index's
description and the project's URLs.

The description is README.md with its relative links resolved.  The index shows no files of the
distribution, so a relative image or link there is broken: with ``SUBDIV_SOURCE_URL`` set (the release's
raw-file URL, e.g. ``https://raw.githubusercontent.com/OWNER/REPO/v0.2.0/``) they become absolute and the
images render; without it (an offline build) each becomes plain text naming the file in the source
distribution.  The URLs (Homepage, Source, Issues, Changelog, Documentation) follow from
``SUBDIV_PROJECT_URL``, the repository's web address (e.g. ``https://github.com/OWNER/REPO``); without it the
distribution names none rather than a guessed one."""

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


def project_urls(home: str) -> dict:
    if not home:
        return {}
    home = home.rstrip("/")
    return {
        "Homepage": home,
        "Source": home,
        "Issues": f"{home}/issues",
        "Changelog": f"{home}/blob/main/CHANGELOG.md",
        "Documentation": f"{home}/tree/main/docs",
    }


setup(
    long_description=index_description(
        (Path(__file__).parent / "README.md").read_text(encoding="utf-8"), os.environ.get("SUBDIV_SOURCE_URL", "")
    ),
    long_description_content_type="text/markdown",
    project_urls=project_urls(os.environ.get("SUBDIV_PROJECT_URL", "")),
)
