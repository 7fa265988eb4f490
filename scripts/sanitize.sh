#!/usr/bin/env bash
# Builds the package with AddressSanitizer + UndefinedBehaviorSanitizer into
# build-sanitize/ and runs the test suite there. Any sanitizer report fails the run.
# Left out: the build and lint checks (no code of ours runs), the fuzzers (their own
# ASan build, fuzz/run_fuzzers.sh), and the tests that load our nodelets into Debian's
# uninstrumented nodelet manager (ASan must be the first library of a process); the
# same job classes run instrumented in rostest_live and the node variant of the replay.
set -euo pipefail
export PATH=/usr/bin:/bin:$PATH
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install_deps.sh"
build=$root/build-sanitize
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$build" --target tests seageo -j2 >/dev/null
# detect_leaks=0: LCM and GLib keep process-lifetime allocations that LeakSanitizer
# reports as leaks; ASan's memory errors and UBSan stay fatal.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build" -j2 --output-on-failure \
  -E 'catkin_workspace_build|catkin_lint|roslaunch_check|fuzz_smoke|rostest_frame_chain|rostest_replay_nodelet|rostest_replay_filter|rviz_screenshot' 
