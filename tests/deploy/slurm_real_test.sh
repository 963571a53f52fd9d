#!/usr/bin/env bash
# copo under a real Slurm (Debian's slurm-wlm 22.05 with munge) of three nodes: slurmctld
# and three slurmd, each node a network namespace with its own address (10.79.0.11 - 13 on
# a bridge) and its own hostname (node1 .. node3), the controller in a fourth (copoctl,
# 10.79.0.10). The filesystem is the one of this box: the results folder is shared, except
# for a tmpfs that only the controller mounts (a folder the nodes cannot see).
#   1. deploy/slurm/train.sbatch on one node: 3 iterations, exit 0, the trial's own keys in
#      OUT/keys and the learner's endpoints, by the node's address, in OUT/learner.endpoints;
#   2. the same folder with a budget of 20 iterations: `scancel --signal=USR1 --batch` (what
#      --signal=B:USR1@300 sends before the time limit) makes the job requeue itself, and
#      the second run resumes and completes iterations 1..20, each once;
#   3. `copo experiment --launcher slurm` refuses, with one line and nothing submitted: no
#      sbatch on PATH, a partition Slurm does not know (sbatch's message), a results folder
#      the nodes do not share;
#   4. an experiment of 4 small trials, one trained already: the other 3 go as one job array
#      across the nodes (one per node); rerun at once, the command submits nothing more.
#      Mid-trial one node's slurmd and every process on it are killed, and another task is
#      `scontrol requeue`d: every trial still ends with iterations 1..20 exactly once and the
#      policy of an uninterrupted run, and the report job writes the report once;
#   5. one trial across three nodes (train.sbatch): the learner on node1, its 4 workers on
#      node2 and node3, reaching it through the endpoints in the results folder: iterations
#      1..10 once, the policy of the same trial run by `copo train` on one box.
#
#   slurm_real_test.sh BIN_DIR   (root; SKIP, exit 77, without slurmctld/slurmd/munged
#                                 or where they or the namespaces cannot start)
set -u
bin="${1:?usage: slurm_real_test.sh BIN_DIR}"
bin=$(cd "$bin" && pwd)
sbatch_script=$(cd "$(dirname "$0")/../../deploy/slurm" && pwd)/train.sbatch
skip() { echo "SKIP: $*"; exit 77; }

if [ "${2:-}" != --inside ]; then
  # Outside: the namespaces and the folder; the rest runs inside the controller's namespace
  # (with a mount and UTS namespace of its own); then whatever is left in them goes.
  [ "$(id -u)" -eq 0 ] || skip "needs root (slurmd runs jobs as root here)"
  for t in munged slurmctld slurmd sbatch scontrol sinfo scancel squeue srun unshare nsenter; do
    command -v "$t" > /dev/null || PATH="$PATH:/usr/sbin" command -v "$t" > /dev/null \
      || skip "$t is not installed (Debian: apt-get install slurm-wlm munge)"
  done
  tag="copo-slr-$$"
  namespaces=()
  work=$(mktemp -d)
  inner=
  cleanup() {
    [ -n "$inner" ] && kill -TERM "$inner" 2> /dev/null && wait "$inner" 2> /dev/null
    for ns in "${namespaces[@]}"; do
      for p in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$p" 2> /dev/null; done
    done
    for ns in "${namespaces[@]}"; do
      for _ in $(seq 20); do [ -z "$(ip netns pids "$ns" 2> /dev/null)" ] && break; sleep 0.1; done
      ip netns del "$ns" 2> /dev/null
    done
    umount "$work/local" 2> /dev/null
    rm -rf "$work"
  }
  trap cleanup EXIT
  trap 'exit 143' TERM INT HUP
  ip netns add "$tag-sw" 2> /dev/null || skip "network namespaces refused"
  namespaces+=("$tag-sw")
  ip -n "$tag-sw" link add br0 type bridge && ip -n "$tag-sw" link set br0 up \
    || skip "no bridge in a namespace"
  host() {  # host NAME LAST_OCTET
    local ns="$tag-$1"
    ip netns add "$ns" || return 1
    namespaces+=("$ns")
    ip link add name eth0 netns "$ns" type veth peer name "p$1" netns "$tag-sw" \
      && ip -n "$tag-sw" link set "p$1" master br0 up \
      && ip -n "$ns" addr add "10.79.0.$2/24" dev eth0 && ip -n "$ns" link set eth0 up \
      && ip -n "$ns" link set lo up
  }
  { host ctl 10 && host n1 11 && host n2 12 && host n3 13; } 2> /dev/null \
    || skip "veth pairs in namespaces refused"
  # nsenter rather than ip netns exec, which remounts /sys without the cgroup mounts that
  # slurmd looks for. In the background so that a signal here reaches cleanup at once.
  PATH="$PATH:/usr/sbin" WORK="$work" TAG="$tag" timeout -k 5 560 \
    nsenter --net="/run/netns/$tag-ctl" unshare --uts --mount --propagation private \
    bash "$0" "$bin" --inside &
  inner=$!
  wait "$inner"
  rc=$?
  inner=
  exit $rc
