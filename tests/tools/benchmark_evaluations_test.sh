#!/usr/bin/env bash
# tools/benchmark_evaluations.py on a hand-written notebook whose lines and means are known:
# a trial printed twice counts once, other outputs are ignored, a file without the lines is
# refused.
set -u
tool="$1"
passed=0; failed=0
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
a='Env Tollgate, Algo 1003_ippo, Model /r/IPPO_MultiAgentTollgateEnv_ad347_00002_2_env=X/checkpoint_610/checkpoint-610, Val 195.000 (Suc 0.040, Eff -0.185 Saf 190.000), total num agent 200.000'
b='Env Tollgate, Algo 1003_ippo, Model /r/IPPO_MultiAgentTollgateEnv_ad347_00008_8_env=X/checkpoint_625/checkpoint-625, Val 100.000 (Suc 0.060, Eff -0.100 Saf 100.000), total num agent 100.000'
c='Env Inter, Algo 1003_copo_formal, Model /r/CoPO_CCMultiAgentIntersectionEnv_647d3_00001_1_env=X/checkpoint_620/checkpoint-620, Val 20.000 (Suc 0.800, Eff 0.080 Saf 20.000), total num agent 100.000'
/usr/bin/python3 - "$dir/nb.ipynb" "$a" "$b" "$c" <<'PY'
import json, sys
path, a, b, c = sys.argv[1:]
cells = [{"cell_type": "code", "source": ["x"], "outputs": [{"text": [a + "\n", b + "\n"]}]},
         {"cell_type": "code", "source": ["y"], "outputs": [{"data": {"text/plain": [a + "\n" + c]}}]},
         {"cell_type": "markdown", "source": ["Env nothing"]}]
json.dump({"cells": cells}, open(path, "w"))
PY
out=$(/usr/bin/python3 "$tool" "$dir/nb.ipynb")
[ "$(wc -l <<< "$out")" = 4 ] && ok "3 trials, the repeated one once" || bad "rows: $out"
grep -qxF "tollgate,ippo,00008,625,0.060,100.000,100.000,-0.100" <<< "$out" && ok "a row" || bad "row: $out"
grep -qxF "intersection,copo,00001,620,0.800,20.000,100.000,0.080" <<< "$out" && ok "names mapped" \
  || bad "names: $out"
out=$(/usr/bin/python3 "$tool" "$dir/nb.ipynb" --summary)
# Tollgate: success (0.04 + 0.06) / 2, failures 145, agents 150, shares (0.95 + 1.0) / 2.
grep -qF "| tollgate | ippo | 2 | 0.050 | 145.0 | 150.0 | 0.97 |" <<< "$out" && ok "summary" \
  || bad "summary: $out"
echo '{"cells": []}' > "$dir/empty.ipynb"
if err=$(/usr/bin/python3 "$tool" "$dir/empty.ipynb" 2>&1); then bad "empty accepted"
else grep -qF "no per-trial test lines" <<< "$err" && ok "empty refused" || bad "empty: $err"; fi
echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
