#!/usr/bin/env bash
# sim_progress_test: wbcd-sim's progress line (docs/tools.md, "Progress") is there on a
# terminal (a pty from script(1)), rewritten in place and cleared at the end, and absent in a
# pipe. A 2 s drive: about 1 s.
# Usage (test/cli/tests.cmake): sim_progress_test.sh WBCD_SIM SOURCE_DIR
set -euo pipefail
sim="$1"
src="$2"
command -v script >/dev/null || { echo "script(1) not installed: skipped"; exit 77; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
args=(run "$src/config/scenarios/drive.yaml" --out "$T/out" --set duration_s=2)

# On a terminal: stdout (the summary) to a file, stderr on the pty that script records.
script -qec "$(printf '%q ' "$sim" "${args[@]}") >$T/summary.json" "$T/tty.log" >/dev/null
grep -aq $'\rwbcd-sim: t [0-9.]* of 2.0 s ([0-9]* %), [0-9.]*x real time, [0-9]* s left' "$T/tty.log" ||
  { echo "FAILED: no progress line on the terminal:"; od -c "$T/tty.log" | head -20; exit 1; }
grep -aq $'\r\033\\[K' "$T/tty.log" || { echo "FAILED: the line is not cleared at the end"; exit 1; }
grep -q '"sim_time_s"' "$T/summary.json" || { echo "FAILED: no summary on stdout"; exit 1; }

# In a pipe: nothing of it.
"$sim" "${args[@]}" >/dev/null 2>"$T/pipe.log"
if grep -aq 'wbcd-sim: t ' "$T/pipe.log"; then
  echo "FAILED: a progress line in a pipe:"; cat "$T/pipe.log"; exit 1
fi
echo "sim_progress_test: passed ($(grep -ao $'\rwbcd-sim: t' "$T/tty.log" | wc -l) updates on the terminal)"
