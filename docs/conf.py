"""Sphinx configuration of `make docs` (mk/docs.mk): the HTML reference of the Python API, built
from the docstrings (autodoc) and the markdown pages of docs/ (MyST), warnings as errors.
The Rust API (cargo doc) is linked from the index page; `make docs` puts it under rust/."""

import sds

project = "sphere-disc-square"
author = "sphere-disc-square developers"
copyright = "2026, the sphere-disc-square developers (MIT)"
release = version = sds.__version__

extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon", "myst_parser"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "requirements.txt"]

# Markdown: headings get anchors (the pages link to each other's sections), $...$ maths.
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath"]

autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "undoc-members": False}
napoleon_google_docstring = False
napoleon_numpy_docstring = True

html_theme = "alabaster"
html_title = f"sphere-disc-square {release}"
