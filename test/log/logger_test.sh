#!/usr/bin/env bash
# logger_test.sh UNIT PUBLISHER WBCD_LOG CONFIG OUT_DIR LCM_NETNS
#
# systemd/wbcd-logger.service's own ExecStart (lcm-logger with rotation), run as the unit has it
# with /var/log/wbcd replaced by OUT_DIR, inside a private network namespace (scripts/lcm-netns):
# spy_publisher sends 2 s of every wbcd type at 50 Hz, SIGHUP (the unit's ExecReload) starts a
# new file, 2 s more, SIGTERM. Passes when the logger wrote wbcd.lcmlog.0 and the rotated .1 and
# wbcd-log reads 100 robot_state_t from each with no tick gap and nothing undecodable.
# Exit 0 pass, 1 fail, 77 skipped (no network namespace here).
set -euo pipefail

unit=$1 publisher=$2 wbcd_log=$3 config=$4 out=$5 netns=$6

if [ "${WBCD_IN_NETNS:-}" != 1 ]; then
  rc=0
  "$netns" "$0" "$@" || rc=$?
  [ $rc -eq 77 ] && echo "logger_test: SKIPPED: no private network namespace here"
  exit $rc
fi

rm -rf "$out"
mkdir -p "$out"
# The unit's ExecStart, continuation lines joined.
cmd=$(sed -e ':a' -e '/\\$/N; s/\\\n//; ta' "$unit" | sed -n 's/^ExecStart=//p')
cmd=${cmd//\/var\/log\/wbcd\//$out\/}
echo "logger_test: $cmd"
read -r -a argv <<<"$cmd"
"${argv[@]}" &
logger=$!
trap 'kill $logger 2>/dev/null || true' EXIT
sleep 1
url=$(printf '%s\n' "${argv[@]}" | sed -n 's/^--lcm-url=//p')
channels=(WBCD_STATE WBCD_REFERENCE WBCD_COMMAND WBCD_STATUS WBCD_HAL_STATUS)
"$publisher" "$url" 2 "${channels[@]}"
sleep 0.5
kill -HUP $logger
sleep 1
"$publisher" "$url" 2 "${channels[@]}"
sleep 0.5
kill -TERM $logger
wait $logger || true
trap - EXIT
ls -l "$out"

fail=0
for f in wbcd.lcmlog.0 wbcd.lcmlog.1; do
  if [ ! -s "$out/$f" ]; then
    echo "logger_test: FAIL: no $f"
    fail=1
    continue
  fi
  "$wbcd_log" "$out/$f" --out "$out/report_$f" --config "$config" >/dev/null 2>"$out/$f.err" || {
    echo "logger_test: FAIL: wbcd-log on $f"; cat "$out/$f.err"; fail=1; continue; }
  summary="$out/report_$f/summary.json"
  states=$(jq '.log.robot_state_t' "$summary")
  gaps=$(jq '.log.tick_gaps' "$summary")
  bad=$(jq '.log.undecodable' "$summary")
  echo "logger_test: $f: $states robot_state_t, $gaps tick gaps, $bad undecodable"
  if [ "$states" != 100 ] || [ "$gaps" != 0 ] || [ "$bad" != 0 ]; then fail=1; fi
done
[ $fail -eq 0 ] && echo "logger_test: PASS"
exit $fail
