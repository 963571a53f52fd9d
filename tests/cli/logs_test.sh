#!/usr/bin/env bash
# The logs of a trial (docs/usage.md, "Logs"), read as an operator reads them after a tiny
# trial whose worker 1 is killed mid-run, while strangers knock at the learner:
#   - every line of logs/copo.log, learner.log and worker_N.log has its time, role and level;
#   - the learner logs its settings, endpoints, each worker's arrival, the killed worker's
#     loss and return, the rollback, every checkpoint and one line per iteration; at warn
#     the CURVE refusal of a stranger's key, the dropped frames and a foreign hello, each
#     with its reason and a running count, rate-limited;
#   - the workers log their connect, their weights versions, and the restart shows as a
#     second start of worker 1; the supervisor logs the restart;
#   - nothing is logged twice (the children's .stderr holds no log line);
#   - --log-level / COPO_LOG_LEVEL set the level, and an unknown level is refused in one line.
set -u
copo="$1"
bin=$(dirname "$copo")
py=/usr/bin/python3
peer="$(dirname "$0")/peer.py"
. "$(dirname "$0")/lib.sh"
common=(--env bottleneck --agents 5 --batch-steps 256 --episode-steps 100 --workers 2
        --learner-threads 1 --no-picture --algo ipo)
line='^\[[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}\.[0-9]{3}Z\] \[(copo|learner|worker-[0-9]+)\] \[(trace|debug|info|warning|error)\] .'

a="$work/a"
# Checkpoints only at 0 and at the end: the killed worker's return always sends the trial
# back (to iteration 0), wherever it was.
"$copo" train "${common[@]}" --steps 6144 --checkpoint-every 1000 --out "$a" > "$work/a.log" 2>&1 &
run=$!
wait_rows "$a" 3
killed=$(worker_pid "$a" 1)
[ -n "$killed" ] && kill -KILL "$killed"
# Once the restarted worker 1 has sent the trial back, worker 0 is frozen for 16 s: the
# learner hears nothing from it and calls it lost; the trial waits for it meanwhile.
for _ in $(seq 100); do grep -q 'rollback 1$' "$a/logs/learner.log" && break; sleep 0.1; done
frozen=$(worker_pid "$a" 0)
kill -STOP "$frozen"
frozen_at=$(date +%s.%N)
# A stranger with a key of its own (and the learner's public key), the run's own worker
# key sending noise, and a hello of another scenario.
"$copo" keygen --out "$work/stranger" > /dev/null && cp "$a/keys/learner.pub" "$work/stranger/"
$py "$peer" "$work/stranger" "$(endpoint "$a" fragments)" hello worker-7 3 0.2 96 bottleneck
$py "$peer" "$a/keys" "$(endpoint "$a" fragments)" noise
$py "$peer" "$a/keys" "$(endpoint "$a" fragments)" hello worker-8 3 0.1 96 roundabout
sleep "$(awk -v a="$frozen_at" -v b="$(date +%s.%N)" 'BEGIN { d = 16.5 - (b - a); print (d > 0 ? d : 0) }')"
kill -CONT "$frozen"
wait $run; rc=$?
[ $rc -eq 0 ] && ok "the trial with a killed worker ends: exit 0" \
  || bad "trial: exit $rc: $(tail -3 "$work/a.log")"
L="$a/logs/learner.log"

for f in copo learner worker_0 worker_1; do
  n=$(grep -c . "$a/logs/$f.log" 2>/dev/null)
  odd=$(grep -cvE "$line" "$a/logs/$f.log" 2>/dev/null)
  [ "${n:-0}" -gt 0 ] && [ "$odd" = 0 ] && ok "logs/$f.log: $n lines, each with time, role and level" \
    || bad "logs/$f.log: $n lines, $odd without time, role, level: $(grep -vE "$line" "$a/logs/$f.log" | head -2)"
done
grep -q '\] \[learner\] \[info\] settings: ipo on bottleneck, 5 agents, 6144 env steps in batches of 256' "$L" \
  && ok "the learner logs its settings" || bad "no settings line: $(head -3 "$L")"
grep -qE '\[info\] copo-learner: ipo on bottleneck, starting; fragments at tcp://127\.0\.0\.1:[0-9]+, weights at tcp://127\.0\.0\.1:[0-9]+ \(CURVE\); OpenBLAS core [A-Za-z0-9]+$' "$L" \
  && ok "and its endpoints and OpenBLAS kernel" || bad "no endpoints line: $(grep -m1 fragments "$L")"
grep -q '\[info\] worker-0 arrived' "$L" && grep -q '\[info\] worker-1 arrived' "$L" \
  && ok "each worker's arrival" || bad "arrivals: $(grep arrived "$L")"
