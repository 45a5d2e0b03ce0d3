#!/bin/sh
# Guest script of vcan_vm_smoke_test (POSIX sh: busybox ash in the VM, the same with --host).
# usage (through run-in-vm): smoke.sh CLASSIC_IFACE FD_IFACE
#   run-in-vm --can can0 --can can1:fd --cbin test/vcan_vm/err_inject.c \
#     --script test/vcan_vm/smoke.sh -- can0 can1
# Checks, and fails on any miss: the CAN modules are loaded; both vcan links are up with mtu
# 16 and 72; lo has multicast and the route 224.0.0.0/4; a cansend frame reaches candump; an
# FD frame crosses the mtu-72 link and is refused by the mtu-16 one; an error frame injected
# from user space (can_id CAN_ERR_FLAG|CAN_ERR_BUSOFF) reaches a socket with CAN_RAW_ERR_FILTER
# and not one without (err_inject, and the same with candump/cansend); cangen frames arrive;
# canbusload runs. Writes smoke-summary.txt into $WBCD_VM_OUT.
set -u
C=${1:?usage: smoke.sh CLASSIC_IFACE FD_IFACE}
F=${2:?usage: smoke.sh CLASSIC_IFACE FD_IFACE}
OUTDIR=${WBCD_VM_OUT:-/tmp}
SUMMARY="$OUTDIR/smoke-summary.txt"
: >"$SUMMARY"
T=$(mktemp -d)
failures=0

pass() { echo "PASS: $*"; echo "PASS: $*" >>"$SUMMARY"; }
fail() { echo "FAIL: $*"; echo "FAIL: $*" >>"$SUMMARY"; failures=$((failures + 1)); }
check() { # check DESCRIPTION COMMAND...
  d=$1
  shift
  if "$@"; then pass "$d"; else fail "$d"; fi
}

# Waits until IFACE has at least N more receivers in /proc/net/can than BEFORE (candump bound).
rx_count() { grep -c "^ *$1 " /proc/net/can/rcvlist_all /proc/net/can/rcvlist_fil \
  /proc/net/can/rcvlist_sff /proc/net/can/rcvlist_err 2>/dev/null | awk -F: '{ s += $NF } END { print s + 0 }'; }
wait_bound() { # IFACE BEFORE
  i=0
  while [ "$(rx_count "$1")" -le "$2" ]; do
    i=$((i + 1))
    [ $i -le 100 ] || return 1
    sleep 0.05
  done
}
# dump_start IFACE[,filters] LOGFILE COUNT: candump -L in the background, bound when it returns.
dump_start() {
  iface=${1%%,*}
  before=$(rx_count "$iface")
  candump -L -n "$3" -T 5000 "$1" >"$2" 2>&1 &
  DUMP_PID=$!
  wait_bound "$iface" "$before" || echo "(candump on $1 did not show up in /proc/net/can)"
}

echo "smoke: kernel $(uname -r), mode ${WBCD_VM_MODE:-?}, interfaces $C (classical) $F (FD)"

# 1. modules (directories in /sys/module exist for loaded modules and for built-in ones)
for m in can can_raw can_dev vcan; do
  check "module $m loaded" test -d "/sys/module/$m"
done

# 2. links
for i in "$C" "$F"; do
  check "$i exists and is a CAN link (type 280)" test "$(cat /sys/class/net/$i/type 2>/dev/null)" = 280
  flags=$(cat /sys/class/net/$i/flags 2>/dev/null || echo 0)
  check "$i is up" test $((flags & 1)) = 1
done
check "$C has mtu 16 (classical CAN)" test "$(cat /sys/class/net/$C/mtu)" = 16
check "$F has mtu 72 (CAN FD)" test "$(cat /sys/class/net/$F/mtu)" = 72
lo_flags=$(cat /sys/class/net/lo/flags)
check "lo is up with multicast" test $((lo_flags & 0x1001)) = $((0x1001))
check "route 224.0.0.0/4 dev lo" sh -c "ip route show | grep -q '^224.0.0.0/4 dev lo'"

# 3. cansend -> candump
dump_start "$C" "$T/c.log" 1
cansend "$C" 123#DEADBEEF
wait $DUMP_PID
check "cansend $C 123#DEADBEEF arrives at candump" grep -q " $C 123#DEADBEEF\$" "$T/c.log"

# 4. CAN FD
dump_start "$F" "$T/f.log" 1
cansend "$F" 1F334455##100112233445566778899AABBCCDDEEFF
wait $DUMP_PID
# candump's flags nibble: 1 = CANFD_BRS, 5 = BRS|CANFD_FDF (6.x kernels set FDF)
check "FD frame (16 bytes, BRS) on $F arrives at candump" \
  grep -Eq " $F 1F334455##[15]00112233445566778899AABBCCDDEEFF\$" "$T/f.log"
if cansend "$C" 123##1AABB >"$T/fd-on-classic.log" 2>&1; then
  fail "an FD frame on $C (mtu 16) is refused (cansend succeeded)"
else
  pass "an FD frame on $C (mtu 16) is refused: $(head -n 1 "$T/fd-on-classic.log")"
fi

# 5. error frames injected from user space
if err_inject check "$C" >"$T/err.log" 2>&1; then
  pass "err_inject: error frame CAN_ERR_FLAG|CAN_ERR_BUSOFF reaches only the CAN_RAW_ERR_FILTER socket"
else
  fail "err_inject check $C"
fi
cat "$T/err.log"
cp "$T/err.log" "$OUTDIR/err_inject.log"
# The same with can-utils: candump with an error mask sees cansend's error frame (8 hex digits
# with bit 29 = CAN_ERR_FLAG); a candump without one sees only the data frame sent after it.
dump_start "$C,#FFFFFFFF" "$T/e.log" 1
dump_start "$C" "$T/p.log" 1
cansend "$C" 20000040#0000000000000000
cansend "$C" 321#01
wait
check "candump $C,#FFFFFFFF receives cansend's error frame 20000040#0000000000000000" \
  grep -q " $C 20000040#0000000000000000\$" "$T/e.log"
check "plain candump $C does not receive it (its first frame is 321#01)" \
  sh -c "grep -v '^\$' '$T/p.log' | head -n 1 | grep -q ' $C 321#01\$'"

# 6. cangen and canbusload
dump_start "$C" "$T/g.log" 20
cangen "$C" -g 1 -I 181 -L 8 -D i -n 20
wait $DUMP_PID
check "cangen: 20 frames 0x181 arrive" test "$(grep -c " $C 181#" "$T/g.log")" = 20
# canbusload runs until a signal; it exits 0 on SIGTERM.
timeout 2 canbusload "$C@1000000" -t >"$T/busload.log" 2>&1
check "canbusload reports $C@1000000 (stopped by timeout after 2 s)" grep -q "$C@1000000" "$T/busload.log"

rm -rf "$T"
echo "smoke: $failures failure(s)" | tee -a "$SUMMARY"
[ $failures -eq 0 ]
