#!/usr/bin/env bash
# The libFuzzer targets of tests/fuzz (docs/fuzzing.md): builds them in their
# own folder (clang, -fsanitize=fuzzer,address,undefined) and runs each, as
# many at a time as FUZZ_JOBS, for a bounded time on its seed corpus. A
# crash, a leak, a timeout or a sanitizer report is a finding: the script
# says which target, keeps the input in <build>/fuzz-artifacts/<target>/ and
# exits 1.
#
#   scripts/fuzz.sh                     build, then every target for 30 s
#   scripts/fuzz.sh -t 600 scenario     build, then fuzz_scenario for 10 minutes
#   scripts/fuzz.sh --no-build model    run only, on what is built
#   scripts/fuzz.sh --build-only        build only
#
# Environment: FUZZ_BUILD_DIR (build-fuzz), FUZZ_JOBS (nproc: the build's
# jobs and the targets run at once), FUZZ_CXX (clang++), FUZZ_TIMEOUT
# (seconds one input may take, 10). New inputs go to
# <build>/fuzz-corpus/<target>/ (kept between runs), never to the repository's
# seed corpus; the log of each run is <build>/fuzz-logs/<target>.log.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=30
build=1
run=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    -t | --time) seconds=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --build-only) run=0; shift ;;
    -h | --help) sed -n '2,18p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done

build_dir=${FUZZ_BUILD_DIR:-build-fuzz}
jobs=${FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}
timeout=${FUZZ_TIMEOUT:-10}

if [ "$build" -eq 1 ]; then
  # -O1 -g1 and assertions on (no NDEBUG): Eigen's and the project's asserts are findings too.
  cmake -S . -B "$build_dir" -DCMAKE_CXX_COMPILER="${FUZZ_CXX:-clang++}" -DFLOATARM_FUZZ=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DFLOATARM_BUILD_TESTS=OFF -DFLOATARM_BUILD_BENCH=OFF -DFLOATARM_WITH_MUJOCO=OFF \
    -DFLOATARM_BROWSER_TESTS=OFF > /dev/null
  cmake --build "$build_dir" --target floatarm_fuzz -j"$jobs"
fi
[ "$run" -eq 1 ] || exit 0

if [ "${#targets[@]}" -eq 0 ]; then
  for binary in "$build_dir"/fuzz/fuzz_*; do targets+=("${binary##*/fuzz_}"); done
fi

# One target's run: its summary (or what it found) in <log>.summary, its exit code in <log>.rc.
run_target() {
  local target=$1 binary="$build_dir/fuzz/fuzz_$1"
  local work="$build_dir/fuzz-corpus/$target" artifacts="$build_dir/fuzz-artifacts/$target"
  local log="$build_dir/fuzz-logs/$target.log"
  mkdir -p "$work" "$artifacts" "$(dirname "$log")"
  rm -f "$log.summary" "$log.rc"
  local options=(-max_total_time="$seconds" -timeout="$timeout" -print_final_stats=1
                 -artifact_prefix="$artifacts/")
  [ -f "tests/fuzz/dict/$target.dict" ] && options+=(-dict="tests/fuzz/dict/$target.dict")
  local seeds=()
  [ -d "tests/fuzz/corpus/$target" ] && seeds+=("tests/fuzz/corpus/$target")
  if "$binary" "${options[@]}" "$work" "${seeds[@]}" > "$log" 2>&1; then
    {
      grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1 || true
      grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$log" | tr '\n' ' '
      echo
    } > "$log.summary"
    echo 0 > "$log.rc"
  else
    {
      echo "fuzz.sh: $target found something; the input is in $artifacts/, the log in $log:"
      grep -E -m 20 'finding:|ERROR: |SUMMARY: |runtime error|Test unit written to|^==[0-9]+==' "$log" || tail -n 30 "$log"
    } > "$log.summary"
    echo 1 > "$log.rc"
  fi
}

for target in "${targets[@]}"; do
  if [ ! -x "$build_dir/fuzz/fuzz_$target" ]; then
    echo "fuzz.sh: no target $target ($build_dir/fuzz/fuzz_$target is not built)" >&2
    exit 2
  fi
done
# The targets run `jobs` at a time (each one process): the same time per
# target, the stage in 1/jobs of the wall time.
echo "== fuzz ${#targets[@]} targets, ${seconds} s each, $jobs at a time"
for target in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run_target "$target" &
done
wait || true

failed=()
for target in "${targets[@]}"; do
  log="$build_dir/fuzz-logs/$target.log"
  echo "== fuzz $target (${seconds} s)"
  cat "$log.summary" 2> /dev/null || echo "fuzz.sh: $target left no summary"
  [ "$(cat "$log.rc" 2> /dev/null)" = 0 ] || failed+=("$target")
done

if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]} (docs/fuzzing.md, \"Reproducing a crash\")" >&2
  exit 1
fi
