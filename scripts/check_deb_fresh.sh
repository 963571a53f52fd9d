#!/usr/bin/env bash
# The .deb on a fresh Debian 12: makes a minimal bookworm root with debootstrap (from
# Debian's archive), installs build/copo_*.deb there with apt (which fetches its Depends),
# and runs `copo --version`, `import copo` (no PYTHONPATH) and a tiny `copo train` in it.
# Needs root and Debian's archive; not part of ctest (the install_package test covers the
# rest offline).   bash scripts/check_deb_fresh.sh [BUILD_DIR]
set -euo pipefail
build="${1:-build}"
(cd "$build" && cpack -G DEB > /dev/null)
deb=$(ls "$build"/copo_*.deb | head -1)
command -v debootstrap > /dev/null || apt-get install -y -qq --no-install-recommends debootstrap
root=$(mktemp -d /tmp/copo-fresh-XXXXXX)
cleanup() { umount "$root/proc" 2> /dev/null || true; rm -rf "$root"; }
trap cleanup EXIT
mirror=$(sed -n 's/^URIs: *//p' /etc/apt/sources.list.d/debian.sources 2> /dev/null | head -1)
debootstrap --variant=minbase bookworm "$root" "${mirror:-http://deb.debian.org/debian}" > /dev/null
cp "$deb" "$root/tmp/"
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
chroot "$root" /bin/bash -c "apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
  apt-get install -y -qq --no-install-recommends /tmp/$(basename "$deb") > /dev/null"
chroot "$root" /bin/bash -ec '
  cd /tmp
  copo --version
  python3 -c "import copo, numpy as np
e = copo.ParallelEnv(\"intersection\", num_agents=5)
o, _ = e.reset(seed=0)
e.step({a: np.zeros(2, np.float32) for a in e.agents})
print(\"import copo:\", copo.__file__, copo.__version__)"
  copo train --env bottleneck --algo ipo --agents 3 --batch-steps 64 --episode-steps 60 \
    --steps 128 --workers 1 --out /tmp/run | tail -1
  test -d /tmp/run/checkpoints'
echo "fresh Debian 12: $(basename "$deb") installs, copo trains, import copo works"
