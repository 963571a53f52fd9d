#!/usr/bin/env bash
# Runs deploy/slurm/train.sbatch without Slurm: stand-ins for srun (runs --ntasks copies
# here, SLURM_PROCID set, --output with %t) and scontrol (show hostnames, requeue), inside
# a network namespace of its own so that the learner's bind to 0.0.0.0 stays private.
#   1. a one-node job of 2 workers trains 768 env steps (3 iterations) and exits 0;
#   2. a "three-node" job resumes that folder with a bigger budget, puts its 4 workers
#      off the first node (srun --exclude), and on USR1 (the time-limit warning) stops at
#      a checkpoint and asks Slurm to requeue;
#   3. the requeued job resumes and finishes the budget.
#
#   slurm_check.sh BIN_DIR      (needs root for the namespace; SKIP, exit 77, without)
set -u
bin="${1:?usage: slurm_check.sh BIN_DIR}"
bin=$(cd "$bin" && pwd)
sbatch=$(cd "$(dirname "$0")/../../deploy/slurm" && pwd)/train.sbatch
[ "$(id -u)" -eq 0 ] || { echo "SKIP: needs root for a network namespace"; exit 77; }
ns="copo-sl-$$"
ip netns add "$ns" 2> /dev/null || { echo "SKIP: network namespaces refused"; exit 77; }
work=$(mktemp -d)
job=
cleanup() {
  [ -n "$job" ] && kill -TERM "$job" 2> /dev/null
  for p in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$p" 2> /dev/null; done
  wait 2> /dev/null
  ip netns del "$ns" 2> /dev/null
  rm -rf "$work"
}
trap cleanup EXIT
ip -n "$ns" link set lo up
failed=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; failed=1; }
rows() { tail -n +2 "$work/out/progress.csv" 2> /dev/null | grep -c .; }
iterations() { tail -n +2 "$work/out/progress.csv" 2> /dev/null | cut -d, -f1 | tr '\n' ' '; }

mkdir -p "$work/stub"
cat > "$work/stub/srun" << 'EOF'
#!/usr/bin/env bash
echo "srun $*" >> "$SLURM_STUB_LOG"
n=1
output=/dev/stdout
while [ $# -gt 0 ]; do
  case "$1" in
    --ntasks=*) n=${1#--ntasks=} ;;
    --output=*) output=${1#--output=} ;;
    --*) ;;
    *) break ;;
  esac
  shift
done
pids=()
trap 'kill -TERM "${pids[@]}" 2> /dev/null' TERM INT
for ((t = 0; t < n; t++)); do
  SLURM_PROCID=$t "$@" > "${output//%t/$t}" 2>&1 &
  pids+=($!)
done
rc=0
for p in "${pids[@]}"; do
  while :; do
    wait "$p"
    r=$?
    kill -0 "$p" 2> /dev/null || break
  done
  [ $r -ne 0 ] && rc=$r
done
exit $rc
EOF
cat > "$work/stub/scontrol" << 'EOF'
#!/usr/bin/env bash
echo "scontrol $*" >> "$SLURM_STUB_LOG"
case "$1 $2" in
  "show hostnames") printf '%s\n' $SLURM_STUB_NODES ;;
  "requeue "*) ;;
  *) exit 1 ;;
esac
EOF
chmod +x "$work/stub/srun" "$work/stub/scontrol"
"$bin/copo" keygen --out "$work/keys" > /dev/null || { echo "FAIL: copo keygen"; exit 1; }
template() {  # template TOTAL_STEPS: a trial as a user would hand it over
  printf '%s\n' \
    'env { scenario: "bottleneck" num_agents: 5 max_episode_steps: 100 respawn_until_step: 100 }' \
    'algorithm { name: "ipo" seed: 1 threads: 1 }' "total_env_steps: $1" \
    'train_batch_env_steps: 256' 'checkpoint_every: 1' 'workers: 9' 'out_dir: "/elsewhere"' \
    'obs_dim: 96' > "$work/trial.txtpb"
}
submit() {  # submit NODES NTASKS LOG: the batch script in the background; its pid in $job
  SLURM_STUB_NODES="$1" SLURM_JOB_NODELIST=stub SLURM_JOB_NUM_NODES=$(echo "$1" | wc -w) \
    SLURM_NTASKS="$2" SLURM_JOB_ID=4242 SLURM_SUBMIT_DIR="$work" SLURM_STUB_LOG="$work/stub.log" \
    COPO_KEYS="$work/keys" COPO_BIN="$bin" COPO_OUT="$work/out" COPO_LEARNER_HOST=127.0.0.1 \
    PATH="$work/stub:$PATH" timeout -k 5 90 ip netns exec "$ns" bash "$sbatch" "$work/trial.txtpb" \
    > "$3" 2>&1 &
  job=$!
}
finish() {  # finish SECONDS: the job's exit status, 124 if it is still running by then
  for _ in $(seq $(($1 * 10))); do kill -0 "$job" 2> /dev/null || break; sleep 0.1; done
  kill -0 "$job" 2> /dev/null && { kill -TERM "$job"; wait "$job"; job=; return 124; }
  wait "$job"
  local rc=$?
  job=
  return $rc
}

