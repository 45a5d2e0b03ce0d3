#!/usr/bin/env bash
# status_view_test: wbcd-status in a terminal (tmux) against the running daemon, inside the
# private network namespace of scripts/lcm-netns (LCM udpm on its loopback only). The daemon
# runs on the sim backend with the drive mission's planner: the page must show ACTIVE, a count
# of accepted references and the joint table; then the planner is killed, the daemon holds the
# robot on its stale reference (a new transition, docs/daemon.md, "Reference validation"), and
# the page must show that fault; --once must say the same in JSON. About 6 s.
#
# Usage (test/cli/tests.cmake): lcm-netns status_view_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
if [ "${WBCD_IN_NETNS:-}" != 1 ]; then
  echo "not inside scripts/lcm-netns: skipped"
  exit 77
fi
command -v tmux >/dev/null || { echo "tmux not installed: skipped"; exit 77; }
T=$(mktemp -d)
socket="$T/tmux"
cleanup() {
  tmux -S "$socket" kill-server 2>/dev/null || true
  [ -n "${planner:-}" ] && kill "$planner" 2>/dev/null || true
  [ -n "${daemon:-}" ] && kill "$daemon" 2>/dev/null || true
  wait 2>/dev/null || true
  rm -rf "$T"
}
trap cleanup EXIT
fail() {
  echo "FAILED: $*"
  echo "--- page:"; cat "$T/page" 2>/dev/null || true
  echo "--- wbcd:"; tail -n 20 "$T/wbcd.log" || true
  exit 1
}

config="$src/config/wbcd.yaml"
"$bin/daemon/wbcd" --config "$config" --set realtime.enabled=false \
  --set safety.damping_duration_s=0.5 --set safety.overrun_streak=10000 \
  --set control_period_s=0.002 --set controller.qp_time_budget_s=0.05 \
  --autostart --duration 30 2>"$T/wbcd.log" &
daemon=$!
"$bin/daemon/wbcd-planner" --config "$config" --mission "$src/config/scenarios/drive.yaml" \
  --duration 30 2>"$T/planner.log" &
planner=$!

status=("$bin/tools/wbcd-status" --config "$config")
# --once until the daemon is ACTIVE (start-up, then the autostart's ENABLE).
for _ in $(seq 1 40); do
  if "${status[@]}" --once --timeout 1 >"$T/once.json" 2>/dev/null &&
     grep -q '"mode": "ACTIVE"' "$T/once.json"; then
    break
  fi
  sleep 0.25
done
grep -q '"mode": "ACTIVE"' "$T/once.json" || fail "the daemon never became ACTIVE"

# The page in a 160x60 terminal, refreshed at 10 Hz.
tmux -S "$socket" new-session -d -x 160 -y 60 "${status[*]} --rate 10"
capture() { tmux -S "$socket" capture-pane -p -t 0 >"$T/page"; }
wait_for() {  # wait_for REGEX: the page shows it within 5 s
  for _ in $(seq 1 50); do
    capture
    grep -Eq "$1" "$T/page" && return 0
    sleep 0.1
  done
  return 1
}
wait_for '^mode +ACTIVE since' || fail "the page does not show mode ACTIVE"
wait_for 'reference age [0-9.]+ ms; accepted [1-9][0-9]*' ||
  fail "the page does not count the accepted references"
wait_for '^lf_haa +-?[0-9]' || fail "the page has no joint table"
echo "ACTIVE page:"; head -n 8 "$T/page"
before=$(sed -n 's/^mode .*, \([0-9]*\) transitions;.*/\1/p' "$T/page")
[ -n "$before" ] || fail "no transition count on the mode line"

kill "$planner"; wait "$planner" 2>/dev/null || true; planner=
# The stale reference: a new transition, shown as the last one and as a fault.
for _ in $(seq 1 50); do
  capture
  now=$(sed -n 's/^mode .*, \([0-9]*\) transitions;.*/\1/p' "$T/page")
  if [ -n "$now" ] && [ "$now" -gt "$before" ] && grep -Eq '^faults +.*stale_reference' "$T/page"; then
    break
  fi
  sleep 0.1
done
grep -Eq '^faults +.*stale_reference' "$T/page" && [ "$now" -gt "$before" ] ||
  fail "the page does not show the stale reference as a new fault (transitions $before -> $now)"
grep -Eq '^mode +(ACTIVE|DAMPING|FAULT) since .*last: .*stale_reference' "$T/page" ||
  fail "the mode line does not give the last transition's reason"
echo "after the planner died:"; head -n 4 "$T/page"

"${status[@]}" --once >"$T/once.json" || fail "--once failed"
grep -Eq '"mode": "(ACTIVE|DAMPING|FAULT)"' "$T/once.json" || fail "--once: $(head -c 400 "$T/once.json")"
grep -q 'stale_reference' "$T/once.json" || fail "--once has no stale_reference fault"
grep -Eq '"accepted": [1-9]' "$T/once.json" || fail "--once has no accepted references"
echo "status_view_test: passed"
