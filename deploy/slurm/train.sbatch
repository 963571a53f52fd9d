#!/usr/bin/env bash
# One copo trial across a Slurm allocation: the learner on the first node, the rollout
# workers on the other nodes (on the first one too when the allocation has one node).
#
#   sbatch deploy/slurm/train.sbatch /shared/trials/roundabout.txtpb
#
# The trial file is a resolved TrialConfig (params.txtpb of a short `copo train`, or by
# hand with obs_dim); this script writes its own copy, out_dir/trial.txtpb, with out_dir,
# learner_port, keys_dir and workers set for the job. The results folder is what the nodes
# share: the trial's own CURVE keys are made there (OUT/keys, 0700) unless COPO_KEYS names
# others, and the learner writes where it listens into OUT/learner.endpoints, which the
# workers read. Settings, from the environment:
#   COPO_OUT       results folder, shared (default: $SLURM_SUBMIT_DIR/results/copo-$SLURM_JOB_ID)
#   COPO_BIN       folder with copo, copo-learner and copo-worker (default: $SLURM_SUBMIT_DIR/build/bin)
#   COPO_KEYS      keys directory to use instead of the trial's own (copo keygen --out DIR)
#   COPO_PORT      fragments port, weights on COPO_PORT + 1 (default 0: any free pair)
#   COPO_WORKERS   worker processes (default: every task slot not on the learner's node)
#   COPO_LEARNER_CPUS  CPUs for the learner (default 2, for algorithm threads: 2)
#   COPO_LEARNER_HOST  the name or address the workers connect to (default: the first
#                  node's NodeAddr, as Slurm knows it, else its name)
# A requeued job (same job id, same results folder) resumes from the last checkpoint.
# Needs Slurm 20.11 or newer (srun --exact).
#
#SBATCH --job-name=copo
#SBATCH --nodes=3
#SBATCH --ntasks-per-node=8
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --output=copo-%j.out
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --signal=B:USR1@300
set -euo pipefail

trial_in="${1:?usage: sbatch train.sbatch TRIAL.txtpb}"
submit="${SLURM_SUBMIT_DIR:-$PWD}"
out="${COPO_OUT:-$submit/results/copo-${SLURM_JOB_ID}}"
bin="${COPO_BIN:-$submit/build/bin}"
keys="${COPO_KEYS:-$out/keys}"
port="${COPO_PORT:-0}"
learner_cpus="${COPO_LEARNER_CPUS:-2}"

