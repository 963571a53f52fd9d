#!/usr/bin/env bash
# Quick start, the main job: installs what is missing, builds, and trains CoPO on the
# Intersection for a short while (2 rollout workers and a learner on this box), leaving a
# results folder with progress.csv, checkpoints, a picture of the trained population, its
# learning curves and a short test. Then, so that the newcomer sees what training gives, it
# tests and draws in the same way a population shipped with copo that was trained for 1M env
# steps on the same scenario, and prints both successes side by side.
#   COPO_DEMO_STEPS=N            the short run's budget in env steps (32000: 20 batches)
#   COPO_DEMO_TRAINED=FILE.npz   the 1M-step Intersection population (docs/results/...)
#   COPO_DEMO_NO_BUILD=1 COPO_BIN=DIR COPO_DEMO_OUT=DIR   use built binaries, results in DIR
#                                (tests/cli/demo_test.sh runs the demo so)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${COPO_DEMO_NO_BUILD:-0}" != 1 ]; then
  bash scripts/install_deps.sh
  bash scripts/build.sh
fi
copo="${COPO_BIN:-./build/bin}/copo"
steps="${COPO_DEMO_STEPS:-32000}"
# CoPO seed 1 of the three 1M-step trials with the CoPO repository's settings: the seed
# whose final population is nearest the three seeds' mean (docs/results/README.md).
trained="${COPO_DEMO_TRAINED:-docs/results/2026-12-15-intersection-1m-reference/copo_seed1.npz}"
episodes=5
[ -f "$trained" ] || { echo "demo: error: no trained population at $trained" >&2; exit 4; }
out="${COPO_DEMO_OUT:-results}/quickstart-$(date +%Y%m%d-%H%M%S)"
"$copo" train --env intersection --algo copo --steps "$steps" --workers 2 --out "$out"
# The learning curve and the LCF over training (matplotlib), and 5 test episodes.
"$copo" plot "$out"
"$copo" eval --checkpoint "$out" --episodes "$episodes" --csv "$out/eval.csv" | tail -2

# The shipped population, tested on the same episode seeds and drawn on the episode of
# trajectories.png (seed 1000000). Each agent draws its LCF from the population's learned
# distribution, as the short run's test does (a copo export carries its mean and std).
# An IPO population (COPO_DEMO_TRAINED) has no LCF.
lcf=() algo=IPO
std=$(/usr/bin/python3 -c 'import sys, numpy
z = numpy.load(sys.argv[1])
print(float(z["copo/lcf_std"]) if "copo/lcf_std" in z.files else "")' "$trained")
[ -n "$std" ] && lcf=(--lcf-std "$std") algo=CoPO
"$copo" eval --env intersection --policy-npz "$trained" "${lcf[@]}" \
  --episodes "$episodes" --csv "$out/eval_trained_1m.csv" | tail -2
"$copo" render --env intersection --policy-npz "$trained" "${lcf[@]}" --seed 1000000 \
  --out "$out/trained_1m.png"

success() {  # "mean +- std %" of an eval CSV's success_rate column
  awk -F, '$1 == "mean" { m = $3 } $1 == "std" { s = $3 }
    END { if (m == "") exit 1; printf "%5.1f +- %4.1f %%", 100 * m, 100 * s }' "$1"
}
echo
echo "success over $episodes test episodes (mean +- std over episodes):"
echo "  $(success "$out/eval.csv")  this run: CoPO after $steps env steps, a few minutes here" \
  "(trajectories.png)"
echo "  $(success "$out/eval_trained_1m.csv")  shipped: $algo after 1,000,000 env steps, about" \
  "$([ $algo = CoPO ] && echo 50 || echo 25) min on a 2-core machine ($trained; trained_1m.png)"
echo "results in $out: params.txtpb, progress.csv, result.json, checkpoints/, logs/,"
echo "  trajectories.png, learning_curves.png, lcf.png, entropy.png, radar.png, eval.csv,"
echo "  trained_1m.png, eval_trained_1m.csv"
