#!/usr/bin/env bash
# Bad input to the copo command: one clear line on stderr naming the problem, non-zero exit.
set -u
copo="$1"
failures=0
passes=0
expect_error() {  # expect_error PATTERN ARGS...
  local pattern="$1"; shift
  local err rc
  err=$("$copo" "$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -eq 0 ]; then
    echo "FAIL: copo $* exited 0"; failures=$((failures + 1)); return
  fi
  if [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ]; then
    echo "FAIL: copo $* printed more than one line: $err"; failures=$((failures + 1)); return
  fi
  if ! printf '%s' "$err" | grep -q -- "$pattern"; then
    echo "FAIL: copo $* said '$err', expected /$pattern/"; failures=$((failures + 1)); return
  fi
  echo "ok: copo $* -> $err"
  passes=$((passes + 1))
}
expect_error "valid: bottleneck, intersection, parkinglot, roundabout, tollgate" \
  eval --env highway --policy heuristic
expect_error "valid: heuristic, random" eval --env roundabout --policy smart
expect_error "spawn capacity 48" eval --env roundabout --policy random --agents 49
expect_error "spawn capacity 11" eval --env parkinglot --policy random --agents 12
expect_error "num_agents = -4 is out of range; allowed: 1 .. 48" \
  eval --env roundabout --policy random --agents -4
expect_error "episodes" eval --env roundabout --policy random --episodes 0
expect_error "valid: bottleneck" bench sim --env moon --steps 10
expect_error "valid: heuristic, random" render --env tollgate --policy nobody --out /tmp/x.png
expect_error "need --checkpoint" eval --env roundabout --policy random --lcf 30
expect_error "heuristic-fraction must be in \[0, 1\]" eval --env roundabout --policy random --heuristic-fraction 2
expect_error "give --policy" eval --env roundabout
expect_error "no checkpoint .*/nonexistent" eval --checkpoint /nonexistent
# copo train, sweep and experiment: refused before anything is written.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A shorthand's range is its setting's (proto/*.proto), named with the flag.
expect_error "^copo: error: --steps 10000000000000: total_env_steps = 10000000000000 is out of range 1 .. 1000000000000$" \
  train --env bottleneck --steps 10000000000000 --out "$work/t"
expect_error "--steps 99999999999999999999: .*expected a whole number (64-bit) in 1 .. 1000000000000" \
  train --env bottleneck --steps 99999999999999999999 --out "$work/t"
expect_error "--seed -1: .*expected a non-negative whole number (64-bit) in 0 .. 18446744073709551615" \
  train --env bottleneck --seed -1 --out "$work/t"
expect_error "--seed 18446744073709551616: .*in 0 .. 18446744073709551615" \
  train --env bottleneck --seed 18446744073709551616 --out "$work/t"
expect_error "--learner-threads 3: algorithm.threads = 3 is out of range 1 .. 2" \
  train --env bottleneck --learner-threads 3 --out "$work/t"
expect_error "--episode-steps 200000: env.respawn_until_step = 200000 is out of range 0 .. 100000" \
  train --env bottleneck --episode-steps 200000 --out "$work/t"
expect_error "env.horizon = 0 is out of range 1 .. 100000" \
  train --env bottleneck --set env.horizon=0 --out "$work/t"
expect_error "spawn capacity 48" train --env roundabout --agents 49 --out "$work/t"
[ -e "$work/t" ] && { echo "FAIL: refused trials created $work/t"; failures=$((failures + 1)); }
mkdir -p "$work/foreign/checkpoints"
echo "iteration,env_steps" > "$work/foreign/progress.csv"
before=$(ls -laR --time-style=full-iso "$work/foreign")
expect_error "results folder $work/foreign holds results but no params.txtpb" \
  train --env bottleneck --out "$work/foreign"
expect_error "nothing to resume" train --env bottleneck --out "$work/foreign" --resume
[ "$before" = "$(ls -laR --time-style=full-iso "$work/foreign")" ] \
  || { echo "FAIL: a refused train touched $work/foreign"; failures=$((failures + 1)); }
expect_error "$work is a folder, not a .yaml file" sweep "$work"
expect_error "no such file: $work/none.yaml" sweep "$work/none.yaml"
printf 'algorithms: [ipo]\nscenarios: [bottleneck]\nseeds: [1, 01]\nout: x\n' > "$work/dup.yaml"
expect_error "dup.yaml: trials bottleneck/ipo/1 and bottleneck/ipo/01 are the same trial" \
  sweep "$work/dup.yaml" --dry-run
printf 'algorithms: [ipo, ipo]\nscenarios: [bottleneck]\nseeds: [1]\nout: x\n' > "$work/dup2.yaml"
expect_error "are the same trial" sweep "$work/dup2.yaml" --dry-run
printf 'algorithms: [ipo]\nscenarios: [roundabout]\nseeds: [1]\nagents: 49\nout: x\n' > "$work/cap.yaml"
expect_error "cap.yaml: trial roundabout/ipo/1: num_agents = 49 exceeds the spawn capacity 48" \
  sweep "$work/cap.yaml" --dry-run
printf 'algorithms: [ipo]\nscenarios: [roundabout]\nseeds: [-1]\nout: x\n' > "$work/neg.yaml"
expect_error "neg.yaml: seeds: -1: .*expected a non-negative whole number" sweep "$work/neg.yaml" --dry-run
printf 'algorithms: [ipo]\nscenarios: [roundabout]\nseeds: [1]\nbatch_steps: 8\nout: x\n' > "$work/batch.yaml"
expect_error "batch.yaml: batch_steps: 8: train_batch_env_steps = 8 is out of range 16 .. 1000000" \
  sweep "$work/batch.yaml" --dry-run
printf 'profiles:\n  reduced: {algorithms: [ipo], scenarios: [parkinglot], seeds: [0, 0], out: x}\n' \
  > "$work/exp_dup.yaml"
expect_error "are the same trial" experiment "$work/exp_dup.yaml" --dry-run
printf 'profiles:\n  reduced: {algorithms: [ipo], scenarios: [parkinglot], seeds: [0], agents: 12, out: x}\n' \
  > "$work/exp_cap.yaml"
expect_error "spawn capacity 11" experiment "$work/exp_cap.yaml" --dry-run
[ -e "$work/x" ] && { echo "FAIL: a refused sweep created $work/x"; failures=$((failures + 1)); }
# The command line itself: --version, no command, a mistyped command.
version=$("$copo" --version 2>&1); rc=$?
if [ $rc -eq 0 ] && printf '%s' "$version" | grep -Eq '^copo [0-9]+\.[0-9]+\.[0-9]+$'; then
  echo "ok: copo --version -> $version"; passes=$((passes + 1))
else
  echo "FAIL: copo --version exited $rc, said '$version'"; failures=$((failures + 1))
fi
# --env and --algo take the registries' names (sim/scenario.cc, learner/algorithm.cc): every
# command's --help lists them, and a near miss is refused with the nearest name.
scenarios="bottleneck, intersection, parkinglot, roundabout, tollgate"
algorithms="ipo, copo, mfpo, cl, copo_fixed_lcf, ipo_global, ipo_neighbour, ipo_lcf_sweep"
for cmd in eval render train "bench sim" "bench train"; do
  # shellcheck disable=SC2086
  if "$copo" $cmd --help 2>&1 | grep -qE -- "--env [A-Z]+ +scenario: $scenarios( |$)"; then
    echo "ok: copo $cmd --help lists the scenarios"; passes=$((passes + 1))
  else
    echo "FAIL: copo $cmd --help: $("$copo" $cmd --help 2>&1 | grep -- --env)"; failures=$((failures + 1))
  fi
done
for cmd in train "bench learner" "bench train"; do
  # shellcheck disable=SC2086
  if "$copo" $cmd --help 2>&1 | grep -qE -- "--algo [A-Z]+ +algorithm: $algorithms( |$)"; then
    echo "ok: copo $cmd --help lists the algorithms"; passes=$((passes + 1))
  else
    echo "FAIL: copo $cmd --help: $("$copo" $cmd --help 2>&1 | grep -- --algo)"; failures=$((failures + 1))
  fi
done
expect_error "^copo: error: --env: unknown scenario 'roundabot' (did you mean 'roundabout'?); valid: $scenarios" \
  eval --env roundabot --policy heuristic
expect_error "unknown scenario 'tolgate' (did you mean 'tollgate'?); valid: $scenarios" \
  render --env tolgate --policy random --out "$work/r.png"
expect_error "^copo: error: --algo: unknown algorithm 'cooo' (did you mean 'copo'?); valid: $algorithms" \
  bench learner --algo cooo
expect_error "unknown algorithm 'ippo' (did you mean 'ipo'?)" train --algo ippo --out "$work/t"
expect_error "unknown scenario 'moon'; valid: $scenarios" bench train --env moon
[ -e "$work/t" ] && { echo "FAIL: a refused name created $work/t"; failures=$((failures + 1)); }
expect_error "^copo: error: unknown command 'trian' (did you mean 'train'?)$" trian --env roundabout
expect_error "unknown 'copo bench' command 'simm' (did you mean 'sim'?)" bench simm
expect_error "unknown command 'frobnicate' (commands: eval, render, train," frobnicate
"$copo" trian > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && { echo "ok: copo trian exits 2"; passes=$((passes + 1)); } \
  || { echo "FAIL: copo trian exited $rc, not 2"; failures=$((failures + 1)); }
usage=$("$copo" 2>&1); rc=$?
if [ $rc -eq 2 ] && printf '%s' "$usage" | grep -q "Usage:" \
    && printf '%s' "$usage" | grep -q "experiment" && printf '%s' "$usage" | grep -q "train"; then
  echo "ok: copo alone prints the usage and the commands, exits 2"; passes=$((passes + 1))
else
  echo "FAIL: copo alone exited $rc, said: $usage"; failures=$((failures + 1))
fi
# copo experiment --out DIR: the plan's trials, report and figures are in DIR, and a dry run
# writes nothing, neither there nor in the source tree's results/.
root=$(cd "$(dirname "$0")/../.." && pwd)
touch "$work/marker"
copo_abs=$(cd "$(dirname "$copo")" && pwd)/$(basename "$copo")
plan=$(cd "$work" && "$copo_abs" experiment table1 --profile reduced --out "$work/exp_out" --dry-run 2>&1)
rc=$?
trials=$(printf '%s\n' "$plan" | grep -c " steps, [0-9]* workers -> $work/exp_out/")
if [ $rc -eq 0 ] && [ "$trials" -eq 24 ] \
    && printf '%s' "$plan" | grep -q "report -> $work/exp_out/report_table1.md, figures -> $work/exp_out/figures_table1/"; then
  echo "ok: experiment --out: 24 trials, report and figures in $work/exp_out"; passes=$((passes + 1))
else
  echo "FAIL: experiment --out (exit $rc, $trials trials in it): $plan"; failures=$((failures + 1))
fi
[ -e "$work/exp_out" ] && { echo "FAIL: a dry run created $work/exp_out"; failures=$((failures + 1)); }
# The profile's own out folder, results/table1-reduced (experiments/table1.yaml): only there,
# since a trial running in this checkout may write elsewhere in results/ meanwhile.
default_out=$root/results/table1-reduced
if [ -e "$default_out" ] && [ -n "$(find "$default_out" -newer "$work/marker" -print -quit)" ]; then
  echo "FAIL: experiment --out --dry-run wrote into $default_out"; failures=$((failures + 1))
fi
# Good input still works, and --json prints JSON lines.
out=$("$copo" eval --env bottleneck --policy random --episodes 1 --agents 3 --json) || {
  echo "FAIL: a good eval failed"; failures=$((failures + 1)); }
printf '%s\n' "$out" | tail -n 1 | grep -q '"summary":true' || {
  echo "FAIL: no JSON summary line"; failures=$((failures + 1)); }
[ $failures -eq 0 ] && passes=$((passes + 1))
echo "$passes passed, $failures failed"
[ $failures -eq 0 ]
