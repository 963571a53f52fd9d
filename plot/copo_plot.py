#!/usr/bin/python3
"""Figures and tables of copo results folders (run through `copo plot`).

Reads every trial folder below the given folders (a trial folder holds progress.csv and
params.json, as `copo train` writes them) and the test results that `copo experiment`
keeps in each trial's eval/ folder, and writes PNG figures with matplotlib:

  learning_curves.png  success rate over env steps (success_rate_smoothed, M2's series, where
                       every trial logs it), mean and std over seeds, per algorithm
  lcf.png              the LCF distribution's mean and std over training (CoPO family)
  entropy.png          the policy's entropy over training, one line per seed: a policy whose
                       entropy climbs back while its success falls is losing its signal
  radar.png            success / efficiency / safety per scenario (paper Fig. 4): with two or
                       more algorithms normalised over them (the worst at 0.2, the best at 1);
                       with one, its raw values on the fixed ranges of RADAR_RANGES
  varying_agents.png   success rate against the number of agents at test time
  generalisation.png   success rate against the share of heuristic vehicles
  lcf_sweep.png        success rate against a fixed LCF for every agent (paper Fig. 3)

With --report FILE it also writes Markdown tables (mean +- std over seeds), led by the
three measures fixed for the paper's experiments (docs/spec.md 3.2): M1 the final
population's test, M2 the highest smoothed training success (success_rate_smoothed), M3
the best checkpoint's test, with every seed's value and CoPO's difference from each other
algorithm with a Welch 95 % interval. The other columns are exploratory.
"""
import argparse
import csv as csvlib
import json
import math
import os
import re
import statistics
import sys
import textwrap
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
# plot/seed_stats.py, beside this file.
from seed_stats import welch, welch_from_moments  # noqa: E402

# The published success rates (%): the paper's Table 1 and the CoPO repository's MetaDrive
# 0.2.5 benchmark, with their sources, in one file that the copo binary embeds too. It sits
# in data/ beside this script's plot/ folder, in the source tree and in share/copo alike.
PUBLISHED_CSV = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "data",
                             "published_success.csv")
# The paper's appendix table of its populations among heuristic vehicles.
PAPER_GENERALISATION_CSV = os.path.join(os.path.dirname(PUBLISHED_CSV),
                                        "paper_generalisation.csv")
# The paper's Table 2: its ablations of global coordination.
PAPER_ABLATIONS_CSV = os.path.join(os.path.dirname(PUBLISHED_CSV), "paper_ablations.csv")
SCENARIO_ORDER = ["roundabout", "intersection", "tollgate", "bottleneck", "parkinglot"]
ALGO_ORDER = ["ipo", "mfpo", "cl", "copo", "copo_fixed_lcf", "ipo_global", "ipo_neighbour",
              "ipo_lcf_sweep"]
LCF_ALGOS = {"copo", "copo_fixed_lcf"}
ABLATIONS = {"copo_fixed_lcf", "ipo_global", "ipo_neighbour"}  # the paper's Table 2


class PlotError(Exception):
    pass


def read_published(path=PUBLISHED_CSV):
    """The rows of data/published_success.csv, each a dict of its columns (text as written)."""
    try:
        with open(path, newline="") as f:
            lines = [line for line in f if line.strip() and not line.startswith("#")]
    except OSError as e:
        raise PlotError(f"cannot read the published figures: {e}")
    return list(csvlib.DictReader(lines))


def paper_generalisation(path=PAPER_GENERALISATION_CSV):
    """{(scenario, algorithm): {heuristic share: success (%) as text}}, the paper's appendix
    table (data/paper_generalisation.csv)."""
    table = {}
    for r in read_published(path):
        share = float(r.pop("heuristic_fraction"))
        algorithm = r.pop("algorithm")
        for scenario, value in r.items():
            table.setdefault((scenario, algorithm), {})[share] = value
    return table


def paper_ablations(path=PAPER_ABLATIONS_CSV):
    """{algorithm: {scenario: (mean, std)}}, the paper's Table 2 (data/paper_ablations.csv),
    as text."""
    return paper_success(read_published(path))


def paper_success(rows):
    """{algorithm: {scenario: (mean, std)}} of the rows with a paper figure (Table 1 in
    data/published_success.csv, Table 2 in data/paper_ablations.csv), as text."""
    table = {}
    for r in rows:
        if r["paper_mean"]:
            table.setdefault(r["algorithm"], {})[r["scenario"]] = (r["paper_mean"], r["paper_std"])
    return table


def benchmark_success(rows, column="benchmark"):
    """{(algorithm, variant): {scenario: (mean, std)}}, the MetaDrive 0.2.5 benchmark's best
    training success per seed, mean and std over its 8 seeds, as text; column
    "benchmark_2022_07" for its first round (July 2022)."""
    table = {}
    for r in rows:
        if r[column + "_mean"]:
            table.setdefault((r["algorithm"], r["variant"]), {})[r["scenario"]] = (
                r[column + "_mean"], r[column + "_std"])
    return table


