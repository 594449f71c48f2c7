#!/bin/sh
# cdpr_coordinator's and cdpr_robot_emulator's bad arguments: exit 2 and a message naming the option and value,
# before any bus is opened (so this runs in any network namespace).
set -u
coordinator=$1 emulator=$2
fails=0
expect() {  # expect "text in the message" program args...
  want=$1
  shift
  out=$("$@" 2>&1)
  rc=$?
  if [ "$rc" -ne 2 ] || ! printf '%s' "$out" | grep -qF -- "$want"; then
    echo "FAIL: $* -> exit $rc, expected 2 with '$want': $out"
    fails=$((fails + 1))
  else
    echo "ok: $* -> $want"
  fi
}
for p in "$coordinator" "$emulator"; do
  expect "--rt-priority '0': expected 1..99" "$p" --rt-priority 0
  expect "--winch-parameter 'foo': expected NAME=VALUE" "$p" --winch-parameter foo
  expect "winch_parameters 'nosuch' is not a firmware parameter" "$p" --winch-parameter nosuch=1
  expect "--feedback 'planned2': expected planned, measured or blend" "$p" --feedback planned2
  expect "--scenario 'no-such-scenario': not a built-in scenario" "$p" --scenario no-such-scenario
  expect "unknown option or missing value: '--frobnicate'" "$p" --frobnicate
  expect "--bus: missing value" "$p" --bus
  expect "--time-scale '0.99': expected 1..100" "$p" --time-scale 0.99
  expect "--time-scale '101': expected 1..100" "$p" --time-scale 101
  expect "--time-scale 'fast': expected 1..100" "$p" --time-scale fast
  expect "--time-scale '': expected 1..100" "$p" --time-scale
  # 1 and 100 are taken: the next bad option is the one named.
  expect "--rt-priority '0': expected 1..99" "$p" --time-scale 1 --rt-priority 0
  expect "--rt-priority '0': expected 1..99" "$p" --time-scale 100 --rt-priority 0
done
expect "--feedback-timeout '0.001': expected 0.008..10 s" "$coordinator" --feedback-timeout 0.001
expect "--duration '-1': expected (0, 86400] s" "$emulator" --duration -1
[ "$fails" -eq 0 ] && echo PASS
exit "$fails"
