#!/usr/bin/env bash
# The worker-silence limit (worker_silence_limit_s, docs/settings.md): the learner logs a
# worker it has heard nothing from for that long as lost, and its return. A worker frozen
# for 5 s is lost under a 2 s limit and not under the default 15 s; a limit outside its
# range is refused before anything is written.
set -u
copo="$1"
. "$(dirname "$0")/lib.sh"
common=(--env bottleneck --agents 5 --batch-steps 256 --episode-steps 100 --workers 2
        --learner-threads 1 --no-picture --algo ipo --steps 2048)

# freeze DIR: train in DIR (with the extra settings after it), stop worker 0 for 5 s once the
# trial has made 2 iterations, then let the trial end. Sets rc and frozen.
freeze() {
  local dir="$1"; shift
  "$copo" train "${common[@]}" "$@" --out "$dir" > "$dir.log" 2>&1 &
  local run=$!
  frozen=""
  if wait_rows "$dir" 2; then
    frozen=$(worker_pid "$dir" 0)
    [ -n "$frozen" ] && kill -STOP "$frozen" && sleep 5 && kill -CONT "$frozen"
  fi
  wait $run; rc=$?
}

freeze "$work/short" --set worker_silence_limit_s=2
L="$work/short/logs/learner.log"
[ $rc -eq 0 ] && [ -n "$frozen" ] && ok "a trial with a worker frozen for 5 s ends: exit 0" \
  || bad "short limit: exit $rc, frozen '$frozen': $(tail -3 "$work/short.log")"
grep -q 'worker_silence_limit_s: 2$' "$work/short/params.txtpb" \
  && ok "the limit is a setting of the trial (params.txtpb)" \
  || bad "params.txtpb: $(grep silence "$work/short/params.txtpb")"
grep -q '\[warning\] worker-0 lost: nothing heard from it for 2 s$' "$L" \
  && grep -qE '\[info\] worker-0 is back after [2-9] s of silence' "$L" \
  && ok "under a 2 s limit the frozen worker is logged lost, and back when it speaks" \
  || bad "2 s limit: $(grep 'worker-0' "$L" | grep -v arrived | head -3)"

freeze "$work/default"
L="$work/default/logs/learner.log"
[ $rc -eq 0 ] && [ -n "$frozen" ] && ! grep -q 'worker-0 lost' "$L" \
  && grep -q 'worker_silence_limit_s: 15$' "$work/default/params.txtpb" \
  && ok "under the default 15 s the same 5 s freeze is no loss" \
  || bad "default limit: exit $rc, frozen '$frozen': $(grep 'worker-0' "$L" | grep -v arrived | head -2)"

out=$("$copo" train "${common[@]}" --set worker_silence_limit_s=1 --out "$work/x" 2>&1); rc=$?
[ $rc -eq 2 ] && [ "$out" = "copo: error: worker_silence_limit_s = 1 is out of range 2 .. 86400" ] \
  && [ ! -e "$work/x" ] && ok "a limit below 2 s is refused in one line: $out" \
  || bad "limit 1: exit $rc: $out"
summary
