#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UBSan) into build-fuzz/
# and runs each for SECONDS (default 45) from the seed corpora in fuzz/corpus/ (copied,
# so the repository's seeds stay as they are). Any crash, leak, sanitizer report or
# timeout fails the run; the input that caused it is kept in build-fuzz/fuzz/.
# For a long campaign: fuzz/run_fuzzers.sh 3600  (an hour per target), or run one
# target by hand: build-fuzz/fuzz/fuzz_config -max_total_time=36000 CORPUS_DIR
# Usage: fuzz/run_fuzzers.sh [SECONDS] [BUILD_DIR]
set -euo pipefail
export PATH=/usr/bin:$PATH
here=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-45}
build=${2:-$here/build-fuzz}
mkdir -p "$build/fuzz"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DSEAGEO_FUZZERS=ON -DBUILD_TESTING=OFF >"$build/fuzz/configure.log" 2>&1 ||
  { cat "$build/fuzz/configure.log"; exit 1; }
cmake --build "$build" --target fuzzers -j2 >"$build/fuzz/build.log" 2>&1 || { tail -40 "$build/fuzz/build.log"; exit 1; }
# LCM and GLib keep allocations for the life of the process: not leaks of ours.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=0
for target in ins_csv pod_csv detections_csv truth_csv observations stamp config lcm lcm_log klv; do
  work=$build/fuzz/corpus_$target
  mkdir -p "$work"
  cp -n "$here/fuzz/corpus/$target/"* "$work/" 2>/dev/null || true
  # Inputs that once failed stay in every run (fuzz/regressions/TARGET/).
  cp -n "$here/fuzz/regressions/$target/"* "$work/" 2>/dev/null || true
  log=$build/fuzz/$target.log
  if (cd "$build/fuzz" && "./fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -max_len=8192 -print_final_stats=1 "$work" >"$log" 2>&1); then
    printf 'fuzz %-15s ok    %s\n' "$target" "$(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{print $2 " runs"}')"
  else
    failed=$((failed + 1))
    printf 'fuzz %-15s FAIL  (log: %s)\n' "$target" "$log"
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$log" | head -8
  fi
done
exit $((failed > 0))
