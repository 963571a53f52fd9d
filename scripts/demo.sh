#!/usr/bin/env bash
# Quick start, the main job: installs what is missing, builds, and trains CoPO on the
# Intersection for a short while (2 rollout workers and a learner on this box), leaving a
# results folder with progress.csv, checkpoints and a picture of the trained population.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
out="results/quickstart-$(date +%Y%m%d-%H%M%S)"
./build/bin/copo train --env intersection --algo copo --steps "${COPO_DEMO_STEPS:-30720}" \
  --workers 2 --out "$out"
echo "results in $out: params.txtpb, progress.csv, result.json, checkpoints/, logs/, trajectories.png"