mapfile -t nodes < <(scontrol show hostnames "$SLURM_JOB_NODELIST")
first="${nodes[0]}"
# (|| true: under set -e a scontrol that cannot show nodes would end this shell)
addr=$(scontrol show node "$first" 2> /dev/null | grep -o 'NodeAddr=[^ ]*' | cut -d= -f2) || true
learner_host="${COPO_LEARNER_HOST:-${addr:-$first}}"
per_node=$((${SLURM_NTASKS:-$SLURM_JOB_NUM_NODES} / SLURM_JOB_NUM_NODES))
worker_nodes=()
if [ "${#nodes[@]}" -gt 1 ]; then
  worker_nodes=(--nodes=$((${#nodes[@]} - 1)) --exclude="$first")
  workers="${COPO_WORKERS:-$(((${#nodes[@]} - 1) * per_node))}"
else
  workers="${COPO_WORKERS:-$((per_node > learner_cpus ? per_node - learner_cpus : 1))}"
fi
mkdir -p "$out/logs"
# The trial's own keys, made once in the results folder and kept for its requeues.
if [ -z "${COPO_KEYS:-}" ] && [ ! -e "$keys/learner.key" ]; then
  "$bin/copo" keygen --out "$keys" > /dev/null || { echo "copo: cannot make keys in $keys" >&2; exit 5; }
fi
for f in learner.key learner.pub worker.key worker.pub; do
  [ -r "$keys/$f" ] || { echo "copo: $keys/$f is missing (copo keygen --out $keys)" >&2; exit 2; }
done

# The job's trial: the template without the settings this job decides, then those.
trial="$out/trial.txtpb"
grep -vE '^(out_dir|learner_address|learner_port|keys_dir|workers):' "$trial_in" > "$trial.tmp"
cat >> "$trial.tmp" << EOF
out_dir: "$out"
learner_address: "tcp://0.0.0.0"
learner_port: $port
keys_dir: "$keys"
workers: $workers
EOF
mv "$trial.tmp" "$trial"
resume=()
[ -s "$out/checkpoints/latest" ] && resume=(--resume)
rm -f "$out/learner.endpoints"

worker_hosts="${nodes[*]:1}"
echo "copo: learner on $first (workers connect to $learner_host), $workers workers on" \
  "${worker_hosts:-$first}; results in $out${resume:+, resuming}"
srun --nodes=1 --ntasks=1 --cpus-per-task="$learner_cpus" --exact --nodelist="$first" \
  --job-name=copo-learner \
  --output="$out/logs/learner.stderr" --open-mode=append \
  "$bin/copo-learner" --trial "$trial" --bind tcp://0.0.0.0 --advertise "$learner_host" \
  --keys "$keys" --no-console-log "${resume[@]}" &
learner=$!

# Shortly before the time limit (--signal above): stop the learner and requeue; the next
# run resumes from its latest periodic checkpoint.
requeue=0
stop_learner() {
  # srun turns a SIGTERM of its own into SIGKILL for its tasks, so ask Slurm to deliver
  # SIGTERM to the learner's step; without a Slurm to ask, signal srun.
  local step  # (|| true: under set -e a failed look-up would end this shell)
  step=$(squeue -h -s -j "$SLURM_JOB_ID" -o '%i %j' 2> /dev/null | awk '$2 == "copo-learner" { print $1 }') || true
  step=${step%%$'\n'*}
  # (return 0: a bare return in a trap gives the interrupted wait's 128+10, fatal here)
  [ -n "$step" ] && scancel --signal=TERM "$step" 2> /dev/null && return 0
  kill -TERM "$learner" 2> /dev/null || true
}
on_usr1() {
  requeue=1
  echo "copo: time limit near; stopping the learner to requeue"
  stop_learner
}
trap on_usr1 USR1

# Workers start once the learner has bound (it writes learner.endpoints then).
for _ in $(seq 600); do
  [ -s "$out/learner.endpoints" ] && break
  kill -0 "$learner" 2> /dev/null || break
  sleep 0.2
done
if [ ! -s "$out/learner.endpoints" ]; then
  echo "copo: the learner did not come up; see $out/logs/learner.log" >&2
  kill -TERM "$learner" 2> /dev/null || true
  wait "$learner" || true
  exit 1
fi
# One task per worker; Slurm's task rank is the worker index (it seeds its random streams).
srun --ntasks="$workers" --cpus-per-task=1 --exact "${worker_nodes[@]}" \
  --output="$out/logs/worker_%t.stderr" --open-mode=append \
  bash -c 'exec "$0" --trial "$1" --endpoints "$2" --keys "$3" --no-console-log --index "$SLURM_PROCID"' \
  "$bin/copo-worker" "$trial" "$out/learner.endpoints" "$keys" &
workers_step=$!

rc=0
while :; do
  wait "$learner" && rc=0 || rc=$?
  kill -0 "$learner" 2> /dev/null || break  # a signal interrupted wait; the learner runs on
done
# The learner's STOP ends the workers; give stragglers a little time.
for _ in $(seq 150); do
  kill -0 "$workers_step" 2> /dev/null || break
  sleep 0.2
done
kill -TERM "$workers_step" 2> /dev/null || true
wait "$workers_step" 2> /dev/null || true
echo "copo: learner exited with $rc; progress in $out/progress.csv"
# 7 is the learner's "interrupted": it stopped before the budget, so run again. A learner
# that finished the budget meanwhile (0) needs no second run.
if [ "$requeue" = 1 ] && [ "$rc" = 7 ]; then
  echo "copo: requeueing job $SLURM_JOB_ID"
  scontrol requeue "$SLURM_JOB_ID" || exit 7
  exit 0  # Slurm may end this shell first; either way the job runs again
fi
exit "$rc"
