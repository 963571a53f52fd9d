#!/usr/bin/python3
"""The CoPO benchmark's per-trial test results, from its evaluation notebook, as a CSV.

The MetaDrive-0.2.5 benchmark of the CoPO repository (benchmarks/MetaDrive-0.2.5/
"Process and plot evaluation results.ipynb") prints one line per trial in the saved output of
its Safety cell: scenario, run, checkpoint, success, failures and agents per episode. This
reads those lines from the notebook (JSON) and writes them as rows; --summary prints the
mean per scenario and algorithm instead, as the table of
docs/results/2026-12-24-benchmark-evaluations/README.md.

  tools/benchmark_evaluations.py NOTEBOOK.ipynb > benchmark_evaluations.csv
  tools/benchmark_evaluations.py NOTEBOOK.ipynb --summary
"""
import argparse
import csv
import json
import re
import sys
from collections import defaultdict

LINE = re.compile(
    r"Env (\w+), Algo (\w+), Model (\S+), Val [-\d.]+ \(Suc ([-\d.]+), Eff ([-\d.]+) "
    r"Saf ([-\d.]+)\), total num agent ([-\d.]+)")
SCENARIOS = {"Bottle": "bottleneck", "Inter": "intersection", "PGMap": "pgmap",
             "Parking": "parkinglot", "Round": "roundabout", "Tollgate": "tollgate"}
ALGORITHMS = {"1003_ippo": "ippo", "1003_copo_formal": "copo", "1003_cl": "cl",
              "1011_ccppo_concat": "ccppo_concat", "1012_ccppo_mf": "ccppo_mf"}
COLUMNS = ["scenario", "algorithm", "ray_trial", "checkpoint", "success_rate",
           "failures_per_episode", "agents_per_episode", "net_successes_per_1000_steps"]


def output_text(notebook):
    for cell in notebook.get("cells", []):
        for out in cell.get("outputs", []):
            text = out.get("text") or out.get("data", {}).get("text/plain") or []
            yield "".join(text) if isinstance(text, list) else text


def rows_of(notebook):
    rows, seen = [], set()
    for text in output_text(notebook):
        for m in LINE.finditer(text):
            env, algo, path, suc, eff, saf, agents = m.groups()
            if path in seen:
                continue
            seen.add(path)
            trial = re.search(r"_[0-9a-f]{5}_(\d{5})_\d+_", path)
            ckpt = re.search(r"checkpoint_(\d+)/", path)
            rows.append({
                "scenario": SCENARIOS.get(env, env), "algorithm": ALGORITHMS.get(algo, algo),
                "ray_trial": trial.group(1) if trial else "",
                "checkpoint": ckpt.group(1) if ckpt else "",
                "success_rate": suc, "failures_per_episode": saf, "agents_per_episode": agents,
                "net_successes_per_1000_steps": eff})
    return rows


def summary(rows):
    cells = defaultdict(list)
    for r in rows:
        cells[(r["scenario"], r["algorithm"])].append(r)
    lines = ["| scenario | algorithm | trials | success | failures per episode | "
             "agents per episode | failures / agents |", "|---|---|---|---|---|---|---|"]
    for (scenario, algo), rs in sorted(cells.items()):
        n = len(rs)
        mean = lambda key: sum(float(r[key]) for r in rs) / n  # noqa: E731
        share = sum(float(r["failures_per_episode"]) / float(r["agents_per_episode"])
                    for r in rs) / n
        lines.append("| %s | %s | %d | %.3f | %.1f | %.1f | %.2f |" % (
            scenario, algo, n, mean("success_rate"), mean("failures_per_episode"),
            mean("agents_per_episode"), share))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("notebook")
    ap.add_argument("--summary", action="store_true", help="the mean per cell, as Markdown")
    args = ap.parse_args()
    try:
        with open(args.notebook) as f:
            notebook = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit("benchmark_evaluations: error: %s: %s" % (args.notebook, e))
    rows = rows_of(notebook)
    if not rows:
        sys.exit("benchmark_evaluations: error: %s: no per-trial test lines in its outputs"
                 % args.notebook)
    if args.summary:
        print(summary(rows))
        return
    w = csv.DictWriter(sys.stdout, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    w.writerows(rows)


if __name__ == "__main__":
    main()
