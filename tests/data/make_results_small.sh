#!/usr/bin/env bash
# Makes tests/data/results_small: a tiny real experiment (IPO and CoPO on the Intersection,
# 2 seeds, 3072 env steps, every kind of test), kept without checkpoints and logs so that
# copo plot can be tested without training. Run from the repository root after a build:
#   bash tests/data/make_results_small.sh build/bin/copo
set -eu
copo="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/small.yaml" <<'YAML'
title: "results_small"
episodes: 2
tests:
  - {}
  - {agents: 10}
  - {agents: 20}
  - {heuristic_fraction: 0.25}
  - {heuristic_fraction: 0.5}
  - {lcf: 0}
  - {lcf: 45}
  - {lcf: 90}
profiles:
  reduced:
    algorithms: [ipo, copo]
    scenarios: [intersection]
    seeds: [0, 1]
    steps: 3072
    workers: 1
    batch_steps: 256
    episode_steps: 300
    checkpoint_every: 4
    learner_threads: 1
    out: results_small
YAML
"$copo" experiment "$work/small.yaml"
dest=tests/data/results_small
rm -rf "$dest"
mkdir -p "$dest"
for t in "$work"/results_small/*/*/seed_*; do
  rel=${t#"$work"/results_small/}
  mkdir -p "$dest/$rel/eval"
  cp "$t/progress.csv" "$t/params.txtpb" "$t/params.json" "$dest/$rel/"
  cp "$t"/eval/*.json "$dest/$rel/eval/"
done
sed -i 's#^out_dir: .*#out_dir: "results_small"#' "$dest"/*/*/seed_*/params.txtpb
sed -i 's#^ "out_dir": .*# "out_dir": "results_small",#' "$dest"/*/*/seed_*/params.json
sed -i "s#$work/##g" "$dest"/*/*/seed_*/eval/*.json
find "$dest" -type f | sort
