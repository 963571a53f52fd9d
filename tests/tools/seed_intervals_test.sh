#!/usr/bin/env bash
# tools/seed_intervals.py against values computed independently (scipy.stats.t, Welch's
# degrees of freedom): the 95 % intervals that docs/results/README.md reports.
set -u
tool="$1"
passed=0; failed=0
err=$(mktemp); trap 'rm -f "$err"' EXIT
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
out=$(/usr/bin/python3 "$tool" 1 2 3)
# mean 2, s 1, t(0.975, 2) = 4.3027: 2 -+ 2.484
[ "$out" = "A: mean 2.0, 95 % interval [-0.5, 4.5] over 3 seeds" ] && ok "one group" || bad "one group: $out"
out=$(/usr/bin/python3 "$tool" 62.4 57.9 65.2 -- 78.3 71.9 62.5)
grep -q "A: mean 61.8, 95 % interval \[52.7, 71.0\]" <<< "$out" \
  && grep -q "B: mean 70.9, 95 % interval \[51.2, 90.6\]" <<< "$out" \
  && grep -q "B - A: +9.1, 95 % interval \[-7.6, +25.8\] (Welch, 2.8 degrees of freedom)" <<< "$out" \
  && ok "two groups and Welch's interval" || bad "two groups: $out"
/usr/bin/python3 "$tool" 1 > /dev/null 2> "$err"; rc=$?
[ $rc -ne 0 ] && grep -q "give at least 2 values" "$err" && ok "one value refused (exit $rc)" \
  || bad "one value: rc $rc, $(cat "$err")"
/usr/bin/python3 "$tool" 1 x > /dev/null 2> "$err"; rc=$?
[ $rc -ne 0 ] && grep -q "seed_intervals: error" "$err" && ok "a non-number refused" \
  || bad "non-number: rc $rc, $(cat "$err")"
echo "$passed passed, $failed failed"; [ $failed -eq 0 ]
