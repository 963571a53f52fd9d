#!/usr/bin/env bash
# copo train end to end on this box: results columns, a killed worker, a killed learner
# (resumed from its checkpoint), hostile bytes on the learner's socket, refused workers,
# and results folders that must not be overwritten. Tiny trials: a few seconds each.
set -u
copo="$1"
bin=$(dirname "$copo")
py=/usr/bin/python3
work=$(mktemp -d)
trap 'pkill -f "$work" 2>/dev/null; rm -rf "$work"' EXIT
passed=0; failed=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
# Episodes shorter than a stream's 64 steps per batch: the streams start new episodes at
# every checkpoint, so longer ones would never finish and the episode columns stay empty.
common=(--env bottleneck --agents 5 --batch-steps 256 --episode-steps 50
        --learner-threads 1 --checkpoint-every 1 --no-picture)
rows() { tail -n +2 "$1/progress.csv" 2>/dev/null | grep -c .; }
col() {  # col DIR NAME: the last row's value of column NAME
  awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
                        { v = $c } END { print v }' "$1/progress.csv"
}
wait_rows() {  # wait_rows DIR N: until progress.csv has N rows (at most 60 s)
  for _ in $(seq 600); do [ "$(rows "$1")" -ge "$2" ] && return 0; sleep 0.1; done
  return 1
}

# 1. A short trial fills the results folder and its columns.
"$copo" train "${common[@]}" --workers 2 --algo ipo --steps 1024 --out "$work/a" > "$work/a.log" 2>&1 \
  && ok "a short trial completes" || bad "short trial: $(tail -3 "$work/a.log")"
[ "$(rows "$work/a")" -eq 4 ] && ok "4 iterations in progress.csv" || bad "rows: $(rows "$work/a")"
for c in success_rate efficiency safety episode_reward env_steps_per_s kl; do
  [ -n "$(col "$work/a" $c)" ] && ok "column $c filled" || bad "column $c empty"
done
for f in params.txtpb params.json result.json checkpoints/latest logs/learner.log; do
  [ -s "$work/a/$f" ] && ok "$f written" || bad "$f missing"
done
[ "$(grep -c . "$work/a/result.json")" -eq 4 ] && ok "result.json has 4 lines" || bad "result.json"

# A trained population from the results folder drives an evaluation; another scenario is
# refused unless asked for, and one of another observation size always, naming the folder.
"$copo" eval --checkpoint "$work/a" --episodes 1 --json 2>&1 | tail -1 | grep -q '"summary":true' \
  && ok "eval --checkpoint runs the trained population" || bad "eval --checkpoint"
"$copo" eval --checkpoint "$work/a" --env intersection --episodes 1 > "$work/x.log" 2>&1 \
  && bad "a checkpoint ran in another scenario unasked" \
  || { grep -q "copo: error: $work/a: its population was trained on 'bottleneck', not 'intersection'" "$work/x.log" \
       && ok "eval refuses a checkpoint of another scenario" || bad "msg: $(cat "$work/x.log")"; }
"$copo" eval --checkpoint "$work/a" --env tollgate --cross-scenario --episodes 1 > "$work/x.log" 2>&1 \
  && bad "a checkpoint ran in a scenario of another observation size" \
  || { grep -q "observation size 96, the env 'tollgate' has 156" "$work/x.log" \
       && ok "eval refuses a checkpoint of another observation size" || bad "msg: $(cat "$work/x.log")"; }

# 2. Folders are not silently reused.
"$copo" train "${common[@]}" --workers 2 --algo ipo --steps 1024 --out "$work/a" > "$work/x.log" 2>&1 \
  && bad "a finished folder was overwritten" \
  || { grep -q "already has results" "$work/x.log" && ok "existing results need --resume" \
       || bad "message: $(cat "$work/x.log")"; }
"$copo" train "${common[@]}" --workers 2 --algo copo --steps 1024 --out "$work/a" --resume > "$work/x.log" 2>&1 \
  && bad "another trial's folder was reused" \
  || { grep -q "algorithm.name differs" "$work/x.log" && ok "another trial's folder is refused, naming the setting" \
       || bad "message: $(cat "$work/x.log")"; }
"$copo" train "${common[@]}" --workers 2 --algo ipo --steps 1024 --out "$work/none" --resume > "$work/x.log" 2>&1 \
  && bad "resumed from nothing" \
  || { grep -q "nothing to resume" "$work/x.log" && ok "resume without a trial says so" \
       || bad "message: $(cat "$work/x.log")"; }

# 3. Resume a finished trial with a bigger budget: it continues, iteration 5 follows 4.
"$copo" train "${common[@]}" --workers 2 --algo ipo --steps 1280 --out "$work/a" --resume > "$work/r.log" 2>&1 \
  && [ "$(rows "$work/a")" -eq 5 ] && [ "$(col "$work/a" iteration)" = 5 ] \
  && ok "resume continues at iteration 5" || bad "resume: $(tail -3 "$work/r.log")"