grep -qE "\[info\] worker-1 lost: its process \(pid $killed\) is gone; it is back as pid [0-9]+" "$L" \
  && ok "the killed worker's loss (pid $killed) and its return" || bad "loss: $(grep -E 'lost|back' "$L" | head -3)"
grep -q '\[warning\] worker-0 lost: nothing heard from it for 15 s' "$L" \
  && grep -qE '\[info\] worker-0 is back after (1[5-9]|[2-9][0-9]) s of silence' "$L" \
  && ok "a worker silent for 15 s is lost, and back when it speaks" \
  || bad "silent worker: $(grep 'worker-0' "$L" | grep -v arrived | head -3)"
grep -qE '\[info\] worker-1 lost its streams at iteration [0-9]+; back to iteration 0 \(the latest checkpoint\), rollback 1' "$L" \
  && ok "the rollback it caused" || bad "rollback: $(grep 'back to' "$L")"
[ "$(grep -c '\[info\] checkpoint of iteration [0-9]* written' "$L")" = 2 ] \
  && grep -q 'checkpoint of iteration 0 written (0 env steps' "$L" \
  && grep -q 'checkpoint of iteration 24 written (6144 env steps' "$L" \
  && ok "every checkpoint (iterations 0 and 24)" || bad "checkpoints: $(grep 'checkpoint of' "$L")"
its=$(grep -oE '\[info\] iteration [0-9]+: ' "$L" | grep -oE '[0-9]+' | tr '\n' ' ')
rows_=$(tail -n +2 "$a/progress.csv" | cut -d, -f1 | tr '\n' ' ')
# A rollback writes again the iterations after its checkpoint: the log has each line of
# progress.csv, in order, and the repeats.
last=$(grep -oE '\[info\] iteration [0-9]+: [0-9]+ env steps \(6144 of 6144\)' "$L" | grep -c .)
[ "$last" = 1 ] && [ "$(printf '%s\n' $its | sort -un | tr '\n' ' ')" = "$rows_" ] \
  && ok "one line per iteration: $(printf '%s\n' $its | grep -c .) lines for iterations $rows_" \
  || bad "iteration lines: '$its' against rows '$rows_'"
grep -qE '\[warning\] copo transport: refused a client from 127\.0\.0\.1 \(client key not authorised, key .{8}\); 1 refusal\(s\) so far' "$L" \
  && ok "the stranger's key is refused, at warn" || bad "CURVE refusal: $(grep -i refus "$L" | head -2)"
drops=$(grep -c '\[warning\] copo transport: dropped a frame on PULL tcp://.*: .* ([0-9]* dropped so far)' "$L")
total=$(grep -oE 'copo-learner: done at iteration 24, 6144 env steps; [0-9]+ stale fragments, [0-9]+ dropped messages' "$L" | grep -oE '[0-9]+ dropped' | grep -oE '[0-9]+')
[ "$drops" -ge 1 ] && [ "$drops" -le 6 ] && [ "${total:-0}" -ge 40 ] \
  && ok "the noise: $total frames dropped, $drops warnings with reason and count (rate-limited)" \
  || bad "noise: $drops warning lines, ${total:-no} dropped: $(grep -m2 'dropped a frame' "$L")"
grep -q "\[warning\] dropped a hello from worker-8: not a worker of this trial (role 'worker', scenario 'roundabout'" "$L" \
  && [ "$(grep -c 'dropped a hello from worker-8' "$L")" -le 5 ] \
  && ok "a foreign hello is dropped with its reason" || bad "foreign hello: $(grep -m1 'hello' "$L")"

W1="$a/logs/worker_1.log"
[ "$(grep -c '\[info\] copo-worker 1 (pid [0-9]*): bottleneck, connecting: fragments to tcp://' "$W1")" = 2 ] \
  && grep -q "copo-worker 1 (pid $killed)" "$W1" \
  && ok "worker 1's log has both its starts (the killed pid $killed and the restart)" \
  || bad "worker 1 starts: $(grep 'copo-worker' "$W1")"
grep -q '\[worker-1\] \[info\] worker-1: connected: the learner at tcp://' "$W1" \
  && grep -q 'worker-1: streams 1, from weights version' "$W1" \
  && [ "$(grep -c 'worker-1: weights version [0-9]*: [0-9]* env steps sampled in' "$W1")" -ge 5 ] \
  && ok "its connects and weights versions" || bad "worker 1 log: $(head -4 "$W1")"
grep -qE '\[worker-0\] \[info\] worker-0: weights version [0-9]+ .*the learner went back' "$a/logs/worker_0.log" \
  && ok "worker 0 follows the rollback" || bad "worker 0: $(grep -m2 'window\|back' "$a/logs/worker_0.log")"
