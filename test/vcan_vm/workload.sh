#!/bin/sh
# Guest script of measure-slowdown: the project's real workload, timed (POSIX sh).
# usage: workload.sh SOURCE_DIR   (wbcd-sim and wbcd-bench in PATH; SOURCE_DIR/config present)
# Writes into $WBCD_VM_OUT: sim-summary.json (wbcd-sim's, with realtime_factor and tick_us_p50),
# sim-wall.txt (seconds, from /proc/uptime) and bench.json (wbcd-bench, JSON).
set -eu
SRC=${1:?usage: workload.sh SOURCE_DIR}
OUTDIR=${WBCD_VM_OUT:?WBCD_VM_OUT not set}
BENCH_FILTER=${BENCH_FILTER:-ClosedLoop|ControllerTick/nullspace_opspace}
up() { cut -d' ' -f1 /proc/uptime; }
cd "$SRC"
echo "workload: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
t0=$(up)
wbcd-sim run config/scenarios/drive.yaml --out /tmp/sim >/tmp/sim.log 2>&1 || { cat /tmp/sim.log; exit 1; }
t1=$(up)
awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f\n", b - a }' >"$OUTDIR/sim-wall.txt"
cp /tmp/sim/summary.json "$OUTDIR/sim-summary.json"
echo "workload: wbcd-sim drive.yaml took $(cat "$OUTDIR/sim-wall.txt") s"
wbcd-bench --benchmark_filter="$BENCH_FILTER" --benchmark_format=json >"$OUTDIR/bench.json" 2>/tmp/bench.err ||
  { cat /tmp/bench.err; exit 1; }
echo "workload: wbcd-bench done"
