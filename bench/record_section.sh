# Sourced by the bench scripts: `record_section NAME TITLE "$@"` runs the calling script
# again with its arguments, its output to the terminal and, when it succeeds, into
# docs/benchmarks.md as section NAME (bench/write_section.py: with the machine, the date
# and the commit). In that second run it returns at once.
record_section() {
  local name=$1 title=$2
  shift 2
  [ -n "${SEAGEO_BENCH_LOG:-}" ] && return 0
  local log status here
  here=$(dirname "$0")
  log=$(mktemp)
  SEAGEO_BENCH_LOG=$log bash "$0" "$@" | tee "$log"
  status=${PIPESTATUS[0]}
  [ "$status" -eq 0 ] && /usr/bin/python3 "$here/write_section.py" "$here/../docs/benchmarks.md" "$name" "$title" "$log"
  rm -f "$log"
  exit "$status"
}
