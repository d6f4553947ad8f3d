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
html_theme_options = {"page_width": "1180px", "sidebar_width": "250px"}  # room for 100-column code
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


# In the Markdown pages, <dr> (the paper's mean distance) and placeholders such as <name> are
# text, but CommonMark passes them to the HTML as unknown tags, which browsers hide. Outside code
# (fenced and indented blocks, `spans`), a <word> that is not an HTML element becomes &lt;word&gt;.
_HTML = {"a", "b", "br", "code", "details", "div", "em", "i", "img", "kbd", "p", "pre", "span",
         "strong", "sub", "summary", "sup", "table", "td", "th", "tr", "u"}
_PSEUDO = re.compile(r"<(/?)([A-Za-z_][A-Za-z0-9_]*)>")


def _text_tags(line):
    parts = line.split("`")
    for k in range(0, len(parts), 2):  # outside `code spans`
        parts[k] = _PSEUDO.sub(lambda m: m.group(0) if m.group(2).lower() in _HTML
                               else f"&lt;{m.group(1)}{m.group(2)}&gt;", parts[k])
    return "`".join(parts)


def _markdown_tags(app, docname, source):
    if not app.env.doc2path(docname).endswith(".md"):
        return
    out, fence = [], None
    for line in source[0].split("\n"):
        stripped = line.lstrip()
        if fence is None and stripped[:3] in ("```", "~~~"):
            fence = stripped[:3]
        elif fence is not None and stripped.startswith(fence):
            fence = None
        elif fence is None and not line.startswith(("    ", "\t")):
            line = _text_tags(line)
        out.append(line)
    source[0] = "\n".join(out)


def setup(app):
    app.connect("autodoc-process-docstring", _plain_docstring)
    app.connect("source-read", _markdown_tags)