# 4. A killed worker is restarted and the trial completes.
"$copo" train "${common[@]}" --workers 2 --algo ipo --steps 3072 --out "$work/b" > "$work/b.log" 2>&1 &
run=$!
wait_rows "$work/b" 2 && pkill -9 -f "copo-worker --trial $work/b/params.txtpb.*--index 0"
wait $run && [ "$(rows "$work/b")" -eq 12 ] && grep -q "worker 0 exited" "$work/b.log" \
  && ok "a killed worker is restarted and the trial completes" \
  || bad "killed worker: $(tail -3 "$work/b.log")"

# 5. A killed learner comes back from its last checkpoint with the same iteration count.
"$copo" train "${common[@]}" --workers 2 --algo ipo --steps 3072 --out "$work/c" > "$work/c.log" 2>&1 &
run=$!
wait_rows "$work/c" 3 && pkill -9 -f "copo-learner --trial $work/c/params.txtpb"
if wait $run; then
  its=$(tail -n +2 "$work/c/progress.csv" | cut -d, -f1 | tr '\n' ' ')
  [ "$its" = "1 2 3 4 5 6 7 8 9 10 11 12 " ] && grep -q "restarting it from its last checkpoint" "$work/c.log" \
    && ok "a killed learner resumes: iterations $its" || bad "learner restart: iterations $its"
else
  bad "killed learner: $(tail -3 "$work/c.log")"
fi

# 6. Random bytes, empty and multi-part frames at the learner's fragment socket, from a
#    peer with the trial's keys (copo train makes them in OUT/keys): dropped and counted,
#    the learner keeps going.
"$copo" train "${common[@]}" --workers 2 --algo ipo --steps 2048 --out "$work/d" > "$work/d.log" 2>&1 &
run=$!
wait_rows "$work/d" 1
ep=$(awk '$1 == "fragments" { print $2 }' "$work/d/learner.endpoints")
$py "$(dirname "$0")/peer.py" "$work/d/keys" "$ep" noise
if wait $run; then
  d=$(col "$work/d" dropped_messages)
  [ "${d:-0}" -ge 50 ] && ok "hostile frames dropped and counted ($d)" || bad "dropped: $d"
else
  bad "the learner did not survive hostile frames: $(tail -3 "$work/d.log")"
fi

# 7. A worker whose observation size differs from the learner's is refused, clearly.
sed 's/^obs_dim: .*/obs_dim: 93/' "$work/a/params.txtpb" > "$work/wrong.txtpb"
"$bin/copo-worker" --trial "$work/wrong.txtpb" --fragments tcp://127.0.0.1:1 \
  --weights tcp://127.0.0.1:2 > "$work/w.log" 2>&1
rc=$?
[ $rc -eq 3 ] && grep -q "observation size 96, the learner expects 93" "$work/w.log" \
  && ok "a worker with another observation size is refused" || bad "refusal rc=$rc: $(cat "$work/w.log")"

# 8. A trial file with an unknown key names the key and the file.
printf 'env { scenario: "bottleneck" }\nworkerz: 3\n' > "$work/typo.txtpb"
"$bin/copo-learner" --trial "$work/typo.txtpb" > "$work/t.log" 2>&1
grep -q "typo.txtpb:2" "$work/t.log" && grep -q "workerz" "$work/t.log" \
  && ok "an unknown key names the key and the file" || bad "typo: $(cat "$work/t.log")"

# 9. With CURVE keys the trial runs encrypted; a worker with a key the learner does not
#    know gets no weights and sends nothing that counts.
"$copo" keygen --out "$work/keys" > /dev/null && "$copo" keygen --out "$work/other" > /dev/null \
  && ok "keygen writes key pairs" || bad "keygen"
"$copo" train "${common[@]}" --workers 2 --algo ipo --steps 512 --out "$work/e" --keys "$work/keys" > "$work/e.log" 2>&1 \
  && [ "$(rows "$work/e")" -eq 2 ] && grep -q CURVE "$work/e/logs/learner.log" \
  && ok "a trial with CURVE keys completes" || bad "CURVE trial: $(tail -3 "$work/e.log")"
"$copo" train "${common[@]}" --algo ipo --steps 512 --workers 1 --out "$work/f" --keys "$work/keys" > "$work/f.log" 2>&1 &
run=$!
for _ in $(seq 100); do [ -s "$work/f/learner.endpoints" ] && break; sleep 0.1; done
mkdir -p "$work/intruder"
cp "$work/other/worker.key" "$work/other/worker.pub" "$work/intruder/"
cp "$work/keys/learner.pub" "$work/intruder/"
timeout 5 "$bin/copo-worker" --trial "$work/f/params.txtpb" --endpoints "$work/f/learner.endpoints" \
  --index 7 --keys "$work/intruder" > "$work/i.log" 2>&1
wait $run
if grep -q "from weights version" "$work/f/logs/worker_0.log" && ! grep -q "from weights version" "$work/i.log"; then
  ok "a worker without an authorised key gets no weights"
else
  bad "intruder: $(cat "$work/i.log")"
fi

