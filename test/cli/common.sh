# Shared by the CLI test scripts: a scratch directory removed on exit, /usr/bin first
# on PATH, and `check NAME COMMAND...` that prints ok/FAIL and counts failures.
export PATH=/usr/bin:/bin:$PATH
w=$(mktemp -d)
trap 'rm -rf "$w"' EXIT
failures=0
check() {
  local name=$1; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; failures=$((failures + 1)); fi
}
