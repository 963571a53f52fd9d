#!/usr/bin/env bash
# The faults of issue 26 part 6, each as a user meets it; tiny trials.
#   (a) A one-box trial lets no stranger in: its sockets speak CURVE with keys made for the
#       run in OUT/keys (0700), so a peer without them hears no weights and gets no Hello
#       through, and another user cannot read the keys.
#   (b) A flood of Hellos from one worker identity sends the trial back at most once in 5 s.
#   (c) A network that becomes non-finite stops the trial with exit 8 naming the iteration.
#   (d) A folder whose learner died before its checkpoint 0 starts afresh, under the same
#       command and under --resume; a second kill while the learner restarts is a restart.
#   (e) Two trials recording to one file: the second is refused as busy, the first's record
#       stays whole.
#   (f) progress.csv cut or deleted: --resume refuses, naming the file (exit 8).
#   (g) Refused before anything is written: an ipc:// learner_address, --record into a
#       missing folder, rollout_streams beyond 1024, a hand-started learner's bind beyond
#       loopback without keys, keys that let no worker in, a missing keys folder, keys a
#       user put in OUT/keys (kept); keygen --client ../evil makes nothing.
#   (h) 60 MiB frames do not grow the learner: its socket refuses frames beyond the largest
#       fragment message the trial can send.
#   (i) A damaged stream makes copo replay exit 8; --trial takes a results folder.
set -u
copo="$1"
bin=$(dirname "$copo")
py=/usr/bin/python3
peer="$(dirname "$0")/peer.py"
. "$(dirname "$0")/lib.sh"
common=(--env bottleneck --agents 5 --batch-steps 256 --episode-steps 100 --workers 2
        --learner-threads 1 --no-picture --algo ipo)
iterations() { tail -n +2 "$1/progress.csv" 2>/dev/null | cut -d, -f1 | tr '\n' ' '; }
wait_file() { for _ in $(seq 300); do [ -s "$1" ] && return 0; sleep 0.1; done; return 1; }
learner_pid() { pgrep -f "copo-learner --trial $1/params.txtpb" | head -1; }

# (a) A stranger on the same box.
"$copo" train "${common[@]}" --steps 256000 --checkpoint-every 5 --out "$work/a" > "$work/a.log" 2>&1 &
run=$!
wait_rows "$work/a" 1
heard=$($py "$peer" - "$(endpoint "$work/a" weights)" listen 2.5)
[ "$heard" = 0 ] && ok "a peer without the run's keys hears no weights" \
  || bad "a peer without keys heard $heard weights messages"
$py "$peer" - "$(endpoint "$work/a" fragments)" hello worker-0 6 0.2 96 bottleneck
before=$(rows "$work/a")
sleep 1
grep -q "lost its streams" "$work/a/logs/learner.log" \
  && bad "a stranger's Hello sent the learner back: $(grep -c 'lost its streams' "$work/a/logs/learner.log") times" \
  || ok "a stranger's Hellos do not reach the learner"
heard=$($py "$peer" "$work/a/keys" "$(endpoint "$work/a" weights)" listen 1.5)
[ "${heard:-0}" -gt 0 ] && ok "with the run's keys a peer hears the weights ($heard messages)" \
  || bad "even with the run's keys nothing was heard"
mode=$(stat -c %a "$work/a/keys" 2>/dev/null)
[ "$mode" = 700 ] && ok "the run's keys folder is 0700" || bad "keys folder mode '$mode'"
if [ "$(id -u)" -eq 0 ] && command -v setpriv > /dev/null; then
  setpriv --reuid=65534 --regid=65534 --clear-groups cat "$work/a/keys/worker.key" > /dev/null 2>&1 \
    && bad "another user reads the run's worker key" || ok "another user cannot read the run's keys"
fi
kill -TERM $run; wait $run
[ ! -e "$work/a/keys" ] && ok "the run's keys go with it" || bad "OUT/keys outlived the run"

