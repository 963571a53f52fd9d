#!/usr/bin/env bash
# Quick start, the main job: installs what is missing, builds, and trains CoPO on the
# Intersection for a short while (2 rollout workers and a learner on this box), leaving a
# results folder with progress.csv, checkpoints, a picture of the trained population, its
# learning curves and a short test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
out="results/quickstart-$(date +%Y%m%d-%H%M%S)"
./build/bin/copo train --env intersection --algo copo --steps "${COPO_DEMO_STEPS:-30720}" \
  --workers 2 --out "$out"
# The learning curve and the LCF over training (matplotlib), and 5 test episodes.
./build/bin/copo plot "$out"
./build/bin/copo eval --checkpoint "$out" --episodes 5 --csv "$out/eval.csv" | tail -2
echo "results in $out: params.txtpb, progress.csv, result.json, checkpoints/, logs/,"
echo "  trajectories.png, learning_curves.png, lcf.png, radar.png, eval.csv"
