#!/usr/bin/python3
"""The published success rates have one home, data/published_success.csv, and every reader
shows its figures: copo plot's report (plot/copo_plot.py reads the file), copo transplant's
table (the binary embeds it) and docs/spec.md 4's table. A figure changed in the file
without a reader following, or a figure a reader still holds of its own, fails here.
    published_success_test.py SOURCE_DIR COPO_BINARY"""
import csv
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

repo = pathlib.Path(sys.argv[1]).resolve()
copo = sys.argv[2]
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


lines = [l for l in (repo / "data" / "published_success.csv").read_text().splitlines()
         if l.strip() and not l.startswith("#")]
rows = list(csv.DictReader(lines))
scenarios = ["roundabout", "intersection", "tollgate", "bottleneck", "parkinglot"]

# The file itself: each row's source names exactly the sources whose columns it fills.
for r in rows:
    given = {"paper": bool(r["paper_mean"]), "benchmark": bool(r["benchmark_mean"]),
             "benchmark_2022_07": bool(r["benchmark_2022_07_mean"]),
             "authors_notes": bool(r["authors_checkpoint"])}
    check(set(r["source"].split("+")) == {k for k, v in given.items() if v},
          f"{r['algorithm']} {r['variant']} {r['scenario']}: source '{r['source']}' names "
          "the columns it fills")
paper = {(r["algorithm"], r["scenario"]): (r["paper_mean"], r["paper_std"])
         for r in rows if r["paper_mean"]}
check(set(paper) == {(a, s) for a in ["ipo", "mfpo", "cl", "copo"] for s in scenarios},
      "the paper's Table 1: IPO, MFPO, CL and CoPO in every scenario")

# 1. copo plot: its tables are the file's, in the report it writes.
sys.path.insert(0, str(repo / "plot"))
import copo_plot  # noqa: E402

check(copo_plot.read_published() == rows, "copo_plot.py reads the file's rows")
check(not re.search(r"\b(82\.90|60\.47|78\.97)\b", (repo / "plot" / "copo_plot.py").read_text()),
      "copo_plot.py holds no figure of its own")
