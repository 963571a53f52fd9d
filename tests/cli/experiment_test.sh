#!/usr/bin/env bash
# experiments/ and copo plot: every experiment file resolves to the intended trials in both
# profiles (dry runs), plot draws the figures and tables of the small results folder in
# tests/data, and bad input (unknown experiment, bad test key, a folder without
# progress.csv) is one clear line and a non-zero exit. Fast: nothing is trained.
set -u
copo="$1"
root="$2"  # the source tree
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0; failed=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
# The experiments run from a copy of experiments/, so that the dry runs read no trials of
# the checkout's own results folder (a trial there of another world would be refused).
cp -r "$root/experiments" "$work/" && cd "$work"

# 1. Every experiment and profile: the number of trials and evaluations it resolves to.
#    name profile trials evaluations
while read -r name profile trials evals; do
  if "$copo" experiment "$name" --profile "$profile" --dry-run > "$work/dry.log" 2>&1; then
    n=$(grep -c " steps, [0-9]* workers -> " "$work/dry.log")
    e=$(sed -n 's/^\([0-9]*\) evaluations;.*/\1/p' "$work/dry.log")
    [ "$n" -eq "$trials" ] && [ "$e" = "$evals" ] \
      && ok "$name/$profile: $trials trials, $evals evaluations" \
      || bad "$name/$profile: $n trials (want $trials), $e evaluations (want $evals)"
  else
    bad "$name/$profile dry run: $(tail -2 "$work/dry.log")"
  fi
done <<'TABLE'
table1 full 160 320
table1 reduced 24 48
table1 local_1m 160 320
table1 local_1m_master_2022_10 64 128
table2 full 160 320
table2 reduced 12 24
table2 local_1m 160 320
generalisation full 80 320
generalisation reduced 12 48
generalisation local_1m 80 320
varying_agents full 96 576
varying_agents reduced 6 36
varying_agents local_1m 96 576
lcf_sweep full 8 56
lcf_sweep reduced 3 21
lcf_sweep local_1m 8 56
intersection_1m reference 6 12
intersection_1m paper 6 12
intersection_1m reference_lcf_per_sample 3 6
intersection_1m reference_radius10 3 6
roundabout_1m reference 6 12
roundabout_1m paper 6 12
TABLE
# The grids are the intended ones: the paper's algorithms, scenarios, seeds and steps.
"$copo" experiment table1 --profile full --dry-run > "$work/t1.log" 2>&1
for a in ipo mfpo cl copo; do
  for s in roundabout intersection tollgate bottleneck parkinglot; do
    grep -q "$s/$a/7 .* 1000000 steps" "$work/t1.log" || bad "table1 full lacks $s/$a/7 at 1M steps"
  done
done && ok "table1 full: 4 algorithms x 5 scenarios x 8 seeds at 1M steps"
"$copo" experiment table2 --profile reduced --dry-run > "$work/t2.log" 2>&1
for a in copo_fixed_lcf ipo_global ipo_neighbour copo; do
  grep -q "intersection/$a/2 .* 300000 steps" "$work/t2.log" || bad "table2 reduced lacks $a"
done && ok "table2 reduced: the three ablations and CoPO"
grep -q "tests of every population, 20 episodes each: default, heuristic_fraction=0.25, heuristic_fraction=0.5, heuristic_fraction=0.75" \
  <("$copo" experiment generalisation --dry-run 2>&1) && ok "generalisation tests 25 / 50 / 75 % heuristic" \
  || bad "generalisation tests"
grep -q "lcf=0, lcf=15, lcf=30, lcf=45, lcf=60, lcf=75, lcf=90" <("$copo" experiment lcf_sweep --dry-run 2>&1) \
  && ok "lcf_sweep tests 0 .. 90 degrees" || bad "lcf_sweep tests"
grep -q "tests of every population, 20 episodes each: default, checkpoint=best$" \
  <("$copo" experiment intersection_1m --dry-run --profile reference 2>&1) \
  && ok "intersection_1m tests the final and the best checkpoint" || bad "intersection_1m tests"
