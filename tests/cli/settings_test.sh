#!/usr/bin/env bash
# One trial schema from the command line: --set PATH=VALUE on any field, --config (YAML and
# text proto) under the flags, --resume with --out alone, conflicts that name the field,
# sweep grids over any field, and errors that name the setting and its type.
set -u
copo="$1"
. "$(dirname "$0")/lib.sh"
tiny=(--env bottleneck --agents 3 --batch-steps 64 --episode-steps 60 --steps 128 --workers 1
      --learner-threads 1 --no-picture)
param() { grep -E "^ *$2: " "$1/params.txtpb" | head -1 | sed 's/.*: *//'; }

"$copo" train "${tiny[@]}" --algo copo --out "$work/a" --set env.neighbour_radius_m=40 \
  --set algorithm.lcf_learning_rate=0.0003 --set env.dynamics=kinematic > "$work/a.log" 2>&1 \
  || bad "--set trial: $(tail -2 "$work/a.log")"
[ "$(param "$work/a" neighbour_radius_m)" = 40 ] && [ "$(param "$work/a" lcf_learning_rate)" = 0.0003 ] \
  && [ "$(param "$work/a" dynamics)" = KINEMATIC ] && ok "--set reaches the trial (a double, a float, an enum)" \
  || bad "params: $(grep -E 'radius|lcf_learning|dynamics' "$work/a/params.txtpb")"
grep -q "^ *gamma: " "$work/a/params.txtpb" && ok "params.txtpb holds every setting, defaults included" \
  || bad "params.txtpb leaves defaults out"

"$copo" train --out "$work/a" --resume --steps 192 > "$work/r.log" 2>&1 && [ "$(rows "$work/a")" -eq 3 ] \
  && ok "--resume with --out alone (and a larger budget) continues the trial" \
  || bad "resume: $(tail -2 "$work/r.log")"
"$copo" train --out "$work/a" --resume --set env.neighbour_radius_m=10 > "$work/r.log" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "env.neighbour_radius_m differs" "$work/r.log" \
  && ok "a resume that changes a setting is refused, naming it" || bad "conflict: rc=$rc $(cat "$work/r.log")"
"$copo" train --out "$work/a" --resume --workers 2 --steps 256 > "$work/r.log" 2>&1 \
  && ok "--workers may change on a resume (the trial does not depend on it)" \
  || bad "workers on resume: $(tail -2 "$work/r.log")"

cat > "$work/c.yaml" << 'YAML'
env:
  scenario: bottleneck
  num_agents: 3
  neighbour_radius_m: 25
algorithm:
  name: ipo
  learning_rate: 0.0001
total_env_steps: 64
YAML
"$copo" train --out "$work/y" --config "$work/c.yaml" --batch-steps 64 --episode-steps 60 \
  --workers 1 --no-picture --set algorithm.gamma=0.9 > "$work/y.log" 2>&1 \
  || bad "--config YAML: $(tail -2 "$work/y.log")"
[ "$(param "$work/y" learning_rate)" = 0.0001 ] && [ "$(param "$work/y" neighbour_radius_m)" = 25 ] \
  && [ "$(param "$work/y" gamma)" = 0.9 ] && [ "$(param "$work/y" total_env_steps)" = 64 ] \
  && ok "--config YAML, then --set over it" || bad "yaml params: $(grep -E 'learning_rate|radius|gamma:|total' "$work/y/params.txtpb")"
printf 'algorithm { name: "ipo" }\nenv { scenario: "bottleneck" num_agents: 3 }\ntotal_env_steps: 9999\n' > "$work/c.txtpb"
"$copo" train --out "$work/t" --config "$work/c.txtpb" --steps 64 --batch-steps 64 --episode-steps 60 \
  --workers 1 --no-picture > "$work/t.log" 2>&1 && [ "$(param "$work/t" total_env_steps)" = 64 ] \
  && ok "--config text proto, a flag given on the command line wins over it" \
  || bad "txtpb: $(tail -2 "$work/t.log") $(param "$work/t" total_env_steps)"

refused() {  # refused NAME PATTERN ARGS...: non-zero exit, one line matching PATTERN, no folder
  local name="$1" pattern="$2"; shift 2
  out=$("$copo" train --out "$work/never" "$@" 2>&1); rc=$?
  if [ $rc -ne 0 ] && [ "$(echo "$out" | grep -c .)" -eq 1 ] && echo "$out" | grep -q -- "$pattern" \
     && [ ! -e "$work/never/params.txtpb" ]; then ok "$name"; else bad "$name: rc=$rc $out"; fi
}
refused "an unknown setting names it and the nearest one" "did you mean algorithm.lcf_learning_rate" \
  --set algorithm.lcf_lr=1e-4
refused "an unparsable value names the expected type" "expected a number" --set algorithm.gamma=high
refused "an enum value names the valid ones" "one of RAYCAST, KINEMATIC" --set env.dynamics=bicycle
refused "an out-of-range value names the setting and range" "algorithm.gamma = 2 is out of range" \
  --set algorithm.gamma=2
refused "a setting without a value" "path=value" --set algorithm.gamma
printf 'env:\n  scenaryo: x\n' > "$work/bad.yaml"
refused "an unknown key in a YAML config names it" "scenaryo" --config "$work/bad.yaml"

