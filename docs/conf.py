"""Sphinx configuration of Subdivision Studio's documentation (``make docs``: HTML into build/docs)."""

from __future__ import annotations

import os

import subdivstudio

os.environ.setdefault("MPLBACKEND", "Agg")

project = "Subdivision Studio"
author = "The Subdivision Studio authors"
copyright = "The Subdivision Studio authors"
release = version = subdivstudio.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
    "sphinxarg.ext",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "build"]
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3

autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the numpydoc sections say the types
autodoc_default_options = {"members": True, "undoc-members": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

html_theme = "alabaster"
html_title = f"Subdivision Studio {release}"
html_static_path: list[str] = []
