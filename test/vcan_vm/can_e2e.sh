#!/bin/sh
# Guest script of vcan_can_e2e_test (docs/can.md, "The VM test"): wbcd with backend: can drives
# wbcd-rig over real SocketCAN frames on vcan, on Debian's kernel in QEMU (or, with run-in-vm
# --host, on a kernel that has vcan). POSIX sh (busybox ash in the VM).
#
# usage (through run-in-vm, see tests.cmake): can_e2e.sh
# The VM runs the project's code about 50x slower than the host (README.md, "Measurements"),
# so the closed loop runs at 50 Hz here (control_period_s 0.02) and the nodes' heartbeat
# timeout is 400 ms; both are printed in the summary. The daemon waits for the rig's answers to
# each SYNC for up to 200 ms (tpdo_wait_us, the synchronous window): the rig's world steps once
# per SYNC, so the loop stays in lockstep when the emulated CPU is late (a stale answer adds a
# period of delay, which the loop does not tolerate at 50 Hz), and a late tick is no fault here
# (safety.overrun_streak raised; the summary reports the SYNC rate reached).
#
# Checks, each a PASS or FAIL line in $WBCD_VM_OUT/can-e2e-summary.txt (the test fails on any
# FAIL):
#  1. SocketCanBus on the kernel: hal_socketcan_test with a classical and an FD vcan;
#  2. start-up: NMT reset communication, SDO configuration, NMT start on the bus (candump), every
#     drive enabled (rig), the daemon ACTIVE;
#  3. candump: SYNC and the PDOs of a node at the configured rate;
#  4. standing, then driving a short distance with wbcd-planner (the rig's world);
#  5. a drive put in FAULT while driving: the daemon goes to DAMPING within 3 periods and names
#     the node; clear-fault and enable bring the drive back;
#  6. (from STANDBY) a silent node: a fault naming it within the heartbeat timeout;
#  7. a stuck IMU (its sample counter stops): a fault naming it;
#  8. an EMCY (the node carries on) and a flood of high-priority frames: no transition;
#  9. bus-off: the daemon's fault names the bus within 3 periods and it sends nothing there;
#     after the restart its drives (faulted by the lost heartbeat) recover with clear-fault and
#     enable;
# 10. the daemon killed: the rig's drives fault by heartbeat within the timeout.
set -u
OUTDIR=${WBCD_VM_OUT:-/tmp}
SUMMARY="$OUTDIR/can-e2e-summary.txt"
: >"$SUMMARY"
T=$(mktemp -d)
WORK_DIR=${WBCD_VM_WORK:-/work}
CFG=$WORK_DIR/config/wbcd.yaml
PERIOD_S=0.02
PERIOD_US=20000
HB_TIMEOUT_MS=400
# joint_damping_nms: the damping phase's explicit damper on the lightest joint (the wrist) is
# stable at 1 kHz with 20 N m s/rad but not at 20 ms; 2 is (docs/can.md, "The VM test").
# qp_time_budget_s: the QP's wall-clock budget (0.4 ms, for the host's 0.1 ms solve) cut the
# VM's 50x slower solves short, and the truncated torques threw the wrist past its velocity limit
# (seen: arm_4, arm_6); 15 ms fits the 20 ms period.
SETS="--set control_period_s=$PERIOD_S --set backend=can --set realtime.enabled=false
  --set safety.overrun_streak=10000 --set safety.joint_damping_nms=2.0
  --set controller.qp_time_budget_s=0.015"
CANSETS="--set-can heartbeat.timeout_ms=$HB_TIMEOUT_MS --set-can tpdo_wait_us=200000"
failures=0

