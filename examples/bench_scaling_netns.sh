#!/usr/bin/env bash
# Env steps/s of one trial against the number of worker nodes, each node a network namespace
# on a bridge (10.78.0.0/24) with its processes pinned to one core, the learner on a node
# of its own, CURVE on; then the model of docs/benchmarks.md ("Scaling across nodes") fitted
# to what it measured, and its predictions for a 64-core box and a 16-node cluster.
#
#   sudo [NICE=-19] examples/bench_scaling_netns.sh BIN_DIR [SCENARIO] [ALGO] [ITERATIONS]
#   (default: intersection copo 10; the first two iterations, which fault in the update's
#   memory, are left out of the medians)
#
# On a box of C cores, the learner's node gets core 0 and worker node k core k mod C: with
# more worker nodes than cores - 1, a worker node shares core 0 with the learner, which is
# idle while the workers sample (the update and the sampling of a batch take turns). The
# trial has as many rollout streams as the most worker nodes measured, so every point is the
# same trial (docs/spec.md: its numbers do not depend on the workers). It prints the
# machine's reference figure (copo bench sim, one core) in the same run.
set -u
bin="${1:?usage: bench_scaling_netns.sh BIN_DIR [SCENARIO] [ALGO] [ITERATIONS]}"
bin=$(cd "$bin" && pwd)
scenario="${2:-intersection}"
algo="${3:-copo}"
iterations="${4:-10}"
[ "$(id -u)" -eq 0 ] || { echo "needs root (network namespaces)"; exit 77; }
cores=$(nproc)
max_nodes=2
tag="copo-sc-$$"
work=$(mktemp -d)
namespaces=()
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  sleep 0.5
  for ns in "${namespaces[@]}"; do
    for p in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$p" 2> /dev/null; done
    ip netns del "$ns" 2> /dev/null
  done
  [ -n "${KEEP:-}" ] && echo "kept $work" || rm -rf "$work"
}
trap cleanup EXIT
ip netns add "$tag-sw" && namespaces+=("$tag-sw") && ip -n "$tag-sw" link add br0 type bridge \
  && ip -n "$tag-sw" link set br0 up || { echo "network namespaces refused"; exit 77; }