grep -q '\[copo\] \[warning\] copo train: worker 1 exited (killed by signal 9); restarting it' "$a/logs/copo.log" \
  && grep -q 'copo train: worker 1 exited (killed by signal 9); restarting it' "$work/a.log" \
  && ok "the supervisor logs the restart, in its log and on its console" \
  || bad "supervisor: $(cat "$a/logs/copo.log" | head -3)"
grep -q '\[worker-0\] \[info\] worker-0: the learner said stop; [0-9]* env steps sampled' "$a/logs/worker_0.log" \
  && ok "the workers log the learner's stop" || bad "no stop: $(tail -2 "$a/logs/worker_0.log")"
dup=$(cat "$a"/logs/*.stderr 2>/dev/null | grep -cE "$line")
[ "$dup" = 0 ] && ok "no log line is also in the children's .stderr" || bad "$dup log lines in .stderr"

# The level: warn keeps the info lines out, debug adds the supervisor's children.
"$copo" train "${common[@]}" --steps 512 --out "$work/w" --log-level warn > "$work/w.log" 2>&1
rc=$?
[ $rc -eq 0 ] && [ "$(grep -c '\[info\]' "$work/w/logs/learner.log" 2>/dev/null)" = 0 ] \
  && [ "$(grep -c '\[info\]' "$work/w/logs/worker_0.log" 2>/dev/null)" = 0 ] \
  && ok "--log-level warn: no info line in any log" || bad "warn: exit $rc, $(head -2 "$work/w/logs/learner.log")"
COPO_LOG_LEVEL=debug "$copo" train "${common[@]}" --steps 512 --checkpoint-every 1 --out "$work/d" > "$work/d.log" 2>&1
rc=$?
[ $rc -eq 0 ] && [ "$(grep -c '\[debug\]' "$work/w/logs/copo.log")" = 0 ] && grep -q '\[copo\] \[debug\] copo train: started the learner (pid' "$work/d/logs/copo.log" \
  && grep -q '\[learner\] \[debug\] the whole trial: ' "$work/d/logs/learner.log" \
  && [ "$(grep -c 'checkpoint of iteration [0-2] written' "$work/d/logs/learner.log")" = 3 ] \
  && ok "COPO_LOG_LEVEL=debug reaches the supervisor and its children" \
  || bad "debug: exit $rc: $(head -2 "$work/d/logs/copo.log")"

# A resume says where it starts from.
"$copo" train "${common[@]}" --steps 2048 --checkpoint-every 1 --out "$work/r" > "$work/r.log" 2>&1 &
run=$!
wait_rows "$work/r" 2
kill -TERM $run; wait $run
"$copo" train --out "$work/r" --resume > "$work/r2.log" 2>&1; rc=$?
at=$(grep -oE '\[learner\] \[info\] resuming from the checkpoint of iteration [0-9]+ \([0-9]+ of 2048 env steps\)' "$work/r/logs/learner.log")
[ $rc -eq 0 ] && [ -n "$at" ] && ok "the resume is logged: ${at#*\[info\] }" \
  || bad "resume: exit $rc: $(grep -m2 resum "$work/r/logs/learner.log")"

# An unknown level: one line naming the valid ones, exit 2, nothing written.
valid="(valid: trace, debug, info, warn, error, off)"
refused() {  # refused WHAT EXPECTED_LINE COMMAND...: exit 2 and exactly that one line
  local what="$1" want="$2"; shift 2
  local out rc
  out=$("$@" 2>&1); rc=$?
  [ $rc -eq 2 ] && [ "$out" = "$want" ] && ok "$what: refused: $out" || bad "$what: exit $rc: $out"
}
refused "copo --log-level loud" "copo: error: unknown log level 'loud' $valid" \
  "$copo" train "${common[@]}" --steps 512 --out "$work/x" --log-level loud
[ ! -e "$work/x" ] && ok "and nothing was written" || bad "the refused run wrote $work/x"
refused "COPO_LOG_LEVEL=loud" "copo: error: unknown log level 'loud' $valid in COPO_LOG_LEVEL" \
  env COPO_LOG_LEVEL=loud "$copo" settings
refused "copo --log-level without a level" "copo: error: --log-level needs a level $valid" \
  "$copo" settings --log-level
refused "copo-learner --log-level" "copo-learner: error: unknown log level 'chatty' $valid" \
  "$bin/copo-learner" --trial "$a/params.txtpb" --log-level chatty
refused "copo-worker --log-level" "copo-worker: error: unknown log level 'Info' $valid" \
  "$bin/copo-worker" --trial "$a/params.txtpb" --log-level Info
summary
