# Shared by the trial tests in tests/cli (sourced after `copo=...` is set): a work folder
# removed on exit with whatever still runs in it, the ok / bad tally, and the ways to
# compare two trials.
work=$(mktemp -d)
trap 'pkill -KILL -f "$work" 2>/dev/null; rm -rf "$work"' EXIT
passed=0; failed=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
summary() { echo "$passed passed, $failed failed"; [ $failed -eq 0 ]; }
rows() { tail -n +2 "$1/progress.csv" 2>/dev/null | grep -c .; }
wait_rows() {  # wait_rows DIR N: until progress.csv has N rows (at most 60 s)
  for _ in $(seq 600); do [ "$(rows "$1")" -ge "$2" ] && return 0; sleep 0.1; done
  return 1
}
# progress.csv without the columns that depend on timing or on message counts.
steady() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) skip[i] = ($i ~ /^(time_s|env_steps_per_s|stale_fragments|dropped_messages|sample_s|learn_s|transport_s|time_total_s|time_this_iter_s|timestamp|experiment_id)$/) }
           { line = ""; for (i = 1; i <= NF; i++) if (!skip[i]) line = line $i ","; print line }' \
    "$1/progress.csv"
}
# endpoint DIR KEY: a learner's endpoint from its learner.endpoints file.
endpoint() { awk -v k="$2" '$1 == k { print $2 }' "$1/learner.endpoints" 2>/dev/null; }
# worker_pid DIR N: the pid of worker N of the trial in DIR.
worker_pid() { pgrep -f "copo-worker --trial $1/params.txtpb.* --index $2\$" | head -1; }
# The trained policy of a results folder, as the .npz export writes it.
policy() { "$copo" export --checkpoint "$1" --npz "$1.npz" > /dev/null 2>&1 && md5sum < "$1.npz"; }
