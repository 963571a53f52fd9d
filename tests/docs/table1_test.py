#!/usr/bin/python3
"""docs/results/README.md's Table 1 is what `copo plot --table1` makes of the trials it names:
a figure edited by hand, a trial added without the table following, or a cell of the paper's
grid left out fails here. Also: a cell without trials says so, one with trials shows its
seeds' count, a single seed shows no spread, CL's M2 reads only its last quarter, and the
learning curves draw M2's series; and the README's Intersection table is what the Table 1 folder's
IPO and CoPO trials give.
    table1_test.py SOURCE_DIR"""
import pathlib
import re
import sys

repo = pathlib.Path(sys.argv[1]).resolve()
sys.path.insert(0, str(repo / "tools"))
sys.path.insert(0, str(repo / "plot"))
import copo_plot  # noqa: E402
import update_table1  # noqa: E402

failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def rows(text):
    """Table 1's rows: scenario, algorithm and five figures (the block's other table, copo
    minus the benchmark, has four columns)."""
    return [l for l in text.splitlines()
            if re.match(r"\| [a-z]+ \| [a-z]+ \|", l) and l.count("|") == 8]


# 1. The results page's block, between its markers, is the generated table of the folders
#    its opening marker names.
m = update_table1.find_block(update_table1.page_of(repo).read_text())
check(m is not None, "docs/results/README.md has a generated Table 1 block")
if m:
    folders = update_table1.block_folders(repo, m)
    check(all(f.is_dir() for f in folders), "the block's trial folders exist: " + m.group(1))
    want = update_table1.render(repo, folders)
    check(m.group(2) == want, "the block is copo plot --table1 of those folders, unedited "
          "(tools/update_table1.py rewrites it)")
    check(len(rows(m.group(2))) == 20, "the block has the paper's 20 cells")

# 2. On the small fixture (the Intersection's IPO and CoPO, 2 seeds each): every other cell
#    says it is not trained; a trained one counts its seeds.
got = rows(update_table1.render(repo, [repo / "tests" / "data" / "results_small"]))
check(len(got) == 20, "20 cells on the fixture too")
check(sum("not trained yet | not trained yet" in l for l in got) == 18,
      "18 cells without trials say 'not trained yet'")
ipo = next((l for l in got if l.startswith("| intersection | ipo |")), "")
check(ipo.startswith("| intersection | ipo | 0.0 ± 0.0 (2 seeds) | - |"),
      "the Intersection's IPO: M1 over 2 seeds, no M2 (the fixture predates its column): "
      + ipo)
check("| 71.91 ± 5.27 | 73.93 ± 9.18 | 60.47 ± 5.79 |" in ipo,
      "beside the benchmark's October and July figures and the paper's")

# 3. One seed: its value, no '± 0.0'.
check(copo_plot.with_count([0.5]) == "50.0 (1 seed)", "one seed: '50.0 (1 seed)'")
check(copo_plot.with_count([0.5, 0.7]) == "60.0 ± 10.0 (2 seeds)", "two seeds: mean ± std")

# 4. CL's M2 reads only the last quarter of its budget (the benchmark's notebook: CL's rows
#    past 1.5M of 2M env steps); every other algorithm, every row.
import pandas as pd  # noqa: E402

rows_ = pd.DataFrame({"env_steps": [250, 500, 750, 751, 1000],
                      "success_rate_smoothed": [0.9, 0.8, 0.7, 0.4, 0.5]})
cl = {"algorithm": "cl", "total_env_steps": 1000, "progress": rows_}
check(copo_plot.smoothed_training_success(cl) == 0.5, "CL's M2: the best row past 750 of 1000")
check(copo_plot.smoothed_training_success(dict(cl, algorithm="ipo")) == 0.9,
      "IPO's M2: the best row of all")

# 5. The learning curves draw M2's series where every trial has it, else the older column.
old = {"progress": pd.DataFrame({"env_steps": [1], "success_rate": [0.1]})}
check(copo_plot.curve_column([cl]) == "success_rate_smoothed", "curves: success_rate_smoothed")
check(copo_plot.curve_column([cl, old]) == "success_rate",
      "curves: success_rate when a trial predates the smoothed column")

# 6. The README's Intersection table (M1 - M3 of IPO and CoPO, each with its Student t
#    interval, and CoPO - IPO by Welch) is what the Table 1 folder's trials give, with the
#    seeds it names: a seed landed without the README following fails here.
from seed_stats import interval, welch  # noqa: E402

cells = repo / "docs" / "results" / "2026-12-24-table1-panda3d-friction" / "trials" / "intersection"
trials = copo_plot.find_trials([str(cells / "ipo"), str(cells / "copo")],
                               {"default", "checkpoint=best"})
per = {}
for algo in ("ipo", "copo"):
    cols = zip(*[copo_plot.measures(t) for t in trials if t["algorithm"] == algo])
    per[algo] = [[v * 100 for v in copo_plot.finite(c)] for c in cols]
readme = (repo / "README.md").read_text()


def with_interval(values):
    return "%.1f [%.1f, %.1f]" % interval(values)


def signed(x):  # the README writes a minus sign, U+2212
    return f"{x:+.1f}".replace("-", "\u2212")


n_ipo, n_copo = len(per["ipo"][1]), len(per["copo"][1])
check(f"| Intersection, success (%) | IPO, {n_ipo} seeds | CoPO, {n_copo} seeds | CoPO − IPO |"
      in readme, f"README's Intersection table names {n_ipo} IPO and {n_copo} CoPO seeds")
for k, label in enumerate(["M1: the final population", "M2: the best", "M3: the checkpoint"]):
    d, lo, hi, _ = welch(per["ipo"][k], per["copo"][k])
    want = (f"| {with_interval(per['ipo'][k])} | {with_interval(per['copo'][k])} | "
            f"{signed(d)} [{signed(lo)}, {signed(hi)}] |")
    line = next((l for l in readme.splitlines() if l.startswith("| " + label)), "")
    check(line.endswith(want), f"README's {label.split(':')[0]} row ends with {want}: {line}")
print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
