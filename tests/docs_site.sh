#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# docs_site.sh - the documentation site (docs/site.md): `cmake --build BUILD --target docs-site`
# builds it (sphinx-build -W: any warning fails the build), then the built HTML is checked:
#   - every local link and image (href, src) names a file of the site, and every #fragment an
#     id of its page (sphinx's linkcheck needs the network; this needs none);
#   - every docs/*.md page is a page of the site; every command of `delayswarm --help` has its
#     section in the CLI reference; every public header its section in the C API, with
#     ds_swarm_create documented; the Python API has delayswarm.Swarm and delayswarm.h5md.open;
#     the gallery shows every docs/images/*.png.
# Sphinx, MyST, Breathe and Doxygen are required (setup.sh installs them): their absence fails.
# Exit 77 (skipped) in a sanitizer build, which has no Python package for autodoc, like the
# notebook test.
set -u
SRC=${DS_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
BUILD=${DS_BUILD_DIR:-$SRC/build}
cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt" | head -1; }
if [ "$(cache DS_SANITIZE)" = ON ] || [[ "$(cache CMAKE_C_FLAGS)" == *-fsanitize* ]] ||
  [ "$(cache DS_PYTHON)" = OFF ]; then
  echo "SKIP: $BUILD is a sanitizer build or has no Python package (DS_PYTHON=OFF): the site's"
  echo "      Python API needs it; the Release build (./setup.sh test) builds and checks the site"
  exit 77
fi
py=/usr/bin/python3
[ -x "$py" ] || py=$(command -v python3)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
start=$(date +%s)
if ! cmake --build "$BUILD" --target docs-site >"$tmp/build.log" 2>&1; then
  echo "FAIL cmake --build --target docs-site:"
  tail -40 "$tmp/build.log"
  exit 1
fi
echo "ok   cmake --build --target docs-site, warnings as errors ($(($(date +%s) - start)) s)"
"$BUILD/delayswarm" --help | awk '/^commands:/ {on = 1; next} on && NF == 0 {on = 0} on {print $1}' >"$tmp/commands"
"$py" - "$BUILD/docs-site/html" "$SRC" "$tmp/commands" <<'PY'
import glob, os, sys
from html.parser import HTMLParser
from urllib.parse import unquote, urlsplit

site, src, commands = sys.argv[1], sys.argv[2], open(sys.argv[3]).read().split()
fails = []


class Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids, self.links = set(), []

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("id", "name") and v:
                self.ids.add(v)
            if k in ("href", "src") and v is not None and not (tag == "link" and k == "href" and v.startswith("http")):
                self.links.append(v)


pages = {}
for path in glob.glob(os.path.join(site, "**", "*.html"), recursive=True):
    p = Page()
    with open(path, encoding="utf-8") as f:
        p.feed(f.read())
    pages[os.path.normpath(path)] = p
checked = external = 0
for path, p in sorted(pages.items()):
    for link in p.links:
        u = urlsplit(link)
        if u.scheme or link.startswith("//"):
            external += 1
            continue
        target = os.path.normpath(os.path.join(os.path.dirname(path), unquote(u.path))) if u.path else path
        checked += 1
        rel = os.path.relpath(path, site)
        if not os.path.exists(target):
            fails.append(f"{rel}: link {link!r}: no {os.path.relpath(target, site)}")
        elif u.fragment and target.endswith(".html") and unquote(u.fragment) not in pages[target].ids:
            fails.append(f"{rel}: link {link!r}: no id {u.fragment!r} in {os.path.relpath(target, site)}")
print(f"links: {checked} local links and images checked in {len(pages)} pages ({external} external ones not followed)")


def text(name):
    with open(os.path.join(site, name), encoding="utf-8") as f:
        return f.read()


for md in glob.glob(os.path.join(src, "docs", "*.md")):
    page = os.path.splitext(os.path.basename(md))[0] + ".html"
    if os.path.normpath(os.path.join(site, page)) not in pages:
        fails.append(f"docs/{os.path.basename(md)} is not a page of the site")
cli = Page()
cli.feed(text("cli.html"))
for c in commands:
    if c not in cli.ids:
        fails.append(f"cli.html: no section for the command {c}")
capi = text("c-api.html")
for h in glob.glob(os.path.join(src, "include", "*.h")):
    if os.path.basename(h) not in capi:
        fails.append(f"c-api.html: no section for {os.path.basename(h)}")
if 'id="c.ds_swarm_create"' not in capi or "Heun step" not in capi:
    fails.append("c-api.html: ds_swarm_create or the step's documentation is missing")
py = text("python-api.html")
for ident in ('id="delayswarm.Swarm"', 'id="delayswarm.h5md.open"'):
    if ident not in py:
        fails.append(f"python-api.html: no {ident}")
gal = text("gallery.html")
for img in glob.glob(os.path.join(src, "docs", "images", "*.png")):
    if os.path.basename(img) not in gal:
        fails.append(f"gallery.html: no {os.path.basename(img)}")
print(f"contents: {len(commands)} commands, the headers, the Python API, the gallery")
for f in fails:
    print("FAIL", f)
sys.exit(1 if fails else 0)
PY
rc=$?
[ $rc -eq 0 ] && echo "docs_site: passed" || echo "docs_site: FAILED"
exit $rc
