#!/usr/bin/env bash
# tools/endings_vs_benchmark.py on hand-written tests whose every mean is known: two IPO
# seeds (M1 only) beside two benchmark IPPO rows, and the refusal of a missing folder.
set -u
tool="$1"
passed=0; failed=0
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
episode() {  # agents successes crash_vehicle crash_object out_of_road
  printf '{"agents": %s, "successes": %s, "crash_vehicle": %s, "crash_object": %s, "out_of_road": %s}' "$@"; }
# Seed 0: episodes of 10 agents (6 arrive, 3 crash into cars, 1 leaves the road) and of 20
# (10 arrive, 5 into cars, 2 into objects, 3 leave): means 15 agents, 5 crashes, 2 exits.
# Seed 1: one episode of 10 agents, 2 crashes, 0 exits. Means over the seeds: success
# (0.55, 0.8) 67.5 %, agents 12.5, crashes 3.5, exits 1.0; failures per agent (7 / 15 and
# 2 / 10) 33.3 %.
mkdir -p "$dir/t/intersection/ipo/seed_0/eval" "$dir/t/intersection/ipo/seed_1/eval"
printf '{"summary": {"success_rate_mean": 0.55}, "episodes": [%s, %s]}' \
  "$(episode 10 6 3 0 1)" "$(episode 20 10 5 2 3)" > "$dir/t/intersection/ipo/seed_0/eval/default.json"
printf '{"summary": {"success_rate_mean": 0.8}, "episodes": [%s]}' \
  "$(episode 10 8 2 0 0)" > "$dir/t/intersection/ipo/seed_1/eval/default.json"
{
  echo "scenario,algorithm,ray_trial,checkpoint,success_rate,failures_per_episode,agents_per_episode,net_successes_per_1000_steps"
  echo "intersection,ippo,00001,625,0.700,30.000,100.000,0.05"
  echo "intersection,ippo,00002,625,0.800,20.000,200.000,0.05"
  echo "roundabout,ippo,00003,625,0.100,99.000,100.000,0.05"
} > "$dir/bench.csv"
out=$(/usr/bin/python3 "$tool" intersection "$dir/t" "$dir/bench.csv")
grep -qF "| copo ipo, M1 | 2 | 67.5 | 12.5 | 3.5 | 1.0 | 33.3 |" <<< "$out" \
  && ok "copo's M1 row: means over the seeds of each seed's episode means" || bad "copo row: $out"
# Benchmark: success 75.0 %, 150 agents, 25 failures, per agent (0.3 + 0.1) / 2 = 20.0 %.
grep -qF "| benchmark ippo | 2 | 75.0 | 150.0 | 25.0 (both) | | 20.0 |" <<< "$out" \
  && ok "the benchmark's rows of the scenario only" || bad "benchmark row: $out"
! grep -q "M3" <<< "$out" && ok "no M3 row without checkpoint=best tests" || bad "M3 row: $out"
/usr/bin/python3 "$tool" tollgate "$dir/t" "$dir/bench.csv" > /dev/null 2> "$dir/err"; rc=$?
[ $rc -ne 0 ] && grep -q "no such folder" "$dir/err" && ok "a scenario without trials refused (exit $rc)" \
  || bad "missing folder: rc $rc, $(cat "$dir/err")"
echo "$passed passed, $failed failed"; [ $failed -eq 0 ]
