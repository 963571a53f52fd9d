#!/usr/bin/env bash
# The logs Tune's and TensorBoard's tools read: Tune's column names in progress.csv and
# result.json (JSON numbers, the trial's config), success from the first row, and the
# TensorBoard events file, read back by tools/read_tfevents.py; then a resume appends.
set -u
copo="$1"
reader="$2"
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0; failed=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
[ -x "$py" ] || { echo "skip: no $py"; exit 77; }
trial=(--env bottleneck --agents 5 --batch-steps 256 --episode-steps 50 --learner-threads 1
       --checkpoint-every 1 --no-picture --workers 2 --algo ipo)

# check DIR ROWS DONE: the rows, the JSON lines and the events agree.
check() {
  "$py" - "$1" "$2" "$reader" "$3" <<'PY'
import csv, json, subprocess, sys
out, n, reader = sys.argv[1], int(sys.argv[2]), sys.argv[3]
rows = list(csv.DictReader(open(out + "/progress.csv")))
lines = [json.loads(l) for l in open(out + "/result.json") if l.strip()]
fail = []
def want(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond: fail.append(what)
want(len(rows) == n and len(lines) == n, "%d rows and JSON lines" % n)
want(all(r["timesteps_total"] == r["env_steps"] and r["training_iteration"] == r["iteration"]
         and r["episode_reward_mean"] == r["episode_reward"] and r["success"] == r["success_rate"]
         for r in rows), "Tune's names carry our columns' values")
want(rows[0]["success_rate"] != "" and int(rows[0]["agents_ended"]) > 0,
     "success_rate filled in the first row")
ends = [int(x) for x in sys.argv[4].split(",")]  # the iterations that spent a budget
want([r["done"] for r in rows] == [str(i in ends) for i in range(1, n + 1)],
     "done on the rows that spent the budget")
want(len({r["trial_id"] for r in rows}) == 1 and rows[0]["trial_id"] != "", "one trial_id")
want(all(type(l["training_iteration"]) is int and type(l["timesteps_total"]) is int
         and type(l["iteration"]) is int for l in lines), "JSON integers are numbers")
want([l["training_iteration"] for l in lines] == list(range(1, n + 1)), "iterations 1..%d" % n)
want(all(isinstance(l.get("config"), dict) and l["config"]["algorithm"]["name"] == "ipo"
         and type(l["config"]["train_batch_env_steps"]) is int for l in lines),
     "every JSON line has the trial's config")
want(all(float(r["time_total_s"]) == l["time_total_s"] or
         abs(float(r["time_total_s"]) - l["time_total_s"]) < 1e-6 * l["time_total_s"]
         for r, l in zip(rows, lines)), "the JSON lines are the CSV rows")
p = subprocess.run([sys.executable, reader, out], capture_output=True, text=True)
want(p.returncode == 0, "read_tfevents.py reads the events files (%s)" % p.stderr.strip())
scalars = {}
for line in p.stdout.splitlines():
    if not line.startswith("#"):
        tag, step, value = line.split()
        scalars[(tag, int(step))] = float(value)  # a later file's point wins
for r in rows:
    s = int(r["env_steps"])
    if scalars.get(("timesteps_total", s)) != s or scalars.get(("training_iteration", s)) != int(r["iteration"]):
        want(False, "events at step %d" % s); break
    if abs(scalars.get(("success_rate", s), -1) - float(r["success_rate"])) > 1e-6:
        want(False, "success_rate event at step %d" % s); break
else:
    want(True, "one scalar per column per iteration, step = env steps")
print("session starts:", [l for l in p.stdout.splitlines() if l.startswith("# session_log")])
sys.exit(1 if fail else 0)
PY
}

"$copo" train "${trial[@]}" --steps 1024 --out "$work/a" > "$work/a.log" 2>&1 \
  && ok "a short trial completes" || bad "short trial: $(tail -3 "$work/a.log")"
ls "$work/a"/events.out.tfevents.* > /dev/null 2>&1 && ok "an events file" || bad "no events file"
check "$work/a" 4 4 && ok "the logs of 4 iterations agree" || bad "the logs of 4 iterations"

# Rows after the checkpoint (as a killed learner leaves them) are cut on resume: the
# JSON lines must parse back for that.
"$py" - "$work/a" <<'PY'
import json, sys
out = sys.argv[1]
last = json.loads(open(out + "/result.json").read().splitlines()[-1])
last["iteration"] = last["training_iteration"] = 5
open(out + "/result.json", "a").write(json.dumps(last) + "\n")
open(out + "/progress.csv", "a").write("5,1280\n")
PY
sleep 1  # a new second: a new events file
"$copo" train "${trial[@]}" --steps 1536 --resume --out "$work/a" > "$work/b.log" 2>&1 \
  && ok "the trial resumes to 1536 steps" || bad "resume: $(tail -3 "$work/b.log")"
[ "$(ls "$work/a"/events.out.tfevents.* | wc -l)" -ge 2 ] && ok "the resume starts a new events file" \
  || bad "events files: $(ls "$work/a")"
"$py" "$reader" "$work/a" | grep -q "^# session_log 1 step 1025$" \
  && ok "the new file marks a restart after the checkpoint's 1024 steps" || bad "no restart mark"
check "$work/a" 6 4,6 && ok "the logs of 6 iterations agree" || bad "the logs of 6 iterations"

# A progress.csv from an older copo (here: without the two LCF-gradient columns, with a
# column copo no longer writes) is carried over to today's columns by name on resume, so
# that the appended rows line up with the header.
cp -r "$work/a" "$work/o"
"$py" - "$work/o/progress.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
drop = {rows[0].index("lcf_grad_means"), rows[0].index("lcf_grad_covariance")}
out = [[c for i, c in enumerate(r) if i not in drop] + [name] for r, name in
       zip(rows, ["retired_column"] + ["x"] * (len(rows) - 1))]
csv.writer(open(sys.argv[1], "w", newline=""), lineterminator="\n").writerows(out)
PY
"$copo" train "${trial[@]}" --steps 2048 --resume --out "$work/o" > "$work/o.log" 2>&1 \
  && ok "a trial with an older progress.csv resumes" || bad "old resume: $(tail -3 "$work/o.log")"
"$py" - "$work/o/progress.csv" "$work/a/progress.csv" <<'PY' && ok "its old rows moved to today's columns by name" || bad "old progress.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
header = next(csv.reader(open(sys.argv[1])))
today = next(csv.reader(open(sys.argv[2])))
raw = [len(r) for r in csv.reader(open(sys.argv[1]))]
before = list(csv.DictReader(open(sys.argv[2])))
ok = (header == today and len(rows) == 8 and set(raw) == {len(today)}
      and [r["iteration"] for r in rows] == [str(i) for i in range(1, 9)]
      and all(r["lcf_grad_means"] == "" and r["env_steps"] == b["env_steps"]
              and r["success_rate"] == b["success_rate"] for r, b in zip(rows[:6], before))
      and all(r["lcf_grad_means"] == "0" for r in rows[6:]))
print(header[-3:], raw, [r["lcf_grad_means"] for r in rows])
sys.exit(0 if ok else 1)
PY

echo "passed $passed, failed $failed"
[ "$failed" -eq 0 ]
