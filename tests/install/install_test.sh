#!/usr/bin/env bash
# copo installed like a package: `cmake --install` into a temporary prefix and the quick
# checks run from there (the CLI, a tiny training run with the installed role executables,
# the Python module from the installed folder, one version everywhere); the folders it
# picks are those Debian's python3 reads; and the .deb CPack makes: its Depends, its files,
# and dpkg installing it into a scratch root.
#   install_test.sh BUILD_DIR SOURCE_DIR
set -u
build="$1"
src="$2"
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passes=0
failures=0
ok() { echo "ok: $1"; passes=$((passes + 1)); }
bad() { echo "FAIL: $1"; failures=$((failures + 1)); }
pyver=$($py -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')
in_sys_path() { env -u PYTHONPATH $py -c "import sys; sys.exit(0 if '$1' in sys.path else 1)"; }

# 1. Into a temporary prefix; everything below runs from there, outside the source tree.
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log" 2>&1 \
  && ok "cmake --install --prefix $prefix" || bad "install: $(tail -3 "$work/install.log")"
site="$prefix/lib/python$pyver/dist-packages"
for f in bin/copo bin/copo-learner bin/copo-worker share/copo/profiles/paper.txtpb \
  share/copo/plot/copo_plot.py share/copo/data/published_success.csv \
  share/copo/experiments/table1.yaml; do
  [ -e "$prefix/$f" ] || bad "missing $f"
done
ls "$site"/copo/_copo*.so "$site"/copo/__init__.py > /dev/null 2>&1 \
  && ok "the module in lib/python$pyver/dist-packages/copo" || bad "no module in $site"
cd "$work"  # not the build folder, whose copo/ would shadow the installed one
cli_version=$("$prefix/bin/copo" --version 2>&1)
mod_version=$(PYTHONPATH="$site" $py -c 'import copo; print(copo.__version__)' 2>&1)
[ "$cli_version" = "copo $mod_version" ] && ok "copo --version ($cli_version) = copo.__version__" \
  || bad "versions: '$cli_version' vs module '$mod_version'"
PYTHONPATH="$site" $py - "$site" "$src/tests/data/published/ippo_inter.npz" > "$work/py.log" 2>&1 <<'PY' \
  && ok "import copo from the installed folder: an env steps, a policy drives" \
  || bad "python: $(tail -5 "$work/py.log")"
import sys
import numpy as np
import copo
assert copo.__file__.startswith(sys.argv[1]), copo.__file__
env = copo.ParallelEnv("intersection", num_agents=5)
obs, _ = env.reset(seed=0)
policy = copo.load_policy(sys.argv[2], env=env)
for _ in range(10):
    obs, *_ = env.step(policy.act_dict(obs))
assert env.agents
PY
"$prefix/bin/copo" train --env bottleneck --algo ipo --agents 3 --batch-steps 64 --episode-steps 60 \
  --steps 128 --workers 1 --no-picture --out "$work/run" > "$work/train.log" 2>&1 \
  && [ -d "$work/run/checkpoints" ] && ok "the installed copo trains with its own learner and worker" \
  || bad "copo train: $(tail -3 "$work/train.log")"
# The installed copo_plot.py finds the published figures in share/copo/data, as in the tree.
env -u PYTHONPATH $py -c "import sys; sys.path.insert(0, sys.argv[1]); import copo_plot; \
rows = copo_plot.read_published(); assert copo_plot.PUBLISHED_CSV.startswith(sys.argv[2]), \
copo_plot.PUBLISHED_CSV; assert len(rows) == 25, len(rows); \
assert len(copo_plot.paper_ablations()) == 3; assert copo_plot.paper_generalisation()" \
  "$prefix/share/copo/plot" "$prefix/share/copo/plot/../data/" > "$work/plot.log" 2>&1 \
  && ok "the installed copo_plot.py reads share/copo/data's published figures" \
  || bad "installed copo_plot.py: $(tail -2 "$work/plot.log")"
"$prefix/bin/copo" experiment table1 --dry-run > "$work/exp.log" 2>&1 \
  && grep -q "($prefix/share/copo/experiments/table1.yaml)" "$work/exp.log" \
  && ok "the installed copo reads its experiments from share/copo" \
  || bad "copo experiment: $(head -2 "$work/exp.log")"

# 2. The standard prefix: the folder is the one Debian's python3 reads (no PYTHONPATH).
DESTDIR="$work/destdir" cmake --install "$build" --prefix /usr/local > /dev/null 2>&1
[ -e "$work/destdir/usr/local/lib/python$pyver/dist-packages/copo/__init__.py" ] \
  && in_sys_path "/usr/local/lib/python$pyver/dist-packages" \
  && ok "prefix /usr/local: the module goes to /usr/local/lib/python$pyver/dist-packages, on python3's path" \
  || bad "prefix /usr/local: module folder not on python3's sys.path"

# 3. The .deb: made by CPack, inspected with dpkg-deb, installed by dpkg into a scratch root.
cpack -G DEB -B "$work/pkg" --config "$build/CPackConfig.cmake" > "$work/cpack.log" 2>&1
deb=$(ls "$work"/pkg/copo_*.deb 2>/dev/null | head -1)
[ -n "$deb" ] && ok "cpack made $(basename "$deb")" || bad "cpack: $(tail -3 "$work/cpack.log")"
if [ -n "$deb" ]; then
  depends=$(dpkg-deb -f "$deb" Depends)
  missing=""
  for p in python3 python3-numpy libbullet libprotobuf libzmq5 libcairo2 libopenblas; do
    printf '%s' "$depends" | grep -q "$p" || missing="$missing $p"
  done
  [ -z "$missing" ] && ok "Depends: $depends" || bad "Depends lacks$missing: $depends"
  # Every dependency is a Debian package (installed on this Debian 12 build machine).
  notdeb=""
  for p in $(printf '%s' "$depends" | tr ',' '\n' | sed 's/(.*//; s/ //g' | sort -u); do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || notdeb="$notdeb $p"
  done
  [ -z "$notdeb" ] && ok "every Depends is an installed Debian package" || bad "not here:$notdeb"
  files=$(dpkg-deb -c "$deb" | awk '{print $6}')
  for f in ./usr/bin/copo ./usr/bin/copo-learner ./usr/bin/copo-worker \
    ./usr/lib/python3/dist-packages/copo/__init__.py ./usr/share/copo/profiles/paper.txtpb; do
    printf '%s\n' "$files" | grep -qx "$f" || bad "the .deb lacks $f"
  done
  printf '%s\n' "$files" | grep -q "^./usr/lib/python3/dist-packages/copo/_copo.*\.so$" \
    && in_sys_path /usr/lib/python3/dist-packages \
    && ok "the .deb puts the module in /usr/lib/python3/dist-packages, on python3's path" \
    || bad "the .deb's module folder"
  root="$work/root"
  mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates" "$root/var/lib/dpkg/triggers"
  touch "$root/var/lib/dpkg/status" "$root/var/lib/dpkg/available"
  # The scratch root holds no other package, so its Depends are forced (checked above).
  if [ "$(id -u)" -eq 0 ]; then
    dpkg --root="$root" --force-depends --log=/dev/null -i "$deb" > "$work/dpkg.log" 2>&1
    dpkg --root="$root" -s copo 2>/dev/null | grep -q "Status: install ok installed" \
      && [ "$("$root/usr/bin/copo" --version)" = "$cli_version" ] \
      && PYTHONPATH="$root/usr/lib/python3/dist-packages" $py -c \
        "import copo; assert copo.__file__.startswith('$root'); copo.VectorEnv('roundabout', 2).reset()" \
      && ok "dpkg installs it into a scratch root; copo and import copo run from there" \
      || bad "dpkg --root: $(tail -3 "$work/dpkg.log")"
  else
    echo "(not root: dpkg --root install skipped)"
  fi
fi
echo "$passes passed, $failures failed"
[ $failures -eq 0 ]