# 11. A learner and a worker started by hand (as a cluster's scheduler does) run a trial of
#     one worker; the learner holds the folder's lock, so copo train is refused meanwhile.
mkdir -p "$work/g"
sed -e "s|^out_dir: .*|out_dir: \"$work/g\"|" -e 's/^total_env_steps: .*/total_env_steps: 512/' \
  -e 's/^workers: .*/workers: 1/' "$work/a/params.txtpb" > "$work/g/params.txtpb"
timeout 60 "$bin/copo-learner" --trial "$work/g/params.txtpb" > "$work/g/l.log" 2>&1 &
lp=$!
for _ in $(seq 100); do [ -s "$work/g/learner.endpoints" ] && break; sleep 0.1; done
"$copo" train "${common[@]}" --workers 1 --algo ipo --steps 512 --out "$work/g" --resume > "$work/x.log" 2>&1
rc=$?
holder=$(head -1 "$work/g/.lock")
[ $rc -eq 9 ] && grep -q "in use by pid $holder " "$work/x.log" \
  && [ "$(cat "/proc/$holder/comm" 2>/dev/null)" = copo-learner ] \
  && ok "a hand-started learner's folder is refused to copo train" || bad "busy: rc=$rc $(cat "$work/x.log")"
timeout 60 "$bin/copo-worker" --trial "$work/g/params.txtpb" --endpoints "$work/g/learner.endpoints" \
  --index 0 > "$work/g/w.log" 2>&1 &
wp=$!
if wait $lp && [ "$(rows "$work/g")" -eq 2 ] && wait $wp; then
  ok "a hand-started learner and worker complete a trial, both exit 0"
else
  bad "hand-started trial: $(tail -2 "$work/g/l.log") $(tail -1 "$work/g/w.log")"
fi

# 10. A sweep: the grid, a dry run, concurrency, resume skipping finished trials, bad keys.
cat > "$work/grid.yaml" <<'YAML'
name: tiny
algorithms: [ipo, copo]
scenarios: [bottleneck]
seeds: [0, 1]
steps: 256
concurrent: 2
workers: 1
agents: 3
batch_steps: 128
episode_steps: 60
learner_threads: 1
out: grid
YAML
n=$("$copo" sweep "$work/grid.yaml" --dry-run | grep -c "steps, 1 workers")
[ "$n" -eq 4 ] && ok "the dry run lists 4 trials" || bad "dry run listed $n"
"$copo" sweep "$work/grid.yaml" > "$work/s.log" 2>&1 && [ -s "$work/grid/bottleneck/copo/seed_1/progress.csv" ] \
  && ok "a sweep of 4 trials completes" || bad "sweep: $(tail -3 "$work/s.log")"
# CoPO's rows carry the two parts of its LCF gradient; IPO, without an LCF update, zeros.
g="$work/grid/bottleneck/copo/seed_1"
awk -v v="$(col "$g" lcf_grad_means)" -v w="$(col "$g" lcf_grad_covariance)" \
  'BEGIN { exit !(v != "" && w != "" && v + 0 != 0 && w + 0 != 0) }' \
  && [ "$(col "$work/grid/bottleneck/ipo/seed_1" lcf_grad_covariance)" = "0" ] \
  && ok "progress.csv: CoPO's LCF gradient parts, zero for IPO" \
  || bad "lcf_grad columns: $(col "$g" lcf_grad_means) $(col "$g" lcf_grad_covariance)"
"$copo" sweep "$work/grid.yaml" --resume > "$work/s2.log" 2>&1 && [ "$(grep -c "already done" "$work/s2.log")" -eq 4 ] \
  && ok "a resumed sweep skips finished trials" || bad "sweep resume: $(tail -3 "$work/s2.log")"
printf 'algorithms: [ipo]\nscenarios: [bottleneck]\nseeds: [0]\nout: x\nstepz: 5\n' > "$work/bad.yaml"
"$copo" sweep "$work/bad.yaml" --dry-run > "$work/b2.log" 2>&1 \
  && bad "a bad sweep file was accepted" \
  || { grep -q "bad.yaml: unknown key 'stepz' (line 5)" "$work/b2.log" && ok "a sweep file's unknown key is named" \
       || bad "bad key: $(cat "$work/b2.log")"; }

# The benchmarks are programs users run: each must run to its figures.
"$copo" bench train --env parkinglot --algo ipo --steps 2048 --batch-steps 1024 --json \
  > "$work/bt.json" 2>&1 && grep -q '"env_steps_per_s"' "$work/bt.json" \
  && grep -q '"iterations":2,' "$work/bt.json" \
  && ok "copo bench train runs a trial of --batch-steps batches and reports it" \
  || bad "bench train: $(tail -2 "$work/bt.json")"
"$copo" bench learner --algo ipo --transitions 600 --json > "$work/bl.json" 2>&1 \
  && grep -q '"seconds_2t"' "$work/bl.json" && ok "copo bench learner reports its update" \
  || bad "bench learner: $(tail -2 "$work/bl.json")"

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
