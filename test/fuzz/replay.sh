#!/usr/bin/env bash
# The fuzz targets' gcc replays (test/fuzz/module.mk), each on its type's
# valid example and on every truncation of it: the valid one must pass the
# target's rules (accepted, decoded whole, re-encoded to the same bytes),
# every truncation must be refused with a reason, and none may crash (under
# SAN=address the replays carry ASan). No bus: a decode path, as the fuzzer
# runs it.
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BIN=${BIN:-$ROOT/build/bin}
case $BIN in /*) ;; *) BIN=$ROOT/$BIN ;; esac
FAILED=0
ok() { echo "ok - $*"; }
not_ok() { echo "not ok - $*"; FAILED=1; }
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

replays=("$BIN"/cdsr-fuzz-replay-*)
if [ ! -x "${replays[0]}" ]; then
  echo "not ok - no fuzz replays in $BIN (make all builds them)"
  exit 1
fi
# One for each type test/fuzz/module.mk lists (12 today); fewer means the
# list or the build lost one.
[ ${#replays[@]} -ge 12 ] && ok "${#replays[@]} replays built" || not_ok "only ${#replays[@]} replays built"

for r in "${replays[@]}"; do
  name=${r##*/cdsr-fuzz-replay-}
  type=$("$r" --type) || { not_ok "$name: --type failed"; continue; }
  d=$WORK/$name
  mkdir -p "$d"
  if ! "$BIN/cdsr-fuzz-seed" "$type" "$d/valid"; then
    not_ok "$name: cdsr-fuzz-seed $type failed"
    continue
  fi
  out=$("$r" "$d/valid" 2> "$d/err")
  if [ $? -eq 0 ] && [ "$out" = "1 of 1 accepted" ]; then ok "$name: its valid $type is accepted, decoded whole and re-encoded alike"
  else not_ok "$name: its valid $type: '$out' $(head -c 300 "$d/err")"; fi
  size=$(stat -c %s "$d/valid")
  cuts=()
  for ((n = 1; n < size; n++)); do
    head -c "$n" "$d/valid" > "$d/cut-$n"
    cuts+=("$d/cut-$n")
  done
  out=$("$r" "${cuts[@]}" 2> "$d/err")
  if [ $? -eq 0 ] && [ "$out" = "0 of $((size - 1)) accepted" ]; then ok "$name: its $((size - 1)) truncations are refused, each with a reason"
  else not_ok "$name: its truncations: '$out' $(head -c 300 "$d/err")"; fi
done
exit $FAILED
