#!/usr/bin/env bash
# README command 1: set up, build, and locate the bundled observations (the SPEC §2
# worked example among them), printing the results table and the status summary.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
out=$root/out/demo
mkdir -p "$out"
"$root/build/bin/seageo" locate --config "$root/config/default.yaml" \
  --input "$root/data/demo_observations.csv" --out "$out/results.csv" 2>"$out/messages.txt" || {
  cat "$out/messages.txt"; exit 1; }
echo
column -s, -t <"$out/results.csv" | cut -c1-200
echo
cat "$out/messages.txt"
echo
echo "results: $out/results.csv (JSON: add --json; flat-earth baseline: --model aop)"