# The one-change profiles change exactly the setting they name, on top of the reference's.
"$copo" experiment intersection_1m --dry-run --profile reference_lcf_per_sample > "$work/ps.log" 2>&1
grep -q "settings reference: the defaults" "$work/ps.log" \
  && grep -q "set in every trial: algorithm.lcf_per_sample=true$" "$work/ps.log" \
  && ok "reference_lcf_per_sample: the reference settings with the per-sample estimator" \
  || bad "reference_lcf_per_sample: $(cat "$work/ps.log")"
grep -q "set in every trial: env.neighbour_radius_m=10$" \
  <("$copo" experiment intersection_1m --dry-run --profile reference_radius10 2>&1) \
  && ok "reference_radius10: the reference settings with a 10 m neighbourhood" || bad "reference_radius10"
# Restricting the grid, as the runs of docs/results do.
n=$("$copo" experiment table1 --dry-run --algorithms ipo,copo --scenarios intersection | grep -c " steps, ")
[ "$n" -eq 6 ] && ok "--algorithms ipo,copo --scenarios intersection: 6 trials" || bad "restricted: $n"

# 2. Bad experiment input: a clear line naming the file, a non-zero exit.
expect_error() {  # expect_error PATTERN ARGS...: fails with one "copo: error:" line matching
  local pattern="$1"; shift
  if "$copo" "$@" > "$work/err.log" 2>&1; then bad "accepted: $*"; return; fi
  grep -q "copo: error: .*$pattern" "$work/err.log" && ok "refused ($pattern): $*" \
    || bad "message for $*: $(cat "$work/err.log")"
}
expect_error "unknown experiment 'table9' (no experiments/table9.yaml); valid: generalisation, intersection_1m, lcf_sweep, roundabout_1m, table1, table2, varying_agents" \
  experiment table9 --dry-run
expect_error "experiments/table1.yaml: no profile 'huge'; valid: full, reduced" experiment table1 --profile huge
expect_error "--scenarios tollgate is not in this profile" experiment table1 --scenarios tollgate --dry-run
cat > "$work/bad_test.yaml" <<'YAML'
profiles:
  reduced: {algorithms: [ipo], scenarios: [parkinglot], seeds: [0], out: r}
tests:
  - {agentz: 4}
YAML
expect_error "bad_test.yaml (line 4): unknown test key 'agentz'" experiment "$work/bad_test.yaml" --dry-run
cat > "$work/bad_ckpt.yaml" <<'YAML'
profiles:
  reduced: {algorithms: [ipo], scenarios: [parkinglot], seeds: [0], out: r}
tests:
  - {checkpoint: first}
YAML
expect_error "bad_ckpt.yaml (line 4): 'checkpoint' must be best or latest, not 'first'" \
  experiment "$work/bad_ckpt.yaml" --dry-run
cat > "$work/too_many.yaml" <<'YAML'
profiles:
  reduced: {algorithms: [ipo], scenarios: [parkinglot], seeds: [0], out: r}
tests:
  - {agents: 30}
YAML
# Refused before anything is trained (no --dry-run here, and no results folder after).
expect_error "too_many.yaml: test agents=30 on parkinglot: .*spawn capacity 11" \
  experiment "$work/too_many.yaml"
[ ! -e "$work/r" ] && ok "nothing trained for a test the scenario cannot hold" || bad "it trained first"
cat > "$work/bad_grid.yaml" <<'YAML'
profiles:
  reduced: {algorithms: [ipo, qmix], scenarios: [parkinglot], seeds: [0], out: r}
YAML
expect_error "bad_grid.yaml profile reduced: .*qmix" experiment "$work/bad_grid.yaml" --dry-run

# 3. copo plot on the small results folder: every figure, non-empty PNGs, and the tables.
data="$root/tests/data/results_small"
if "$copo" plot "$data" --out "$work/fig" --report "$work/report.md" > "$work/plot.log" 2>&1; then
  ok "plot runs"
