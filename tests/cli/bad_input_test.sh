#!/usr/bin/env bash
# Bad input to the copo command: one clear line on stderr naming the problem, non-zero exit.
set -u
copo="$1"
failures=0
passes=0
expect_error() {  # expect_error PATTERN ARGS...
  local pattern="$1"; shift
  local err rc
  err=$("$copo" "$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -eq 0 ]; then
    echo "FAIL: copo $* exited 0"; failures=$((failures + 1)); return
  fi
  if [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ]; then
    echo "FAIL: copo $* printed more than one line: $err"; failures=$((failures + 1)); return
  fi
  if ! printf '%s' "$err" | grep -q -- "$pattern"; then
    echo "FAIL: copo $* said '$err', expected /$pattern/"; failures=$((failures + 1)); return
  fi
  echo "ok: copo $* -> $err"
  passes=$((passes + 1))
}
expect_error "valid: bottleneck, intersection, parkinglot, roundabout, tollgate" \
  eval --env highway --policy heuristic
expect_error "valid: heuristic, random" eval --env roundabout --policy smart
expect_error "spawn capacity 48" eval --env roundabout --policy random --agents 49
expect_error "spawn capacity 11" eval --env parkinglot --policy random --agents 12
expect_error "num_agents = -4 is out of range; allowed: 1 .. 48" \
  eval --env roundabout --policy random --agents -4
expect_error "episodes" eval --env roundabout --policy random --episodes 0
expect_error "valid: bottleneck" bench sim --env moon --steps 10
expect_error "valid: heuristic, random" render --env tollgate --policy nobody --out /tmp/x.png
expect_error "need --checkpoint" eval --env roundabout --policy random --lcf 30
expect_error "heuristic-fraction must be in \[0, 1\]" eval --env roundabout --policy random --heuristic-fraction 2
expect_error "give --policy" eval --env roundabout
expect_error "no checkpoint in /nonexistent" eval --checkpoint /nonexistent
# Good input still works, and --json prints JSON lines.
out=$("$copo" eval --env bottleneck --policy random --episodes 1 --agents 3 --json) || {
  echo "FAIL: a good eval failed"; failures=$((failures + 1)); }
printf '%s\n' "$out" | tail -n 1 | grep -q '"summary":true' || {
  echo "FAIL: no JSON summary line"; failures=$((failures + 1)); }
[ $failures -eq 0 ] && passes=$((passes + 1))
echo "$passes passed, $failures failed"
[ $failures -eq 0 ]
