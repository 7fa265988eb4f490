#!/usr/bin/env bash
# seageo analyze end to end: the sensitivity table of the worked example, custom steps
# and their errors, the Monte Carlo files (CSV, table, heat maps), determinism.
# Usage: test_analyze.sh SEAGEO SOURCE_DIR
set -u
seageo=$1
src=$2
source "$(dirname "$0")/common.sh"
"$seageo" analyze sensitivity >"$w/s.md" 2>&1; rc=$?
check "sensitivity of the worked example exits 0" test $rc -eq 0
check "27 rows like the seed's tables" test "$(grep -c '^| [a-z_]* | [0-9.]* ' "$w/s.md")" -eq 27
"$seageo" analyze sensitivity --input "$src/data/demo_observations.csv" --id helicopter_150m_5deg_down \
  --step heading=0.1 --step pixel_v=2,4 --csv >"$w/s.csv"; rc=$?
check "custom geometry and steps" bash -c "test $rc -eq 0 && grep -q '^heading,0.1,' '$w/s.csv' && grep -q '^pixel_v,4,' '$w/s.csv'"
"$seageo" analyze sensitivity --step yaw=1 >/dev/null 2>&1; rc=$?
check "unknown input exits 2" test $rc -eq 2
"$seageo" analyze sensitivity --step heading=abc >/dev/null 2>&1; rc=$?
check "non-numeric step exits 2" test $rc -eq 2
"$seageo" analyze montecarlo --ranges 1000,3000 --heights 150,300 --samples 100 --out "$w/mc" >"$w/mc.md" 2>/dev/null; rc=$?
check "montecarlo exits 0 and writes its files" bash -c "test $rc -eq 0 && test -s '$w/mc/montecarlo.csv' && test -s '$w/mc/montecarlo.md' && test -s '$w/mc/heatmap_median.png' && test -s '$w/mc/heatmap_p95.png'"
check "montecarlo table and budget" bash -c "grep -q '| 150 m |' '$w/mc.md' && grep -q 'Error budget at 3000 m' '$w/mc.md'"
"$seageo" analyze montecarlo --ranges 1000,3000 --heights 150,300 --samples 100 --out "$w/mc2" --no-plots >/dev/null 2>&1
check "montecarlo is deterministic for a seed" cmp -s "$w/mc/montecarlo.csv" "$w/mc2/montecarlo.csv"
"$seageo" analyze montecarlo --ranges 2000 --heights 150 --samples 20 --out "$w/mc" --no-plots >/dev/null 2>&1
check "a run without plots into an earlier run's directory leaves no heat map of that run" \
  bash -c "test ! -e '$w/mc/heatmap_median.png' && test ! -e '$w/mc/heatmap_p95.png'"
"$seageo" analyze >/dev/null 2>&1; rc=$?
check "analyze without a subcommand exits 2" test $rc -eq 2
echo "cli_analyze: $failures failed"
test $failures -eq 0