pass() { echo "PASS: $*"; echo "PASS: $*" >>"$SUMMARY"; }
fail() { echo "FAIL: $*"; echo "FAIL: $*" >>"$SUMMARY"; failures=$((failures + 1)); }
info() { echo "INFO: $*"; echo "INFO: $*" >>"$SUMMARY"; }
# CLOCK_MONOTONIC now [us] (busybox: /proc/uptime, 10 ms resolution, the same clock in the VM).
now_us() { awk '{ printf "%d\n", $1 * 1000000 }' /proc/uptime; }
# wait_for FILE PATTERN SECONDS: until grep finds PATTERN (extended) in FILE.
wait_for() {
  n=0
  while ! grep -Eq "$2" "$1" 2>/dev/null; do
    n=$((n + 1))
    [ $n -le $(($3 * 5)) ] || return 1
    sleep 0.2
  done
}
# count FILE PATTERN: matching lines.
count() { grep -Ec "$2" "$1" 2>/dev/null || true; }
# wait_for_count FILE PATTERN N SECONDS: until more than N lines match.
wait_for_count() {
  i=0
  while [ "$(count "$1" "$2")" -le "$3" ]; do
    i=$((i + 1))
    [ $i -le $(($4 * 5)) ] || return 1
    sleep 0.2
  done
}
# daemon_t PATTERN: the t of the last daemon transition line matching PATTERN [us].
daemon_t() { grep -E "$1" "$T/wbcd.log" | tail -n 1 | sed -n 's/.*(t \([0-9]*\) us).*/\1/p'; }
# rig_t PATTERN: the t of the last rig line matching PATTERN [us].
rig_t() { grep -E "$1" "$T/rig.log" | tail -n 1 | sed -n 's/^wbcd-rig: t \([0-9]*\) us.*/\1/p'; }
# daemon_tick PATTERN: the tick of the last daemon transition line matching PATTERN.
daemon_tick() { grep -E "$1" "$T/wbcd.log" | tail -n 1 | sed -n 's/^wbcd: tick \([0-9]*\) .*/\1/p'; }
# rig_cycle PATTERN: the rig's cycle (SYNC rounds) at its last line matching PATTERN.
rig_cycle() {
  grep -E "$1" "$T/rig.log" | tail -n 1 |
    sed -n 's/^wbcd-rig: t [0-9]* us, sim \([0-9.]*\) s.*/\1/p' |
    awk -v p="$PERIOD_S" '{ printf "%d\n", $1 / p + 0.5 }'
}
# within_ticks LABEL DAEMON_PATTERN RIG_PATTERN LIMIT: the daemon's transition within LIMIT
# control periods of the rig's injection: daemon ticks against rig cycles (one SYNC per tick;
# the start-up's SYNC and tick k's make cycle k + 2, so an injection at cycle c falls after
# tick c - 2).
within_ticks() {
  d=$(($(daemon_tick "$2") - $(rig_cycle "$3") + 2))
  if [ "$d" -ge 0 ] && [ "$d" -le "$4" ]; then
    pass "$1: $d periods (limit $4)"
  else
    fail "$1: $d periods (limit $4)"
  fi
}
rig() { echo "$*" >&3; }
last_transition() { grep ' -> ' "$T/wbcd.log" | tail -n 1; }
# wait_for_last_transition ERE: until the daemon's latest transition matches (at most 15 s).
wait_for_last_transition() {
  i=0
  while ! last_transition | grep -Eq "$1"; do
    i=$((i + 1))
    [ $i -le 75 ] || break
    sleep 0.2
  done
}
cmd() { wbcd-cmd --config "$CFG" "$@"; }
# back_to_active LABEL: after the damping phase (FAULT), the robot back on its wheels (the
# damping phase lets it sink, by design), clear-fault, enable, and wait for ACTIVE.
back_to_active() {
  n_active=$(count "$T/wbcd.log" "STANDBY -> ACTIVE")
  wait_for_last_transition "DAMPING -> FAULT"
  rig reset-world
  sleep 0.3
  cmd clear-fault
  sleep 1.5
  cmd enable
  wait_for_count "$T/wbcd.log" "STANDBY -> ACTIVE" "$n_active" 10 &&
    pass "$1: back to ACTIVE after clear-fault and enable" ||
    fail "$1: back to ACTIVE after clear-fault and enable"
}
# within LABEL DELTA_US LIMIT_US
within() {
  if [ -n "$2" ] && [ "$2" -ge 0 ] && [ "$2" -le "$3" ]; then
    pass "$1: $(($2 / 1000)) ms (limit $(($3 / 1000)) ms)"
  else
    fail "$1: '${2:-none}' us (limit $(($3 / 1000)) ms)"
  fi
}
finish() {
  for f in wbcd.log rig.log startup.candump rate.candump flood.candump; do
    [ -f "$T/$f" ] && cp "$T/$f" "$OUTDIR/"
  done
  echo "can_e2e: $failures failure(s)"
  echo "can_e2e: $failures failure(s)" >>"$SUMMARY"
  exit $((failures > 0))
}

info "kernel $(uname -r), mode ${WBCD_VM_MODE:-?}, control period $PERIOD_S s, heartbeat timeout $HB_TIMEOUT_MS ms"

# 1. The transport on the kernel.
if WBCD_TEST_CAN_INTERFACE=can6 WBCD_TEST_CANFD_INTERFACE=can0 hal_socketcan_test \
  >"$T/socketcan_test.log" 2>&1; then
  pass "hal_socketcan_test on can6 (classical) and can0 (FD): $(grep -c '\[       OK' "$T/socketcan_test.log") cases"
