#!/usr/bin/env bash
# Chaos: a 2-worker trial during which the learner or a worker is killed -9 ten times, at
# random progress rows (a fixed schedule seed, printed), and the supervisor gets one SIGTERM
# and is resumed. The trial must end with every iteration in progress.csv exactly once and the
# final policy of an uninterrupted run of the same seed.
set -u
copo="$1"
. "$(dirname "$0")/lib.sh"
RANDOM=${CHAOS_SEED:-2026}
trial=(--env bottleneck --algo ipo --agents 4 --batch-steps 256 --episode-steps 60
       --rollout-streams 2 --steps 40960 --seed 11 --checkpoint-every 2 --learner-threads 1
       --no-picture)
iterations=160

"$copo" train "${trial[@]}" --workers 2 --out "$work/ref" > "$work/ref.log" 2>&1 \
  || bad "the uninterrupted run: $(tail -2 "$work/ref.log")"

start() { "$copo" train "${trial[@]}" --workers 2 --out "$work/c" "$@" >> "$work/c.log" 2>&1 & sup=$!; }
start
# Each kill waits for a progress row of its own (random, 7 - 21 rows after the previous
# one's, the last by row 138 of 160), so that all ten land inside the trial however fast the
# machine runs it.
targets=(); row=5
for k in $(seq 0 9); do targets+=($((row + RANDOM % 8))); row=$((row + 14)); done
kills=0; learner_kills=0
while [ $kills -lt 10 ] && kill -0 "$sup" 2>/dev/null; do
  sleep 0.2
  [ "$(rows "$work/c")" -ge "${targets[$kills]}" ] || continue
  if [ $kills -eq 3 ] && [ -z "${termed:-}" ]; then
    termed=1
    kill -TERM "$sup"; wait "$sup"; rc=$?
    [ $rc -eq 7 ] && ok "SIGTERM at row $(rows "$work/c"): exit 7" || bad "SIGTERM: exit $rc"
    learner_kills=0  # a new supervisor, a new restart budget
    start --resume
    continue
  fi
  # At most 4 learner kills per supervisor: it gives a learner 5 restarts.
  victim=$((RANDOM % 3))
  [ $victim -eq 0 ] && [ $learner_kills -ge 4 ] && victim=1
  if [ $victim -eq 0 ]; then
    pkill -KILL -f "copo-learner --trial $work/c/" && { kills=$((kills + 1)); learner_kills=$((learner_kills + 1)); \
      echo "kill $kills: the learner at row $(rows "$work/c")"; }
  else
    pkill -KILL -f "copo-worker --trial $work/c/.*--index $((victim - 1))\$" && { kills=$((kills + 1)); \
      echo "kill $kills: worker $((victim - 1)) at row $(rows "$work/c")"; }
  fi
done
wait "$sup"; rc=$?
[ $kills -eq 10 ] && ok "10 kills -9 during the trial" || bad "only $kills kills before the trial ended"
[ $rc -eq 0 ] && ok "the trial completes" || bad "exit $rc: $(tail -3 "$work/c.log")"
its=$(tail -n +2 "$work/c/progress.csv" | cut -d, -f1 | tr '\n' ' ')
[ "$its" = "$(seq -s ' ' 1 $iterations) " ] && ok "iterations 1 .. $iterations, each exactly once" \
  || bad "iterations: $its"
[ "$(steady "$work/c")" = "$(steady "$work/ref")" ] && ok "progress.csv is the uninterrupted run's" \
  || { bad "progress.csv differs"; diff <(steady "$work/c") <(steady "$work/ref") | head -4; }
[ "$(policy "$work/c")" = "$(policy "$work/ref")" ] && ok "the final policy is the uninterrupted run's" \
  || bad "the final policy differs"
echo "rollbacks: $(grep -c 'back to iteration' "$work/c/logs/learner.log"), learner starts: $(grep -c 'copo-learner: ' "$work/c/logs/learner.log")"
summary
