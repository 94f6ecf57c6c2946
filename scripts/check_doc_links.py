#!/usr/bin/python3
"""Relative links and anchors of Markdown pages: every link target must exist, and a #anchor must
be a heading of its target (GitHub's rule: lower case, letters, marks, digits, '-', '_' and
spaces kept, spaces as '-', a repeated heading numbered -1, -2, ...). Written when the session
logs of solver.md, tank.md and mixing.md moved to docs/history/ (their image links must resolve
from there). Code blocks are skipped; absolute URLs are not checked.

    /usr/bin/python3 scripts/check_doc_links.py README.md docs/*.md docs/history/*.md

Prints each broken link as `page: missing file|anchor TARGET` and exits 1 if there is one.
"""
import os
import re
import sys
import unicodedata


def slug(heading):
    kept = []
    for ch in heading.strip().lower():
        cat = unicodedata.category(ch)
        if ch in "-_ " or cat[0] in "LM" or cat == "Nd":
            kept.append(ch)
    return "".join(kept).replace(" ", "-")


def anchors(path):
    seen, result, in_code = {}, set(), False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("```"):
                in_code = not in_code
            m = None if in_code else re.match(r"^#+\s+(.*)", line)
            if m:
                s = slug(m.group(1).replace("`", ""))
                n = seen.get(s, 0)
                seen[s] = n + 1
                result.add(s if n == 0 else f"{s}-{n}")
    return result


def broken_links(page):
    with open(page, encoding="utf-8") as f:
        text = re.sub(r"```.*?```", "", f.read(), flags=re.S)
    for m in re.finditer(r"\]\(([^)\s]+)\)", text):
        target = m.group(1)
        if re.match(r"[a-z]+:", target):
            continue
        name, _, anchor = target.partition("#")
        path = os.path.normpath(os.path.join(os.path.dirname(page), name)) if name else page
        if not os.path.exists(path):
            yield f"{page}: missing file {target}"
        elif anchor and os.path.isfile(path) and anchor not in anchors(path):
            yield f"{page}: missing anchor {target}"


def main(pages):
    bad = [b for page in pages for b in broken_links(page)]
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
