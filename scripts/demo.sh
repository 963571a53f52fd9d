#!/usr/bin/env bash
# Quick start, the main job: installs what is missing, builds, and drives the Roundabout
# with the heuristic driver; prints the SPEC 3 metrics and writes pictures to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
mkdir -p out
./build/coordinator/copo eval --env roundabout --policy heuristic --episodes 3 --seed 0
./build/coordinator/copo render --env roundabout --policy heuristic --seed 0 \
  --out out/roundabout.png --snapshot out/roundabout_snapshot.png --snapshot-step 300 \
  --video out/roundabout.mp4
