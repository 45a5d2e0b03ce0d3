#!/usr/bin/env bash
# completion_test: tools/completion/wbcd.bash completes the commands, options, option values and
# choices of the built tools (docs/tools.md, "Bash completion").
# Usage (test/cli/tests.cmake): completion_test.sh COMPLETION_FILE DIR_OF_TOOLS...
set -uo pipefail
file="$1"
shift
for dir in "$@"; do PATH="$dir:$PATH"; done
export PATH
# compopt only works inside a completion run: a stub here.
compopt() { :; }
# shellcheck source=/dev/null
source "$file"
failures=0
# expect "WORDS OF THE LINE" "WORD BEING COMPLETED" "expected completions (sorted, space-separated)"
expect() {
  read -r -a COMP_WORDS <<<"$1"
  COMP_WORDS+=("$2")
  COMP_CWORD=$(( ${#COMP_WORDS[@]} - 1 ))
  _wbcd_complete
  local got
  got=$(printf '%s\n' "${COMPREPLY[@]}" | sort | tr '\n' ' ' | sed 's/ $//')
  if [ "$got" != "$3" ]; then
    echo "FAILED: '$1 $2<TAB>': got '$got', expected '$3'"
    failures=$((failures + 1))
  else
    echo "ok: '$1 $2<TAB>' -> $got"
  fi
}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
touch "$T/a.yaml" "$T/b.yaml"
mkdir "$T/outdir"

expect "wbcd-model" "" "--help --version dynamics info"
expect "wbcd-model" "i" "info"
expect "wbcd-model info" "--p" "--print-defaults"
expect "wbcd-qp" "c" "compare"
expect "wbcd-qp solve" "--so" "--solver"
expect "wbcd-sim run" "--o" "--out"
expect "wbcd" "--c" "--check --config"
expect "wbcd" "--set-" "--set-can"
expect "wbcd --config" "$T/a" "$T/a.yaml"
expect "wbcd --duration" "" ""
expect "wbcd-cmd" "e" "enable estop"
expect "wbcd-cmd enable" "release" "release-estop"
expect "wbcd-log x.lcmlog --out" "$T/out" "$T/outdir"
expect "wbcd-status" "--o" "--once"
expect "wbcd-planner --mission" "$T/b" "$T/b.yaml"
if [ "$failures" -gt 0 ]; then
  echo "completion_test: $failures failure(s)"
  exit 1
fi
echo "completion_test: passed"
