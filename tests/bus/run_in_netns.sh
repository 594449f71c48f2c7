#!/bin/sh
# Runs "$@" in a private user + network namespace whose only interface is lo, with multicast routed to lo
# (platform-facts: "Network safety"). Every test that sends UDP multicast goes through here.
set -eu
if [ "${CDPR_INSIDE_PRIVATE_NETNS:-}" != 1 ]; then
  if ! command -v unshare >/dev/null 2>&1; then
    echo "run_in_netns: unshare (util-linux) is missing" >&2
    exit 1
  fi
  exec unshare -rn env CDPR_INSIDE_PRIVATE_NETNS=1 sh "$0" "$@"
fi
# Refuse to touch routes in a namespace that has real interfaces (the marker alone is not trusted).
others=$(ip -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | grep -v '^lo$' || true)
if [ -n "$others" ]; then
  echo "run_in_netns: refusing: this namespace has interfaces besides lo: $others" >&2
  exit 1
fi
ip link set lo up
ip route replace 224.0.0.0/4 dev lo
ip -6 route replace local ff00::/8 dev lo table local 2>/dev/null || true  # IPv6 may be disabled; IPv4 is used
exec "$@"