else
  bad "plot: $(tail -3 "$work/plot.log")"
fi
for f in learning_curves lcf entropy radar varying_agents generalisation lcf_sweep; do
  [ "$(head -c 8 "$work/fig/$f.png" 2>/dev/null | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] \
    && [ "$(stat -c %s "$work/fig/$f.png")" -gt 10000 ] && ok "$f.png drawn" || bad "$f.png missing or empty"
done
grep -q "^| ipo | " "$work/report.md" && grep -q "^| copo | " "$work/report.md" \
  && ok "report has a row per algorithm" || bad "report rows: $(head -20 "$work/report.md")"
grep -q "copo (paper) | 78.97 ± 4.23" "$work/report.md" && ok "report quotes the paper's Table 1" \
  || bad "report lacks the paper's numbers"
grep -q "## Generalisation: share of heuristic vehicles" "$work/report.md" \
  && ok "report has the generalisation table" || bad "no generalisation table"
# The report's numbers are the test results': mean ± std over the seeds of each seed's
# test mean (here the efficiency column of the scenario table, per 1000 steps).
want=$(/usr/bin/python3 -c "
import json, statistics
v = [json.load(open('$data/intersection/copo/seed_%d/eval/default.json' % s))['summary']['efficiency_mean'] for s in (0, 1)]
print('%.2f ± %.2f' % (1000 * sum(v) / 2, 1000 * statistics.pstdev(v)))")
grep -q "^| copo | 2 | [^|]* | $want |" "$work/report.md" \
  && ok "report cell = mean ± std over seeds of their tests ($want)" \
  || bad "report copo efficiency, want $want: $(grep '^| copo | 2' "$work/report.md" | head -1)"

# The best-training-success column: each seed's highest progress.csv success (the CoPO
# benchmark's measure), mean ± std over seeds. Seeds by hand: maxima 0.7 and 0.6, so 65.0 ±
# 5.0; the end-of-training column is the mean of each seed's last 10 % of rows (here its last
# row, 0.5 and 0.6: 55.0 ± 5.0).
for s in 0 1; do mkdir -p "$work/best/roundabout/ipo/seed_$s"; done
printf 'env_steps,success_rate,efficiency,safety\n1000,0.2,0,1\n2000,0.7,0,1\n3000,0.5,0,1\n' \
  > "$work/best/roundabout/ipo/seed_0/progress.csv"
printf 'env_steps,success_rate,efficiency,safety\n1000,0.4,0,1\n2000,0.6,0,1\n' \
  > "$work/best/roundabout/ipo/seed_1/progress.csv"
mkdir -p "$work/best/roundabout/ipo/seed_0/eval" "$work/best/roundabout/ipo/seed_1/eval"
for s in 0 1; do  # tested best checkpoints: success 0.8 and 0.9, so 85.0 ± 5.0
  printf '{"summary": {"test": "checkpoint=best", "success_rate_mean": 0.%d, "efficiency_mean": 0,
    "safety_mean": 1, "episodes": 20}}' $((8 + s)) > "$work/best/roundabout/ipo/seed_$s/eval/best.json"
done
"$copo" plot "$work/best" --out "$work/best" --report "$work/best/report.md" > /dev/null 2>&1
grep -q "^| ipo | 2 | [^|]* | [^|]* | [^|]* | 65.0 ± 5.0 |" "$work/best/report.md" \
  && ok "report's best training success = mean ± std of each seed's maximum" \
  || bad "best training success, want 65.0 ± 5.0: $(grep '^| ipo | 2' "$work/best/report.md")"
grep -q "^| ipo | 2 | [^|]* | [^|]* | [^|]* | 65.0 ± 5.0 | 55.0 ± 5.0 |" "$work/best/report.md" \
  && ok "report's end-of-training success = mean ± std of each seed's last rows" \
  || bad "end-of-training success, want 55.0 ± 5.0: $(grep '^| ipo | 2' "$work/best/report.md")"
