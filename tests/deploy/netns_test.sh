#!/usr/bin/env bash
# Multi-host test on one machine: the learner and the workers each get a Linux network
# namespace of their own, cabled by veth pairs to a bridge that lives in a further
# "switch" namespace, so they can only reach each other over real IP addresses
# (10.77.0.0/24) and through CURVE. Nothing is added to the root namespace.
#
#   netns_test.sh BIN_DIR     (BIN_DIR holds copo-learner and copo-worker; copo for keygen)
#
# 1. A learner without keys refuses to bind 10.77.0.1.
# 2. Learner on 10.77.0.1, workers on .2 and .3 with the authorised key: the trial of 3
#    iterations completes, every process exits 0, the bytes went over the veth.
# 3. A worker on .4 with a fresh key pair that is not in authorized/ (it knows learner.pub):
#    for 4 s the learner counts nothing and keeps waiting, and the worker never hears the
#    learner; then an authorised worker joins and the same learner finishes its iteration.
#
# Needs root and network namespaces; where `ip netns add` is refused it prints SKIP and
# exits 77 (ctest's SKIP_RETURN_CODE). Every process is started under `timeout`, and the
# EXIT trap kills what is left by its id and deletes the namespaces.
set -u
bin="${1:?usage: netns_test.sh BIN_DIR}"
bin=$(cd "$bin" && pwd)
py=/usr/bin/python3
skip() { echo "SKIP: $*"; exit 77; }
for exe in copo-learner copo-worker; do
  [ -x "$bin/$exe" ] || { echo "FAIL: $bin/$exe is missing (build first)"; exit 1; }
done
command -v ip > /dev/null || skip "no 'ip' command (apt-get install iproute2)"
[ "$(id -u)" -eq 0 ] || skip "network namespaces need root"

