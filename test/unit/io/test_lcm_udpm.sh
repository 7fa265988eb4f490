#!/usr/bin/env bash
# Runs a test binary (test_lcm_udpm, test_cot_multicast) inside a new network
# namespace (user namespace too, so no root is needed) whose only interface is
# loopback, with a multicast route on it. Where
# namespaces may not be created (many containers and chroots: "unshare: Operation not
# permitted") the test cannot run without touching the host network: it exits 77,
# which ctest reports as skipped (SKIP_RETURN_CODE), with the reason.
set -euo pipefail
binary=$1
if ! reason=$(unshare --user --map-root-user --net true 2>&1); then
  echo "SKIPPED: cannot create a network namespace here (${reason:-unshare failed}); multicast is never tested on the host network"
  exit 77
fi
exec unshare --user --map-root-user --net bash -c '
  ip link set lo up
  ip route add 224.0.0.0/4 dev lo
  SEAGEO_IN_NETNS=1 exec "$0"
' "$binary"