def read_params(trial_dir):
    """scenario, algorithm, seed, agents and total env steps of a trial, from the params.json
    `copo train` writes beside params.txtpb (protobuf's JSON mapping of the trial: 64-bit
    numbers are strings); else from its <scenario>/<algo>/seed_<s> path (the last two None)."""
    params = {}
    path = os.path.join(trial_dir, "params.json")
    if os.path.exists(path):
        try:
            with open(path) as f:
                params = json.load(f)
        except ValueError as e:
            raise PlotError(f"{path}: not JSON ({e})")
    env, algo = params.get("env", {}), params.get("algorithm", {})
    if not (env.get("scenario") and algo.get("name")):
        parts = os.path.normpath(trial_dir).split(os.sep)
        if len(parts) < 3:
            raise PlotError(f"{trial_dir}: no params.json and no <scenario>/<algo>/seed_<s> path")
        return parts[-3], parts[-2], parts[-1].replace("seed_", ""), None, None
    agents, total = env.get("num_agents"), params.get("total_env_steps")
    return (env["scenario"], algo["name"], str(algo.get("seed", "0")),
            int(agents) if agents else None, int(total) if total else None)


def find_trials(folders, tests=None):
    trials, seen = [], set()
    for folder in folders:
        if not os.path.isdir(folder):
            raise PlotError(f"{folder}: no such folder")
        found = 0
        for root, dirs, files in os.walk(folder):
            dirs.sort()
            if "progress.csv" not in files:
                continue
            dirs[:] = []  # a trial folder holds no further trials
            found += 1
            if os.path.realpath(root) in seen:  # named twice on the command line
                continue
            seen.add(os.path.realpath(root))
            csv = os.path.join(root, "progress.csv")
            try:
                progress = pd.read_csv(csv)
            except Exception as e:  # pandas raises several kinds for a broken file
                raise PlotError(f"{csv}: cannot read: {e}")
            for col in ("env_steps", "success_rate"):
                if col not in progress.columns:
                    raise PlotError(f"{csv}: no '{col}' column (not a copo progress.csv)")
            scenario, algorithm, seed, agents, total = read_params(root)
            trials.append({"dir": root, "scenario": scenario, "algorithm": algorithm,
                           "seed": seed, "agents": agents, "total_env_steps": total,
                           "progress": progress,
                           "eval": read_evals(root, tests)})
        if found == 0:
            raise PlotError(f"{folder}: no progress.csv found (not a copo results folder)")
    return trials


def read_evals(trial_dir, tests=None):
    """test name -> summary dict, from eval/*.json (only the named tests, if given)."""
    out = {}
    d = os.path.join(trial_dir, "eval")
    if not os.path.isdir(d):
        return out
    for name in sorted(os.listdir(d)):
        if not name.endswith(".json"):
            continue
        path = os.path.join(d, name)
        try:
            with open(path) as f:
                summary = json.load(f)["summary"]
        except (OSError, ValueError, KeyError) as e:
            raise PlotError(f"{path}: not a copo evaluation file: {e}")
        test = summary.get("test", name[:-5])
        if tests is None or test in tests:
            out[test] = summary
    return out


def rank(value, order):
    """A value's place in order; a value not in it comes after every one that is."""
    return order.index(value) if value in order else len(order)


def ordered(values, order):
    return sorted(set(values), key=lambda v: (rank(v, order), v))


def groups(trials):
    scenarios = ordered([t["scenario"] for t in trials], SCENARIO_ORDER)
    algorithms = ordered([t["algorithm"] for t in trials], ALGO_ORDER)
    return scenarios, algorithms


def seed_curves(trials, column, grid):
    """One row per seed: `column` interpolated on the env-steps grid (NaN beyond its end)."""
    rows = []
    for t in trials:
        p = t["progress"][["env_steps", column]].dropna()
        if p.empty:
            continue
        x, y = p["env_steps"].to_numpy(float), p[column].to_numpy(float)
        row = np.interp(grid, x, y, left=np.nan, right=np.nan)
        row[grid > x[-1]] = np.nan
        rows.append(row)
    return np.array(rows)


def band(ax, grid, curves, label, color):
    if len(curves) == 0:
        return
    mean = np.nanmean(curves, axis=0)
    std = np.nanstd(curves, axis=0)
    seeds = f"{len(curves)} seed" + ("" if len(curves) == 1 else "s")
    ax.plot(grid, mean, label=f"{label} ({seeds})", color=color)
    ax.fill_between(grid, mean - std, mean + std, color=color, alpha=0.2)


def subplots(n):
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.8 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def label_panel(ax, title, xlabel, ylabel, unit_range=False):
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if unit_range:
        ax.set_ylim(0, 1)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def fit(text, width_in, fontsize=12):
    """text wrapped to lines that fit width_in inches at fontsize points (an average glyph
    is about 0.55 em wide), so that no title runs past the figure's edges."""
    chars = max(10, int(width_in * 72 / (0.55 * fontsize)))
    return "\n".join(textwrap.fill(line, chars) for line in text.split("\n"))


def save(fig, out, title=None):
    if title:
        fig.suptitle(fit(title, fig.get_figwidth() * 0.95))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def color_of(algorithms):
    cmap = plt.get_cmap("tab10")
    return {a: cmap(i % 10) for i, a in enumerate(algorithms)}


