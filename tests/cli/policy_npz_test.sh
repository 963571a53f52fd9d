#!/usr/bin/env bash
# Policies between copo and the CoPO authors' code: their published .npz drives here, a
# trained population exports to a file numpy reads in their layout and imports back with
# the same actions, the transplant table is written, and bad files or options are refused
# with one line naming the problem.
set -u
copo="$1"
data="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passes=0
failures=0
ok() { echo "ok: $1"; passes=$((passes + 1)); }
bad() { echo "FAIL: $1"; failures=$((failures + 1)); }

# 1. A published population drives the Intersection, its LCF fixed at the given mean.
"$copo" eval --env intersection --policy-npz "$data/copo_inter.npz" --lcf-mean 0.3682 \
  --agents 5 --episodes 1 --json > "$work/e.json" 2>&1 \
  && grep -q '"summary":true' "$work/e.json" && ok "a CoPO-repo population drives here" \
  || bad "eval --policy-npz: $(tail -2 "$work/e.json")"

# 1b. Without --lcf-mean an authors' CoPO file acts at the LCF mean they test it with
#     (learner/published_lcf.cc), not at 0.
lcf_hash() {
  "$copo" eval --env intersection --policy-npz "$data/copo_inter.npz" --agents 4 --episodes 1 \
    --seed 3 --json "$@" | tail -1 | grep -o '"hash":"[0-9a-f]*"'
}
hd=$(lcf_hash); hpub=$(lcf_hash --lcf-mean 0.36824979071031544); hz=$(lcf_hash --lcf-mean 0)
[ -n "$hd" ] && [ "$hd" = "$hpub" ] && [ "$hd" != "$hz" ] \
  && ok "an authors' CoPO file drives at their published LCF mean by default" \
  || bad "default LCF: default $hd, published $hpub, zero $hz"

# 1c. A test episode is the same whatever OpenBLAS's thread count: with 30 agents a step's
#     products are big enough for threaded sgemm, which sums in another order (this failed
#     before `copo` fixed one BLAS thread: the episode depended on the machine's cores).
blas_hash() {
  OPENBLAS_NUM_THREADS=$1 "$copo" eval --env intersection --policy-npz "$data/copo_inter.npz" \
    --episodes 1 --seed 3 --json | tail -1 | grep -o '"hash":"[0-9a-f]*"'
}
h1=$(blas_hash 1); h2=$(blas_hash 2)
[ -n "$h1" ] && [ "$h1" = "$h2" ] && ok "a test episode does not depend on OPENBLAS_NUM_THREADS" \
  || bad "OPENBLAS_NUM_THREADS 1: $h1, 2: $h2"

# 2. Export a trained population; numpy reads the TensorFlow names of the CoPO files, and
#    the import drives exactly as the checkpoint does (same seed, same trajectory hash).
"$copo" train --env intersection --algo copo --agents 4 --batch-steps 256 --episode-steps 60 \
  --steps 512 --workers 1 --out "$work/t" --no-picture > "$work/t.log" 2>&1 \
  || bad "training: $(tail -3 "$work/t.log")"
"$copo" export --checkpoint "$work/t" --npz "$work/p.npz" > "$work/x.log" 2>&1 \
  && ok "export writes $(basename "$work/p.npz")" || bad "export: $(cat "$work/x.log")"
/usr/bin/python3 - "$work/p.npz" > "$work/py.log" 2>&1 <<'PY' && ok "numpy reads the export" || bad "numpy: $(cat "$work/py.log")"
import sys, numpy
d = numpy.load(sys.argv[1])
assert d["default/fc_1_1/kernel"].shape == (92, 256), d["default/fc_1_1/kernel"].shape
assert d["default/fc_out_1/kernel"].shape == (256, 4)
assert d["default/fc_2_1/kernel"].dtype == numpy.float32
assert -1 < float(d["copo/lcf_mean"]) < 1 and float(d["copo/lcf_std"]) > 0
assert float(d["copo/pgdrive_2021_state_encoding"]) == 0  # trained with MetaDrive 0.2.5's
assert float(d["copo/pgdrive_2021_vehicle"]) == 0  # and its vehicle
assert float(d["copo/pgdrive_2021_rules"]) == 0  # and its rules
PY
lcf=$(/usr/bin/python3 -c "import numpy,sys; print(float(numpy.load(sys.argv[1])['copo/lcf_mean']))" "$work/p.npz")
h1=$("$copo" eval --checkpoint "$work/t" --lcf "$(/usr/bin/python3 -c "print($lcf*90)")" --agents 4 \
  --episodes 1 --seed 3 --json | tail -1 | grep -o '"hash":"[0-9a-f]*"')