tag="copo-nt-$$"  # namespace names; the pid keeps parallel runs apart
# A run that was SIGKILLed cannot clean up: remove namespaces whose run is gone.
for ns in $(ip netns list 2> /dev/null | awk '{print $1}' | grep '^copo-nt-'); do
  pid=${ns#copo-nt-}
  pid=${pid%%-*}
  [ -d "/proc/$pid" ] || ip netns del "$ns" 2> /dev/null
done

work=$(mktemp -d)
pids=()
namespaces=()
cleanup() {
  local p ns
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  for _ in $(seq 30); do
    local alive=0
    for p in "${pids[@]}"; do running "$p" && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2> /dev/null; done
  wait 2> /dev/null
  for ns in "${namespaces[@]}"; do
    # Anything still inside one of our namespaces was started by this test.
    for p in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$p" 2> /dev/null; done
    ip netns del "$ns" 2> /dev/null
  done
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

passed=0
failed=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
# A finished child stays a zombie until waited for, and kill -0 still finds a zombie.
running() { [ -r "/proc/$1/stat" ] && ! awk '{exit $3 != "Z"}' "/proc/$1/stat" 2> /dev/null; }
wait_exit() {  # wait_exit PID SECONDS: its exit status, or 124 if still running by then
  for _ in $(seq $(($2 * 10))); do
    running "$1" || break
    sleep 0.1
  done
  running "$1" && return 124
  wait "$1"
}
rows() { tail -n +2 "$1/progress.csv" 2> /dev/null | grep -c .; }
log_tail() { tail -n 4 "$1" 2> /dev/null | tr '\n' '|'; }

# The network: a switch namespace with a bridge, one namespace per host.
start=$SECONDS
sw="$tag-sw"
if ! err=$(ip netns add "$sw" 2>&1); then
  skip "the kernel refuses network namespaces here ($err)"
fi
namespaces+=("$sw")
ip -n "$sw" link add br0 type bridge && ip -n "$sw" link set br0 up \
  || { echo "FAIL: cannot make a bridge in a namespace"; exit 1; }
host() {  # host NAME LAST_OCTET: a namespace with eth0 at 10.77.0.LAST_OCTET on the bridge
  local ns="$tag-$1"
  ip netns add "$ns" || return 1
  namespaces+=("$ns")
  ip link add name eth0 netns "$ns" type veth peer name "p$1" netns "$sw" \
    && ip -n "$sw" link set "p$1" master br0 up \
    && ip -n "$ns" addr add "10.77.0.$2/24" dev eth0 \
    && ip -n "$ns" link set eth0 up \
    && ip -n "$ns" link set lo up
}
if ! { host learner 1 && host w1 2 && host w2 3 && host rogue 4; } 2> "$work/ip.err"; then
  if grep -qiE "not supported|permission|operation not permitted" "$work/ip.err"; then
    skip "veth pairs are refused here: $(head -1 "$work/ip.err")"
  fi
  echo "FAIL: cannot build the test network: $(cat "$work/ip.err")"
  exit 1
fi

# Keys: copo keygen when it exists, else the same layout by hand with pyzmq.
keys="$work/keys"
rogue="$work/rogue-keys"
pyzmq_pair() {  # pyzmq_pair DIR NAME
  $py - "$1" "$2" << 'PY'
import os, sys, zmq
d, name = sys.argv[1], sys.argv[2]
pub, sec = zmq.curve_keypair()
fd = os.open(os.path.join(d, name + ".key"), os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
os.write(fd, b"# CURVE secret key '" + name.encode() + b"'\n" + sec + b"\n")
os.close(fd)
with open(os.path.join(d, name + ".pub"), "wb") as f:
    f.write(b"# CURVE public key '" + name.encode() + b"'\n" + pub + b"\n")
PY
}
make_keys() {  # make_keys DIR: learner and worker pairs, the worker authorised
  if [ -x "$bin/copo" ] && "$bin/copo" keygen --out "$1" > "$work/keygen.log" 2>&1 \
    && [ -s "$1/learner.key" ] && [ -s "$1/worker.key" ] && [ -s "$1/authorized/worker.pub" ]; then
    keygen="copo keygen"
    return 0
  fi
  keygen=pyzmq
  rm -rf "$1"
  mkdir -p "$1/authorized" && pyzmq_pair "$1" learner && pyzmq_pair "$1" worker \
    && cp "$1/worker.pub" "$1/authorized/worker.pub"
}
make_keys "$keys" || { echo "FAIL: cannot make CURVE keys (neither copo keygen nor python3-zmq)"; exit 1; }
# The rogue knows the learner's public key but has its own pair, not in authorized/.
make_keys "$rogue" || { echo "FAIL: cannot make the rogue's keys"; exit 1; }
cp -f "$keys/learner.pub" "$rogue/learner.pub"
cmp -s "$keys/worker.pub" "$rogue/worker.pub" && { echo "FAIL: the rogue's key is not fresh"; exit 1; }

trial() {  # trial OUT_DIR TOTAL_STEPS WORKERS
  cat << EOF
env { scenario: "bottleneck" num_agents: 5 max_episode_steps: 100 respawn_until_step: 100 }
algorithm { name: "ipo" seed: 1 threads: 1 }
total_env_steps: $2
train_batch_env_steps: 256
workers: $3
checkpoint_every: 1
out_dir: "$1"
learner_address: "tcp://10.77.0.1"
learner_port: 5555
obs_dim: 96
EOF
}
endpoints=(--fragments tcp://10.77.0.1:5555 --weights tcp://10.77.0.1:5556)
run_in() {  # run_in HOST LIMIT_S LOG CMD...: in the background; its pid in $last
  local ns="$tag-$1" limit=$2 log=$3
  shift 3
  timeout -k 5 "$limit" ip netns exec "$ns" "$@" > "$log" 2>&1 &
  last=$!
  pids+=("$last")
}
learner_started() {  # learner_started LOG: until it has bound (at most 15 s)
  for _ in $(seq 150); do
    grep -q "fragments at" "$1" 2> /dev/null && return 0
    sleep 0.1
  done
  return 1
}

# 1. Beyond loopback, no keys, no learner.
mkdir -p "$work/nokeys"
trial "$work/nokeys" 256 1 > "$work/nokeys.txtpb"
timeout 20 ip netns exec "$tag-learner" "$bin/copo-learner" --trial "$work/nokeys.txtpb" \
  > "$work/nokeys.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "beyond loopback needs CURVE keys" "$work/nokeys.log" \
  && ok "a learner without keys refuses to bind 10.77.0.1" \
  || bad "no-keys learner rc=$rc: $(log_tail "$work/nokeys.log")"

# 2. Three hosts, CURVE on: 768 env steps in batches of 256 are 3 iterations.
mkdir -p "$work/a"
trial "$work/a" 768 2 > "$work/a.txtpb"
rx0=$(ip netns exec "$tag-learner" cat /sys/class/net/eth0/statistics/rx_bytes)
run_in learner 90 "$work/a-learner.log" "$bin/copo-learner" --trial "$work/a.txtpb" \
  --bind tcp://10.77.0.1 --keys "$keys"
learner=$last
if learner_started "$work/a-learner.log"; then
  grep -q "(CURVE)" "$work/a-learner.log" && ok "the learner binds 10.77.0.1 with CURVE" \
    || bad "no CURVE: $(log_tail "$work/a-learner.log")"
  workers=()
  for w in 1 2; do
    run_in "w$w" 90 "$work/a-w$w.log" "$bin/copo-worker" --trial "$work/a.txtpb" \
      "${endpoints[@]}" --index $((w - 1)) --keys "$keys"
    workers+=("$last")
  done
  wait_exit "$learner" 60
  rc=$?
  [ $rc -eq 0 ] && ok "the learner finishes the trial and exits 0" \
    || bad "learner rc=$rc: $(log_tail "$work/a-learner.log")"
  its=$(tail -n +2 "$work/a/progress.csv" 2> /dev/null | cut -d, -f1 | tr '\n' ' ')
  [ "$its" = "1 2 3 " ] && ok "progress.csv has iterations 1 2 3" || bad "iterations: '$its'"
  steps=$(tail -n 1 "$work/a/progress.csv" | cut -d, -f2)
  [ "${steps:-0}" -ge 768 ] 2> /dev/null && ok "env_steps $steps >= 768" || bad "env_steps '$steps'"
  [ -s "$work/a/checkpoints/latest" ] && ok "a checkpoint was written" || bad "no checkpoint"
  for w in 1 2; do
    wait_exit "${workers[$((w - 1))]}" 20
    rc=$?
    [ $rc -eq 0 ] && ok "worker on 10.77.0.$((w + 1)) stops on the learner's STOP (exit 0)" \
      || bad "worker $w rc=$rc: $(log_tail "$work/a-w$w.log")"
  done
  rx=$(($(ip netns exec "$tag-learner" cat /sys/class/net/eth0/statistics/rx_bytes) - rx0))
  # 768 env steps x 5 agents x 91 floats of observations alone are over 1 MB.
  [ "$rx" -gt 1000000 ] && ok "the fragments crossed the veth ($rx bytes into 10.77.0.1)" \
    || bad "only $rx bytes reached the learner's interface"
else
  bad "the learner did not start: $(log_tail "$work/a-learner.log")"
fi

# 3. An unauthorised key gets nothing in and nothing out.
mkdir -p "$work/b"
trial "$work/b" 256 1 > "$work/b.txtpb"
run_in learner 90 "$work/b-learner.log" "$bin/copo-learner" --trial "$work/b.txtpb" \
  --bind tcp://10.77.0.1 --keys "$keys"
learner=$last
if learner_started "$work/b-learner.log"; then
  run_in rogue 90 "$work/b-rogue.log" "$bin/copo-worker" --trial "$work/b.txtpb" \
    "${endpoints[@]}" --index 0 --keys "$rogue"
  rogue_pid=$last
  sleep 4
  [ "$(rows "$work/b")" -eq 0 ] && ok "with only the unauthorised worker, progress.csv stays empty" \
    || bad "the rogue's fragments were counted: $(rows "$work/b") rows"
  running "$learner" && ok "the learner is still waiting for fragments" \
    || bad "the learner stopped: $(log_tail "$work/b-learner.log")"
  running "$rogue_pid" && ok "the unauthorised worker has heard nothing (still waiting)" \
    || bad "the unauthorised worker exited: $(log_tail "$work/b-rogue.log")"
  # The control: the same learner is reachable and working for an authorised key.
  run_in w1 90 "$work/b-w1.log" "$bin/copo-worker" --trial "$work/b.txtpb" "${endpoints[@]}" \
    --index 0 --keys "$keys"
  good=$last
  wait_exit "$learner" 30
  rc=$?
  [ $rc -eq 0 ] && [ "$(rows "$work/b")" -eq 1 ] \
    && ok "an authorised worker then completes the iteration (learner exit 0, 1 row)" \
    || bad "control run rc=$rc rows=$(rows "$work/b"): $(log_tail "$work/b-learner.log")"
  wait_exit "$good" 20
  rc=$?
  [ $rc -eq 0 ] && ok "the authorised worker gets the STOP" || bad "control worker rc=$rc"
  # The STOP went out three times; a rogue that could subscribe would have exited 0.
  sleep 1
  running "$rogue_pid" && ok "the unauthorised worker never received the STOP broadcast" \
    || bad "the unauthorised worker exited: $(log_tail "$work/b-rogue.log")"
  grep -q " 0 dropped messages, 0 refused" "$work/b-learner.log" \
    && ok "nothing from the rogue reached the learner's message loop" \
    || bad "learner summary: $(grep "done at" "$work/b-learner.log")"
else
  bad "the second learner did not start: $(log_tail "$work/b-learner.log")"
fi

echo "keys made by $keygen; $passed passed, $failed failed in $((SECONDS - start)) s"
[ $failed -eq 0 ]
