#!/usr/bin/env bash
# Applies each of four single-line slips to the LCF step (learner/algorithm.cc), one at a
# time, in a scratch copy of the source tree, and runs the learner tests that are not golden
# hashes: every slip must make one fail. Usage: bash tools/lcf_mutations.sh [SCRATCH_DIR]
# (about 1 min of build per slip on 2 cores).
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
scratch="${1:-$(mktemp -d)}"
mkdir -p "$scratch/src"
tar -C "$src" --exclude='./build*' --exclude=./results --exclude=./.git -cf - . | tar -C "$scratch/src" -xf -
cmake -S "$scratch/src" -B "$scratch/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
file="$scratch/src/learner/algorithm.cc"
cp "$file" "$scratch/algorithm.cc.orig"
# name|text in the code|the slip
slips=(
  "estimators swapped at the call site|lcf_form{config_.lcf_per_sample(),|lcf_form{!config_.lcf_per_sample(),"
  "updated and old policies swapped|MetaGradient meta(policy_, old_policy,|MetaGradient meta(old_policy, policy_,"
  "A_G not standardised|  Standardize(&a_global);|  (void)a_global;"
  "descent on sigma|static_cast<float>(-lo.d_q)}|static_cast<float>(lo.d_q)}"
)
status=0
for s in "${slips[@]}"; do
  IFS='|' read -r name from to <<<"$s"
  cp "$scratch/algorithm.cc.orig" "$file"
  grep -qF "$from" "$file" || { echo "$name: the line is gone from learner/algorithm.cc"; status=1; continue; }
  sed -i "s|$(printf '%s' "$from" | sed 's/[][\.*^$|]/\\&/g')|$to|" "$file"
  cmake --build "$scratch/build" -j "$(nproc)" --target learner_test >/dev/null
  failed=$({ "$scratch/build/bin/learner_test" 2>/dev/null || true; } |
           sed -n 's/^\[  FAILED  \] \([^ ,]*\.[^ ,]*\).*/\1/p' | sort -u)
  if [ -n "$failed" ]; then echo "caught: $name, by $(echo "$failed" | wc -l) test(s): $(echo $failed)"
  else echo "MISSED: $name"; status=1; fi
done
cp "$scratch/algorithm.cc.orig" "$file"
exit $status