node() {  # node NAME LAST_OCTET
  ip netns add "$tag-$1" && namespaces+=("$tag-$1") \
    && ip link add name eth0 netns "$tag-$1" type veth peer name "p$1" netns "$tag-sw" \
    && ip -n "$tag-sw" link set "p$1" master br0 up \
    && ip -n "$tag-$1" addr add "10.78.0.$2/24" dev eth0 && ip -n "$tag-$1" link set eth0 up \
    && ip -n "$tag-$1" link set lo up
}
node learner 1 || exit 1
for k in $(seq 1 $max_nodes); do node "w$k" $((k + 1)) || exit 1; done
# On a shared box, NICE=-19 gives the pinned processes their cores over everyone else's.
nice_to=${NICE:-0}
on() {  # on NODE CORE CMD...: run CMD in NODE's namespace, pinned to CORE
  local ns=$1 core=$2
  shift 2
  ip netns exec "$tag-$ns" nice -n "$nice_to" taskset -c "$core" "$@"
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "reference: $(nice -n "$nice_to" taskset -c 1 "$bin/copo" bench sim --env "$scenario" --steps 2000 --json)"
"$bin/copo" keygen --out "$work/keys" > /dev/null

# The trial: the scenario's own agents and batch; resolved by copo train (then stopped).
"$bin/copo" train --env "$scenario" --algo "$algo" --steps 100000000 --workers 1 \
  --rollout-streams $max_nodes --learner-threads 1 --checkpoint-every 1000 --no-picture \
  --out "$work/resolve" > /dev/null 2>&1 &
r=$!
for _ in $(seq 300); do [ -s "$work/resolve/params.txtpb" ] && break; sleep 0.1; done
# (taken at once: a trial stopped before its first checkpoint takes its params.txtpb away)
cp "$work/resolve/params.txtpb" "$work/resolved.txtpb" || { echo "cannot resolve the trial"; exit 1; }
kill -TERM $r; wait $r 2> /dev/null
batch=$(awk '/^train_batch_env_steps:/ { print $2 }' "$work/resolved.txtpb")
span=$(awk '/^fragment_env_steps:/ { print $2 }' "$work/resolved.txtpb")
agents=$(awk '/num_agents:/ { print $2; exit }' "$work/resolved.txtpb")

median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
column() {  # column CSV NAME: the values of a column, the first two iterations left out
  awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
                        NR > 3 && c { print $c }' "$1"
}

printf '\n%-12s %9s %9s %11s %9s %12s %12s %12s\n' "worker nodes" "sample_s" "learn_s" "transport_s" "iter_s" \
  "env steps/s" "learner cpu" "workers cpu"
for n in $(seq 1 $max_nodes); do
  out="$work/n$n"
  mkdir -p "$out"
  total=$((batch * (iterations + 1)))
  sed -e "s|^out_dir: .*|out_dir: \"$out\"|" -e "s|^workers: .*|workers: $n|" \
    -e "s|^total_env_steps: .*|total_env_steps: $total|" -e '/^learner_address:/d' -e '/^learner_port:/d' \
    "$work/resolved.txtpb" > "$out/trial.txtpb"
  printf 'learner_address: "tcp://10.78.0.1"\nlearner_port: 5555\n' >> "$out/trial.txtpb"
  # /usr/bin/time: the CPU seconds each process used, which the box's other load does not
  # inflate as it does the wall-clock times.
  on learner 0 /usr/bin/time -f "%U %S" -o "$out/learner.cpu" \
    "$bin/copo-learner" --trial "$out/trial.txtpb" --keys "$work/keys" > "$out/learner.log" 2>&1 &
  learner=$!
  pids+=($learner)
  for _ in $(seq 100); do [ -s "$out/learner.endpoints" ] && break; sleep 0.1; done
  for k in $(seq 1 "$n"); do
    on "w$k" $((k % cores)) /usr/bin/time -f "%U %S" -o "$out/worker_$k.cpu" "$bin/copo-worker" --trial "$out/trial.txtpb" \
      --fragments tcp://10.78.0.1:5555 --weights tcp://10.78.0.1:5556 --keys "$work/keys" \
      --index $((k - 1)) > "$out/worker_$k.log" 2>&1 &
    pids+=($!)
  done
  wait $learner
  for _ in $(seq 100); do [ "$(ls "$out"/worker_*.cpu 2> /dev/null | wc -l)" -eq "$n" ] && break; sleep 0.1; done
  rows=$(tail -n +2 "$out/progress.csv" | grep -c .)
  # CPU seconds per iteration: the learner's, and all the workers' together.
  lcpu=$(awk -v r="$rows" '{ print ($1 + $2) / r }' "$out/learner.cpu")
  wcpu=$(cat "$out"/worker_*.cpu | awk -v r="$rows" '{ t += $1 + $2 } END { print t / r }')
  sample=$(column "$out/progress.csv" sample_s | median)
  learn=$(column "$out/progress.csv" learn_s | median)
  transport=$(column "$out/progress.csv" transport_s | median)
  iter=$(column "$out/progress.csv" time_this_iter_s | median)
  rate=$(column "$out/progress.csv" env_steps_per_s | median)
  printf '%-12s %9.3f %9.3f %11.4f %9.3f %12.0f %11.3fs %11.3fs  (%d iterations)\n' "$n" "$sample" "$learn" \
    "$transport" "$iter" "$rate" "$lcpu" "$wcpu" "$rows"
  echo "$n $sample $learn $transport $iter $rate $lcpu $wcpu" >> "$work/points"
  sleep 1
done

# The model: an iteration is the sampling of the batch by n workers side by side, the
# transport of its span messages, and the update: T(n) = B / (n s) + m(n) f + u, where s is
# one worker's env steps per CPU second, f the learner's transport time per span message
# (received one at a time), m(n) the span messages of a batch, u the learner's CPU seconds
# an iteration (the update, mostly). s and u come from CPU time, so that they stand for
# dedicated cores; the wall-clock points above also carry the rest of the box's load.
awk -v B="$batch" -v span="$span" -v agents="$agents" '
  function messages(n) { return n * int((B / n + span - 1) / span) }
  function rate(n) { return B / (B / (n * s) + messages(n) * f + u) }
  NR == 1 { s = B / $8; u = $7 - $4; f = $4 / messages(1) }
  { measured[$1] = $6 }
  END {
    printf "\nmodel: B = %d env steps a batch (%d agents); a worker samples s = %.0f env steps per CPU\n", B, agents, s
    printf "       second; the learner spends u = %.3f CPU s an iteration beyond transport, f = %.2f ms per\n", u, 1000 * f
    printf "       span message (of up to %d env steps); T(n) = B / (n s) + m(n) f + u\n", span
    printf "%-40s %12s %12s\n", "one trial on n worker nodes", "predicted", "measured"
    split("1 2 4 8 15 62 254", ns, " ")
    for (i = 1; i <= 7; i++) {
      n = ns[i]
      printf "  n = %-36d %12.0f %12s\n", n, rate(n), (n in measured) ? sprintf("%.0f", measured[n]) : "-"
    }
    printf "  %-38s %12.0f\n", "the limit, n large (update alone)", B / u
    printf "whole boxes, trials side by side, each a learner core and n worker cores:\n"
    for (n = 1; n <= 3; n++)
      printf "  64 cores, %2d trials of 1 + %d: %8.0f env steps/s; 16 such nodes: %9.0f\n", int(64 / (n + 1)), n,
             int(64 / (n + 1)) * rate(n), 16 * int(64 / (n + 1)) * rate(n)
  }' "$work/points"