# (b) A Hello flood from one identity, with the run's keys: 2 a second for 10 s.
"$copo" train "${common[@]}" --steps 25600 --checkpoint-every 5 --out "$work/b" > "$work/b.log" 2>&1 &
run=$!
wait_rows "$work/b" 2
start=$(rows "$work/b")
$py "$peer" "$work/b/keys" "$(endpoint "$work/b" fragments)" hello worker-0 20 0.5 96 bottleneck
backs=$(grep -c "lost its streams" "$work/b/logs/learner.log")
gained=$(( $(rows "$work/b") - start ))
kill -TERM $run; wait $run
[ "$backs" -le 3 ] && ok "20 Hellos in 10 s sent the trial back $backs times" \
  || bad "20 Hellos in 10 s sent the trial back $backs times"
[ "$gained" -ge 5 ] && ok "the trial went on meanwhile: $gained rows" || bad "only $gained rows in 10 s of Hellos"

# (c) A learning rate of 1 makes the network non-finite in its first update.
"$copo" train "${common[@]}" --steps 5120 --checkpoint-every 1 --set algorithm.learning_rate=1 \
  --out "$work/c" > "$work/c.log" 2>&1
rc=$?
[ $rc -eq 8 ] && grep -q "error: .*iteration 1: the update made .*non-finite" "$work/c.log" \
  && ok "a non-finite network stops the trial: exit 8, iteration 1 named" \
  || bad "non-finite network: exit $rc: $(tail -2 "$work/c.log")"
[ "$(rows "$work/c")" -eq 0 ] && ok "no row of a non-finite update is written" \
  || bad "rows after a non-finite update: $(iterations "$work/c")"

# (d) A folder its learner left before checkpoint 0 (killed while starting).
"$copo" train "${common[@]}" --steps 768 --checkpoint-every 1 --out "$work/d" > /dev/null 2>&1
rm -rf "$work/d/checkpoints" "$work/d/progress.csv" "$work/d/result.json"
"$copo" train "${common[@]}" --steps 768 --checkpoint-every 1 --out "$work/d" > "$work/d1.log" 2>&1
rc=$?
[ $rc -eq 0 ] && [ "$(iterations "$work/d")" = "1 2 3 " ] \
  && ok "the same command starts a folder with no checkpoint afresh" || bad "same command: exit $rc: $(tail -2 "$work/d1.log")"
rm -rf "$work/d/checkpoints" "$work/d/progress.csv" "$work/d/result.json"
"$copo" train --out "$work/d" --resume --no-picture > "$work/d2.log" 2>&1
rc=$?
[ $rc -eq 0 ] && [ "$(iterations "$work/d")" = "1 2 3 " ] \
  && ok "--resume starts a folder with no checkpoint afresh" || bad "--resume: exit $rc: $(tail -2 "$work/d2.log")"
# A second kill while the learner restarts: the trial goes on (a restart of 5).
"$copo" train "${common[@]}" --steps 3072 --checkpoint-every 1 --out "$work/d3" > "$work/d3.log" 2>&1 &
run=$!
wait_rows "$work/d3" 3
first=$(learner_pid "$work/d3")
kill -KILL "$first"
# The new learner is killed the moment it shows in /proc, long before it has bound.
$py - "$work/d3" "$first" <<'PY'
import os, signal, sys, time
folder, first = sys.argv[1], sys.argv[2]
end = time.time() + 20
while time.time() < end:
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or pid == first:
            continue
        try:
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                args = f.read().split(b"\0")
        except OSError:
            continue
        if args[0].endswith(b"copo-learner") and (folder + "/params.txtpb").encode() in args:
            os.kill(int(pid), signal.SIGKILL)
            sys.exit(0)
PY
wait $run; rc=$?
[ $rc -eq 0 ] && [ "$(iterations "$work/d3")" = "$(seq -s ' ' 1 12) " ] \
  && ok "two kills in a row: the trial completes iterations 1..12 once each" \
  || bad "two kills: exit $rc, iterations $(iterations "$work/d3"): $(tail -2 "$work/d3.log")"
grep -q "exited while starting" "$work/d3.log" && ok "the second kill landed while the learner started" \
  || bad "the second kill did not land while the learner started: $(grep 'copo train:' "$work/d3.log" | tr '\n' '|')"

# (e) Two trials, one record file.
"$copo" train "${common[@]}" --steps 2560 --checkpoint-every 1 --out "$work/e1" \
  --record "$work/e.stream" > "$work/e1.log" 2>&1 &
