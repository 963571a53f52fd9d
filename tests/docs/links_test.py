#!/usr/bin/python3
"""Every relative link of the README and docs/ leads somewhere: the file or folder exists,
and a #anchor names a heading of the target page (GitHub's heading ids). A moved section
or a renamed file then fails here instead of leaving a reader at a dead link."""
import pathlib
import re
import sys

repo = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
pages = [repo / "README.md", repo / "deploy" / "README.md"] + sorted((repo / "docs").rglob("*.md"))


def slug(heading):
    """GitHub's id of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading.strip()).lower()
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(page):
    text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)
    ids, seen = set(), {}
    for h in re.findall(r"^#{1,6} (.+)$", text, re.M):
        s = slug(h)
        n = seen.get(s, 0)
        seen[s] = n + 1
        ids.add(s if n == 0 else f"{s}-{n}")
    return ids


bad = []
count = 0
for page in pages:
    text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)
    text = re.sub(r"`[^`\n]*`", "", text)
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", target):
            continue
        count += 1
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        where = f"{page.relative_to(repo)}: ({target})"
        if not dest.exists():
            bad.append(f"{where}: no such file")
        elif anchor and dest.is_file() and anchor not in anchors(dest):
            bad.append(f"{where}: no heading '{anchor}' in {dest.relative_to(repo)}")
for b in bad:
    print("FAIL:", b)
print(f"{count} links in {len(pages)} pages, {len(bad)} broken")
sys.exit(1 if bad or count == 0 else 0)