def max_steps(trials):
    return max(float(t["progress"]["env_steps"].max()) for t in trials)


def scenario_panels(trials):
    """A figure with one panel per scenario: the figure, the algorithms, their colours and,
    per panel, (axes, scenario, the scenario's trials, an env-steps grid to 200 points)."""
    scenarios, algorithms = groups(trials)
    fig, axes = subplots(len(scenarios))
    panels = []
    for ax, scenario in zip(axes, scenarios):
        sts = [t for t in trials if t["scenario"] == scenario]
        panels.append((ax, scenario, sts, np.linspace(0, max_steps(sts), 200)))
    return fig, algorithms, color_of(algorithms), panels


def curve_column(trials):
    """The learning curves' column: success_rate_smoothed where every trial has it."""
    return "success_rate_smoothed" if all(
        "success_rate_smoothed" in t["progress"] and
        t["progress"]["success_rate_smoothed"].notna().any() for t in trials) else "success_rate"


def plot_learning_curves(trials, out):
    """M2's series, success_rate_smoothed (the benchmark's own curve), where every trial has
    it; else the older success_rate with a moving mean over ~5 % of training (its rows are
    noisy 10-iteration windows)."""
    column = curve_column(trials)
    smoothed = column == "success_rate_smoothed"
    fig, algorithms, colors, panels = scenario_panels(trials)
    for ax, scenario, ts, grid in panels:
        for a in algorithms:
            curves = seed_curves([t for t in ts if t["algorithm"] == a], column, grid)
            if len(curves) and not smoothed:
                curves = pd.DataFrame(curves.T).rolling(10, min_periods=1).mean().to_numpy().T
            band(ax, grid, curves, a, colors[a])
        label_panel(ax, scenario, "env steps", column if smoothed else "success rate",
                    unit_range=True)
    what = ("over the last 100 finished episodes (M2's series)" if smoothed else
            "of the agents that ended in the last 10 iterations, moving mean of 10 rows")
    return save(fig, out, f"Success rate during training, {what}; mean and std over seeds")


def plot_lcf(trials, out):
    ts = [t for t in trials if t["algorithm"] in LCF_ALGOS
          and "lcf_mu_deg" in t["progress"].columns]
    if not ts:
        return None
    fig, algorithms, colors, panels = scenario_panels(ts)
    for ax, scenario, sts, grid in panels:
        for a in algorithms:
            at = [t for t in sts if t["algorithm"] == a]
            band(ax, grid, seed_curves(at, "lcf_mu_deg", grid), f"{a} LCF mean", colors[a])
            sig = seed_curves(at, "lcf_sigma_deg", grid)
            if len(sig):
                ax.plot(grid, np.nanmean(sig, axis=0), "--", color=colors[a],
                        label=f"{a} LCF std")
        label_panel(ax, scenario, "env steps", "degrees")
    return save(fig, out, "Local coordination factor during training (mean over seeds)")


def plot_entropy(trials, out):
    ts = [t for t in trials if "entropy" in t["progress"].columns]
    if not ts:
        return None
    fig, algorithms, colors, panels = scenario_panels(ts)
    for ax, scenario, sts, grid in panels:
        for a in algorithms:
            # Per seed, not a band: a mean hides the seed whose entropy turns back up.
            curves = seed_curves([t for t in sts if t["algorithm"] == a], "entropy", grid)
            for i, row in enumerate(curves):
                row = pd.Series(row).rolling(10, min_periods=1).mean().to_numpy()
                ax.plot(grid, row, color=colors[a], alpha=0.8, lw=1.2,
                        label=f"{a} ({len(curves)} seed{'' if len(curves) == 1 else 's'})"
                        if i == 0 else None)
        label_panel(ax, scenario, "env steps", "entropy per action (nats)")
    return save(fig, out, "Policy entropy during training (one line per seed)")


def final_metrics(t):
    """success, efficiency, safety of a trial: its 'default' test if evaluated, else the mean
    of the last 10 % of its progress rows (then marked as training-time numbers)."""
    e = t["eval"].get("default")
    if e:
        return e["success_rate_mean"], e["efficiency_mean"], e["safety_mean"], "test"
    tail = training_tail(t)
    if tail.empty:
        return math.nan, math.nan, math.nan, "training"
    return (tail["success_rate"].mean(), tail["efficiency"].mean(), tail["safety"].mean(),
            "training")