run=$!
wait_rows "$work/e1" 2
size=$(stat -c %s "$work/e.stream"); inode=$(stat -c %i "$work/e.stream")
"$copo" train "${common[@]}" --steps 2560 --out "$work/e2" --record "$work/e.stream" > "$work/e2.log" 2>&1
rc=$?
[ $rc -eq 9 ] && grep -q "being written by another trial" "$work/e2.log" && [ ! -e "$work/e2/params.txtpb" ] \
  && ok "a second trial recording to the same file is refused as busy, writing nothing" \
  || bad "second --record: exit $rc: $(tail -1 "$work/e2.log")"
[ "$(stat -c %i "$work/e.stream")" = "$inode" ] && [ "$(stat -c %s "$work/e.stream")" -ge "$size" ] \
  && ok "the first trial's record is intact" \
  || bad "the record was replaced or shrank: inode $inode -> $(stat -c %i "$work/e.stream"), $size -> $(stat -c %s "$work/e.stream") bytes"
wait $run
"$copo" replay "$work/e.stream" --trial "$work/e1" --compare "$work/e1" > "$work/e3.log" 2>&1 \
  && ok "the first record replays to its trial's policy (--trial takes the results folder)" \
  || bad "replay of the first record: $(tail -1 "$work/e3.log")"

# (f) progress.csv cut mid-row, then deleted.
"$copo" train "${common[@]}" --steps 1536 --checkpoint-every 1 --out "$work/f" > /dev/null 2>&1
truncate -s $(( $(stat -c %s "$work/f/progress.csv") * 2 / 3 )) "$work/f/progress.csv"
cp "$work/f/progress.csv" "$work/f.cut"
"$copo" train --out "$work/f" --resume --steps 2560 --no-picture > "$work/f1.log" 2>&1
rc=$?
[ $rc -eq 8 ] && grep -q "progress.csv" "$work/f1.log" && cmp -s "$work/f.cut" "$work/f/progress.csv" \
  && ok "--resume refuses a cut progress.csv, naming it, and leaves it as it was" \
  || bad "cut progress.csv: exit $rc: $(tail -1 "$work/f1.log")"
rm "$work/f/progress.csv"
"$copo" train --out "$work/f" --resume --steps 2560 --no-picture > "$work/f2.log" 2>&1
rc=$?
[ $rc -eq 8 ] && grep -q "progress.csv is missing" "$work/f2.log" \
  && ok "--resume refuses a deleted progress.csv, naming it" || bad "deleted progress.csv: exit $rc: $(tail -1 "$work/f2.log")"

# (g) Refusals before anything is written.
timeout 30 "$copo" train "${common[@]}" --steps 512 --set 'learner_address=ipc:///tmp/copo-x' \
  --out "$work/g1" > "$work/g1.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "learner_address 'ipc:///tmp/copo-x' must be tcp://HOST" "$work/g1.log" && [ ! -e "$work/g1" ] \
  && ok "an ipc:// learner_address is refused at once" || bad "ipc address: exit $rc: $(tail -1 "$work/g1.log")"
"$copo" train "${common[@]}" --steps 512 --record "$work/nowhere/x.stream" --out "$work/g2" > "$work/g2.log" 2>&1
rc=$?
[ $rc -eq 4 ] && grep -q "does not exist" "$work/g2.log" && [ ! -e "$work/g2" ] \
  && ok "--record into a missing folder is refused, writing nothing" || bad "record folder: exit $rc, $(ls "$work/g2" 2>&1 | tr '\n' ' ')"
"$copo" train "${common[@]}" --steps 512 --set train_batch_env_steps=200000 --set rollout_streams=100000 \
  --out "$work/g3" > "$work/g3.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "rollout_streams = 100000 is out of range 1 .. 1024" "$work/g3.log" && [ ! -e "$work/g3" ] \
  && ok "rollout_streams beyond 1024 is refused" || bad "rollout_streams: exit $rc: $(tail -1 "$work/g3.log")"
sed -e 's|^out_dir: .*|out_dir: "'"$work/g4"'"|' -e 's|^learner_address: .*|learner_address: "tcp://0.0.0.0"|' \
  "$work/d/params.txtpb" > "$work/g4.txtpb"
