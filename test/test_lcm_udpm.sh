#!/usr/bin/env bash
# Runs test_lcm_udpm inside a new network namespace (user namespace too, so no root
# is needed) whose only interface is loopback, with a multicast route on it.
set -euo pipefail
binary=$1
exec unshare --user --map-root-user --net bash -c '
  ip link set lo up
  ip route add 224.0.0.0/4 dev lo
  SEAGEO_IN_NETNS=1 exec "$0"
' "$binary"