cat > "$work/grid.yaml" << 'YAML'
algorithms: [copo]
scenarios: [bottleneck]
seeds: [0]
steps: 64
agents: 3
batch_steps: 64
episode_steps: 60
workers: 1
out: g
set:
  env.neighbour_radius_m: 30
grid:
  algorithm.lcf_learning_rate: [0.0001, 0.0003]
YAML
"$copo" sweep "$work/grid.yaml" > "$work/g.log" 2>&1 || bad "grid sweep: $(tail -2 "$work/g.log")"
g="$work/g/bottleneck/copo"
[ "$(param "$g/lcf_learning_rate=0.0001/seed_0" lcf_learning_rate)" = 0.0001 ] \
  && [ "$(param "$g/lcf_learning_rate=0.0003/seed_0" lcf_learning_rate)" = 0.0003 ] \
  && [ "$(param "$g/lcf_learning_rate=0.0003/seed_0" neighbour_radius_m)" = 30 ] \
  && ok "a sweep grid over any field: one folder per value, set: in each" \
  || bad "grid: $(ls "$g" 2>&1)"
sed -i 's/lcf_learning_rate: \[/lcf_lr: [/' "$work/grid.yaml"
out=$("$copo" sweep "$work/grid.yaml" --dry-run 2>&1); rc=$?
[ $rc -ne 0 ] && echo "$out" | grep -q "lcf_lr" && ok "a mistyped grid key is refused at --dry-run" \
  || bad "grid typo: rc=$rc $out"

# Checkpoints users choose: a bounded number on disk, the best by training success, files.
"$copo" train --env bottleneck --agents 3 --batch-steps 64 --episode-steps 60 --steps 640 \
  --workers 1 --learner-threads 1 --no-picture --algo ipo --checkpoint-every 2 --keep-checkpoints 2 \
  --out "$work/k" > "$work/k.log" 2>&1 || bad "keep trial: $(tail -2 "$work/k.log")"
n=$(ls "$work/k/checkpoints" | grep -c '^checkpoint_.*\.pb$')
[ "$n" -le 3 ] && [ -s "$work/k/checkpoints/best" ] && ok "--keep-checkpoints 2 keeps $n files, and best" \
  || bad "checkpoints: $(ls "$work/k/checkpoints" | tr '\n' ' ')"
for c in "$work/k/checkpoints/best" "$work/k/checkpoints/$(cat "$work/k/checkpoints/latest")"; do
  "$copo" eval --checkpoint "$c" --episodes 1 > "$work/e.log" 2>&1 && ok "eval takes $(basename "$c")" \
    || bad "eval $c: $(tail -1 "$work/e.log")"
done

# CL's best checkpoint comes from the last quarter of its budget, where every agent drives
# (the benchmark's measure leaves out CL's earlier phases: docs/spec.md 3.2).
# Every checkpoint from the second on has a smoothed success here (0 or more), so without the
# rule the first would already be "the best so far".
"$copo" train --env bottleneck --agents 4 --batch-steps 64 --episode-steps 60 --steps 640 \
  --workers 1 --learner-threads 1 --no-picture --algo cl --checkpoint-every 2 \
  --out "$work/cl" > "$work/cl.log" 2>&1 || bad "CL trial: $(tail -2 "$work/cl.log")"
bests=$(grep -o "([0-9]* env steps, the best so far)" "$work/cl/logs/learner.log" | grep -o "^([0-9]*" | tr -d '(')
[ -n "$bests" ] && [ "$(echo "$bests" | sort -n | head -1)" -gt 480 ] && [ -s "$work/cl/checkpoints/best" ] \
  && ok "CL's best checkpoints are all of the last quarter (at env steps $(echo $bests))" \
  || bad "CL's best checkpoints at env steps '$(echo $bests)'"

"$copo" train --help > "$work/h.txt" 2>&1
grep -q "intersection" "$work/h.txt" && grep -q "train_batch_env_steps 1600" "$work/h.txt" \
  && grep -q "sets total_env_steps 1000000)" "$work/h.txt" && grep -q -- "--set" "$work/h.txt" \
  && ok "--help lists the names, the settings each shorthand sets with the schema's defaults, and --set" \
  || bad "help: $(head -5 "$work/h.txt")"
# docs/settings.md is exactly what tools/settings_doc.py makes of `copo settings`: every
# setting, in order, with the default and the range the schema gives it.
doc=$(dirname "$0")/../../docs/settings.md
listed=$(grep -o '^| `[^`]*`' "$doc" | sed 's/^| `//; s/`$//')
[ -n "$listed" ] && [ "$listed" = "$("$copo" settings | cut -f1)" ] \
  && /usr/bin/python3 "$(dirname "$0")/../../tools/settings_doc.py" "$copo" | cmp -s - "$doc" \
  && grep -q '^| `env.horizon` | int32 | `1000` | `1 .. 100000` |' "$doc" \
  && ok "docs/settings.md lists every setting, in order, with its default and range" \
  || bad "docs/settings.md is out of date: /usr/bin/python3 tools/settings_doc.py build/bin/copo > docs/settings.md"
summary
