#!/usr/bin/env bash
# Installs the dependencies and builds seageo (and, with --tests, the test suite)
# standalone into ./build. Debian's ROS lives in /usr: /usr/bin goes first on PATH so
# that catkin finds the system python3 with catkin_pkg (docs/architecture.md).
set -euo pipefail
export PATH=/usr/bin:/bin:$PATH
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install_deps.sh"
targets=(seageo)
[ "${1:-}" = "--tests" ] && targets+=(tests)
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >"$root/build.log" 2>&1 \
  || { cat "$root/build.log"; exit 1; }
cmake --build "$root/build" --target "${targets[@]}" -j2 >>"$root/build.log" 2>&1 \
  || { tail -n 60 "$root/build.log"; exit 1; }
echo "build: ok (log in build.log)"
