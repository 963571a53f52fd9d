#!/usr/bin/python3
"""Rewrites docs/results/README.md's Table 1 block from the trials its marker names, with
`copo plot --table1` (plot/copo_plot.py), after a cell lands. Test docs_table1 checks it
with this file's functions.
    tools/update_table1.py [SOURCE_DIR]"""
import pathlib
import re
import subprocess
import sys
import tempfile

BLOCK = re.compile(r"<!-- table1 from: (.+?) -->\n(.*?)<!-- table1 end -->\n", re.S)


def page_of(repo):
    return pathlib.Path(repo) / "docs" / "results" / "README.md"


def find_block(text):
    """The page's block as a match: group 1 the folders (under docs/results), group 2 the
    table; None when the page has none."""
    return BLOCK.search(text)


def render(repo, folders):
    """What `copo plot --table1` writes for these folders."""
    with tempfile.TemporaryDirectory() as work:
        out = pathlib.Path(work) / "table1.md"
        subprocess.run([sys.executable, str(pathlib.Path(repo) / "plot" / "copo_plot.py"),
                        *map(str, folders), "--tests", "default,checkpoint=best",
                        "--table1", str(out)], check=True, stdout=subprocess.DEVNULL)
        return out.read_text()


def block_folders(repo, match):
    return [pathlib.Path(repo) / "docs" / "results" / f for f in match.group(1).split()]


def main():
    repo = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else
                        pathlib.Path(__file__).resolve().parent.parent)
    page = page_of(repo)
    text = page.read_text()
    m = find_block(text)
    if not m:
        sys.exit(f"{page}: no '<!-- table1 from: FOLDER ... -->' block")
    block = (f"<!-- table1 from: {m.group(1)} -->\n{render(repo, block_folders(repo, m))}"
             "<!-- table1 end -->\n")
    page.write_text(text[:m.start()] + block + text[m.end():])
    print(f"updated {page}")


if __name__ == "__main__":
    main()