h2=$("$copo" eval --env intersection --policy-npz "$work/p.npz" --agents 4 --episodes 1 --seed 3 \
  --json | tail -1 | grep -o '"hash":"[0-9a-f]*"')
[ -n "$h1" ] && [ "$h1" = "$h2" ] && ok "the imported export drives exactly as its checkpoint ($h1)" \
  || bad "round trip: checkpoint $h1, npz $h2"

# 2b. The authors' files carry no encoding marker and are observed with PGDrive 2021's
#     ego-state encoding (what they were trained with); --obs-encoding overrides it.
enc_hash() {
  "$copo" eval --env intersection --policy-npz "$data/ippo_inter.npz" --agents 4 --episodes 1 \
    --seed 3 --json "$@" | tail -1 | grep -o '"hash":"[0-9a-f]*"'
}
ha=$(enc_hash); hp=$(enc_hash --obs-encoding pgdrive2021); hm=$(enc_hash --obs-encoding metadrive)
[ -n "$ha" ] && [ "$ha" = "$hp" ] && [ "$ha" != "$hm" ] \
  && ok "an authors' file is observed with PGDrive 2021's encoding unless told otherwise" \
  || bad "encodings: auto $ha, pgdrive2021 $hp, metadrive $hm"
# Our export, marked MetaDrive 0.2.5, drives the same under auto and metadrive.
h3=$("$copo" eval --env intersection --policy-npz "$work/p.npz" --agents 4 --episodes 1 --seed 3 \
  --obs-encoding metadrive --json | tail -1 | grep -o '"hash":"[0-9a-f]*"')
[ "$h3" = "$h2" ] && ok "an export's marker picks its encoding" || bad "export marker: $h3 vs $h2"

# 2c. The authors' files also drive PGDrive 2021's vehicle unless told otherwise; our export,
#     marked MetaDrive 0.2.5, drives MetaDrive's under auto.
hv=$(enc_hash --vehicle pgdrive2021); hmv=$(enc_hash --vehicle metadrive)
[ -n "$ha" ] && [ "$ha" = "$hv" ] && [ "$ha" != "$hmv" ] \
  && ok "an authors' file drives PGDrive 2021's vehicle unless told otherwise" \
  || bad "vehicles: auto $ha, pgdrive2021 $hv, metadrive $hmv"
h4=$("$copo" eval --env intersection --policy-npz "$work/p.npz" --agents 4 --episodes 1 --seed 3 \
  --vehicle metadrive --json | tail -1 | grep -o '"hash":"[0-9a-f]*"')
h5=$("$copo" eval --env intersection --policy-npz "$work/p.npz" --agents 4 --episodes 1 --seed 3 \
  --vehicle pgdrive2021 --json | tail -1 | grep -o '"hash":"[0-9a-f]*"')
[ "$h4" = "$h2" ] && [ "$h5" != "$h2" ] && ok "an export's marker picks its vehicle" \
  || bad "export vehicle marker: metadrive $h4, pgdrive2021 $h5, auto $h2"

# 2d. --world sets every part at once; a part's own flag goes over it.
hw=$(enc_hash --world pgdrive2021); hwm=$(enc_hash --world metadrive)
hparts=$(enc_hash --obs-encoding metadrive --vehicle metadrive --rules metadrive)
hmix=$(enc_hash --world metadrive --vehicle pgdrive2021)
[ "$hw" = "$ha" ] && [ "$hwm" = "$hparts" ] && [ "$hwm" != "$ha" ] && [ "$hmix" != "$hwm" ] \
  && [ "$hmix" != "$ha" ] && ok "--world pgdrive2021 is the authors' default, --world metadrive its parts" \
  || bad "worlds: auto $ha, pgdrive2021 $hw, metadrive $hwm, parts $hparts, mixed $hmix"

