#!/bin/sh
# Instructions per call of one function inside a benchmark program, counted by
# callgrind (load on the machine does not change instruction counts).
#
#   bench/support/callgrind_per_call.sh BINARY BENCHMARK_FILTER FUNCTION
#
# Runs BINARY under `valgrind --tool=callgrind` with --benchmark_filter, then
# divides FUNCTION's inclusive instruction count by its number of calls.
# FUNCTION is the name as callgrind prints it, without the argument list, e.g.
# floatarm::core::forward_dynamics, floatarm::core::Integrator::step or mj_forward.
# (--toggle-collect is not used: it undercounts functions that tail-call, as
# mj_forward does.) MIN_TIME (default 0.3) is --benchmark_min_time, in valgrind's
# slow time. Example:
#   bench/support/callgrind_per_call.sh build/bench/dynamics_bench \
#     'BM_PaperPlanar_Floatarm$' floatarm::core::forward_dynamics
set -eu
binary=$1 filter=$2 function=$3
out=$(mktemp /tmp/callgrind.XXXXXX)
trap 'rm -f "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$out" \
  "$binary" --benchmark_filter="$filter" --benchmark_min_time="${MIN_TIME:-0.3}" >/dev/null 2>&1
# In the caller tree, a function's line (marked *) follows one line per caller
# (marked <) with the number of calls from that caller.
callgrind_annotate --inclusive=yes --tree=caller "$out" 2>/dev/null | awk -v fn="$function" '
  function number(s) { gsub(",", "", s); return s + 0 }
  / < / { n = 0
    if (match($0, /\(([0-9,]+)x\)/)) n = number(substr($0, RSTART + 1, RLENGTH - 3))
    pending += n; next }
  / \* / { if (index($0, ":" fn "(") > 0 || index($0, ":" fn " ") > 0) {
      calls += pending; cost += number($1) }
    pending = 0; next }
  { pending = 0 }
  END {
    if (calls == 0) { printf "no calls of %s found\n", fn > "/dev/stderr"; exit 1 }
    printf "%s: %d calls, %.0f instructions per call\n", fn, calls, cost / calls }'