# 1. One node, 4 task slots, the learner's 2 CPUs: 2 workers.
template 768
submit node1 4 "$work/job1.log"
finish 60
rc=$?
[ $rc -eq 0 ] && [ "$(iterations)" = "1 2 3 " ] && ok "a one-node job trains 3 iterations and exits 0" \
  || bad "one-node job: exit $rc, iterations '$(iterations)': $(tail -3 "$work/job1.log")"
grep -q '^workers: 2$' "$work/out/trial.txtpb" && grep -q "^out_dir: \"$work/out\"$" "$work/out/trial.txtpb" \
  && [ "$(grep -c '^workers:' "$work/out/trial.txtpb")" = 1 ] \
  && ok "the job's trial sets workers and out_dir once" || bad "trial: $(cat "$work/out/trial.txtpb")"
[ -s "$work/out/logs/worker_0.log" ] && [ -s "$work/out/logs/worker_1.log" ] \
  && [ ! -e "$work/out/logs/worker_2.log" ] && ok "two worker tasks, one log each" \
  || bad "worker logs: $(ls "$work/out/logs")"

# 2. Three nodes of 2 slots: 4 workers off node1; USR1 stops it at a checkpoint.
template 5120
: > "$work/stub.log"
submit "node1 node2 node3" 6 "$work/job2.log"
for _ in $(seq 300); do [ "$(rows)" -ge 5 ] && break; sleep 0.1; done
grep -q "resuming" "$work/job2.log" && ok "a job on a folder with a checkpoint resumes" \
  || bad "no resume: $(head -3 "$work/job2.log")"
# The batch shell is the child of timeout and ip netns exec (which execs into bash).
batch=$(pgrep -P "$job" -x bash | head -1)
kill -USR1 "$batch"
finish 30
rc=$?
last=$(tail -n 1 "$work/out/progress.csv" | cut -d, -f1)
ckpt=$(sed 's/checkpoint_0*\([0-9][0-9]*\)\.pb/\1/' "$work/out/checkpoints/latest")
[ $rc -eq 0 ] && [ "$ckpt" = "$last" ] && [ "$last" -lt 20 ] \
  && ok "USR1 stops the learner at a checkpoint of its last iteration ($last)" \
  || bad "USR1: exit $rc, checkpoint $ckpt, last row $last: $(tail -3 "$work/job2.log")"
grep -q "^scontrol requeue 4242$" "$work/stub.log" && ok "and the job asks to be requeued" \
  || bad "no requeue: $(cat "$work/stub.log")"
grep -q -- "--ntasks=4 .*--nodes=2 --exclude=node1" "$work/stub.log" \
  && grep -q -- "--nodelist=node1" "$work/stub.log" \
  && ok "the learner runs on node1, 4 workers on the 2 other nodes" \
  || bad "srun steps: $(grep srun "$work/stub.log")"

# 3. The requeued job finishes the budget: 20 iterations, none twice.
submit "node1 node2 node3" 6 "$work/job3.log"
finish 80
rc=$?
its=$(iterations)
[ $rc -eq 0 ] && [ "$its" = "$(seq -s ' ' 1 20) " ] \
  && ok "the requeued job resumes and completes iterations 1..20" \
  || bad "requeued job: exit $rc, $(rows) rows: $(tail -3 "$work/job3.log")"
[ $failed -eq 0 ] && echo "slurm check passed" || echo "slurm check FAILED"
exit $failed