else
  cat "$T/socketcan_test.log"
  fail "hal_socketcan_test"
fi
if grep -q SKIPPED "$T/socketcan_test.log"; then fail "hal_socketcan_test skipped cases"; fi

# 2. Start-up.
candump -L can0 >"$T/startup.candump" 2>&1 &
DUMP=$!
mkfifo "$T/rig.in"
wbcd-rig --config "$CFG" --set control_period_s=$PERIOD_S $CANSETS <"$T/rig.in" 2>"$T/rig.log" &
RIG=$!
exec 3>"$T/rig.in"
if ! wait_for "$T/rig.log" "nodes powered on" 60; then
  fail "wbcd-rig did not start: $(tail -n 3 "$T/rig.log")"
  finish
fi
wbcd --config "$CFG" $SETS $CANSETS --autostart 2>"$T/wbcd.log" &
WBCD=$!
if wait_for "$T/wbcd.log" "STANDBY -> ACTIVE" 120; then
  pass "daemon ACTIVE over CAN ($(grep -c 'budgeted load' "$T/wbcd.log") buses, $(grep -m1 'budgeted load' "$T/wbcd.log" | sed 's/^wbcd: //'))"
else
  fail "daemon ACTIVE over CAN: $(tail -n 5 "$T/wbcd.log")"
  finish
fi
wait_for "$T/rig.log" "start-up complete" 10 && pass "rig: every drive and hydraulic node enabled" ||
  fail "rig: not every node enabled"
sleep 0.5
kill $DUMP 2>/dev/null
wait $DUMP 2>/dev/null
grep -q " 000#8200" "$T/startup.candump" && pass "candump: NMT reset communication (000#8200)" ||
  fail "candump: no NMT reset communication"
n_sdo=$(count "$T/startup.candump" " 60[1-4]#")
n_sdo_resp=$(count "$T/startup.candump" " 58[1-4]#")
[ "$n_sdo" -ge 40 ] && [ "$n_sdo_resp" -eq "$n_sdo" ] &&
  pass "candump: SDO configuration of the leg_lf nodes, $n_sdo requests, $n_sdo_resp responses" ||
  fail "candump: SDO requests $n_sdo, responses $n_sdo_resp"
grep -q " 000#0100" "$T/startup.candump" && pass "candump: NMT start (000#0100)" ||
  fail "candump: no NMT start"

# 3. The cycle on the bus.
timeout 3 candump -t a can0 >"$T/rate.candump" 2>/dev/null
awk -v period="$PERIOD_S" '
  { gsub(/[()]/, "", $1); t = $1 + 0; id = $3 }
  id == "080" { if (n_sync == 0) t0 = t; t1 = t; n_sync++ }
  id == "181" { n_tpdo++ } id == "201" { n_rpdo++ }
  END {
    rate = (n_sync > 1) ? (n_sync - 1) / (t1 - t0) : 0
    printf "%d %d %d %.1f\n", n_sync, n_tpdo, n_rpdo, rate
  }' "$T/rate.candump" >"$T/rate.txt"
read n_sync n_tpdo n_rpdo rate <"$T/rate.txt"
# One SYNC per tick, never faster than configured; in lockstep with the rig the VM holds less
# (the loop waits for the world; 24 to 50 Hz seen), at least 40 % of it.
ok=$(awk -v r="$rate" -v p="$PERIOD_S" 'BEGIN { print (r > 0.4 / p && r < 1.05 / p) ? 1 : 0 }')
[ "$ok" = 1 ] && pass "candump can0: SYNC at $rate Hz (configured $(awk -v p=$PERIOD_S 'BEGIN{print 1/p}') Hz; the rate the VM holds in lockstep), $n_sync SYNC, $n_rpdo RPDO 201, $n_tpdo TPDO 181 in 3 s" ||
  fail "candump can0: SYNC at $rate Hz, $n_sync SYNC"