def training_tail(t):
    """The last 10 % of a trial's progress rows that have a success rate: the populations
    as training ended (about the last 100k env steps of a 1M-step trial)."""
    p = t["progress"].dropna(subset=["success_rate"])
    return p.tail(max(1, len(p) // 10))


def end_of_training_success(t):
    """Mean training success over training_tail: where the learning curve ends, averaged
    over more episodes than a test of the final population."""
    tail = training_tail(t)
    return math.nan if tail.empty else float(tail["success_rate"].mean())


def smoothed_training_success(t):
    """M2 (docs/spec.md 3.2): the highest success_rate_smoothed of a trial, the CoPO
    benchmark's measure done its way; NaN for a trial trained before the column existed.
    CL's rows count only in the last quarter of its budget, where every agent drives, as the
    benchmark's notebook keeps CL's rows past 1.5M of 2M env steps (and the learner picks
    CL's checkpoints/best, M3's, by the same rule)."""
    p = t["progress"]
    if "success_rate_smoothed" not in p:
        return math.nan
    if t["algorithm"] == "cl":
        total = t.get("total_env_steps") or p["env_steps"].max()
        p = p[p["env_steps"] * 4 > total * 3]
    v = p["success_rate_smoothed"].dropna()
    return math.nan if v.empty else float(v.max())


def measures(t):
    """(M1, M2, M3) of a trial, as fractions; NaN where a test or the column is missing."""
    m1 = t["eval"].get("default", {}).get("success_rate_mean", math.nan)
    m3 = t["eval"].get("checkpoint=best", {}).get("success_rate_mean", math.nan)
    return float(m1), smoothed_training_success(t), float(m3)


def finite(values):
    return [v for v in values if not (isinstance(v, float) and math.isnan(v))]


def with_seeds(values, scale=100.0):
    """'mean ± std (v1, v2, ...)' over the seeds that have a value; one seed's value alone."""
    got = finite(values)
    if not got:
        return "-"
    if len(got) == 1:
        return pm_or_value(got, scale)
    each = ", ".join(f"{v * scale:.1f}" for v in got)
    return f"{pm(got, scale)} ({each})"


def difference(base, other, scale=100.0):
    """mean(other) - mean(base) with its Welch 95 % interval, or '-' below 2 seeds each."""
    a, b = [v * scale for v in finite(base)], [v * scale for v in finite(other)]
    if len(a) < 2 or len(b) < 2:
        return "-"
    d, lo, hi, _ = welch(a, b)
    return f"{d:+.1f} [{lo:+.1f}, {hi:+.1f}]"


def measures_section(trials, scenarios, algorithms):
    lines = ["", "## Measures M1 - M3 (docs/spec.md 3.2)", "",
             "Success rate (%), mean ± std over seeds, then every seed's value. M1: the final "
             "population's test; M2: the highest success_rate_smoothed during training (the "
             "CoPO benchmark's measure; CL's of its last quarter, with every agent); M3: checkpoints/best (the saved checkpoint of the "
             "highest success_rate_smoothed) on the same test. '-': not measured (a test not "
             "run, or a trial trained before success_rate_smoothed was logged).", "",
             "| Scenario | Algorithm | Seeds | M1 final test | M2 training success | "
             "M3 best checkpoint test |", "|---|---|---|---|---|---|"]
    per = {}
    for s in scenarios:
        for a in algorithms:
            ts = [t for t in trials if t["scenario"] == s and t["algorithm"] == a]
            if not ts:
                continue
            per[(s, a)] = list(zip(*[measures(t) for t in ts]))
            lines.append(f"| {s} | {a} | {len(ts)} | " +
                         " | ".join(with_seeds(v) for v in per[(s, a)]) + " |")
    pairs = [(s, a) for (s, a) in per if a != "copo" and (s, "copo") in per]
    if pairs:
        lines += ["", "CoPO minus each other algorithm, in points, with the Welch 95 % interval "
                  "(not given below 2 seeds a side):", "",
                  "| Scenario | CoPO - | M1 | M2 | M3 |", "|---|---|---|---|---|"]
        for s, a in pairs:
            lines.append(f"| {s} | {a} | " + " | ".join(
                difference(per[(s, a)][k], per[(s, "copo")][k]) for k in range(3)) + " |")
    return lines


def with_count(values, scale=100.0):
    """'mean ± std (n seeds)' over the seeds that have a value, '-' when none has."""
    got = finite(values)
    if not got:
        return "-"
    return f"{pm_or_value(got, scale)} ({len(got)} seed{'s' if len(got) > 1 else ''})"


TABLE1_ALGORITHMS = ["ipo", "mfpo", "cl", "copo"]


def published_tables():
    """The paper's Table 1 with its Table 2's ablation rows, the benchmark's October 2022
    round and its July 2022 round, from data/published_success.csv and
    data/paper_ablations.csv."""
    published = read_published()
    return ({**paper_success(published), **paper_ablations()}, benchmark_success(published),
            benchmark_success(published, "benchmark_2022_07"))


def table1_section(trials, scenarios, algorithms, paper_table, benchmark_table, july_table,
                   every_cell=False):
    """The paper's Table 1 as one table: each cell's M1 and M2 beside the CoPO benchmark's M2
    (both its rounds) and the paper's figure, every figure with its seeds. every_cell: a
    cell without trials gets a row saying so."""
    tables = "Tables 1 and 2" if ABLATIONS & set(algorithms) else "Table 1"
    lines = ["", f"## {tables}: M1 and M2 beside the published figures", "",
             "Success rate (%), mean ± std over the seeds each figure has. M1: the final "
             "population's test; M2: the highest success_rate_smoothed in training (CL's: of "
             "its last quarter, with every agent), the benchmark's own measure (docs/spec.md "
             "3.2). Benchmark: the CoPO repository's "
             "MetaDrive 0.2.5 benchmark (M2, 8 seeds; MFPO as its mean-field CCPPO), trained "
             "in October 2022; its July 2022 round: the same code on a MetaDrive that, by "
             "copo's reading of its commits, had the tag's rules (no CL); paper: Table 1 "
             "(tests of 8 seeds' populations, pgdrive's world of 2021); "
             "data/published_success.csv." + (
                 " The ablations' paper column is its Table 2 (data/paper_ablations.csv)."
                 if ABLATIONS & set(algorithms) else ""), "",
             "| Scenario | Algorithm | M1 final test | M2 training success | "
             "benchmark M2 (8 seeds) | benchmark M2, July 2022 (8 seeds) | paper (8 seeds) |",
             "|---|---|---|---|---|---|---|"]
    variant = {"mfpo": "mean_field"}
    against = []  # (scenario, algorithm, seeds, copo's M2 minus the benchmark's)
    for s in scenarios:
        for a in algorithms:
            ts = [t for t in trials if t["scenario"] == s and t["algorithm"] == a]
            if ts:
                m1, m2, _ = zip(*[measures(t) for t in ts])
                ours = f"{with_count(m1)} | {with_count(m2)}"
                gap = minus_benchmark(m2, benchmark_table.get((a, variant.get(a, "")), {}).get(s))
                if gap:
                    against.append((s, a, len(finite(m2)), gap))
            elif every_cell:
                ours = "not trained yet | not trained yet"
            else:
                continue
            bench = benchmark_table.get((a, variant.get(a, "")), {}).get(s)
            paper = paper_table.get(a, {}).get(s)
            july = july_table.get((a, variant.get(a, "")), {}).get(s)
            lines.append(f"| {s} | {a} | {ours} | " +
                         ("%s ± %s" % bench if bench else "-") + " | " +
                         ("%s ± %s" % july if july else "-") + " | " +
                         ("%s ± %s" % paper if paper else "-") + " |")
    if against:
        lines += ["", "copo's M2 minus the benchmark's (October 2022), in points, with the Welch "
                  "95 % interval, for the cells with 2 seeds or more. The benchmark's side is its "
                  f"{BENCHMARK_SEEDS} seeds' mean and std (its notebook's numpy std, whose sample "
                  f"variance is std² × {BENCHMARK_SEEDS}/{BENCHMARK_SEEDS - 1}). An interval "
                  "without 0 is a difference beyond the two sides' seed spread.", "",
                  "| Scenario | Algorithm | copo seeds | copo M2 - benchmark M2 |",
                  "|---|---|---|---|"]
        lines += [f"| {s} | {a} | {n} | {gap} |" for s, a, n, gap in against]
    return lines


# The benchmark's seeds per cell, and how its notebook took their std: np.std, which divides
# by n (benchmarks/MetaDrive-0.2.5/"Process and plot training results.ipynb" of the CoPO
# repository at 86975e9).
BENCHMARK_SEEDS = 8


def minus_benchmark(m2, bench, scale=100.0):
    """copo's mean M2 minus the benchmark's ('mean', 'std' as text, in %) with the Welch 95 %
    interval, or None below 2 copo seeds or without a benchmark figure."""
    ours = [v * scale for v in finite(m2)]
    if len(ours) < 2 or not bench:
        return None
    n = BENCHMARK_SEEDS
    mean_b, std_b = float(bench[0]), float(bench[1])
    d, lo, hi, _ = welch_from_moments(mean_b, std_b ** 2 * n / (n - 1), n, statistics.mean(ours),
                                      statistics.variance(ours), len(ours))
    return f"{d:+.1f} [{lo:+.1f}, {hi:+.1f}]"


def best_training_success(t):
    """The highest success_rate of a trial's progress rows: the measure of the CoPO
    repository's MetaDrive 0.2.5 benchmark (each seed's maximum training success)."""
    p = t["progress"].dropna(subset=["success_rate"])
    return math.nan if p.empty else float(p["success_rate"].max())


# The radar's fixed ranges when there is one algorithm (nothing to normalise over): the raw
# value is drawn at (v - lo) / (hi - lo), clipped to [0, 1]; the outer rim is the better end.
# success: success rate; efficiency: (successes - failures) per 1000 env steps; safety:
# failures per episode (0 at the rim).
RADAR_RANGES = {"success": (0.0, 1.0), "efficiency": (-50.0, 50.0), "safety": (200.0, 0.0)}
RADAR_SCALE = {"success": 1.0, "efficiency": 1000.0, "safety": 1.0}


def plot_radar(trials, out):
    scenarios, algorithms = groups(trials)
    colors = color_of(algorithms)
    metric_names = ["success", "efficiency", "safety"]
    single = len(algorithms) == 1
    axes_labels, values, raw = [], {a: [] for a in algorithms}, []
    for scenario in scenarios:
        per_algo = {}
        for a in algorithms:
            ms = [final_metrics(t)[:3] for t in trials
                  if t["scenario"] == scenario and t["algorithm"] == a]
            per_algo[a] = np.nanmean(np.array(ms), axis=0) if ms else [math.nan] * 3
        for k, name in enumerate(metric_names):
            axes_labels.append(f"{scenario}\n{name}")
            col = np.array([per_algo[a][k] for a in algorithms], float)
            if single:
                # Normalising over one algorithm would put every axis at the same value.
                v = col[0] * RADAR_SCALE[name]
                lo, hi = RADAR_RANGES[name]
                raw.append(v)
                values[algorithms[0]].append(float(np.clip((v - lo) / (hi - lo), 0, 1))
                                             if not math.isnan(v) else 0.0)
                continue
            if name == "safety":
                col = -col  # fewer failures is better
            lo, hi = np.nanmin(col), np.nanmax(col)
            for a, v in zip(algorithms, col):
                # Per scenario and metric: the worst algorithm at 0.2, the best at 1.
                values[a].append(0.6 if hi - lo < 1e-12 else 0.2 + 0.8 * (v - lo) / (hi - lo))
    n = len(axes_labels)
    if n < 3:
        return None
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False).tolist()
    fig = plt.figure(figsize=(6.5, 6.5))
    ax = fig.add_subplot(projection="polar")
    for a in algorithms:
        v = values[a] + values[a][:1]
        ax.plot(angles + angles[:1], v, color=colors[a], label=a)
        ax.fill(angles + angles[:1], v, color=colors[a], alpha=0.12)
    if single:
        for angle, r, v, label in zip(angles, values[algorithms[0]], raw, axes_labels):
            name = label.split("\n")[1]
            text = "-" if math.isnan(v) else (f"{v:.2f}" if name == "success" else f"{v:.1f}")
            ax.annotate(text, (angle, r), textcoords="offset points", xytext=(0, 6),
                        ha="center", fontsize=7, color=colors[algorithms[0]])
    ax.set_xticks(angles)
    ax.set_xticklabels(axes_labels, fontsize=8)
    ax.set_ylim(0, 1)
    ax.set_yticklabels([])
    ax.legend(loc="upper right", bbox_to_anchor=(1.25, 1.1), fontsize=8)
    if single:
        title = f"Success / efficiency / safety of {algorithms[0]}, raw values"
        fig.text(0.5, 0.02, fit("Fixed ranges, centre to rim: success rate 0 .. 1; efficiency "
                                "-50 .. 50 per 1000 env steps; safety 200 .. 0 failures per "
                                "episode (clipped)", fig.get_figwidth() * 0.9, 8),
                 ha="center", va="bottom", fontsize=8)
    else:
        title = "Success / efficiency / safety, normalised per scenario"
    ax.set_title(fit(title, fig.get_figwidth() * 0.8), pad=24)
    return save(fig, out)


def test_values(trials, key, metric="success_rate_mean"):
    """(scenario, algorithm) -> {x: [per-seed success means]} for tests named key=x; the
    'default' test counts as x = 0 heuristic share, or x = the trained number of agents. A
    trial without a test named key has no points (its default alone is no curve)."""
    out = {}
    for t in trials:
        if not any(re.fullmatch(re.escape(key) + r"=.*", test) for test in t["eval"]):
            continue
        points = {}
        default = t["eval"].get("default")
        if default and key == "heuristic_fraction":
            points[0.0] = default.get(metric, math.nan)
        if default and key == "agents" and t["agents"]:
            points[float(t["agents"])] = default.get(metric, math.nan)
        for test, s in t["eval"].items():
            m = re.fullmatch(re.escape(key) + r"=([-0-9.e+]+)", test)
            if m:
                points[float(m.group(1))] = s.get(metric, math.nan)
        for x, v in points.items():
            out.setdefault((t["scenario"], t["algorithm"]), {}).setdefault(x, []).append(v)
    return out


def cell_order(cell):
    """Sort key of a (scenario, algorithm) cell: the paper's order, unknown names last."""
    s, a = cell
    return rank(s, SCENARIO_ORDER), rank(a, ALGO_ORDER)


def generalisation_paper_rows(data, xs):
    """The paper's appendix figures for the (scenario, algorithm) cells of data, as rows of the
    generalisation table under it, with what they are."""
    paper = paper_generalisation()
    cells = [k for k in sorted(data, key=cell_order) if k in paper]
    if not cells:
        return []
    lines = ["", "The paper's appendix table (\"Generalization experiments\"), for comparison: "
             "one figure per cell (no spread, no seed count), its populations in pgdrive's "
             "world of 2021 among its own heuristic driver (copo's is another, docs/spec.md "
             "1.8); it does not say whether the heuristic vehicles count in its rate "
             "(data/paper_generalisation.csv).", "",
             "| Scenario | Algorithm | Seeds | " + " | ".join(f"{x:g}" for x in xs) + " |",
             "|---|---|---|" + "---|" * len(xs)]
    for s, a in cells:
        lines.append(f"| {s} | {a} (paper) | - | " +
                     " | ".join(paper[(s, a)].get(x, "-") for x in xs) + " |")
    return lines


def plot_test_curve(trials, key, xlabel, title, out, metric="success_rate_mean"):
    data = test_values(trials, key, metric)
    if not data or all(len(v) < 2 for v in data.values()):
        return None
    scenarios = ordered([s for s, _ in data], SCENARIO_ORDER)
    algorithms = ordered([a for _, a in data], ALGO_ORDER)
    colors = color_of(algorithms)
    fig, axes = subplots(len(scenarios))
    for ax, scenario in zip(axes, scenarios):
        for a in algorithms:
            pts = data.get((scenario, a))
            if not pts:
                continue
            xs = sorted(pts)
            mean = np.array([np.mean(pts[x]) for x in xs])
            std = np.array([np.std(pts[x]) for x in xs])
            ax.errorbar(xs, mean, yerr=std, marker="o", capsize=3, color=colors[a], label=a)
        label_panel(ax, scenario, xlabel, "success rate", unit_range=True)
    return save(fig, out, title)


def pm(values, scale=1.0, digits=1):
    values = [v for v in values if not (isinstance(v, float) and math.isnan(v))]
    if not values:
        return "-"
    return f"{np.mean(values) * scale:.{digits}f} ± {np.std(values) * scale:.{digits}f}"


def pm_or_value(values, scale=1.0, digits=1):
    """pm, but one value alone: a single seed has no spread to show."""
    got = finite(values)
    return f"{got[0] * scale:.{digits}f}" if len(got) == 1 else pm(got, scale, digits)


def write_report(trials, path, title):
    scenarios, algorithms = groups(trials)
    lines = [f"# {title}", ""]
    sources = {final_metrics(t)[3] for t in trials}
    episodes = sorted({int(t["eval"]["default"]["episodes"]) for t in trials
                       if "default" in t["eval"]})
    seeds = sorted({len([t for t in trials if t["scenario"] == s and t["algorithm"] == a])
                    for s in scenarios for a in algorithms} - {0})
    where = ("test episodes" + (f" ({', '.join(map(str, episodes))} per seed)" if episodes else "")
             if sources == {"test"} else "the last 10 % of training (no test results)"
             if sources == {"training"} else "test episodes where present, else late training")
    lines.append(f"Success rate (%), mean ± std over seeds ({'/'.join(map(str, seeds))} per "
                 f"cell); each seed scored on {where}.")
    lines.append("")
    lines.append("| Algorithm | " + " | ".join(scenarios) + " |")
    lines.append("|---|" + "---|" * len(scenarios))
    for a in algorithms:
        cells = []
        for s in scenarios:
            cells.append(pm([final_metrics(t)[0] for t in trials
                             if t["scenario"] == s and t["algorithm"] == a], 100))
        lines.append(f"| {a} | " + " | ".join(cells) + " |")
    paper_table, benchmark_table, july_table = published_tables()

    def published_block(intro, label, table):
        """A table of published figures, one row per key, after its introducing sentence."""
        if not table:
            return []
        return ["", intro, "", "| Algorithm | " + " | ".join(scenarios) + " |",
                "|---|" + "---|" * len(scenarios)] + [
            f"| {label(key)} | " + " | ".join(
                ("%s ± %s" % table[key][s]) if s in table[key] else "-" for s in scenarios) + " |"
            for key in table]

    def variant_label(key):
        return f", {key[1]}" if key[1] else ""

    lines += published_block(
        "The paper's Table 1 (docs/spec.md 4), for comparison:", lambda a: f"{a} (paper)",
        {a: paper_table[a] for a in algorithms if a in paper_table and a not in ABLATIONS})
    lines += published_block(
        "The paper's Table 2, its ablations of global coordination (8 seeds, pgdrive's world "
        "of 2021; data/paper_ablations.csv), for comparison:", lambda a: f"{a} (paper)",
        {a: paper_table[a] for a in algorithms if a in paper_table and a in ABLATIONS})
    lines += published_block(
        "The CoPO repository's MetaDrive 0.2.5 benchmark (of each of 8 seeds the best training "
        "success, as M2 here):", lambda k: f"{k[0]} (benchmark{variant_label(k)})",
        {k: v for a in algorithms for k, v in benchmark_table.items() if k[0] == a})
    lines += published_block(
        "The same benchmark's first round, July 2022 (the same code and measure on a MetaDrive "
        "that, by copo's reading of its commits, had the tag's rules; no CL row):",
        lambda k: f"{k[0]} (benchmark, July 2022{variant_label(k)})",
        {k: v for a in algorithms for k, v in july_table.items() if k[0] == a})
    lines += table1_section(trials, scenarios, algorithms, paper_table, benchmark_table,
                            july_table)
    lines += measures_section(trials, scenarios, algorithms)
    lines += ["", "The tables below are exploratory (measures added before and after the "
              "experiments' trials; docs/spec.md 3.2 says which back a claim)."]
    for s in scenarios:
        lines += ["", f"## {s}", "",
                  "| Algorithm | Seeds | Success rate (%) | Efficiency (per 1000 steps) | "
                  "Safety (failures / episode) | Best training success (%) | "
                  "End of training success (%) | Env steps trained |",
                  "|---|---|---|---|---|---|---|---|"]
        for a in algorithms:
            ts = [t for t in trials if t["scenario"] == s and t["algorithm"] == a]
            if not ts:
                continue
            m = [final_metrics(t) for t in ts]
            steps = int(np.mean([t["progress"]["env_steps"].max() for t in ts]))
            lines.append(f"| {a} | {len(ts)} | {pm([x[0] for x in m], 100)} | "
                         f"{pm([x[1] for x in m], 1000, 2)} | {pm([x[2] for x in m])} | "
                         f"{pm([best_training_success(t) for t in ts], 100)} | "
                         f"{pm([end_of_training_success(t) for t in ts], 100)} | {steps} |")
    best = [t for t in trials if "checkpoint=best" in t["eval"]]
    if best:
        lines += ["", "## The best checkpoint (highest training success), tested", "",
                  "Each seed's checkpoints/best (of the checkpoints it saved, the one of the "
                  "highest training success), on the same test episodes; mean ± std over "
                  "seeds.", "",
                  "| Scenario | Algorithm | Seeds | Success rate (%) | "
                  "Efficiency (per 1000 steps) | Safety (failures / episode) |",
                  "|---|---|---|---|---|---|"]
        for s in scenarios:
            for a in algorithms:
                es = [t["eval"]["checkpoint=best"] for t in best
                      if t["scenario"] == s and t["algorithm"] == a]
                if es:
                    lines.append(
                        f"| {s} | {a} | {len(es)} | "
                        f"{pm([e['success_rate_mean'] for e in es], 100)} | "
                        f"{pm([e['efficiency_mean'] for e in es], 1000, 2)} | "
                        f"{pm([e['safety_mean'] for e in es])} |")
    for key, metric, name, what in (
            ("heuristic_fraction", "learned_success_rate_mean",
             "Generalisation: share of heuristic vehicles",
             "Success rate (%) of the learned vehicles, mean ± std over seeds."),
            ("heuristic_fraction", "success_rate_mean",
             "Generalisation: share of heuristic vehicles, all vehicles",
             "Success rate (%) of every vehicle (learned and heuristic), mean ± std over seeds."),
            ("agents", "success_rate_mean", "Generalisation: agents at test time",
             "Success rate (%), mean ± std over seeds; the trained number is the default test."),
            ("lcf", "success_rate_mean", "LCF sweep: one fixed LCF (degrees) for every agent",
             "Success rate (%), mean ± std over seeds.")):
        data = test_values(trials, key, metric)
        if not data or all(len(v) < 2 for v in data.values()):
            continue
        xs = sorted({x for v in data.values() for x in v})
        lines += ["", f"## {name}", "", what, "",
                  "| Scenario | Algorithm | Seeds | " + " | ".join(f"{x:g}" for x in xs) + " |",
                  "|---|---|---|" + "---|" * len(xs)]
        for (s, a), pts in sorted(data.items(), key=lambda kv: cell_order(kv[0])):
            n = max(len(finite(v)) for v in pts.values())
            lines.append(f"| {s} | {a} | {n} | " +
                         " | ".join(pm_or_value(pts.get(x, []), 100) for x in xs) + " |")
        if metric == "learned_success_rate_mean":
            lines += generalisation_paper_rows(data, xs)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def main():
    ap = argparse.ArgumentParser(prog="copo plot", description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+", help="results folders (trials or trees of trials)")
    ap.add_argument("--out", help="folder for the PNG files (default: the first results folder)")
    ap.add_argument("--report", help="also write Markdown tables to this file")
    ap.add_argument("--title", default="copo results", help="title of the report")
    ap.add_argument("--tests", help="read only these test results (comma-separated names)")
    ap.add_argument("--table1", metavar="FILE",
                    help="write only Table 1 (M1 and M2 beside the published figures) with "
                    "every cell of the paper's, the untrained ones too, and draw nothing")
    args = ap.parse_args()
    # Means over seeds of steps that only some seeds reached: NaN is the intended answer.
    warnings.simplefilter("ignore", RuntimeWarning)
    try:
        trials = find_trials(args.results, set(args.tests.split(",")) if args.tests else None)
        if args.table1:
            lines = table1_section(trials, SCENARIO_ORDER, TABLE1_ALGORITHMS,
                                   *published_tables(), every_cell=True)
            with open(args.table1, "w") as f:
                f.write("\n".join(lines[3:]) + "\n")  # no heading: it goes into a page
            print(f"{len(trials)} trials; wrote {args.table1}")
            return 0
        out = args.out or args.results[0]
        os.makedirs(out, exist_ok=True)
        written = [
            plot_learning_curves(trials, os.path.join(out, "learning_curves.png")),
            plot_lcf(trials, os.path.join(out, "lcf.png")),
            plot_entropy(trials, os.path.join(out, "entropy.png")),
            plot_radar(trials, os.path.join(out, "radar.png")),
            plot_test_curve(trials, "agents", "agents at test time",
                            "Success rate with a different number of agents",
                            os.path.join(out, "varying_agents.png")),
            plot_test_curve(trials, "heuristic_fraction", "share of heuristic vehicles",
                            "Success rate of the learned vehicles among heuristic ones",
                            os.path.join(out, "generalisation.png"), "learned_success_rate_mean"),
            plot_test_curve(trials, "lcf", "LCF of every agent (degrees)",
                            "Success rate with one fixed LCF (paper Fig. 3)",
                            os.path.join(out, "lcf_sweep.png")),
        ]
        if args.report:
            written.append(write_report(trials, args.report, args.title))
    except PlotError as e:
        print(f"copo plot: error: {e}", file=sys.stderr)
        return 1
    print(f"{len(trials)} trials; wrote " + ", ".join(w for w in written if w))
    return 0


if __name__ == "__main__":
    sys.exit(main())