fi

# Inside the controller's namespaces, in $WORK.
work="$WORK"
tag="$TAG"
daemons=()
node_pid=()
stop_daemons() {
  for p in "${daemons[@]}" "${node_pid[@]}"; do kill -TERM "$p" 2> /dev/null; done
  for p in "${daemons[@]}" "${node_pid[@]}"; do
    for _ in $(seq 30); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2> /dev/null
  done
}
trap stop_daemons EXIT
trap 'exit 143' TERM INT HUP
failed=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; failed=1; }
rows() { tail -n +2 "$1/progress.csv" 2> /dev/null | grep -c .; }
iterations() { tail -n +2 "$1/progress.csv" 2> /dev/null | cut -d, -f1 | tr '\n' ' '; }
field() { scontrol show job "$1" -o 2> /dev/null | grep -o "\b$2=[^ ]*" | head -1 | cut -d= -f2; }
policy() { "$bin/copo" export --checkpoint "$1" --npz "$1.npz" > /dev/null 2>&1 && md5sum < "$1.npz"; }
logs() {  # the daemons' and the jobs' last words, for a failure
  for f in "$work"/log/*.log "$work"/copo-*.out "$@"; do
    [ -s "$f" ] && { echo "--- $f"; tail -n 8 "$f"; }
  done
}
wait_done() {  # wait_done JOB SECONDS: until the job has ended (COMPLETED, FAILED, ...)
  local s
  for _ in $(seq $(($2 * 5))); do
    s=$(field "$1" JobState)
    case "$s" in COMPLETED | FAILED | CANCELLED | TIMEOUT | OUT_OF_MEMORY) break ;; esac
    sleep 0.2
  done
  field "$1" JobState
}

# Names: a hosts file of our own in this mount namespace, inherited by the nodes'.
printf '127.0.0.1 localhost\n10.79.0.10 copoctl\n10.79.0.11 node1\n10.79.0.12 node2\n10.79.0.13 node3\n' \
  > "$work/hosts"
mount --bind "$work/hosts" /etc/hosts || skip "cannot give the namespace its own /etc/hosts"
hostname copoctl

# munged as root on its own key and socket; Slurm finds the socket through AuthInfo. A
# socket on the filesystem reaches every network namespace.
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log"
chmod 0711 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 0400 "$work/munge/munge.key"
munged -F --force -S "$work/munge/socket" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/log/munged.log" \
  --seed-file="$work/munge/seed" 2> "$work/log/munged.err" &
daemons+=($!)
for _ in $(seq 50); do [ -S "$work/munge/socket" ] && break; sleep 0.1; done
[ -S "$work/munge/socket" ] || skip "munged did not start: $(tail -n 2 "$work"/log/munged.*)"

# 4 CPUs a node on a box of fewer (config_overrides): room for a learner's 2 and 2 workers.
cat > "$work/slurm.conf" << EOF
ClusterName=copotest
SlurmctldHost=copoctl(10.79.0.10)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=6817
SlurmdPort=6818
AuthType=auth/munge
CredType=cred/munge
# cred_expire is also how long a requeued job waits before it may start again.
AuthInfo=socket=$work/munge/socket,cred_expire=5
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool/%n
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd-%n.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd-%n.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
MpiDefault=none
ReturnToService=2
JobRequeue=1
# A node that stops answering is down within seconds, and its jobs requeued.
SlurmdTimeout=6
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
SchedulerParameters=sched_interval=2
MailProg=/bin/true
NodeName=node1 NodeAddr=10.79.0.11 CPUs=4 RealMemory=1000 State=UNKNOWN
NodeName=node2 NodeAddr=10.79.0.12 CPUs=4 RealMemory=1000 State=UNKNOWN
NodeName=node3 NodeAddr=10.79.0.13 CPUs=4 RealMemory=1000 State=UNKNOWN
PartitionName=copo Nodes=node[1-3] Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" > "$work/log/slurmctld.err" 2>&1 &
daemons+=($!)
start_node() {  # start_node K: slurmd of nodeK in its namespace, with its hostname
  nsenter --net="/run/netns/$tag-n$1" unshare --uts --mount --propagation private \
    sh -c "hostname node$1 && exec slurmd -D -N node$1 -f $SLURM_CONF" \
    >> "$work/log/slurmd-node$1.err" 2>&1 &
  node_pid[$1]=$!
  disown "$!"  # its death by SIGKILL below is no news to report
}
for k in 1 2 3; do start_node $k; done
idle() { [ "$(sinfo -h -N -o '%N %t' 2> /dev/null | grep -c ' idle$')" -eq 3 ]; }
for _ in $(seq 150); do idle && break; sleep 0.2; done
idle || { logs; skip "slurmctld and three slurmd did not bring the nodes up"; }
ok "$(sinfo -V): nodes $(sinfo -h -N -o '%N' | tr '\n' ' ')idle"
# A folder of the controller alone: mounted after the nodes started, so they do not see it.
mkdir -p "$work/local" && mount -t tmpfs -o size=16m tmpfs "$work/local" \
  || skip "cannot mount a tmpfs"

out="$work/out"
template() {  # template TOTAL_STEPS [MORE...]: a trial as a user would hand it over
  printf '%s\n' \
    'env { scenario: "bottleneck" num_agents: 5 max_episode_steps: 100 respawn_until_step: 100 }' \
    'algorithm { name: "ipo" seed: 1 threads: 1 }' "total_env_steps: $1" \
    'train_batch_env_steps: 256' 'checkpoint_every: 1' 'workers: 9' 'out_dir: "/elsewhere"' \
    'obs_dim: 96' "${@:2}" > "$work/trial-$1.txtpb"
}
submit() {  # submit OUT TOTAL_STEPS SBATCH_OPTIONS...: the job id (train.sbatch)
  local dir=$1 steps=$2
  shift 2
  template "$steps"
  (cd "$work" && env COPO_BIN="$bin" COPO_OUT="$dir" \
    sbatch --parsable "$@" --time=15 "$sbatch_script" "$work/trial-$steps.txtpb")
}
ckpt() { sed 's/checkpoint_0*\([0-9][0-9]*\)\.pb/\1/' "$1/checkpoints/latest" 2> /dev/null; }

# 1. A short job to the end, on one node.
t0=$SECONDS
job=$(submit "$out" 768 --nodes=1 --ntasks-per-node=4) || { logs; echo "FAIL: sbatch refused the script"; exit 1; }
state=$(wait_done "$job" 60)
[ "$state" = COMPLETED ] && [ "$(field "$job" ExitCode)" = 0:0 ] && [ "$(iterations "$out")" = "1 2 3 " ] \
  && [ "$(ckpt "$out")" = 3 ] && ok "job $job: 3 iterations, a checkpoint of the last, exit 0 ($((SECONDS - t0)) s)" \
  || { bad "job $job: $state, exit $(field "$job" ExitCode), iterations '$(iterations "$out")'"; logs "$out/logs/learner.log"; }
grep -q '^workers: 2$' "$out/trial.txtpb" && [ -s "$out/logs/worker_1.log" ] && [ ! -e "$out/logs/worker_2.log" ] \
  && ok "the learner's 2 CPUs and 2 worker tasks on one node" \
  || bad "workers: $(grep '^workers' "$out/trial.txtpb"), logs $(ls "$out/logs" | tr '\n' ' ')"
[ "$(stat -c %a "$out/keys" 2> /dev/null)" = 700 ] && [ -s "$out/keys/authorized/worker.pub" ] \
  && grep -Eq '^fragments tcp://10\.79\.0\.1[123]:[0-9]+$' "$out/learner.endpoints" \
  && ok "the trial's own keys in OUT/keys (0700); endpoints by the node's address: $(head -1 "$out/learner.endpoints")" \
  || bad "keys $(stat -c %a "$out/keys" 2>&1), endpoints $(cat "$out/learner.endpoints" 2>&1)"

# 2. USR1 to the batch shell: the job stops the learner and requeues itself.
t0=$SECONDS
job=$(submit "$out" 5120 --nodes=1 --ntasks-per-node=4) || { logs; echo "FAIL: sbatch refused the script"; exit 1; }
for _ in $(seq 300); do [ "$(rows "$out")" -ge 6 ] && break; sleep 0.2; done
[ "$(rows "$out")" -ge 6 ] || bad "job $job wrote no new rows: $(field "$job" JobState)"
scancel --signal=USR1 --batch "$job" || bad "scancel --signal=USR1 --batch $job"
for _ in $(seq 150); do [ "$(field "$job" Restarts)" = 1 ] && break; sleep 0.2; done
[ "$(field "$job" Restarts)" = 1 ] && ok "USR1: job $job requeued itself after $(rows "$out") iterations" \
  || { bad "USR1: job $job not requeued: $(field "$job" JobState)"; logs; }
state=$(wait_done "$job" 120)
its=$(iterations "$out")
[ "$state" = COMPLETED ] && [ "$(field "$job" ExitCode)" = 0:0 ] && [ "$its" = "$(seq -s ' ' 1 20) " ] \
  && [ "$(ckpt "$out")" = 20 ] && ok "the requeued run resumed and completed iterations 1..20, each once ($((SECONDS - t0)) s)" \
  || { bad "requeued job $job: $state, iterations '$its'"; logs; }
[ "$(grep -c 'resuming' "$work/copo-$job.out")" = 2 ] && grep -q "requeueing job $job" "$work/copo-$job.out" \
  && ok "its output shows the first run requeueing and both runs resuming" \
  || { bad "output of job $job:"; cat "$work/copo-$job.out"; }

# 3. and 4. An experiment of 4 small trials of 20 iterations.
mkdir -p "$work/exp"
cat > "$work/exp/small.yaml" << 'EOF'
title: "Four small trials under Slurm"
episodes: 1
tests: [{}]
profiles:
  small: {algorithms: [ipo], scenarios: [bottleneck], seeds: [1, 2, 3, 4], steps: 5120, workers: 1,
          agents: 5, batch_steps: 256, episode_steps: 100, checkpoint_every: 2, learner_threads: 1,
          out: results}
EOF
exp_out="$work/exp/results"
trial_args() {  # the copo train arguments of seed $1, as the experiment gives them
  echo --env bottleneck --algo ipo --seed "$1" --steps 5120 --workers 1 --agents 5 --batch-steps 256 \
    --episode-steps 100 --checkpoint-every 2 --learner-threads 1 --rollout-streams 2
}
experiment() { "$bin/copo" experiment "$work/exp/small.yaml" --profile small --launcher slurm "$@"; }
# Seed 1 trained already here; seeds 2 - 4 uninterrupted, for their final policies.
"$bin/copo" train $(trial_args 1) --out "$exp_out/bottleneck/ipo/seed_1" > /dev/null 2>&1 \
  || bad "the local trial of seed 1"
for s in 2 3 4; do
  "$bin/copo" train $(trial_args $s) --no-picture --out "$work/ref/seed_$s" > /dev/null 2>&1 \
    || bad "the reference trial of seed $s"
done
before=$(md5sum < "$exp_out/bottleneck/ipo/seed_1/progress.csv")

PATH=/nonexistent "$bin/copo" experiment "$work/exp/small.yaml" --profile small --launcher slurm \
  > "$work/r1.log" 2>&1
rc=$?
[ $rc -eq 4 ] && grep -q "sbatch is not on PATH" "$work/r1.log" && [ "$(grep -c 'error' "$work/r1.log")" = 1 ] \
  && ok "no sbatch on PATH: refused in one line (exit 4)" || bad "no sbatch: exit $rc: $(cat "$work/r1.log")"
experiment --partition nope > "$work/r2.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "copo: error: sbatch refused the trials' array: .*invalid partition" -i "$work/r2.log" \
  && ok "an unknown partition: refused with sbatch's message: $(grep error "$work/r2.log" | sed 's/.*array: //')" \
  || bad "unknown partition: exit $rc: $(cat "$work/r2.log")"
experiment --out "$work/local/exp" > "$work/r3.log" 2>&1
rc=$?
[ $rc -eq 3 ] && grep -q "is not on storage the nodes share" "$work/r3.log" && [ -z "$(ls "$work/local/exp/slurm"/array-* 2> /dev/null)" ] \
  && ok "a results folder the nodes cannot see: refused (exit 3)" || bad "unshared folder: exit $rc: $(cat "$work/r3.log")"
# (The marker check's one-minute step has ended by then; nothing else may be there.)
[ "$(squeue -h -o %j | grep -c '^copo-small')" = 0 ] && ok "and nothing was submitted by the three" \
  || bad "jobs were left: $(squeue -h -o '%i %j %T')"

t0=$SECONDS
experiment --max-concurrent 3 --time 15 --slurm-arg=--exclusive > "$work/e1.log" 2>&1 \
  || { bad "copo experiment --launcher slurm: $(tail -3 "$work/e1.log")"; logs; }
array=$(sed -n 's/^submitted 3 trials as job array \([0-9]*\).*/\1/p' "$work/e1.log")
grep -q "^3 of 4 trials to train" "$work/e1.log" && [ -n "$array" ] \
  && ok "the 3 trials not yet trained go as job array $array" || bad "submission: $(cat "$work/e1.log")"
experiment --max-concurrent 3 --time 15 > "$work/e2.log" 2>&1
grep -q "nothing to submit" "$work/e2.log" && [ "$(squeue -h -o %j | grep -c -- '-report$')" = 1 ] \
  && ok "run again at once, the command submits nothing" || bad "second submission: $(cat "$work/e2.log")"
trial_of() { echo "$exp_out/bottleneck/ipo/seed_$(($1 + 2))"; }  # array task K trains seed K + 2
running() { [ "$(squeue -h -j "${array}_$1" -o %T 2> /dev/null)" = RUNNING ]; }
for _ in $(seq 600); do
  running 0 && running 1 && [ "$(rows "$(trial_of 0)")" -ge 3 ] && [ "$(rows "$(trial_of 1)")" -ge 3 ] && break
  sleep 0.2
done
victim=$(squeue -h -j "${array}_0" -o %N)
k=${victim#node}
echo "task ${array}_0 on $victim ($(rows "$(trial_of 0)") rows), task ${array}_1 on $(squeue -h -j "${array}_1" -o %N)"
# The node dies: its slurmd and every process on it, the trial's among them.
kill -KILL "${node_pid[$k]}" 2> /dev/null
for p in $(ip netns pids "$tag-n$k"); do kill -KILL "$p" 2> /dev/null; done
scontrol requeue "${array}_1" || bad "scontrol requeue ${array}_1"
for _ in $(seq 150); do sinfo -h -n "$victim" -o %t | grep -q down && break; sleep 0.2; done
sinfo -h -n "$victim" -o %t | grep -q down && ok "$victim is down once its slurmd is gone" \
  || bad "$victim: $(sinfo -h -n "$victim" -o %t)"
start_node "$k"  # it comes back (ReturnToService=2) for what follows
report=$(squeue -h -o '%i %j' | awk '$2 ~ /-report$/ { print $1 }')
state=$(wait_done "$report" 300)
echo "the array and the report took $((SECONDS - t0)) s"
for t in 0 1 2; do
  d=$(trial_of $t)
  r=$(field "${array}_$t" Restarts)
  [ "$(iterations "$d")" = "$(seq -s ' ' 1 20) " ] && [ "$(policy "$d")" = "$(policy "$work/ref/seed_$((t + 2))")" ] \
    && ok "task ${array}_$t (restarts ${r:-?}): iterations 1..20 once, the uninterrupted run's policy" \
    || { bad "task ${array}_$t: iterations '$(iterations "$d")'"; logs "$d/train.log" "$exp_out/slurm/task-${array}_$t.out"; }
done
[ "$(field "${array}_0" Restarts)" -ge 1 ] 2> /dev/null && [ "$(field "${array}_1" Restarts)" -ge 1 ] 2> /dev/null \
  && ok "the task on the dead node and the requeued one both ran again" \
  || bad "restarts: ${array}_0 $(field "${array}_0" Restarts), ${array}_1 $(field "${array}_1" Restarts)"
[ "$(md5sum < "$exp_out/bottleneck/ipo/seed_1/progress.csv")" = "$before" ] \
  && ok "the trial trained beforehand was not run again" || bad "seed 1 changed"
reports=$(cat "$exp_out"/slurm/report-*.out 2> /dev/null | grep -c "^wrote the report")
[ "$state" = COMPLETED ] && [ "$reports" = 1 ] && [ -s "$exp_out/report_small.md" ] \
  && grep -q "ipo" "$exp_out/report_small.md" \
  && ok "the report job ($report) wrote $exp_out/report_small.md once" \
  || { bad "report job $report: $state, written $reports times"; logs "$exp_out"/slurm/report-*.out; }

# 5. One trial across the three nodes: the learner on node1, 4 workers on node2 and node3.
t0=$SECONDS
wide="$work/wide"
for _ in $(seq 100); do idle && break; sleep 0.2; done
# The trial as copo train resolves it (every setting written out), run on one box first.
"$bin/copo" train --env bottleneck --agents 5 --episode-steps 100 --batch-steps 256 --algo ipo --seed 1 \
  --learner-threads 1 --rollout-streams 4 --workers 2 --checkpoint-every 1 --steps 2560 --no-picture \
  --out "$work/wide_ref" > /dev/null 2>&1 || bad "the one-box run of the wide trial"
job=$(cd "$work" && env COPO_BIN="$bin" COPO_OUT="$wide" sbatch --parsable --nodes=3 \
  --ntasks-per-node=2 --time=15 "$sbatch_script" "$work/wide_ref/params.txtpb") \
  || { logs; echo "FAIL: sbatch refused the three-node job"; exit 1; }
state=$(wait_done "$job" 150)
[ "$state" = COMPLETED ] && [ "$(iterations "$wide")" = "$(seq -s ' ' 1 10) " ] \
  && ok "job $job across three nodes: iterations 1..10 once ($((SECONDS - t0)) s)" \
  || { bad "job $job: $state, iterations '$(iterations "$wide")'"; logs "$wide/logs/learner.log" "$wide/logs/worker_0.log"; }
grep -q "learner on node1 .*4 workers on node2 node3" "$work/copo-$job.out" && [ -s "$wide/logs/worker_3.log" ] \
  && grep -q '^fragments tcp://10\.79\.0\.11:' "$wide/learner.endpoints" \
  && ok "its learner on node1 (endpoints $(head -1 "$wide/learner.endpoints" | cut -d' ' -f2)), 4 workers on node2 and node3" \
  || { bad "placement: $(head -2 "$work/copo-$job.out")"; cat "$wide/learner.endpoints"; }
[ "$(policy "$wide")" = "$(policy "$work/wide_ref")" ] \
  && ok "and it ends with the policy of the same trial on one box" || bad "the wide trial's policy differs from one box's"
[ $failed -eq 0 ] && echo "slurm real test passed" || echo "slurm real test FAILED"
exit $failed
