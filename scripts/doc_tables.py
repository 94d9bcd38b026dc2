"""Writes a generated Markdown table into a document of the repository,
between the lines `<!-- NAME:begin -->` and `<!-- NAME:end -->`, so that the
numbers a document shows are the ones the script that measures them printed.

Import with scripts/ on sys.path; runs under Debian's /usr/bin/python3.
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def write(doc, name, text):
    """Replaces what stands between NAME's markers in ROOT/doc by text (which
    ends with a newline). Exits with one line when the markers are not there
    exactly once; leaves the file untouched when nothing changes."""
    path = os.path.join(ROOT, doc)
    begin, end = "<!-- %s:begin -->\n" % name, "<!-- %s:end -->" % name
    with open(path, encoding="utf-8") as f:
        content = f.read()
    if content.count(begin) != 1 or content.count(end) != 1:
        sys.exit("%s: expected one '%s' line and one '%s' line" % (doc, begin.strip(), end))
    head, rest = content.split(begin)
    tail = rest.split(end)[1]
    new = head + begin + text + end + tail
    if new == content:
        return
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(new)
    os.replace(tmp, path)
