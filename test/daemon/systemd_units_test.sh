#!/usr/bin/env bash
# systemd_units_test: `systemd-analyze verify` on every unit of systemd/, and a dry run of the
# sysusers file. Any message counts as a failure: verify exits 0 on an unknown key and only
# prints "Unknown key ..., ignoring".
#
# verify insists that each ExecStart= binary exists and is executable ("Command
# /usr/lib/wbcd/wbcd is not executable"). The units name their installed paths, so the test
# runs verify on copies in which /usr/lib/wbcd/NAME is rewritten to the build tree's NAME
# (passed as NAME=PATH arguments by test/daemon/tests.cmake: wbcd and wbcd-planner). A binary
# that is not built is replaced by a stub executable in the scratch folder, and the test says so.
#
# Usage: systemd_units_test.sh UNIT_DIR SCRATCH_DIR [NAME=PATH ...]
set -euo pipefail

unit_dir="$(realpath "$1")"
scratch="$2"
shift 2

rm -rf "$scratch"
mkdir -p "$scratch/units" "$scratch/stubs" "$scratch/root"

declare -A built=()
for pair in "$@"; do
  built["${pair%%=*}"]="${pair#*=}"
done

mapfile -t units < <(find "$unit_dir" -maxdepth 1 -name '*.service' | sort)
if [ ${#units[@]} -eq 0 ]; then
  echo "no units in $unit_dir" >&2
  exit 1
fi

for unit in "${units[@]}"; do
  copy="$scratch/units/$(basename "$unit")"
  cp "$unit" "$copy"
  for name in $(grep -o '/usr/lib/wbcd/[A-Za-z0-9_.-]*' "$unit" | sort -u | sed 's|.*/||'); do
    target="${built[$name]:-}"
    if [ -z "$target" ] || [ ! -x "$target" ]; then
      target="$scratch/stubs/$name"
      printf '#!/bin/sh\nexit 1\n' > "$target"
      chmod +x "$target"
      echo "note: $name is not built yet: verifying $(basename "$unit") against a stub"
    fi
    sed -i "s|/usr/lib/wbcd/$name\\b|$target|g" "$copy"
  done
done

# All units in one call: wbcd-planner.service's Requires=wbcd.service then resolves to the copy
# beside it (verify adds the units' folders to its search path).
status=0
output=$(cd "$scratch/units" && systemd-analyze verify ./*.service 2>&1) || status=$?
if [ $status -ne 0 ] || [ -n "$output" ]; then
  echo "$output"
  echo "FAILED: systemd-analyze verify (exit $status)"
  exit 1
fi
echo "systemd-analyze verify: ${#units[@]} units clean"

for conf in "$unit_dir"/*.sysusers.conf; do
  [ -e "$conf" ] || continue
  if ! systemd-sysusers --root="$scratch/root" --dry-run "$conf" > "$scratch/sysusers.log" 2>&1 ||
     grep -qiE 'fail|error|invalid' "$scratch/sysusers.log"; then
    cat "$scratch/sysusers.log"
    echo "FAILED: systemd-sysusers --dry-run $(basename "$conf")"
    exit 1
  fi
  echo "systemd-sysusers --dry-run: $(basename "$conf") clean"
done
