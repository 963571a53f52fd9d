#!/usr/bin/env bash
# Quick start, the tests: installs what is missing, builds, and runs every test.
#   bash scripts/test.sh          Release build, the whole suite (long tests included)
#   bash scripts/test.sh --asan   ASan + UBSan build in build-asan/, the suite without 'long'
#   bash scripts/test.sh --tsan   ThreadSanitizer build in build-tsan/ of the learner's
#                                 threaded update (libzmq and OpenBLAS are not instrumented,
#                                 so the socket code is covered by ASan and the e2e tests)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
if [ "${1:-}" = "--asan" ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOPO_SANITIZE=address \
    -DCOPO_WERROR="$([ "${CI:-}" = true ] && echo ON || echo OFF)" >/dev/null
  cmake --build build-asan -j "$(nproc)"
  ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp" \
    UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -LE long
elif [ "${1:-}" = "--tsan" ]; then
  cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOPO_SANITIZE=thread \
    -DCOPO_WERROR="$([ "${CI:-}" = true ] && echo ON || echo OFF)" >/dev/null
  cmake --build build-tsan --target learner_test -j "$(nproc)"
  TSAN_OPTIONS=halt_on_error=1 ./build-tsan/bin/learner_test
else
  bash scripts/build.sh
  ctest --test-dir build --output-on-failure -j "$(nproc)"
fi
