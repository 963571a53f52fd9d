#!/usr/bin/env bash
# `copo experiment NAME --launcher k8s --dry-run`, checked without a cluster:
#   1. its output is the Indexed Job of the trials not yet trained and the report Job, and
#      both are valid batch/v1 Jobs of Kubernetes v1.29 by the API's own JSON schema
#      (tests/third_party/kubernetes-json-schema, strict: unknown fields are errors);
#   2. the schema check can fail: a misspelt field and a wrong type are caught;
#   3. the pod's script, run here with the real copo on PATH, trains the trial of its
#      completion index, resumes it when run again, and refuses an index it has no trial for;
#   4. the report Job's command tests nothing while a trial is unfinished (exit 4).
#
#   k8s_jobs_check.sh BIN_DIR   (SKIP, exit 77, without Debian's python3-yaml / -jsonschema)
set -u
bin="${1:?usage: k8s_jobs_check.sh BIN_DIR}"
bin=$(cd "$bin" && pwd)
schema=$(cd "$(dirname "$0")/../third_party/kubernetes-json-schema" && pwd)/v1.29.0-standalone-strict/job-batch-v1.json
py=/usr/bin/python3
$py -c 'import yaml, jsonschema' 2> /dev/null || { echo "SKIP: needs python3-yaml and python3-jsonschema"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; failed=1; }

cat > "$work/tiny.yaml" << 'EOF'
title: "Three tiny trials"
episodes: 1
profiles:
  tiny: {algorithms: [ipo], scenarios: [bottleneck], seeds: [1, 2, 3], steps: 512, workers: 1,
         agents: 5, batch_steps: 256, episode_steps: 50, checkpoint_every: 1, learner_threads: 1,
         out: results}
EOF
results="$work/results"
# Seed 1 is trained already: the Job holds the other two.
"$bin/copo" train --env bottleneck --algo ipo --seed 1 --steps 512 --workers 1 --agents 5 \
  --batch-steps 256 --episode-steps 50 --checkpoint-every 1 --learner-threads 1 --no-picture \
  --out "$results/bottleneck/ipo/seed_1" > /dev/null 2>&1 || bad "the trial of seed 1"
"$bin/copo" experiment "$work/tiny.yaml" --profile tiny --launcher k8s --dry-run --max-concurrent 2 \
  --image registry.example/copo:0.1 --claim copo-results > "$work/jobs.yaml" 2> "$work/jobs.err"
rc=$?
[ $rc -eq 0 ] && ok "the manifests are printed" || bad "copo experiment --launcher k8s: exit $rc: $(cat "$work/jobs.err")"

# 1. and 2. The API schema, and a check that it bites.
$py - "$work/jobs.yaml" "$schema" "$work" << 'PY' || failed=1
import copy, json, sys, yaml, jsonschema
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d is not None]
validator = jsonschema.Draft7Validator(json.load(open(sys.argv[2])))
bad = 0
def check(ok, what):
    global bad
    print(("ok: " if ok else "FAIL: ") + what)
    bad += not ok
def errors(doc):
    return sorted(e.message for e in validator.iter_errors(doc))
check(len(docs) == 2, "two Jobs: the trials' and the report's (%d documents)" % len(docs))
for d in docs:
    e = errors(d)
    check(not e, "%s is a valid batch/v1 Job of Kubernetes v1.29%s" % (d["metadata"]["name"], "" if not e else ": " + "; ".join(e[:3])))
trials, report = docs[0], docs[1]
spec = trials["spec"]
check(spec.get("completionMode") == "Indexed" and spec.get("completions") == 2 and spec.get("parallelism") == 2,
      "an Indexed Job of 2 completions (the 2 untrained trials), 2 at once")
pod = spec["template"]["spec"]
c = pod["containers"][0]
check(c["image"] == "registry.example/copo:0.1" and pod["volumes"][0]["persistentVolumeClaim"]["claimName"] == "copo-results"
      and c["volumeMounts"][0]["mountPath"] == sys.argv[3] + "/results",
      "the image, and the results claim mounted at the results folder's path")
open(sys.argv[3] + "/pod.sh", "w").write(c["args"][0])
open(sys.argv[3] + "/report.sh", "w").write(report["spec"]["template"]["spec"]["containers"][0]["args"][0])
misspelt = copy.deepcopy(trials); misspelt["spec"]["completionsMode"] = "Indexed"
wrong = copy.deepcopy(trials); wrong["spec"]["completions"] = "two"
check(any("completionsMode" in m for m in errors(misspelt)), "the schema refuses a misspelt field")
check(bool(errors(wrong)), "the schema refuses completions: \"two\"")
sys.exit(1 if bad else 0)
PY

# 3. The pod's script with the image's executables (here: this build's) on PATH.
sh -n "$work/pod.sh" && sh -n "$work/report.sh" && ok "both pod scripts parse under sh" || bad "pod scripts: sh -n"
pod() { env PATH="$bin:$PATH" JOB_COMPLETION_INDEX="$1" sh -c "$(cat "$work/pod.sh")" > "$work/pod$1.log" 2>&1; }
pod 0
rc=$?
s2="$results/bottleneck/ipo/seed_2"
[ $rc -eq 0 ] && [ "$(tail -n +2 "$s2/progress.csv" | cut -d, -f1 | tr '\n' ' ')" = "1 2 " ] \
  && [ ! -e "$results/bottleneck/ipo/seed_3/progress.csv" ] \
  && ok "completion index 0 trains seed 2, and only it" || bad "index 0: exit $rc: $(tail -2 "$work/pod0.log")"
pod 0
rc=$?
[ $rc -eq 0 ] && grep -q "resuming" "$s2/logs/learner.log" \
  && [ "$(tail -n +2 "$s2/progress.csv" | grep -c .)" = 2 ] \
  && ok "run again (a pod restarted for its index) it resumes, writing no row twice" \
  || bad "index 0 again: exit $rc: $(tail -2 "$work/pod0.log")"
pod 7
rc=$?
[ $rc -eq 2 ] && grep -q "no trial for index 7" "$work/pod7.log" && ok "an index without a trial is refused" \
  || bad "index 7: exit $rc"

# 4. The report's command while seed 3 is untrained: exit 4, nothing tested.
cmd=$(grep -o 'copo experiment .* --no-train' "$work/report.sh")
env PATH="$bin:$PATH" sh -c "$cmd" > "$work/report.log" 2>&1
rc=$?
[ $rc -eq 4 ] && grep -q "1 of 3 trials are not trained yet" "$work/report.log" && [ ! -e "$results/report_tiny.md" ] \
  && ok "the report waits while a trial is unfinished (exit 4)" || bad "report: exit $rc: $(cat "$work/report.log")"
[ $failed -eq 0 ] && echo "k8s jobs check passed" || echo "k8s jobs check FAILED"
exit $failed
