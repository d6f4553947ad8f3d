#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# build.py - builds the documentation site (docs/site.md), offline, with Debian's Sphinx, MyST,
# Breathe and Doxygen; run by the CMake target docs-site:
#   build.py --source SRC --build BUILD [--out DIR]      (default DIR: BUILD/docs-site/html)
# 1. stages the Sphinx sources in BUILD/docs-site/src: docs/site/*, every docs/*.md page and
#    docs/images (the pages' links and images keep their relative paths);
# 2. generates there the CLI reference (cli.md: `delayswarm --help` and every command's --help,
#    the texts the option tables produce, like the man page), the gallery (gallery.md: every
#    docs/images/*.png with its caption from the pages) and the C API page (c-api.rst: one
#    section per public header);
# 3. runs Doxygen on include/*.h (XML only; docs/site/doxyfilter.py marks the headers' comments
#    as documentation) for Breathe;
# 4. runs sphinx-build -E -W (afresh, every warning an error) -b html, with the build's Python package on
#    sys.path for autodoc (BUILD/python).
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"docs-site: {' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}{r.stderr}")
    return r.stdout


def stage(src, dest):
    if os.path.isdir(dest):
        shutil.rmtree(dest)
    shutil.copytree(HERE, dest, ignore=shutil.ignore_patterns("build.py", "doxyfilter.py", "__pycache__"))
    docs = os.path.join(src, "docs")
    for page in glob.glob(os.path.join(docs, "*.md")) + glob.glob(os.path.join(docs, "*.png")):
        shutil.copy(page, dest)
    shutil.copytree(os.path.join(docs, "images"), os.path.join(dest, "images"))
    shutil.copytree(os.path.join(src, "examples"), os.path.join(dest, "examples"),
                    ignore=shutil.ignore_patterns("*.ipynb"))  # the tutorial's literalinclude


