#!/usr/bin/python3
"""Rewrites docs/results/README.md's Table 1 block from the trials its marker names, with
`copo plot --table1` (plot/copo_plot.py), after a cell lands. Test docs_table1 checks it.
    tools/update_table1.py [SOURCE_DIR]"""
import pathlib
import re
import subprocess
import sys
import tempfile

repo = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else
                    pathlib.Path(__file__).resolve().parent.parent)
page = repo / "docs" / "results" / "README.md"
text = page.read_text()
m = re.search(r"<!-- table1 from: (.+?) -->\n.*?<!-- table1 end -->\n", text, re.S)
if not m:
    sys.exit(f"{page}: no '<!-- table1 from: FOLDER ... -->' block")
with tempfile.TemporaryDirectory() as work:
    out = pathlib.Path(work) / "table1.md"
    subprocess.run([sys.executable, str(repo / "plot" / "copo_plot.py"),
                    *(str(repo / "docs" / "results" / f) for f in m.group(1).split()),
                    "--tests", "default,checkpoint=best", "--table1", str(out)], check=True)
    block = f"<!-- table1 from: {m.group(1)} -->\n{out.read_text()}<!-- table1 end -->\n"
page.write_text(text[:m.start()] + block + text[m.end():])
print(f"updated {page}")