grep -q "^| roundabout | ipo | 2 | 85.0 ± 5.0 |" "$work/best/report.md" \
  && ok "report's best-checkpoint table = mean ± std of the seeds' tests" \
  || bad "best-checkpoint table: $(grep -A6 'best checkpoint' "$work/best/report.md")"

# The measures M1 - M3 (docs/spec.md 3.2) with every seed's value, and CoPO's difference
# with its Welch interval. By hand: IPO M2 maxima 0.6 / 0.7, M1 tests 0.5 / 0.6, M3 tests
# 0.62 / 0.68; CoPO 0.8 / 0.76, 0.7 / 0.74, 0.75 / 0.81. M1 difference +17.0, its Welch
# interval from plot/seed_stats.py (checked against scipy in tools_seed_intervals).
m="$work/measures"
row() { printf 'env_steps,success_rate,success_rate_smoothed\n1000,0.1,\n2000,0.2,%s\n3000,0.3,%s\n' "$1" "$2"; }
test_json() { printf '{"summary": {"test": "%s", "success_rate_mean": %s, "efficiency_mean": 0, "safety_mean": 1, "episodes": 20}}' "$1" "$2"; }
i=0
for spec in "ipo 0 0.6 0.5 0.62" "ipo 1 0.7 0.6 0.68" "copo 0 0.8 0.7 0.75" "copo 1 0.76 0.74 0.81"; do
  set -- $spec
  d="$m/intersection/$1/seed_$2"; mkdir -p "$d/eval"
  row 0.3 "$3" > "$d/progress.csv"
  test_json default "$4" > "$d/eval/default.json"
  test_json checkpoint=best "$5" > "$d/eval/best.json"
done
"$copo" plot "$m" --out "$m" --report "$m/report.md" > "$m/plot.log" 2>&1 || bad "measures plot: $(tail -3 "$m/plot.log")"
grep -qF "| intersection | ipo | 2 | 55.0 ± 5.0 (50.0, 60.0) | 65.0 ± 5.0 (60.0, 70.0) | 65.0 ± 3.0 (62.0, 68.0) |" "$m/report.md" \
  && grep -qF "| intersection | copo | 2 | 72.0 ± 2.0 (70.0, 74.0) | 78.0 ± 2.0 (80.0, 76.0) | 78.0 ± 3.0 (75.0, 81.0) |" "$m/report.md" \
  && ok "report's measures M1 - M3: mean ± std and every seed's value" \
  || bad "measures table: $(grep -A8 'Measures M1' "$m/report.md")"
# Table 1 as one table: M1 and M2 with their seeds beside the benchmark's (October and July
# 2022) and the paper's figures (their values: tests/docs/published_success_test.py).
grep -qE "^\| intersection \| ipo \| 55\.0 ± 5\.0 \(2 seeds\) \| 65\.0 ± 5\.0 \(2 seeds\) \| [0-9.]+ ± [0-9.]+ \| [0-9.]+ ± [0-9.]+ \| [0-9.]+ ± [0-9.]+ \|$" "$m/report.md" \
  && grep -qE "^\| intersection \| copo \| 72\.0 ± 2\.0 \(2 seeds\) \| 78\.0 ± 2\.0 \(2 seeds\) \| [0-9.]+ ± [0-9.]+ \| [0-9.]+ ± [0-9.]+ \| [0-9.]+ ± [0-9.]+ \|$" "$m/report.md" \
  && ok "report's Table 1: M1, M2 and their seeds beside the published figures" \
  || bad "Table 1: $(grep -A8 '## Table 1' "$m/report.md")"
