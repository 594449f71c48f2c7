#!/bin/sh
# Runs the short move twice with a winch killed at 1.5 s and restarted 0.5 s later: once in-process, once
# with 8 winch processes on UDP multicast (the process really gets SIGKILL). Lockstep makes both logs byte
# identical; the summary must name node 3 and feedback_timeout, and cdpr_sim must exit 1 (faults).
# Run only inside a private lo-only namespace (scripts/run_in_netns.sh).
set -u
sim=$1 scenario=$2 out=$3
mkdir -p "$out"
faults="--kill-winch 3@1.5:0.5 --loss 2 --delay 1 --jitter 1"
"$sim" --quiet --scenario "$scenario" --bus inproc: --out "$out/inproc" $faults >"$out/inproc.txt"
rc_a=$?
"$sim" --quiet --scenario "$scenario" --bus udp:239.74.163.2:43113 --processes --out "$out/udp" $faults >"$out/udp.txt"
rc_b=$?
cat "$out/udp.txt"
[ "$rc_a" -eq 1 ] || { echo "FAIL: in-process exit $rc_a, expected 1"; exit 1; }
[ "$rc_b" -eq 1 ] || { echo "FAIL: udp exit $rc_b, expected 1"; exit 1; }
grep -q "winches processes" "$out/udp.txt" || { echo "FAIL: the UDP run did not use winch processes"; exit 1; }
grep -q "node 3: feedback_timeout" "$out/udp.txt" || { echo "FAIL: node 3's loss not reported"; exit 1; }
cmp "$out/inproc/log.csv" "$out/udp/log.csv" || { echo "FAIL: logs differ between in-process and UDP processes"; exit 1; }
echo "PASS: byte-identical logs, in-process and 8 UDP winch processes"
