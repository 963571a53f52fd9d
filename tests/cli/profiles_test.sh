#!/usr/bin/env bash
# Settings profiles (docs/spec.md 2.5) from the command line: `copo train --settings NAME`
# from any working folder, --set over the profile, unknown names refused in one line with
# exit 2, a sweep's `settings:` key, a plain train with the reference settings (the
# defaults), and experiments/intersection_1m.yaml's dry run listing its 6 trials.
set -u
copo="$(realpath "$1")"
. "$(dirname "$0")/lib.sh"
src="$(cd "$(dirname "$0")/../.." && pwd)"
tiny=(--env bottleneck --agents 3 --batch-steps 64 --episode-steps 60 --steps 64 --workers 1
      --learner-threads 1 --no-picture)
param() { grep -E "^ *$2: " "$1/params.txtpb" | head -1 | sed 's/.*: *//'; }

# From a folder without profiles/ or experiments/ in it: the profile is found from the binary.
cd "$work"
"$copo" train "${tiny[@]}" --algo copo --settings reference --out "$work/r" \
  --set env.neighbour_radius_m=25 > "$work/r.log" 2>&1 || bad "reference trial: $(tail -2 "$work/r.log")"
[ "$(param "$work/r" kl_coeff_initial)" = 0.2 ] && [ "$(param "$work/r" lcf_per_sample)" = false ] \
  && [ "$(param "$work/r" neighbours_after_step)" = true ] \
  && ok "--settings reference reaches the trial, from any working folder" \
  || bad "reference params: $(grep -E 'kl_coeff|per_sample|after_step' "$work/r/params.txtpb")"
[ "$(param "$work/r" neighbour_radius_m)" = 25 ] && ok "--set wins over the profile" \
  || bad "radius $(param "$work/r" neighbour_radius_m), want 25"
"$copo" train "${tiny[@]}" --algo ipo_neighbour --settings reference --out "$work/n" > "$work/n.log" 2>&1 \
  && [ "$(param "$work/n" neighbour_ablation_reference)" = true ] \
  && ok "ablation (c) trains with the reference reward" || bad "ipo_neighbour: $(tail -2 "$work/n.log")"
"$copo" train "${tiny[@]}" --algo copo --settings paper --out "$work/p" > "$work/p.log" 2>&1 \
  && [ "$(param "$work/p" kl_coeff_initial)" = 1 ] && [ "$(param "$work/p" neighbour_radius_m)" = 10 ] \
  && [ "$(param "$work/p" lcf_sigma_scaled)" = true ] \
  && ok "--settings paper reaches the trial" || bad "paper: $(tail -2 "$work/p.log")"
# No profile: the reference settings are the defaults.
"$copo" train "${tiny[@]}" --algo copo --out "$work/d" > "$work/d.log" 2>&1 \
  && [ "$(param "$work/d" kl_coeff_initial)" = 0.2 ] && [ "$(param "$work/d" neighbour_radius_m)" = 40 ] \
  && [ "$(param "$work/d" lcf_per_sample)" = false ] && [ "$(param "$work/d" lcf_sigma_scaled)" = false ] \
  && ok "a plain copo train trains with the reference settings" || bad "defaults: $(tail -2 "$work/d.log")"

out=$("$copo" train "${tiny[@]}" --settings referenc --out "$work/never" 2>&1); rc=$?
[ $rc -eq 2 ] && [ "$(echo "$out" | grep -c .)" -eq 1 ] \
  && echo "$out" | grep -q "unknown settings profile 'referenc' (valid: paper, reference)" \
  && [ ! -e "$work/never/params.txtpb" ] && ok "an unknown profile: one line naming the valid ones, exit 2" \
  || bad "unknown profile: rc=$rc $out"

cat > "$work/s.yaml" << 'YAML'
algorithms: [ipo]
scenarios: [bottleneck]
seeds: [0]
steps: 64
out: s
settings: nope
YAML
out=$("$copo" sweep "$work/s.yaml" --dry-run 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "settings: unknown settings profile 'nope'" \
  && ok "a sweep's unknown settings profile is refused at --dry-run" || bad "sweep settings: rc=$rc $out"

# From a copy of experiments/: the dry runs read no trial of the checkout's results folder.
mkdir -p "$work/tree" && cp -r "$src/experiments" "$work/tree/" && cd "$work/tree"
out=$("$copo" experiment intersection_1m --profile reference --dry-run 2>&1); rc=$?
n=$(echo "$out" | grep -c " steps, 2 workers -> .*intersection-1m-reference/.*(settings reference)$")
[ $rc -eq 0 ] && [ "$n" -eq 6 ] && ok "intersection_1m reference: 6 trials with the reference settings" \
  || bad "intersection_1m: rc=$rc n=$n $out"
echo "$out" | grep -q "settings reference: the defaults" \
  && ok "the dry run says the reference profile is the defaults" || bad "differences: $out"
for a in ipo copo; do for s in 0 1 2; do
  echo "$out" | grep -q "intersection/$a/$s .* 1000000 steps" || bad "missing intersection/$a/$s"
done; done
out=$("$copo" experiment intersection_1m --profile paper --dry-run 2>&1)
echo "$out" | grep -q "settings paper: env.neighbour_radius_m=10, env.neighbours_after_step=false, algorithm.kl_coeff_initial=1, algorithm.lcf_per_sample=true, algorithm.lcf_sigma_scaled=true, .*train_batch_env_steps=1024" \
  && [ "$(echo "$out" | grep -c "intersection-1m-paper/.*(settings paper)$")" -eq 6 ] \
  && ok "intersection_1m paper: 6 trials, and what the paper profile changes" || bad "paper dry run: $out"
summary
