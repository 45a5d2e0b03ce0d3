#!/usr/bin/env bash
# Tests of scripts/check-layers on the fake trees of test/data/layers/ (each with its own
# docs/architecture.md "Layers" tables): a clean tree with one listed violation passes; an
# upward include, a listed violation that is gone, an upward link, a PUBLIC link where only
# PRIVATE is allowed and a target that compiles another layer's source (through a fragment's
# list) each fail with the file and line. Usage: check_layers_test.sh SOURCE_DIR
set -uo pipefail
src="${1:?usage: check_layers_test.sh SOURCE_DIR}"
check="$src/scripts/check-layers"
data="$src/test/data/layers"
failures=0

# expect NAME TREE RC [PATTERN...]: check-layers on TREE exits RC and its output holds every
# PATTERN (grep -F), and, when RC is 1, no more problem lines than patterns.
expect() {
  local name="$1" tree="$2" want_rc="$3"
  shift 3
  local out rc
  out="$("$check" --root "$data/$tree" 2>&1)"
  rc=$?
  if [ "$rc" -ne "$want_rc" ]; then
    echo "FAIL $name: exit $rc, expected $want_rc; output:"
    echo "$out"
    failures=$((failures + 1))
    return
  fi
  local p
  for p in "$@"; do
    if ! grep -qF -- "$p" <<<"$out"; then
      echo "FAIL $name: output lacks '$p'; output:"
      echo "$out"
      failures=$((failures + 1))
      return
    fi
  done
  if [ "$want_rc" -eq 1 ]; then
    local lines
    lines=$(grep -c '^[^ ]*:[0-9]*: ' <<<"$out")
    if [ "$lines" -ne "$#" ]; then
      echo "FAIL $name: $lines problem lines, expected $#; output:"
      echo "$out"
      failures=$((failures + 1))
      return
    fi
  fi
  echo "ok   $name"
}

expect clean clean 0 "2 layers, 1 known violations, none new"
expect upward upward 1 'low/upward.h:3: `low` includes "high/high.h" of `high`'
expect stale stale 1 'docs/architecture.md:12: listed violation `low/sideways.cc` -> `high/high.h` no longer exists'
expect link link 1 \
  'CMakeLists.txt:5: target high (`high`) links PUBLIC low of `low`, which it may link only PRIVATE' \
  'CMakeLists.txt:7: target low (`low`) links PRIVATE high of `high`, which it may not use'
expect sources sources 1 \
  'CMakeLists.txt:4: target low (`low`) compiles high/high.cc of `high`: a target holds the sources of its layer only'

# The real tree's document must at least parse (its violations are scripts/test's business).
out="$("$check" --root "$src" 2>&1)"
rc=$?
if [ "$rc" -eq 2 ]; then
  echo "FAIL docs/architecture.md does not parse: $out"
  failures=$((failures + 1))
else
  echo "ok   docs/architecture.md parses"
fi

[ "$failures" -eq 0 ]
