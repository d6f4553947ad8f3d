# SPDX-License-Identifier: BSD-3-Clause
# conf.py - Sphinx configuration of the documentation site (docs/site.md), run by
# docs/site/build.py on the staged sources: MyST for the Markdown pages of docs/, Breathe for the
# C API (Doxygen's XML of include/*.h), autodoc for the Python package of the build tree.
import os
import re
import sys

SOURCE = os.environ.get("DS_SITE_SOURCE", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
with open(os.path.join(SOURCE, "CMakeLists.txt"), encoding="utf-8") as f:
    release = re.search(r"project\(delayswarm\s+VERSION\s+([0-9.]+)", f.read()).group(1)
version = release
project = "delayswarm"
author = "the delayswarm authors"
copyright = "2026, the delayswarm authors (BSD-3-Clause)"

# The package built by CMake (build/python), which autodoc imports.
if os.environ.get("DS_SITE_PYTHONPATH"):
    sys.path.insert(0, os.environ["DS_SITE_PYTHONPATH"])

extensions = ["myst_parser", "breathe", "sphinx.ext.autodoc"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = []
myst_heading_anchors = 3

breathe_projects = {"delayswarm": os.environ.get("DS_SITE_DOXYGEN_XML", "")}
breathe_default_project = "delayswarm"
breathe_domain_by_extension = {"h": "c"}

autodoc_member_order = "bysource"
autodoc_typehints = "signature"

html_theme = "alabaster"
highlight_language = "none"  # literal blocks are plain text unless a page names a language
html_title = f"delayswarm {release}"
html_static_path = []
html_show_sourcelink = False
html_copy_source = False


# The package's docstrings are plain text, not reStructuredText: |x| is a norm, not a
# substitution, * a product, and an indented block after a line is an example or a formula. So
# that they render as written (and -W holds), each docstring is made literal-safe before
# docutils reads it: outside ``literals``, the characters reST would take as markup are escaped,
# and every indented block becomes a literal block.
_MARKUP = re.compile(r"([|*\\`])|(?<=\w)_(?=\W|$)")


def _escape(text):
    parts = text.split("``")
    for k in range(0, len(parts), 2):  # the parts outside ``...``
        parts[k] = _MARKUP.sub(lambda m: "\\" + m.group(0), parts[k])
    return "``".join(parts)


def _plain_docstring(app, what, name, obj, options, lines):
    out = []
    in_block = False
    for line in lines:
        indented = line.startswith(" ") and line.strip() != ""
        if indented and not in_block:
            out += ["", "::", ""]  # a paragraph of its own: docutils drops it, keeps the block
            in_block = True
        elif in_block and line.strip() and not indented:
            out.append("")
            in_block = False
        out.append(line if in_block else _escape(line))
    lines[:] = out


def setup(app):
    app.connect("autodoc-process-docstring", _plain_docstring)
