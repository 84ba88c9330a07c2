#!/usr/bin/env bash
# The test command (README): installs what the project needs (Debian packages,
# the pinned npm packages, the dashboard build), builds with warnings as
# errors, runs every test (the C++ suites, the API against a real `floatarm
# serve`, the dashboard in headless Chromium), runs each libFuzzer target of
# tests/fuzz for 30 s on its seed corpus (docs/fuzzing.md), then rebuilds
# under AddressSanitizer and UndefinedBehaviorSanitizer and runs every C++ and
# API test again.
set -euo pipefail
cd "$(dirname "$0")/.."

# The store's PostgreSQL tests fail rather than skip when no server can be
# had: CI must not pass by leaving the second backend untested. ctest runs
# under scripts/with-postgres.sh, so its per-test processes share one
# throwaway server (a database each) instead of an initdb each.
export FLOATARM_REQUIRE_POSTGRES=1

jobs=$(nproc 2>/dev/null || echo 2)
started=$(date +%s)

bash scripts/install-deps.sh
bash scripts/build-web.sh

echo "== release build (-Werror)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFLOATARM_WERROR=ON > /dev/null
cmake --build build -j"$jobs"
echo "== release tests"
bash scripts/with-postgres.sh ctest --test-dir build --output-on-failure -j"$jobs"

echo "== fuzz targets (clang, libFuzzer + ASan/UBSan; 30 s each on the seed corpus)"
fuzz_started=$(date +%s)
FUZZ_JOBS="$jobs" bash scripts/fuzz.sh --time 30
echo "== fuzz stage took $(( $(date +%s) - fuzz_started )) s"

echo "== sanitizer build (address,undefined)"
# -O1 -g1 (line tables, enough for the sanitizers' stack traces) instead of
# RelWithDebInfo's -O2 -g: the build takes about half as long (a codec file:
# 18 s -> 10 s), the tests a little longer.
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DFLOATARM_WERROR=ON -DFLOATARM_SANITIZE=address,undefined -DFLOATARM_BUILD_BENCH=OFF \
  -DFLOATARM_BROWSER_TESTS=OFF > /dev/null
cmake --build build-sanitize -j"$jobs"
echo "== sanitizer tests"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  bash scripts/with-postgres.sh ctest --test-dir build-sanitize --output-on-failure -j"$jobs"

echo "== all tests passed in $(( $(date +%s) - started )) s"
