#!/bin/sh
# The guest half of tests/vm/sim_socketcan_test.sh: the simulation with 8 winch processes over socketcan:vcan0
# while candump -l logs the bus; results in $CDPR_VM_OUT (can/log.csv, can.txt, candump.log, sim_status).
set -u
sim=$1 scenario=$2
cd "$CDPR_VM_OUT" || exit 1
candump -l vcan0 >/dev/null &
candump_pid=$!
i=0
while ! ls candump-*.log >/dev/null 2>&1; do  # candump opens its log once its socket is bound
  i=$((i + 1))
  [ "$i" -le 100 ] || { echo "FAIL: candump -l started no log in 20 s"; exit 1; }
  sleep 0.2
done
"$sim" --quiet --scenario "$scenario" --bus socketcan:vcan0 --processes --out "$CDPR_VM_OUT/can" >can.txt 2>&1
echo $? >sim_status
sleep 0.5
kill -INT "$candump_pid"
wait "$candump_pid"
mv candump-*.log candump.log
