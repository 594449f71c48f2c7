#!/bin/sh
# Runs "$@" in a private network namespace whose only interface is lo, with multicast routed to lo
# (platform-facts: "Network safety"). Everything that sends UDP multicast goes through here: the bus tests and
# scripts/run_simulation.sh.
#
# How the namespace is made depends on what the caller may do (platform-facts: "User namespaces are refused
# in a chroot"): root uses `unshare -n` (and `unshare -rn` if that is refused), anyone else `unshare -rn`.
# Where no private namespace can be made, it prints one line with the reason and exits 77 (CTest's
# SKIP_RETURN_CODE of the bus tests; run_simulation.sh falls back to the in-process bus). Nothing is ever
# run in the caller's own namespace.
#
#   run_in_netns.sh CMD [ARGS...]   run CMD there; CMD's exit code, or 77 when no namespace can be made
#   run_in_netns.sh --probe         exit 0 when a namespace can be made, else print the reason and exit 77
#   CDPR_NO_PRIVATE_NETNS=1         behave as if none could be made (tests the fallback paths)
set -eu
no_netns=77

if [ "${CDPR_INSIDE_PRIVATE_NETNS:-}" != 1 ]; then
  reason=""
  flags=""
  if [ "${CDPR_NO_PRIVATE_NETNS:-}" = 1 ]; then
    reason="CDPR_NO_PRIVATE_NETNS=1 is set"
  elif ! command -v unshare >/dev/null 2>&1; then
    reason="unshare (util-linux) is missing"
  else
    if [ "$(id -u)" -eq 0 ]; then candidates="-n -rn"; else candidates="-rn"; fi
    for f in $candidates; do
      if err=$(unshare "$f" true 2>&1); then flags=$f; break; fi
      reason="${reason:+$reason; }unshare $f: ${err:-refused}"
    done
    [ -n "$flags" ] && reason=""
  fi
  if [ -n "$reason" ]; then
    echo "run_in_netns: no private network namespace can be made here ($reason)" >&2
    exit "$no_netns"
  fi
  [ "${1:-}" = --probe ] && exit 0
  exec unshare "$flags" env CDPR_INSIDE_PRIVATE_NETNS=1 sh "$0" "$@"
fi

[ "${1:-}" = --probe ] && exit 0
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