d=$((n_sync - n_tpdo))
[ "$n_tpdo" -gt 0 ] && [ ${d#-} -le 2 ] && [ "$n_rpdo" -gt 0 ] && pass "candump can0: one TPDO and RPDO of node 1 per SYNC" ||
  fail "candump can0: TPDO 181 $n_tpdo, RPDO 201 $n_rpdo for $n_sync SYNC"

# 4. Standing, then a short drive.
sleep 2
rig report
sleep 0.5
z=$(grep "report: cycles" "$T/rig.log" | tail -n 1 | sed -n 's/.*base at ([^,]*, [^,]*, \([^)]*\)) m.*/\1/p')
ok=$(awk -v z="$z" 'BEGIN { print (z > 0.5 && z < 0.65) ? 1 : 0 }')
[ "$ok" = 1 ] && pass "standing: base height $z m" || fail "standing: base height '$z' m"
# The mission clock in daemon ticks (--tick-clock): the rig's world steps once per SYNC, slower
# than the wall clock in the VM; on wall time the reference would run ahead of the robot. Reniced:
# its start-up (model, scenario) must not starve the daemon and the rig of the two emulated CPUs
# (a rig answer later than tpdo_wait_us is a stale sample: tried, the loop then falls).
wbcd-planner --config "$CFG" --mission "$WORK_DIR/config/scenarios/drive.yaml" --rate 50 \
  --horizon 0.1 --duration 6 --tick-clock $PERIOD_S --set drive.speed_m_s=0.3 2>"$T/planner.log" &
PLANNER=$!
renice -n 19 $PLANNER >/dev/null 2>&1 || info "renice of the planner failed"
wait $PLANNER
sleep 1
rig report
sleep 0.5
x=$(grep "report: cycles" "$T/rig.log" | tail -n 1 | sed -n 's/.*base at (\([^,]*\),.*/\1/p')
ok=$(awk -v x="$x" 'BEGIN { print (x > 0.3) ? 1 : 0 }')
[ "$ok" = 1 ] && pass "drive: the base moved $x m forward (0.3 m/s for 6 s of wall time)" ||
  fail "drive: base x '$x' m; planner: $(tail -n 2 "$T/planner.log")"
grep -q "ACTIVE -> DAMPING" "$T/wbcd.log" && fail "a fault while standing or driving: $(grep 'ACTIVE -> DAMPING' "$T/wbcd.log" | head -n 1)"

# 5. A drive in FAULT, while driving: ACTIVE -> DAMPING within 3 periods, the node named. Then
# the CAN side of the recovery: clear-fault resets the drive (STANDBY), enable re-enables every
# drive (ACTIVE, and the rig sees them all OPERATION ENABLED).
rig fault lf_wheel 0x2310
wait_for "$T/wbcd.log" "drive_fault: node lf_wheel" 10
within_ticks "drive FAULT -> DAMPING (lf_wheel named)" "drive_fault: node lf_wheel" \
  "inject fault lf_wheel" 3
info "drive FAULT -> DAMPING: $((($(daemon_t "drive_fault: node lf_wheel") - $(rig_t "inject fault lf_wheel")) / 1000)) ms of wall time"
grep -q "ACTIVE -> DAMPING: drive_fault: node lf_wheel on leg_lf:can0 (error code 0x2310)" "$T/wbcd.log" &&
  pass "the transition names the node, its bus and the EMCY code" || fail "the drive_fault transition text"
back_to_active "drive fault"
# (the enable sequence takes a few ticks after ACTIVE)
wait_for_count "$T/rig.log" "lf_wheel: OPERATION ENABLED" 1 5 &&
  pass "lf_wheel OPERATION ENABLED again after its fault reset" ||
  fail "lf_wheel not enabled again ($(count "$T/rig.log" "lf_wheel: OPERATION ENABLED") times in the rig log)"

# The next faults hit the daemon in STANDBY (drives torque-free, the bus cycle running: SYNC,
# heartbeats, PDOs): a fault there goes straight to FAULT, naming the node or bus. A commanded damp
# ends in STANDBY; the world is reset after its damping phase.
in_standby() {
  cmd damp
  sleep 0.5
  wait_for_last_transition " -> (STANDBY|FAULT)"
  rig reset-world
  sleep 0.5
  if last_transition | grep -q " -> FAULT"; then
    info "the re-enabled controller faulted before the damp: $(last_transition)"
    cmd clear-fault
    sleep 1
  fi
  last_transition | grep -q " -> STANDBY" && pass "STANDBY for the next faults" ||
    fail "not in STANDBY: $(last_transition)"
}
# clear_to_standby LABEL: clear-fault and STANDBY again.
clear_to_standby() {
  n=$(count "$T/wbcd.log" "FAULT -> STANDBY")
  cmd clear-fault
  wait_for_count "$T/wbcd.log" "FAULT -> STANDBY" "$n" 10 &&
    pass "$1: STANDBY after clear-fault" || fail "$1: STANDBY after clear-fault"
}
in_standby

# 6. A silent node: its TPDOs stop (a timeout after pdo_timeout_periods SYNCs), and its heartbeat.
rig silence lf_haa
wait_for "$T/wbcd.log" "drive_timeout: node lf_haa" 10
within "silent node -> FAULT (lf_haa named) within the heartbeat timeout" \
  "$(($(daemon_t "drive_timeout: node lf_haa") - $(rig_t "inject silence lf_haa")))" $((HB_TIMEOUT_MS * 1000))
rig resume lf_haa
sleep 0.5
clear_to_standby "silent node"

# 7. A stuck IMU (its sample counter stops).
rig stick imu
wait_for "$T/wbcd.log" "sensor_timeout: node imu" 10
within_ticks "stuck IMU -> FAULT (imu named)" "sensor_timeout: node imu" "inject stick imu" 6
rig unstick imu
sleep 0.5
clear_to_standby "stuck IMU"

# 8. An EMCY and a flood: the daemon carries on.
n_before=$(count "$T/wbcd.log" " -> ")
rig emcy arm_2 0x4310
timeout 2 candump -L can0,001:7FF >"$T/flood.candump" 2>/dev/null &
FLOOD_DUMP=$!
rig flood leg_lf 0.5
sleep 2.5
wait $FLOOD_DUMP 2>/dev/null
n_flood=$(count "$T/flood.candump" " 001#")
n_after=$(count "$T/wbcd.log" " -> ")
[ "$n_flood" -gt 100 ] && pass "flood: $n_flood frames of id 0x001 on can0 in 0.5 s" || fail "flood: $n_flood frames"
[ "$n_after" -eq "$n_before" ] && pass "EMCY (arm_2 0x4310) and flood: no transition" ||
  fail "EMCY and flood: $(grep ' -> ' "$T/wbcd.log" | tail -n 1)"

# 9. Bus-off, then the controller's restart: the fault names the bus, nothing is sent on it, its
# drives fault by the lost heartbeat; after the restart clear-fault brings them back (NMT start,
# fault reset) and enable enables them.
rig bus-off leg_rh
wait_for "$T/wbcd.log" "can_bus_off.*leg_rh" 10
within_ticks "bus-off -> FAULT (leg_rh named)" "can_bus_off.*leg_rh" "inject bus-off leg_rh" 3
timeout 1 candump -L can3 >"$T/busoff.candump" 2>/dev/null
n_busoff=$(grep -c " can3 " "$T/busoff.candump" || true)
[ "$n_busoff" -eq 0 ] && pass "bus-off: the daemon sends nothing on can3 (1 s of candump)" ||
  fail "bus-off: $n_busoff frames on can3 (first: $(head -n 1 "$T/busoff.candump"))"
wait_for "$T/rig.log" "rh_wheel: FAULT.*master heartbeat lost" 5 &&
  pass "bus-off longer than the heartbeat timeout: rh_wheel faulted by the lost heartbeat" ||
  fail "rh_wheel did not fault during the bus-off"
rig restart leg_rh
sleep 0.5
t_restart=$(now_us)
clear_to_standby "bus-off and restart"
n_active=$(count "$T/wbcd.log" "STANDBY -> ACTIVE")
sleep 0.6  # ENABLE waits safety.command_dwell_s (0.5 s) after a mode change (docs/daemon.md)
cmd enable
wait_for_count "$T/wbcd.log" "STANDBY -> ACTIVE" "$n_active" 10 &&
  pass "after the restart: enable accepted (STANDBY -> ACTIVE)" || fail "after the restart: no ACTIVE"
# The enable sequence takes a few ticks after ACTIVE: wait for it (up to 5 s).
i=0
while :; do
  t_enabled=$(rig_t "rh_wheel: OPERATION ENABLED")
  if [ -n "$t_enabled" ] && [ "$t_enabled" -gt "$t_restart" ]; then
    pass "after the restart rh_wheel is operational and OPERATION ENABLED again"
    break
  fi
  i=$((i + 1))
  if [ $i -gt 25 ]; then
    fail "rh_wheel not enabled after the restart"
    break
  fi
  sleep 0.2
done

# 10. The daemon killed.
kill -9 $WBCD
t_kill=$(now_us)
if wait_for "$T/rig.log" "lf_wheel: FAULT.*master heartbeat lost" 5; then
  delta=$(($(rig_t "lf_wheel: FAULT.*master heartbeat lost") - t_kill))
  within "daemon killed -> lf_wheel faults by heartbeat" "$delta" $(((HB_TIMEOUT_MS + 200) * 1000))
else
  fail "daemon killed: lf_wheel did not fault"
fi
rig quit
exec 3>&-
wait $RIG 2>/dev/null
info "rig: $(grep 'wbcd-rig: cycles' "$T/rig.log" | tail -n 1)"
finish
