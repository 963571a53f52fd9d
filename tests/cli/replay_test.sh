#!/usr/bin/env bash
# copo replay on the captured stream in tests/data: the batches it assembles are the live
# learner's (a hash with no BLAS in it, compared everywhere), the update is deterministic
# (two replays, one policy), and under a pinned OpenBLAS kernel it ends with the policy the
# live learner had (per-kernel goldens: Prescott runs on any x86-64, Haswell needs AVX2).
# A broken stream is refused.
set -u
copo="$1"; data="$2"
passed=0; failed=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
golden() { awk -v k="$1" '$1 == k { print $2 }' "$data/copo_bottleneck.goldens"; }
replay() { "$copo" replay "$data/copo_bottleneck.stream" --trial "$data/copo_bottleneck.txtpb"; }
field() { awk -v k="$1" '/policy hash/ { for (i = 1; i < NF; ++i) if ($i == k) print $(i + 2) }' \
            | tr -d ,; }

out=$(replay)
a=$(echo "$out" | field policy); b=$(replay | field policy)
[ -n "$a" ] && [ "$a" = "$b" ] && ok "two replays give one policy ($a)" || bad "replays: '$a' vs '$b'"
got=$(echo "$out" | field batch)
[ "$got" = "$(golden batch)" ] && ok "the assembled batches are the live learner's ($got)" \
  || bad "batch hash $got, the capture's is $(golden batch)"
echo "$out" | grep -q "3 iterations, 192 env steps, 0 fragment messages dropped" \
  && ok "3 iterations of 64 env steps, nothing dropped" || bad "replay summary: $out"

if [ "$(uname -m)" = x86_64 ]; then
  for core in Prescott Haswell; do
    if [ "$core" = Haswell ] && ! grep -qw avx2 /proc/cpuinfo; then
      echo "note: no AVX2 here; the Haswell golden is not compared"; continue
    fi
    h=$(OPENBLAS_CORETYPE=$core replay | field policy)
    [ "$h" = "$(golden "$core")" ] && ok "with OpenBLAS $core the replay ends with its golden policy" \
      || bad "OpenBLAS $core: policy $h, the golden is $(golden "$core")"
  done
else
  echo "note: the policy goldens are for x86-64 OpenBLAS kernels; compared batches only"
fi

tmp=$(mktemp); trap 'rm -f "$tmp"' EXIT
head -c 100000 "$data/copo_bottleneck.stream" > "$tmp"
out=$("$copo" replay "$tmp" --trial "$data/copo_bottleneck.txtpb" 2>&1); rc=$?
[ $rc -eq 8 ] && echo "$out" | grep -q "offset" && ok "a truncated stream is corrupt data (exit 8), naming the offset" \
  || bad "truncated stream: rc=$rc $out"
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
