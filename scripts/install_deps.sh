#!/usr/bin/env bash
# Installs the Debian packages copo needs, only those missing. Needs root (or sudo).
set -euo pipefail
pkgs=(build-essential cmake pkg-config
      libbullet-dev libeigen3-dev libzmq3-dev cppzmq-dev
      libprotobuf-dev protobuf-compiler libspdlog-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      zlib1g-dev libcairo2-dev libcli11-dev libyaml-cpp-dev libopenblas-dev ffmpeg
      python3 python3-numpy python3-zmq python3-yaml python3-matplotlib python3-pandas iproute2 procps
      pybind11-dev python3-dev python3-pytest
      python3-tk  # copo.ParallelEnv(render_mode="human")'s window
      python3-cloudpickle python3-typing-extensions xvfb xauth python3-pil  # tests: Gymnasium, Xvfb
      slurmctld slurmd slurm-client munge  # the test under a real Slurm
      python3-jsonschema)  # the Kubernetes Jobs checked against the API schema (tests/deploy)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
