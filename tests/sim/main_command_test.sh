#!/bin/sh
# The main command's bus choice: on the UDP bus inside a private namespace where one can be made,
# otherwise (forced here with CDPR_NO_PRIVATE_NETNS=1) on the in-process bus with exactly one line saying why.
# Both runs of the short move must give the same log bytes (lockstep), so the fallback loses nothing.
set -u
root=$1 sim=$2 scenario=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
fallback_line="no private network namespace can be made here"
run() {  # run NAME [env...]: the main command on the short move into $out/NAME
  name=$1
  shift
  env "$@" CDPR_SIM_BINARY="$sim" "$root/scripts/run_simulation.sh" --quiet --scenario "$scenario" \
    --out "$out/$name" >"$out/$name.txt" 2>&1
  echo "$?" >"$out/$name.rc"
  cat "$out/$name.txt"
}
fail() { echo "FAIL: $*"; exit 1; }

run forced CDPR_NO_PRIVATE_NETNS=1
[ "$(cat "$out/forced.rc")" -eq 0 ] || fail "forced fallback: exit $(cat "$out/forced.rc"), expected 0"
[ "$(grep -c "$fallback_line" "$out/forced.txt")" -eq 1 ] || fail "forced fallback: the reason line is not there exactly once"
grep -q "^run_simulation: .*CDPR_NO_PRIVATE_NETNS=1 is set.*: using the in-process bus instead of udp:" "$out/forced.txt" ||
  fail "forced fallback: the line does not name the reason and the bus it replaces"
grep -q "winches processes" "$out/forced.txt" && fail "forced fallback: winch processes were started (UDP?)"
[ -s "$out/forced/log.csv" ] || fail "forced fallback: no log"

if sh "$root/scripts/run_in_netns.sh" --probe 2>/dev/null; then
  run netns
  [ "$(cat "$out/netns.rc")" -eq 0 ] || fail "namespace run: exit $(cat "$out/netns.rc"), expected 0"
  grep -q "$fallback_line" "$out/netns.txt" && fail "namespace run: fallback line printed although a namespace can be made"
  grep -q "winches processes" "$out/netns.txt" || fail "namespace run: the UDP run did not use winch processes"
  cmp "$out/forced/log.csv" "$out/netns/log.csv" || fail "logs differ between the UDP run and the fallback"
  echo "PASS: fallback line exactly when forced; UDP and fallback logs byte-identical"
else
  echo "PASS (fallback path only): no private namespace here, so the UDP path was not run:"
  sh "$root/scripts/run_in_netns.sh" --probe 2>&1 || true
fi
