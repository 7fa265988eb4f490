#!/usr/bin/env bash
# README command 2 (and .ci/run): set up, build everything, run every test, and end
# with "N passed, N failed, N skipped" (skipped: a test that cannot run here and says why,
# e.g. multicast where network namespaces are refused). Exit code is non-zero on any failure.
set -uo pipefail
export PATH=/usr/bin:/bin:$PATH
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh" --tests || { echo "0 passed, 1 failed"; exit 1; }
log=$root/build/ctest.log
ctest --test-dir "$root/build" -j2 --output-on-failure --timeout 600 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
summary=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n 1)
if [ -z "$summary" ]; then
  echo "0 passed, 1 failed"
  exit 1
fi
failed=$(echo "$summary" | sed -E 's/.* ([0-9]+) tests? failed out of.*/\1/')
total=$(echo "$summary" | sed -E 's/.*out of ([0-9]+).*/\1/')
# ctest counts a skipped test as passed in its summary and lists it as "(Skipped)".
skipped=$(grep -cE '^[[:space:]]*[0-9]+ - .* \(Skipped\)$' "$log" || true)
grep -E '^[[:space:]]*[0-9]+ - .* \(Skipped\)$' "$log" | sed 's/^[[:space:]]*/skipped: /'
echo "$((total - failed - skipped)) passed, $failed failed, $skipped skipped"
[ "$status" -eq 0 ] && [ "$failed" -eq 0 ]
