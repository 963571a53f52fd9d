#!/usr/bin/env bash
# One tiny experiment end to end (train, test, tables, figures), then a second run that
# trains and tests nothing, and the paper's pictures of the trained population:
# copo render --checkpoint with the 25-past / 25-future view and an MP4.
set -u
copo="$1"
work=$(mktemp -d)
trap 'pkill -f "$work" 2>/dev/null; rm -rf "$work"' EXIT
passed=0; failed=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
is_png() { [ "$(head -c 8 "$1" 2>/dev/null | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ]; }

cat > "$work/tiny.yaml" <<'YAML'
title: "Tiny"
episodes: 2
tests:
  - {}
  - {agents: 4}
  - {heuristic_fraction: 0.5}
  - {checkpoint: best}
profiles:
  reduced:
    algorithms: [ipo, copo]
    scenarios: [parkinglot]
    seeds: [0]
    steps: 512
    workers: 1
    batch_steps: 256
    episode_steps: 100
    checkpoint_every: 1
    learner_threads: 1
    out: results
YAML
out="$work/results"
if "$copo" experiment "$work/tiny.yaml" > "$work/run.log" 2>&1; then ok "the experiment runs"
else bad "experiment: $(tail -5 "$work/run.log")"; fi
for a in ipo copo; do
  t="$out/parkinglot/$a/seed_0"
  [ -s "$t/progress.csv" ] && ok "$a trained" || bad "$a: no progress.csv"
  for test in default agents=4 heuristic_fraction=0.5 checkpoint=best; do
    [ -s "$t/eval/$test.json" ] && [ "$(tail -n +2 "$t/eval/$test.csv" | grep -c .)" -eq 4 ] \
      && ok "$a tested: $test (2 episodes, mean, std)" || bad "$a $test results"
  done
  grep -q '"test":"agents=4"' "$t/eval/agents=4.json" && ok "$a: the test is named in its result" \
    || bad "$a agents=4 label"
  grep -q "\"policy\":\"checkpoint [^\"]*/checkpoints/best\",\"test\":\"checkpoint=best\"" \
    "$t/eval/checkpoint=best.json" && ok "$a: checkpoint=best tested checkpoints/best" \
    || bad "$a checkpoint=best: $(head -c 300 "$t/eval/checkpoint=best.json")"
  # checkpoints/best is the checkpoint (one per iteration here) of the highest
  # success_rate_smoothed, the latest of equals (measure M3's population, docs/spec.md 3.2).
  /usr/bin/python3 - "$t" <<'PY' && ok "$a: checkpoints/best has the highest smoothed training success" \
    || bad "$a: checkpoints/best is not the checkpoint of the highest success_rate_smoothed"
import csv, sys
t = sys.argv[1]
rows = [r for r in csv.DictReader(open(t + "/progress.csv")) if r["success_rate_smoothed"]]
best = int(open(t + "/checkpoints/best").read().strip().split("_")[1].split(".")[0])
top = max(float(r["success_rate_smoothed"]) for r in rows)
want = max(int(r["iteration"]) for r in rows if float(r["success_rate_smoothed"]) == top)
sys.exit(0 if rows and best == want else 1)
PY
done
# With half the vehicles heuristic, exactly the other half counts as learned (ids 0..n-1
# hand agent k to the heuristic when floor((k + 1) / 2) > floor(k / 2)).
/usr/bin/python3 - "$out/parkinglot/copo/seed_0/eval/heuristic_fraction=0.5.json" <<'PY' \
  && ok "heuristic_fraction=0.5: the learned half of every episode is scored apart" || bad "learned share"
import json, sys
eps = json.load(open(sys.argv[1]))["episodes"]
sys.exit(0 if eps and all(e["learned_agents"] == e["agents"] - e["agents"] // 2 for e in eps) else 1)
PY
[ -s "$out/report_tiny.md" ] && grep -q "^| copo | " "$out/report_tiny.md" && ok "report written" \
  || bad "report: $(cat "$out/report_tiny.md" 2>/dev/null | head)"
for f in learning_curves radar varying_agents generalisation; do
  is_png "$out/figures_tiny/$f.png" && ok "figure $f.png" || bad "figure $f.png"
done

# A second run finds everything done.
"$copo" experiment "$work/tiny.yaml" > "$work/run2.log" 2>&1
[ "$(grep -c "already done" "$work/run2.log")" -eq 2 ] && [ "$(grep -c "tested already" "$work/run2.log")" -eq 8 ] \
  && ok "a second run trains and tests nothing" || bad "second run: $(cat "$work/run2.log")"

# An archived trial (finished, its checkpoints removed, its tests kept) keeps its results;
# the report is made again from them.
cp -r "$out/parkinglot/ipo/seed_0" "$work/ipo_kept"
rm -rf "$out/parkinglot/ipo/seed_0/checkpoints"
"$copo" experiment "$work/tiny.yaml" > "$work/run3.log" 2>&1 \
  && [ "$(grep -c "tested already" "$work/run3.log")" -eq 8 ] && grep -q "^| ipo | " "$out/report_tiny.md" \
  && ok "an archived trial keeps its tests" || bad "archived trial: $(cat "$work/run3.log")"
rm -rf "$out/parkinglot/ipo/seed_0" && mv "$work/ipo_kept" "$out/parkinglot/ipo/seed_0"

# Trials trained otherwise than the experiment asks are refused, naming the trial and the
# setting, before anything is trained or tested: another setting in the profile, and a
# trial stored before a rule of today's world existed (its params.txtpb lacks the field, so
# it ran the rule's stored_default).
sed 's/    out: results/    set: {env.success_before_failure: false}\n    out: results/' \
  "$work/tiny.yaml" > "$work/tiny_other.yaml"
"$copo" experiment "$work/tiny_other.yaml" > "$work/run4.log" 2>&1; rc=$?
[ $rc -ne 0 ] && grep -q "trial parkinglot/ipo/0 in .* was trained with env.success_before_failure other than" "$work/run4.log" \
  && ! grep -q "success rate" "$work/run4.log" \
  && ok "a trial of other settings is refused, naming it and the setting" || bad "other settings: rc=$rc $(cat "$work/run4.log")"
params="$out/parkinglot/copo/seed_0/params.txtpb"
cp "$params" "$work/params_kept"
grep -v "freeze_on_contact" "$work/params_kept" > "$params"
"$copo" experiment "$work/tiny.yaml" > "$work/run5.log" 2>&1; rc=$?
[ $rc -ne 0 ] && grep -q "trial parkinglot/copo/0 in .* was trained with env.freeze_on_contact other than" "$work/run5.log" \
  && ok "a trial of an older world is refused, naming the rule" || bad "older world: rc=$rc $(cat "$work/run5.log")"
cp "$work/params_kept" "$params"

# The trained population's pictures.
t="$out/parkinglot/copo/seed_0"
if "$copo" render --checkpoint "$t" --seed 3 --max-steps 120 --out "$work/traj.png" \
     --snapshot "$work/snap.png" --snapshot-step 60 --video "$work/ep.mp4" > "$work/render.log" 2>&1; then
  is_png "$work/traj.png" && ok "render --checkpoint: trajectories PNG" || bad "trajectories PNG"
  is_png "$work/snap.png" && ok "render --checkpoint: 25-past / 25-future PNG" || bad "snapshot PNG"
  [ "$(head -c 8 "$work/ep.mp4" | tail -c 4)" = "ftyp" ] && [ "$(stat -c %s "$work/ep.mp4")" -gt 1000 ] \
    && ok "render --checkpoint: MP4" || bad "MP4"
else
  bad "render: $(tail -3 "$work/render.log")"
fi
# copo eval --csv of the same population.
"$copo" eval --checkpoint "$t" --episodes 2 --csv "$work/e.csv" > /dev/null 2>&1 \
  && [ "$(sed -n 4p "$work/e.csv" | cut -d, -f1)" = "mean" ] && ok "eval --csv" || bad "eval --csv"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
