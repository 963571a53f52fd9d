#!/usr/bin/env bash
# copo replay on the captured stream in tests/data: the update is deterministic (two
# replays, one hash) and reproduces the live learner's policy; a broken stream is refused.
set -u
copo="$1"; data="$2"
passed=0; failed=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
hash_of() { "$copo" replay "$data/copo_bottleneck.stream" --trial "$data/copo_bottleneck.txtpb" \
              | awk '/policy hash/ { print $NF }'; }
a=$(hash_of); b=$(hash_of)
[ -n "$a" ] && [ "$a" = "$b" ] && ok "two replays give one policy ($a)" || bad "replays: '$a' vs '$b'"
want=$(cat "$data/copo_bottleneck.policy_hash")
if [ "$a" = "$want" ]; then
  ok "the replay reproduces the live learner's policy"
elif [ "${OPENBLAS_CORETYPE:-}" = "Haswell" ]; then
  bad "policy $a, the live learner had $want"
else
  echo "note: OpenBLAS core ${OPENBLAS_CORETYPE:-auto} differs from the capture's (Haswell); hash not compared"
fi
tmp=$(mktemp); trap 'rm -f "$tmp"' EXIT
head -c 100000 "$data/copo_bottleneck.stream" > "$tmp"
out=$("$copo" replay "$tmp" --trial "$data/copo_bottleneck.txtpb" 2>&1); rc=$?
[ $rc -ne 0 ] && echo "$out" | grep -q "offset" && ok "a truncated stream is refused naming the offset" \
  || bad "truncated stream: rc=$rc $out"
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
