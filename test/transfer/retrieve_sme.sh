#!/usr/bin/env bash
# cdsr-sme --retrieve over a real bus: with K, a query matches only MAC's K
# candidates most like the room and says so; with all, every candidate; a
# bad K is refused. The room is studio-ell's perceived case (its library
# entry without its regions), the bases the other rooms taught a Kitchen
# (studios and flats). Rooms kept packed between requests (--awake-mb)
# answer as rooms kept unpacked; --blur changes the combined outline only.
source "$(dirname "$0")/../integration/lib.sh"
trap 'sme_stop; finish' EXIT
start_sme() { sme_start --library "$ROOT/data/library" --exclude-base studio-ell "$@"; }
target=$CDSR_RUN_DIR/studio-ell.case
grep -v -e '^(regionType ' -e '^(boundarySegment ' "$ROOT/data/library/studio-ell.case" > "$target"
nkitchens=$(grep -l '^(regionType [^ ]* KitchenRegion)' "$ROOT"/data/library/*.case | wc -l)

check "cdsr-sme --retrieve 2 starts" start_sme --retrieve 2
out=$("$BIN/cdsr-query" --no-log --timeout 60 --target-case "$target" KitchenRegion); rc=$?
check "K=2: ok, 2 bases tried of the $((nkitchens - 1)) candidates, by MAC/FAC" \
  test "$rc" = 0 -a -n "$(echo "$out" | grep "2 bases tried")" \
       -a -n "$(echo "$out" | grep "the 2 of $((nkitchens - 1)) candidate bases most like the room (MAC/FAC)")"
sme_stop

check "cdsr-sme --retrieve all starts" start_sme --retrieve all
out=$("$BIN/cdsr-query" --no-log --timeout 60 --target-case "$target" KitchenRegion); rc=$?
check "all: ok, every candidate tried, no MAC/FAC note" \
  test "$rc" = 0 -a -n "$(echo "$out" | grep "$((nkitchens - 1)) bases tried")" -a -z "$(echo "$out" | grep "MAC/FAC")"
sme_stop

# Rooms kept asleep (--awake-mb: every room packed between requests, each
# woken when retrieved) answer the same: base, score and polygon. Two
# types, so that the second query wakes rooms the first put back to sleep.
answer() { python3 -c 'import json,sys; q=json.load(sys.stdin); print(q["status"], q["base_room"], q["score"], q["polygon"])'; }
for awake in 0 0.0001; do
  check "cdsr-sme --awake-mb $awake starts" start_sme --retrieve 2 --awake-mb $awake
  for t in KitchenRegion SleepingRegion; do
    "$BIN/cdsr-query" --no-log --json --timeout 60 --target-case "$target" $t | answer > "$CDSR_RUN_DIR/awake-$awake-$t.txt"
  done
  sme_stop
done
for t in KitchenRegion SleepingRegion; do
  check "$t: rooms asleep answer as rooms awake ($(cut -c1-40 "$CDSR_RUN_DIR/awake-0-$t.txt"))" \
    cmp -s "$CDSR_RUN_DIR/awake-0-$t.txt" "$CDSR_RUN_DIR/awake-0.0001-$t.txt"
  check "$t: answered ok" test "$(cut -d' ' -f1 "$CDSR_RUN_DIR/awake-0-$t.txt")" = 0
done
# The combined answer's votes blurred (--blur, default 0.2 m) or not: the
# same chosen base and score, another outline.
for b in 0 0.2; do
  check "cdsr-sme --blur $b starts" start_sme --retrieve all --blur $b
  "$BIN/cdsr-query" --no-log --json --timeout 60 --target-case "$target" KitchenRegion | answer > "$CDSR_RUN_DIR/blur-$b.txt"
  sme_stop
done
check "--blur 0 and 0.2: the same base and score ($(cut -d' ' -f1-3 "$CDSR_RUN_DIR/blur-0.txt"))" \
  test "$(cut -d' ' -f1-3 "$CDSR_RUN_DIR/blur-0.txt")" = "$(cut -d' ' -f1-3 "$CDSR_RUN_DIR/blur-0.2.txt")"
check "--blur 0 and 0.2: another polygon" bash -c "! cmp -s '$CDSR_RUN_DIR/blur-0.txt' '$CDSR_RUN_DIR/blur-0.2.txt'"
"$BIN/cdsr-sme" --blur -1 >/dev/null 2>&1; rc=$?
check "--blur -1 is bad usage (exit 2)" test "$rc" = 2

"$BIN/cdsr-sme" --awake-mb -1 >/dev/null 2>&1; rc=$?
check "--awake-mb -1 is bad usage (exit 2)" test "$rc" = 2

"$BIN/cdsr-sme" --retrieve 0 >/dev/null 2>&1; rc=$?
check "--retrieve 0 is bad usage (exit 2)" test "$rc" = 2