want=$(/usr/bin/python3 -c "
import sys; sys.path.insert(0, '$root/plot'); from seed_stats import welch
for a, b in (([50, 60], [70, 74]), ([60, 70], [80, 76]), ([62, 68], [75, 81])):
    d, lo, hi, _ = welch(a, b); print(f'{d:+.1f} [{lo:+.1f}, {hi:+.1f}]', end=' | ')")
grep -qF "| intersection | ipo | ${want% | } |" "$m/report.md" && grep -qF "+17.0 [" "$m/report.md" \
  && ok "report's CoPO - IPO with Welch intervals ($want)" \
  || bad "differences, want $want: $(grep -A4 'CoPO minus' "$m/report.md")"
# copo's M2 minus the benchmark's, Welch from the benchmark's 8 seeds' mean and numpy std
# (Intersection IPPO 71.91 ± 5.27, CoPO 79.47 ± 4.97; sample variance std² x 8/7). Computed
# apart with scipy.stats.t: IPO 65 - 71.91 = -6.9 [-45.4, +31.6] (1.34 degrees of freedom),
# CoPO 78 - 79.47 = -1.5 [-9.9, +7.0] (3.19).
grep -qF "| intersection | ipo | 2 | -6.9 [-45.4, +31.6] |" "$m/report.md" \
  && grep -qF "| intersection | copo | 2 | -1.5 [-9.9, +7.0] |" "$m/report.md" \
  && ok "report's M2 minus the benchmark's, with Welch intervals" \
  || bad "minus the benchmark: $(grep -A5 'minus the benchmark' "$m/report.md")"

# 4. Bad plot input.
mkdir -p "$work/empty/trial"
expect_error "$work/empty: no progress.csv found" plot "$work/empty"
expect_error "/nonexistent: no such folder" plot /nonexistent
mkdir -p "$work/broken"; echo "a,b" > "$work/broken/progress.csv"
expect_error "broken/progress.csv: no 'env_steps' column" plot "$work/broken"

# 4. On a cluster (coordinator/launcher.h), as printed: the paper's Table 1 (160 trials) as a
#    Slurm array of 160 tasks, at most 40 at once, and a report job after it; the same
#    sweep as a Kubernetes Indexed Job of 160 completions; without sbatch on PATH, refused.
"$copo" experiment table1 --profile full --launcher slurm --dry-run --max-concurrent 40 --partition big \
  --out "$work/t1" > "$work/slurm.log" 2>&1
grep -q '^#SBATCH --array=0-159%40$' "$work/slurm.log" && grep -q '^#SBATCH --partition=big$' "$work/slurm.log" \
  && [ "$(grep -c '^  [0-9]*) out=' "$work/slurm.log")" = 160 ] && grep -q 'afterany' "$work/slurm.log" \
  && grep -q -- "experiment .*table1.yaml --profile full --out $work/t1 --no-train" "$work/slurm.log" \
  && [ ! -e "$work/t1" ] \
  && ok "table1 full on Slurm: an array of 160 tasks, 40 at once, then the report job; nothing written" \
  || bad "slurm dry run: $(head -5 "$work/slurm.log")"
printf 'algorithms: [ipo, copo]\nscenarios: [roundabout]\nseeds: [0, 1, 2]\nsteps: 1000\nout: grid\n' \
  > "$work/grid.yaml"
"$copo" sweep "$work/grid.yaml" --launcher k8s --dry-run --max-concurrent 4 > "$work/k8s.log" 2>&1
grep -q '^  completionMode: Indexed$' "$work/k8s.log" && grep -q '^  completions: 6$' "$work/k8s.log" \
  && grep -q '^  parallelism: 4$' "$work/k8s.log" && grep -q "copo sweep .*grid.yaml --no-train" "$work/k8s.log" \
  && ok "a sweep of 6 trials as a Kubernetes Indexed Job, 4 at once, and its report Job" \
  || bad "k8s sweep: $(head -5 "$work/k8s.log")"
PATH=/nonexistent "$copo" sweep "$work/grid.yaml" --launcher slurm > "$work/nosb.log" 2>&1
rc=$?
[ $rc -eq 4 ] && grep -q "sbatch is not on PATH" "$work/nosb.log" && ok "no sbatch: refused, exit 4" \
  || bad "no sbatch: exit $rc: $(cat "$work/nosb.log")"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
