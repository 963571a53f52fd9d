#!/usr/bin/python3
"""How copo's test episodes end, beside the CoPO benchmark's own tests, for one scenario.

    tools/endings_vs_benchmark.py SCENARIO TRIALS BENCHMARK_CSV

TRIALS holds copo trials as SCENARIO/ALGORITHM/seed_N/eval/{default,checkpoint=best}.json
(`copo experiment`'s layout; a docs folder's trials/). BENCHMARK_CSV is
docs/results/2026-12-24-benchmark-evaluations/benchmark_evaluations.csv. Prints a Markdown
table: per algorithm, copo's M1 (default) and M3 (checkpoint=best) tests as means over the
seeds of each seed's per-episode means (success rate, agents, crashes into cars or objects,
exits from the road, and failures per agent), then the benchmark's best-checkpoint test of
the same algorithm (mean over its seeds; it gives crashes and exits only as one sum).
Standard library only.
"""
import csv
import glob
import json
import os
import statistics
import sys

# copo's algorithm names and the benchmark's run names (its CSV's `algorithm` column).
BENCHMARK_NAME = {"ipo": "ippo", "copo": "copo", "cl": "cl", "mfpo": "ccppo_mf"}
TESTS = [("default", "M1"), ("checkpoint=best", "M3")]


def seed_means(path):
    """One test file's per-episode means: success (%), agents, crashes, exits, failures per
    agent (%)."""
    with open(path) as f:
        doc = json.load(f)
    episodes = doc["episodes"]
    if not episodes:
        raise ValueError(f"{path}: no episodes")
    n = len(episodes)
    mean = lambda key: sum(e[key] for e in episodes) / n
    agents = mean("agents")
    crashes = mean("crash_vehicle") + mean("crash_object")
    exits = mean("out_of_road")
    return (100 * doc["summary"]["success_rate_mean"], agents, crashes, exits,
            100 * (crashes + exits) / agents if agents else 0.0)


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    scenario, trials, bench_csv = argv
    if not os.path.isdir(os.path.join(trials, scenario)):
        sys.exit(f"endings_vs_benchmark: error: {os.path.join(trials, scenario)}: no such folder")
    try:
        with open(bench_csv) as f:
            bench = [r for r in csv.DictReader(f) if r["scenario"] == scenario]
    except (OSError, KeyError) as e:
        sys.exit(f"endings_vs_benchmark: error: {bench_csv}: {e}")
    print("| | seeds | success (%) | agents | crashes | out of road | failures per agent (%) |")
    print("|---|---|---|---|---|---|---|")
    for algo in sorted(os.listdir(os.path.join(trials, scenario))):
        seeds = sorted(glob.glob(os.path.join(trials, scenario, algo, "seed_*")))
        for test, measure in TESTS:
            files = [os.path.join(s, "eval", test + ".json") for s in seeds]
            files = [p for p in files if os.path.exists(p)]
            if not files:
                continue
            try:
                rows = [seed_means(p) for p in files]
            except (ValueError, KeyError) as e:
                sys.exit(f"endings_vs_benchmark: error: {e}")
            cols = [statistics.mean(c) for c in zip(*rows)]
            print(f"| copo {algo}, {measure} | {len(rows)} | " +
                  " | ".join(f"{v:.1f}" for v in cols) + " |")
        rows = [r for r in bench if r["algorithm"] == BENCHMARK_NAME.get(algo)]
        if rows:
            mean = lambda key: statistics.mean(float(r[key]) for r in rows)
            per_agent = statistics.mean(float(r["failures_per_episode"]) /
                                        float(r["agents_per_episode"]) for r in rows)
            print(f"| benchmark {BENCHMARK_NAME[algo]} | {len(rows)} | "
                  f"{100 * mean('success_rate'):.1f} | {mean('agents_per_episode'):.1f} | "
                  f"{mean('failures_per_episode'):.1f} (both) | | {100 * per_agent:.1f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
