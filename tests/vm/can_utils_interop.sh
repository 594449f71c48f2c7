#!/bin/sh
# Runs in the test VM (scripts/vm/run_in_vm.sh): Debian's can-utils on the other end of our SocketCAN backend.
#  1. frames sent by socketcan_peer (hal::host::OpenBus) are what candump -L prints, ids and bytes;
#  2. frames sent by cansend are what socketcan_peer receives.
# Classic frames (standard, extended, empty, remote) on vcan0; FD frames (flags BRS/ESI, 12 and 64 bytes) on
# vcan1. The frame texts below are can-utils' own notation (cansend's input, candump -L's output).
set -u
peer=$1
work=$(mktemp -d)
fail() {
  echo "FAIL: $*"
  exit 1
}
command -v candump >/dev/null && command -v cansend >/dev/null || fail "no candump/cansend (package can-utils)"

classic="123#DEADBEEF 1ABCDE42#0011223344556677 7FF# 000#01 321#R4 00000000#FF"
fd="1F0##1000102030405060708090A0B 1234ABCD##3$(printf '%02X' $(seq 0 63)) 0AB##2 0AC##0C0FFEE00"
# candump prints the flags the kernel delivers: on Linux 6.1 every FD frame carries CANFD_FDF (0x4) besides
# BRS (0x1) and ESI (0x2), so it shows the same frames with that bit set.
fd_in_candump="1F0##5000102030405060708090A0B 1234ABCD##7$(printf '%02X' $(seq 0 63)) 0AB##6 0AC##4C0FFEE00"
sentinel=7E0#

# Waits until $1 has a line matching $2 (a started candump or socketcan_peer is listening), 15 s at most.
wait_for() {
  i=0
  while ! grep -q "$2" "$1" 2>/dev/null; do
    i=$((i + 1))
    [ "$i" -le 75 ] || fail "nothing matching '$2' in $1 after 15 s"
    [ -z "${3:-}" ] || cansend "$3" "$sentinel"
    sleep 0.2
  done
}

expect_lines() {  # $1: file, $2: the frames expected, in order
  printf '%s\n' $2 >"$work/expected"
  if ! cmp -s "$work/expected" "$1"; then
    echo "expected:"; cat "$work/expected"; echo "got:"; cat "$1"
    fail "$3"
  fi
  echo "ok: $3 ($(wc -l <"$1") frames)"
}

# 1. Ours -> candump.
for link in vcan0 vcan1; do
  candump -L "$link" >"$work/dump.$link" &
  echo $! >"$work/candump.$link"
  wait_for "$work/dump.$link" " $link $sentinel" "$link"
done
"$peer" send socketcan:vcan0 $classic || fail "socketcan_peer send on vcan0"
"$peer" send socketcan:vcan1 $fd || fail "socketcan_peer send on vcan1"
sleep 0.5
for link in vcan0 vcan1; do
  kill -INT "$(cat "$work/candump.$link")"
  wait "$(cat "$work/candump.$link")"
  grep -v " $link $sentinel\$" "$work/dump.$link" | cut -d' ' -f3 >"$work/seen.$link"
done
expect_lines "$work/seen.vcan0" "$classic" "candump sees our classic frames on vcan0"
expect_lines "$work/seen.vcan1" "$fd_in_candump" "candump sees our FD frames on vcan1"

# 2. cansend -> ours.
for link in vcan0 vcan1; do
  if [ "$link" = vcan0 ]; then frames=$classic; else frames=$fd; fi
  "$peer" receive "socketcan:$link" "$(printf '%s\n' $frames | wc -l)" 10000 >"$work/ours.$link" &
  pid=$!
  wait_for "$work/ours.$link" '^ready$'
  for f in $frames; do cansend "$link" "$f" || fail "cansend $link $f"; done
  wait "$pid" || fail "socketcan_peer receive on $link"
  grep -v '^ready$' "$work/ours.$link" >"$work/got.$link"
  expect_lines "$work/got.$link" "$frames" "our backend receives cansend's frames on $link"
done
echo "PASS: can-utils interop, both directions, classic and FD"
