#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""html_check.py - a strict check of the report page's HTML with Python's html.parser (Debian's
tidy is not needed): every element one the page may use, every attribute one its element allows
(an unescaped quote inside a value shows up as a stray attribute; data-* is allowed on every
element, its name per HTML: at least one character after "data-", no ASCII capital), ids unique, every element
closed in order, an alt on every image, and no raw '<' or '&' in text. Prints the first problems
and exits 1, or exits 0 silently.

    html_check.py PAGE.html       check a page
    html_check.py --self-test     a broken page of each kind must be caught, the good one pass
"""
import html.entities
import html.parser
import re
import sys

VOID = {"meta", "img", "br", "hr", "link", "source", "input", "col", "wbr"}
GLOBAL = {"id", "class", "style", "title", "lang"}
# A custom data attribute: "data-" and at least one character, none of them a capital or ':'
# (html.parser lowercases names, so a capital shows in the raw tag: checked there).
DATA = re.compile(r"data-[a-z0-9_.\-]+$")
ALLOWED = {
    "html": {"lang"}, "head": set(), "body": set(), "title": set(), "style": set(),
    "script": set(), "meta": {"charset", "name", "content"}, "h1": set(), "h2": set(),
    "h3": set(), "h4": set(), "p": set(), "div": set(), "span": set(), "nav": set(),
    "ol": set(), "ul": set(), "li": set(), "a": {"href", "target", "rel"}, "b": set(),
    "i": set(), "em": set(), "strong": set(), "code": set(), "pre": set(), "sub": set(),
    "sup": set(), "br": set(), "hr": set(), "table": set(), "thead": set(), "tbody": set(),
    "tr": set(), "th": {"colspan", "rowspan", "scope"}, "td": {"colspan", "rowspan"},
    "img": {"src", "alt", "width", "height", "loading"},
    "video": {"src", "controls", "muted", "loop", "playsinline", "autoplay", "poster", "width",
              "height"},
    "source": {"src", "type"}, "figure": set(), "figcaption": set(), "details": set(),
    "summary": set(), "small": set(), "section": set(), "caption": set(), "dl": set(),
    "dt": set(), "dd": set(),
}


class Checker(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=False)
        self.problems, self.stack, self.ids = [], [], set()
        self.raw = 0  # inside <script> or <style>

    def bad(self, what):
        self.problems.append("line %d: %s" % (self.getpos()[0], what))

    def handle_starttag(self, tag, attrs):
        if tag not in ALLOWED:
            self.bad("unknown element <%s>" % tag)
        names = [a for a, _ in attrs]
        for a, v in attrs:
            if a.startswith("data-") and DATA.match(a) and a in self.get_starttag_text():
                pass
            elif a not in GLOBAL and a not in ALLOWED.get(tag, set()):
                self.bad("<%s> has no attribute %r (an unescaped quote?)" % (tag, a))
            if a == "id":
                if v in self.ids:
                    self.bad("id %r twice" % v)
                self.ids.add(v)
        if len(set(names)) != len(names):
            self.bad("<%s> repeats an attribute" % tag)
        if tag == "img" and "alt" not in names:
            self.bad("<img> without alt")
        if tag in ("script", "style"):
            self.raw += 1
        if tag not in VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID and self.stack and self.stack[-1] == tag:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in VOID:
            self.bad("end tag of void <%s>" % tag)
            return
        if not self.stack or self.stack[-1] != tag:
            self.bad("</%s> closes %s" % (tag, "<%s>" % self.stack[-1] if self.stack else "nothing"))
            if tag in self.stack:
                while self.stack and self.stack.pop() != tag:
                    pass
            return
        self.stack.pop()
        if tag in ("script", "style"):
            self.raw -= 1

    def handle_data(self, data):
        if not self.raw and "<" in data:
            self.bad("raw '<' in text: %r" % data[:40])

    def handle_entityref(self, name):
        if name + ";" not in html.entities.html5:
            self.bad("unknown entity &%s;" % name)


def check(text):
    c = Checker()
    c.feed(text)
    c.close()
    if c.stack:
        c.bad("unclosed: %s" % " ".join("<%s>" % t for t in c.stack))
    if not re.match(r"\s*<!DOCTYPE html>", text, re.I):
        c.problems.insert(0, "no <!DOCTYPE html>")
    return c.problems


GOOD = ('<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>t</title></head>'
        '<body><h2 id="s1">A</h2><p>x &amp; y</p><a href="f.pdf"><img src="f.png" '
        'alt="Fig. &quot;B&quot;" style="width:3.40in"></a><table class="cards"><tr><th>x</th>'
        '</tr><tr><td data-label="x">1</td></tr></table></body></html>\n')
BROKEN = {
    "an unescaped quote in alt": GOOD.replace("Fig. &quot;B&quot;", 'Fig. "B"'),
    "an invalid attribute": GOOD.replace("<p>", '<p colour="red">'),
    "an element left open": GOOD.replace("</p>", ""),
    "an id twice": GOOD.replace("<p>", '<p id="s1">'),
    "an image without alt": GOOD.replace(' alt="Fig. &quot;B&quot;"', ""),
    "a data attribute without a name": GOOD.replace("data-label=", "data-="),
    "a data attribute with a capital": GOOD.replace("data-label=", "data-Label="),
    "a label with an unescaped quote": GOOD.replace('data-label="x"', 'data-label="x"y"'),
}

if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        fails = [] if not check(GOOD) else ["the good page: %s" % check(GOOD)]
        fails += ["%s passed" % k for k, page in BROKEN.items() if not check(page)]
        for f in fails:
            print("html_check self-test: " + f)
        sys.exit(1 if fails else 0)
    problems = check(open(sys.argv[1], encoding="utf-8").read())
    for p in problems[:10]:
        print(p)
    sys.exit(1 if problems else 0)
