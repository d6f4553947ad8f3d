#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# doxyfilter.py - Doxygen's INPUT_FILTER for the public headers (docs/site/build.py): the headers
# document every declaration in plain C comments, which Doxygen ignores, so this filter hands
# Doxygen the same text with each comment marked as documentation, on the same lines (so that
# Doxygen's line numbers stay right):
#   the file's first comment             -> /** @file ... */
#   a comment after code on its line     -> /**< ... */  (a member's or enumerator's)
#   any other comment                    -> /** ... */   (documents what follows)
#   section rulers (/* ---- name */) and comments after a preprocessor line stay plain.
# In the text, Doxygen's special characters are escaped, and lines indented past the comment's
# margin (formulas, examples) become @verbatim blocks, kept as written.
import re
import sys

SPECIAL = re.compile(r"([\\@<>&#%$])")
RULER = re.compile(r"^\s*-{3,}")


def escape(line):
    return SPECIAL.sub(r"\\\1", line)


def body(text):
    """The comment's text with verbatim blocks for indented lines; escaped elsewhere."""
    out = []
    verb = False
    lines = text.split("\n")
    for k, line in enumerate(lines):
        m = re.match(r"^(\s*\*?)( ?)(.*)$", line) if k > 0 else re.match(r"^()( ?)(.*)$", line)
        lead, sp, rest = m.group(1), m.group(2), m.group(3)
        indented = k > 0 and lead.strip() == "*" and rest.startswith("  ") and rest.strip() != ""
        if indented and not verb:
            out[-1] += " @verbatim"  # on the line before, so that the line count is kept
            verb = True
        elif not indented and verb and rest.strip() != "":
            out[-1] = out[-1] + " @endverbatim" if out else "@endverbatim"
            verb = False
        # In a verbatim block Doxygen keeps the margin's "*": the text goes without it.
        out.append((sp + rest if lead.strip() == "*" else line) if verb else lead + sp + escape(rest))
    if verb:
        out[-1] = out[-1] + " @endverbatim"
    return "\n".join(out)


def convert(src):
    out = []
    pos = 0
    first = True
    for m in re.finditer(r'/\*(.*?)\*/|"(?:\\.|[^"\\\n])*"|//[^\n]*', src, re.S):
        out.append(src[pos : m.start()])
        pos = m.end()
        tok = m.group(0)
        if not tok.startswith("/*"):
            out.append(tok)
            continue
        text = m.group(1)
        line_start = src.rfind("\n", 0, m.start()) + 1
        before = src[line_start : m.start()]
        if first and src[: m.start()].strip() == "":
            out.append("/** @file" + body(text) + "*/")
        elif before.lstrip().startswith("#") or RULER.match(text):
            out.append(tok)
        elif before.strip():
            out.append("/**<" + body(text) + "*/")
        else:
            out.append("/**" + body(text) + "*/")
        first = False
    out.append(src[pos:])
    return "".join(out)


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        sys.stdout.write(convert(f.read()))