# 2e. And pgdrive's rules of 2021 (speed reward, slot jitter, lane-heading test, line width).
hrm=$(enc_hash --rules metadrive); hrp=$(enc_hash --rules pgdrive2021)
[ -n "$hrm" ] && [ "$hrp" = "$ha" ] && [ "$hrm" != "$ha" ] \
  && ok "an authors' file plays by pgdrive's rules of 2021 unless told otherwise" \
  || bad "rules: auto $ha, pgdrive2021 $hrp, metadrive $hrm"

# 3. The transplant table over a folder of populations.
mkdir -p "$work/pop" && cp "$data/ippo_inter.npz" "$work/p.npz" "$work/pop/" \
  && mv "$work/pop/p.npz" "$work/pop/copo_inter_ours.npz"
"$copo" transplant "$work/pop" --episodes 1 --out "$work/table.md" > "$work/tr.log" 2>&1 \
  && grep -q "| ippo_inter.npz | intersection | 1 |" "$work/table.md" \
  && grep -q "| copo_inter_ours.npz | intersection |" "$work/table.md" \
  && ok "copo transplant writes the table" || bad "transplant: $(cat "$work/tr.log")"

# 3b. Fidelity: in its world of 2021 the authors' copo_inter drives as their tests of such
#     checkpoints did (65 - 85 %; 77.8 % over 20 episodes here). 5 episodes, at least 74 %.
sr=$("$copo" eval --env intersection --policy-npz "$data/copo_inter.npz" --lcf-mean 0.3682 \
  --episodes 5 2>&1 | tail -1 | sed -n 's/.*success rate \([0-9.]*\).*/\1/p')
[ -n "$sr" ] && /usr/bin/python3 -c "import sys; sys.exit(0 if float('$sr') >= 0.74 else 1)" \
  && ok "copo_inter succeeds $sr in its world of 2021" || bad "copo_inter success: '$sr'"

# 4. Bad input: one line, non-zero exit.
expect_error() {  # expect_error PATTERN ARGS...
  local pattern="$1"; shift
  local err rc
  err=$("$copo" "$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -ne 0 ] && [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] && printf '%s' "$err" | grep -q -- "$pattern"; then
    ok "copo $* -> $err"
  else
    bad "copo $* (rc $rc): $err"
  fi
}
expect_error "ippo_inter.npz: the policy takes 91 inputs; this scenario's observation needs 96" \
  eval --env bottleneck --policy-npz "$data/ippo_inter.npz" --episodes 1
expect_error "apply to CoPO populations only" \
  eval --env intersection --policy-npz "$data/ippo_inter.npz" --lcf-mean 0.3 --episodes 1
expect_error "not a .npz (zip) file" \
  eval --env intersection --policy-npz "$data/LICENSE-CoPO.txt" --episodes 1
expect_error "give one of --policy, --checkpoint and --policy-npz" \
  eval --env intersection --policy random --policy-npz "$data/ippo_inter.npz"
expect_error "no .npz files in" transplant "$work/t"
expect_error "obs-encoding" eval --env intersection --policy-npz "$data/ippo_inter.npz" \
  --obs-encoding pgdrive --episodes 1
expect_error "vehicle" eval --env intersection --policy-npz "$data/ippo_inter.npz" \
  --vehicle pgdrive --episodes 1
expect_error "world" eval --env intersection --policy-npz "$data/ippo_inter.npz" \
  --world 2021 --episodes 1
expect_error "rules" eval --env intersection --policy-npz "$data/ippo_inter.npz" \
  --rules 2021 --episodes 1
expect_error "rules" transplant "$work/pop" --rules pgdrive --episodes 1
echo "$passes passed, $failures failed"
[ $failures -eq 0 ]
