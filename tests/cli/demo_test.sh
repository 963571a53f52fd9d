#!/usr/bin/env bash
# The quick start's scripts/demo.sh after its install and build steps, with a shorter
# training run: the results folder it promises, the shipped 1M-step population tested and
# drawn beside the short run, and both successes printed, the trained one far above.
set -u
copo="$1"
demo="$2"
source "$(dirname "$0")/lib.sh"
run_demo() {  # run_demo LOG [VAR=VALUE ...]: the demo on the built binaries, results in $work
  local log="$1"; shift
  env COPO_DEMO_NO_BUILD=1 COPO_BIN="$(dirname "$copo")" COPO_DEMO_OUT="$work/out" \
    COPO_DEMO_STEPS=2048 "$@" bash "$demo" > "$log" 2>&1
}
is_png() { [ "$(head -c 8 "$1" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; }

# 1. Bad input first: a missing population is refused before anything trains.
run_demo "$work/bad.log" COPO_DEMO_TRAINED="$work/none.npz"
rc=$?
if [ $rc -ne 0 ] && grep -q "demo: error: no trained population at $work/none.npz" "$work/bad.log" \
   && [ ! -e "$work/out" ]; then
  ok "a missing trained population: exit $rc, one line, nothing written"
else
  bad "missing population: rc $rc, $(tail -2 "$work/bad.log"), out: $(ls "$work/out" 2>&1)"
fi

# 2. The demo end to end.
if run_demo "$work/demo.log"; then ok "the demo completes"; else bad "demo: $(tail -5 "$work/demo.log")"; fi
out=$(ls -d "$work"/out/quickstart-* 2>/dev/null | head -1)
for f in params.txtpb progress.csv result.json eval.csv eval_trained_1m.csv; do
  [ -s "$out/$f" ] && ok "$f written" || bad "no $f in '$out'"
done
for f in trajectories.png learning_curves.png lcf.png radar.png trained_1m.png; do
  is_png "$out/$f" && ok "$f is a PNG" || bad "$f is missing or not a PNG"
done
# trained_1m.png is the shipped population's episode, not a copy of the short run's.
cmp -s "$out/trajectories.png" "$out/trained_1m.png" && bad "trained_1m.png equals trajectories.png" \
  || ok "trained_1m.png is its own picture"

# 3. Both successes, side by side, each saying what it is; the shipped one far above.
short=$(grep "this run: CoPO after 2048 env steps" "$work/demo.log" | awk '{print $1}')
trained=$(grep "shipped: CoPO after 1,000,000 env steps" "$work/demo.log" | awk '{print $1}')
[ -n "$short" ] && ok "the short run's success is printed ($short %)" || bad "no short-run line"
[ -n "$trained" ] && ok "the shipped population's success is printed ($trained %)" \
  || bad "no shipped-population line"
# They are the CSVs' means, not numbers of the script's own.
csv_mean() { awk -F, '$1 == "mean" { printf "%.1f", 100 * $3 }' "$1"; }
[ "$short" = "$(csv_mean "$out/eval.csv")" ] && [ "$trained" = "$(csv_mean "$out/eval_trained_1m.csv")" ] \
  && ok "the printed successes are those of eval.csv and eval_trained_1m.csv" \
  || bad "printed $short / $trained, CSVs $(csv_mean "$out/eval.csv") / $(csv_mean "$out/eval_trained_1m.csv")"
# A trained population, not a barely trained one: about 70 % (docs/results/README.md).
awk -v t="${trained:-0}" -v s="${short:-100}" 'BEGIN { exit !(t >= 50 && t > s + 30) }' \
  && ok "the shipped population succeeds far more ($trained %) than the short run ($short %)" \
  || bad "shipped $trained %, short run $short %"
# Tested as it trained: MetaDrive 0.2.5's world (its trial's, params.txtpb beside it) and
# each agent's LCF drawn from the learned N(mean, std) the file carries: the same episodes as
# an explicit eval so (the trajectory hash covers every agent's every step).
npz="$(dirname "$demo")/../docs/results/2026-12-15-intersection-1m-reference/copo_seed1.npz"
std=$(/usr/bin/python3 -c 'import sys, numpy; print(float(numpy.load(sys.argv[1])["copo/lcf_std"]))' "$npz")
want=$("$copo" eval --env intersection --policy-npz "$npz" --world metadrive --lcf-std "$std" \
  --episodes 5 | grep "over 5 episodes" | grep -o 'hash [0-9a-f]*')
got=$(grep "npz .*copo_seed1.npz / default over 5 episodes" "$work/demo.log" | grep -o 'hash [0-9a-f]*')
[ -n "$want" ] && [ "$got" = "$want" ] \
  && ok "tested in its training world with its learned LCF distribution ($got)" \
  || bad "demo's test '$got', explicit world and LCF '$want'"
[ "$(grep -c '^[0-9]' "$out/eval_trained_1m.csv")" -eq 5 ] && ok "5 test episodes of the shipped population" \
  || bad "eval_trained_1m.csv has $(grep -c '^[0-9]' "$out/eval_trained_1m.csv") episodes"
summary
