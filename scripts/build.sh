#!/usr/bin/env bash
# Configures and builds copo into build/ (Release, warnings as errors under CI).
set -euo pipefail
cd "$(dirname "$0")/.."
werror=OFF; [ "${CI:-}" = "true" ] && werror=ON
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCOPO_WERROR=$werror >/dev/null
cmake --build build -j "$(nproc)"