work = pathlib.Path(tempfile.mkdtemp())
try:
    trials = copo_plot.find_trials([str(repo / "tests" / "data" / "results_small")])
    report = pathlib.Path(copo_plot.write_report(trials, str(work / "report.md"), "t")).read_text()
    for a in ["ipo", "copo"]:
        want = f"| {a} (paper) | " + " | ".join(
            "%s ± %s" % paper[(a, s)] for s in ["intersection"]) + " |"
        check(want in report.splitlines(), f"the report's paper row: {want}")
        b = next(r for r in rows if (r["algorithm"], r["variant"], r["scenario"])
                 == (a, "", "intersection"))
        want = f"| {a} (benchmark) | {b['benchmark_mean']} ± {b['benchmark_std']} |"
        check(want in report.splitlines(), f"the report's benchmark row: {want}")
        want = (f"| {a} (benchmark, July 2022) | {b['benchmark_2022_07_mean']} ± "
                f"{b['benchmark_2022_07_std']} |")
        check(want in report.splitlines(), f"the report's July 2022 row: {want}")
        suffix = (f" | {b['benchmark_mean']} ± {b['benchmark_std']} | "
                  f"{b['benchmark_2022_07_mean']} ± {b['benchmark_2022_07_std']} | "
                  f"{paper[(a, 'intersection')][0]} ± {paper[(a, 'intersection')][1]} |")
        check(any(l.startswith(f"| intersection | {a} | ") and l.endswith(suffix)
                  for l in report.splitlines()), f"the report's Table 1 row ends {suffix}")

    # 1b. The paper's appendix table of heuristic vehicles: its 0 % row is Table 1's, and the
    #     report's generalisation table sets the file's figures under copo's.
    glines = [l for l in (repo / "data" / "paper_generalisation.csv").read_text().splitlines()
              if l.strip() and not l.startswith("#")]
    grows = list(csv.DictReader(glines))
    check(sorted((r["algorithm"], r["heuristic_fraction"]) for r in grows)
          == sorted((a, x) for a in ["ipo", "copo"] for x in ["0", "0.25", "0.5", "0.75"]),
          "data/paper_generalisation.csv: IPO and CoPO at 0, 25, 50 and 75 % heuristic")
    for r in grows:
        if r["heuristic_fraction"] == "0":
            check(all(r[s] == paper[(r["algorithm"], s)][0] for s in scenarios),
                  f"the appendix's {r['algorithm']} at 0 % is its Table 1 row")
    for a in ["ipo", "copo"]:
        r = {x["heuristic_fraction"]: x["intersection"] for x in grows if x["algorithm"] == a}
        want = f"| intersection | {a} (paper) | - | {r['0']} | {r['0.25']} | {r['0.5']} |"
        check(want in report.splitlines(), f"the report's generalisation paper row: {want}")

    # 1c. The paper's Table 2: the three ablations in every scenario, (b) failing everywhere;
    #     a report of an ablation's trial shows its row, in the published block and as the
    #     paper column of its Table 1 row, and never as Table 1's.
    alines = [l for l in (repo / "data" / "paper_ablations.csv").read_text().splitlines()
              if l.strip() and not l.startswith("#")]
    arows = list(csv.DictReader(alines))
    ablation = {(r["algorithm"], r["scenario"]): (r["paper_mean"], r["paper_std"]) for r in arows}
    check(set(ablation) == {(a, s) for a in ["copo_fixed_lcf", "ipo_global", "ipo_neighbour"]
                            for s in scenarios},
          "data/paper_ablations.csv: the three ablations in every scenario")
    check(all(ablation[("ipo_global", s)] == ("0.00", "0.00") for s in scenarios),
          "the paper's IPO on the global reward fails in every scenario")
    src = repo / "tests" / "data" / "results_small" / "intersection" / "ipo" / "seed_0"
    dst = work / "ablation" / "intersection" / "ipo_neighbour" / "seed_0"
    shutil.copytree(src, dst)
    params = dst / "params.json"
    params.write_text(params.read_text().replace('"name": "ipo"', '"name": "ipo_neighbour"', 1))
    ab_trials = copo_plot.find_trials([str(work / "ablation")])
    check([t["algorithm"] for t in ab_trials] == ["ipo_neighbour"],
          "the copied trial is an ablation's")
    ab = pathlib.Path(copo_plot.write_report(ab_trials, str(work / "ab.md"), "t")).read_text()
    m, sd = ablation[("ipo_neighbour", "intersection")]
    want = f"| ipo_neighbour (paper) | {m} ± {sd} |"
    check(want in ab.splitlines(), f"the ablation report's Table 2 row: {want}")
    check(any(l.startswith("| intersection | ipo_neighbour | ") and l.endswith(f" | {m} ± {sd} |")
              for l in ab.splitlines()), "the ablation's Table 1 row ends with its Table 2 figure")
    check("The paper's Table 1 (docs/spec.md 4), for comparison:" not in ab,
          "an ablation's report shows no Table 1 block")
    check("## Tables 1 and 2: M1 and M2 beside the published figures" in ab.splitlines(),
          "an ablation's M1 / M2 table is headed as Tables 1 and 2")

    # 2. copo transplant: the published columns of an authors' file are its row's.
    pop = work / "pop"
    pop.mkdir()
    shutil.copy(repo / "tests" / "data" / "published" / "ippo_parking.npz", pop)
    out = subprocess.run([copo, "transplant", str(pop), "--episodes", "1", "--out",
                          str(work / "table.md")], capture_output=True, text=True)
    r = next(r for r in rows if r["npz"] == "ippo_parking.npz")
    want = f"| {r['benchmark_mean']} | {r['paper_mean']} | {r['authors_checkpoint'] or '-'} |"
    table = (work / "table.md").read_text() if out.returncode == 0 else out.stderr
    line = next((l for l in table.splitlines() if l.startswith("| ippo_parking.npz |")), table)
    check(line.endswith(want), f"copo transplant's ippo_parking.npz row ends {want}: {line}")
finally:
    shutil.rmtree(work)

# 3. docs/spec.md 4: its table of the paper's figures is the file's.
spec = (repo / "docs" / "spec.md").read_text()
names = {"IPO": "ipo", "MFPO": "mfpo", "CL": "cl", "CoPO": "copo"}
for label, a in names.items():
    want = f"| {label} | " + " | ".join("%s +- %s" % paper[(a, s)] for s in scenarios) + " |"
    check(want in spec.splitlines(), f"docs/spec.md 4: {want}")

# 4. The README's results table: its paper and benchmark rows for the Intersection are the
# file's (IPO, CoPO, and CoPO - IPO as the difference of the two means).
readme = (repo / "README.md").read_text().splitlines()
ipo_b = next(r for r in rows if r["algorithm"] == "ipo" and r["scenario"] == "intersection"
             and r["benchmark_mean"])
copo_b = next(r for r in rows if r["algorithm"] == "copo" and r["scenario"] == "intersection"
              and r["benchmark_mean"])
pi, pc = paper[("ipo", "intersection")], paper[("copo", "intersection")]
want = (f"| paper Table 1 (8 seeds, mean ± std) | {pi[0]} ± {pi[1]} | {pc[0]} ± {pc[1]} | "
        f"+{float(pc[0]) - float(pi[0]):.1f} |")
check(want in readme, f"README: {want}")
want = (f"| CoPO repository's MetaDrive 0.2.5 benchmark (8 seeds, mean ± std): M2 | "
        f"{ipo_b['benchmark_mean']} ± {ipo_b['benchmark_std']} | "
        f"{copo_b['benchmark_mean']} ± {copo_b['benchmark_std']} | "
        f"+{float(copo_b['benchmark_mean']) - float(ipo_b['benchmark_mean']):.1f} |")
check(want in readme, f"README: {want}")

print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
