#!/usr/bin/env bash
# Where user namespaces are refused (a container, a chroot), test_lcm_udpm.sh must say
# so and exit 77 (ctest: skipped), not fail: shown here with an unshare that refuses
# the way the kernel does there.
set -uo pipefail
script=$1
fake=$(mktemp -d)
trap 'rm -rf "$fake"' EXIT
printf '#!/bin/sh\necho "unshare: unshare failed: Operation not permitted" >&2\nexit 1\n' >"$fake/unshare"
chmod +x "$fake/unshare"
out=$(PATH="$fake:/usr/bin:/bin" bash "$script" /bin/false 2>&1)
rc=$?
echo "$out"
[ "$rc" -eq 77 ] || { echo "expected exit 77 (skipped), got $rc"; exit 1; }
echo "$out" | grep -q '^SKIPPED: cannot create a network namespace here (unshare: unshare failed: Operation not permitted)' ||
  { echo "the reason is not said"; exit 1; }
echo "skip path: ok"