def cli_reference(cli, dest):
    """cli.md: the top-level help and each command's, as the executable prints them."""
    top = run([cli, "--help"])
    commands = []
    on = False
    for line in top.splitlines():
        if line.startswith("commands:"):
            on = True
        elif on and not line.strip():
            on = False
        elif on:
            name, _, summary = line.strip().partition(" ")
            commands.append((name, summary.strip()))
    if not commands:
        sys.exit("docs-site: `delayswarm --help` lists no commands")
    out = ["# Command-line reference", "",
           "Generated at build time from the option tables by the built `delayswarm` (the same "
           "texts as `delayswarm COMMAND --help` and the man page, `man delayswarm`).", "",
           "```text", top.rstrip(), "```", ""]
    for name, summary in commands:
        out += [f"## {name}", "", f"{summary[:1].upper()}{summary[1:]}.", "",
                "```text", run([cli, name, "--help"]).rstrip(), "```", ""]
    with open(os.path.join(dest, "cli.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(out))
    return len(commands)


def captions(src):
    """Each image's alternative text where a page or the README shows it."""
    found = {}
    for page in glob.glob(os.path.join(src, "docs", "*.md")) + [os.path.join(src, "README.md")]:
        with open(page, encoding="utf-8") as f:
            for alt, path in re.findall(r"!\[([^\]]*)\]\(([^)\s]+)\)", f.read()):
                found.setdefault(os.path.basename(path), alt.strip())
    return found


def gallery(src, dest):
    caps = captions(src)
    images = sorted(os.path.basename(p) for p in glob.glob(os.path.join(src, "docs", "images", "*.png")))
    out = ["# Figure gallery", "",
           "Every figure of `docs/images/`, made by the commands shown in [the figures page]"
           "(figures.md) and the README.", ""]
    for name in images:
        cap = caps.get(name) or os.path.splitext(name)[0].replace("_", " ")
        out += [f"## {cap}", "", f"![{cap}](images/{name})", "", f"`docs/images/{name}`", ""]
    with open(os.path.join(dest, "gallery.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(out))
    return len(images)


def c_api(src, dest):
    headers = sorted(os.path.basename(p) for p in glob.glob(os.path.join(src, "include", "*.h")))
    out = ["C API", "=====", "",
           "The public headers of ``include/``, from their comments (Doxygen and Breathe). "
           "``delayswarm.h`` includes every other one; each layer's header declares that layer's "
           "functions (docs/architecture.md).", ""]
    for h in headers:
        out += [h, "-" * len(h), "", f".. doxygenfile:: {h}", "   :project: delayswarm", ""]
    with open(os.path.join(dest, "c-api.rst"), "w", encoding="utf-8") as f:
        f.write("\n".join(out))
    return headers


def others(dest):
    """others.rst: the staged pages that index.rst does not list (new docs/*.md pages), so that
    every page is reachable and Sphinx has no page outside a toctree."""
    with open(os.path.join(dest, "index.rst"), encoding="utf-8") as f:
        listed = set(re.findall(r"^   ([\w./-]+)$", f.read(), re.M))
    pages = sorted(os.path.splitext(os.path.basename(p))[0] for p in glob.glob(os.path.join(dest, "*.md")))
    rest = [p for p in pages if p not in listed and p not in ("others", "index")]
    out = ["Other pages", "===========", ""]
    if rest:
        out += [".. toctree::", "   :maxdepth: 1", ""] + [f"   {p}" for p in rest] + [""]
    else:
        out += ["Every page of ``docs/`` is listed on the front page.", ""]
    with open(os.path.join(dest, "others.rst"), "w", encoding="utf-8") as f:
        f.write("\n".join(out))


def doxygen(src, work):
    xml = os.path.join(work, "doxygen")
    if os.path.isdir(xml):
        shutil.rmtree(xml)
    filt = f"{sys.executable} {os.path.join(HERE, 'doxyfilter.py')}"
    conf = f"""PROJECT_NAME = delayswarm
INPUT = {os.path.join(src, 'include')}
FILE_PATTERNS = *.h
OUTPUT_DIRECTORY = {xml}
INPUT_FILTER = "{filt}"
FILTER_SOURCE_FILES = NO
EXTRACT_ALL = YES
EXTRACT_STATIC = YES
OPTIMIZE_OUTPUT_FOR_C = YES
MARKDOWN_SUPPORT = NO
AUTOLINK_SUPPORT = NO
ENABLE_PREPROCESSING = YES
MACRO_EXPANSION = YES
EXPAND_ONLY_PREDEF = YES
SEARCH_INCLUDES = YES
INCLUDE_PATH = {os.path.join(src, 'include')}
EXPAND_AS_DEFINED = DS_PARAM_REGISTRY DS__PARAM_ENUM DS__PARAM_ID_ID DS__PARAM_ID_IDF DS__PARAM_ID_FLD
PREDEFINED = DS_API=
GENERATE_HTML = NO
GENERATE_LATEX = NO
GENERATE_XML = YES
XML_PROGRAMLISTING = NO
QUIET = YES
WARN_IF_UNDOCUMENTED = NO
WARN_AS_ERROR = FAIL_ON_WARNINGS
"""
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "Doxyfile")
    with open(path, "w", encoding="utf-8") as f:
        f.write(conf)
    run(["doxygen", path])
    return os.path.join(xml, "xml")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--out")
    a = ap.parse_args()
    src, build = os.path.abspath(a.source), os.path.abspath(a.build)
    work = os.path.join(build, "docs-site")
    out = os.path.abspath(a.out or os.path.join(work, "html"))
    staged = os.path.join(work, "src")
    stage(src, staged)
    ncmd = cli_reference(os.path.join(build, "delayswarm"), staged)
    nimg = gallery(src, staged)
    headers = c_api(src, staged)
    others(staged)
    xml = doxygen(src, work)
    env = dict(os.environ, DS_SITE_SOURCE=src, DS_SITE_DOXYGEN_XML=xml,
               DS_SITE_PYTHONPATH=os.path.join(build, "python"), PYTHONDONTWRITEBYTECODE="1")
    if os.path.isdir(out):
        shutil.rmtree(out)
    run([sys.executable, "-m", "sphinx", "-E", "-W", "--keep-going", "-q", "-b", "html",
         "-d", os.path.join(work, "doctrees"), staged, out], env=env)
    print(f"docs-site: {out}/index.html ({ncmd} commands, {nimg} figures, "
          f"{len(headers)} headers)")


if __name__ == "__main__":
    main()