grep -q '^learner_address' "$work/g4.txtpb" || echo 'learner_address: "tcp://0.0.0.0"' >> "$work/g4.txtpb"
"$bin/copo-learner" --trial "$work/g4.txtpb" > "$work/g4.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "beyond loopback needs CURVE keys" "$work/g4.log" \
  && [ ! -e "$work/g4/checkpoints" ] && [ ! -e "$work/g4/progress.csv" ] \
  && ok "a refused bind beyond loopback writes no checkpoint or results" \
  || bad "refused bind: exit $rc, left $(ls "$work/g4" 2>&1 | tr '\n' ' ')"
"$copo" keygen --out "$work/k" --client ../evil > "$work/k1.log" 2>&1
rc=$?
[ $rc -eq 2 ] && [ ! -e "$work/k" ] && [ ! -e "$work/evil.key" ] && ok "keygen --client ../evil is refused, making nothing" \
  || bad "keygen ../evil: exit $rc, $(ls "$work/k" 2>&1 | tr '\n' ' ')"
"$copo" keygen --out "$work/k" --client nodeA > /dev/null 2>&1 && [ -s "$work/k/authorized/nodeA.pub" ] \
  && ok "the corrected keygen then works" || bad "keygen after a refusal"
mkdir -p "$work/k2/authorized" && cp "$work/k/learner."* "$work/k/nodeA.key" "$work/k2/"
"$copo" train "${common[@]}" --steps 512 --keys "$work/k2" --out "$work/g5" > "$work/g5.log" 2>&1
rc=$?
[ $rc -ne 0 ] && [ ! -e "$work/g5/params.txtpb" ] && ok "keys that let no worker in are refused before the folder is written (exit $rc)" \
  || bad "bad keys: exit $rc, left $(ls "$work/g5" 2>&1 | tr '\n' ' ')"

"$copo" train "${common[@]}" --steps 512 --keys "$work/no-such-keys" --out "$work/g6" > "$work/g6.log" 2>&1
rc=$?
[ $rc -eq 4 ] && [ ! -e "$work/g6" ] && ok "a missing keys folder is refused before the folder is written (exit 4)" \
  || bad "missing keys: exit $rc, left $(ls "$work/g6" 2>&1 | tr '\n' ' ')"

mkdir -p "$work/g7" && "$copo" keygen --out "$work/g7/keys" > /dev/null
"$copo" train "${common[@]}" --steps 512 --out "$work/g7" > "$work/g7.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "holds keys copo train did not make" "$work/g7.log" && [ -s "$work/g7/keys/learner.key" ] \
  && [ ! -e "$work/g7/params.txtpb" ] && ok "keys a user put in OUT/keys are neither replaced nor removed" \
  || bad "OUT/keys of a user: exit $rc: $(tail -1 "$work/g7.log")"

# (h) 60 MiB frames, with the run's keys, under max_message_bytes (64 MiB). The budget is
# far beyond what the test waits for, so the learner is still there to be measured however
# fast the box; it must then train on.
"$copo" train "${common[@]}" --steps 256000 --checkpoint-every 5 --out "$work/h" > "$work/h.log" 2>&1 &
run=$!
wait_rows "$work/h" 1
pid=$(learner_pid "$work/h")
$py "$peer" "$work/h/keys" "$(endpoint "$work/h" fragments)" big 60 5
peak=$(awk '/VmHWM/ { print $2 }' "/proc/$pid/status" 2>/dev/null)
after=$(rows "$work/h")
wait_rows "$work/h" $((after + 2))
trained=$(( $(rows "$work/h") - after ))
kill -TERM $run; wait $run
[ -n "$peak" ] && [ "$peak" -lt 200000 ] && [ "$trained" -ge 2 ] \
  && ok "five 60 MiB frames: the learner peaked at $((peak / 1024)) MB and trained on" \
  || bad "60 MiB frames: learner peak ${peak:-?} kB, $trained rows after them"

# (i) A damaged stream is corrupt data (exit 8).
head -c 3000 "$work/e.stream" > "$work/i.stream"
"$copo" replay "$work/i.stream" --trial "$work/e1/params.txtpb" > "$work/i.log" 2>&1
rc=$?
[ $rc -eq 8 ] && grep -q "offset" "$work/i.log" && ok "a damaged stream: copo replay exits 8 naming the offset" \
  || bad "damaged stream: exit $rc: $(tail -1 "$work/i.log")"
summary
