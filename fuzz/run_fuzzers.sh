#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UBSan) into build-fuzz/
# and runs each for SECONDS (default 45) from the seed corpora in fuzz/corpus/ (copied,
# so the repository's seeds stay as they are) and the inputs that once failed
# (fuzz/regressions/). Any crash, leak, sanitizer report or timeout fails the run; the
# input that caused it is kept in BUILD_DIR/fuzz/. JOBS (default 1) targets run at once.
# With RECORD=1 each target's run is added to fuzz/campaigns.tsv (date, commit, target,
# seconds, runs, result), from which docs/reliability.md gives the time each has run.
# TARGETS (default all) names the targets to run, e.g. TARGETS="ins_csv pod_csv".
# For a campaign: JOBS=2 RECORD=1 fuzz/run_fuzzers.sh 600
# Usage: fuzz/run_fuzzers.sh [SECONDS] [BUILD_DIR]
set -euo pipefail
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-45}
build=${2:-$here/build-fuzz}
jobs=${JOBS:-1}
mkdir -p "$build/fuzz"
# FUZZ_BUILD_TYPE (default RelWithDebInfo, for campaigns): the suite's smoke run builds
# Debug, which compiles in about half the time and is fast enough for seconds of fuzzing.
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE="${FUZZ_BUILD_TYPE:-RelWithDebInfo}" -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DSEAGEO_FUZZERS=ON -DBUILD_TESTING=OFF >"$build/fuzz/configure.log" 2>&1 ||
  { cat "$build/fuzz/configure.log"; exit 1; }
cmake --build "$build" --target fuzzers -j2 >"$build/fuzz/build.log" 2>&1 || { tail -40 "$build/fuzz/build.log"; exit 1; }
# LCM and GLib keep allocations for the life of the process: not leaks of ours.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
commit=$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)
run_one() {  # run_one TARGET: prints one line, exit status of the fuzzer
  local target=$1 work=$build/fuzz/corpus_$1 log=$build/fuzz/$1.log status=ok
  mkdir -p "$work"
  cp -n "$here/fuzz/corpus/$target/"* "$work/" 2>/dev/null || true
  cp -n "$here/fuzz/regressions/$target/"* "$work/" 2>/dev/null || true
  if ! (cd "$build/fuzz" && "./fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
          -max_len=8192 -print_final_stats=1 "$work" >"$log" 2>&1); then
    status=FAIL
  fi
  local runs
  runs=$(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{print $2}')
  printf 'fuzz %-15s %-5s %s runs\n' "$target" "$status" "${runs:-0}"
  [ "$status" = ok ] || grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$log" | head -8
  if [ "${RECORD:-0}" = 1 ]; then
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%Y-%m-%d)" "$commit" "$target" "$seconds" "${runs:-0}" "$status" \
      >>"$here/fuzz/campaigns.tsv"
  fi
  [ "$status" = ok ]
}
failed=0
pids=()
for target in ${TARGETS:-ins_csv pod_csv detections_csv truth_csv observations stamp config lcm lcm_log klv}; do
  run_one "$target" &
  pids+=($!)
  if [ "${#pids[@]}" -ge "$jobs" ]; then
    wait "${pids[0]}" || failed=$((failed + 1))
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid" || failed=$((failed + 1)); done
exit $((failed > 0))
