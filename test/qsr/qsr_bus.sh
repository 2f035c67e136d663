#!/usr/bin/env bash
# cdsr-qsr on a real bus: a MAP in, the QSR_CASE out, the same case the
# library makes (facts, strengths, anchors, room), the MAP's utime kept; an
# invalid MAP is dropped and counted in the heartbeat, and the process goes
# on; --world FILE --print prints the case text with its header line.
source "$(dirname "$0")/../integration/lib.sh"
trap 'kill $qsr 2>/dev/null; wait $qsr 2>/dev/null; finish' EXIT
export CDSR_TYPES=$ROOT/data/types.txt
W=$CDSR_RUN_DIR/room.world
cat > "$W" <<'WORLD'
room qsr-bus-test
kind classroom
entity Room3
outline 0 0 8 0 8 6 0 6
object Desk1 Desk 3 2 90
object Desk2 Desk 5 2 90
object Desk3 Desk 3 4 90
object Desk4 Desk 5 4 90
object TDesk TeacherDesk 4 5.2 -90
object Bin1 Bin 7.5 5.5 0
group Front Desk Desk1 Desk2 Desk3 Desk4
WORLD
val() { sed -n "s/^$1 //p" "$2"; }

"$BIN/cdsr-qsr" --world "$W" 2> "$CDSR_RUN_DIR/cdsr-qsr.log" &
qsr=$!
P=$CDSR_RUN_DIR/probe.txt
CDSR_PROBE_DUMP=$CDSR_RUN_DIR/case "$BIN/cdsr-qsr-probe" --world "$W" --bad-first --timeout 20 > "$P"
check "a MAP on the bus gets a QSR_CASE back" test $? = 0
sed 's/^/# /' "$P"
check "the case validates and keeps the MAP's utime" test "$(val valid "$P")/$(val utime "$P")" = "1/4242"
check "the case is the library's (facts, strengths, anchors, room)" test "$(val same "$P")" = 1
check "it has facts, anchors and a room" \
  bash -c "[ $(val facts "$P") -gt 10 ] && [ $(val anchors "$P") -gt 12 ] && [ $(val room_points "$P") -ge 3 ]"
check "entities: the room, 6 objects, the group Front" test "$(val entities "$P")" = 8
check "the invalid MAP was dropped and counted" test "$(val invalid "$P")" -ge 1
check "cdsr-qsr is still running" kill -0 $qsr

C=$CDSR_RUN_DIR/room.case
"$BIN/cdsr-qsr" --world "$W" --print --with-regions > "$C"
check "--print exits 0" test $? = 0
check "--print names the world's group" grep -q '^(isa Front DeskGroup)$' "$C"
check "--print has the room's anchors" grep -q '^;@anchor Room3 YMidXFewestFn 0 3$' "$C"
check "--print's facts count the header announces" \
  test "$(grep -c '^(' "$C")" = "$(sed -n 's/^; cdsr-qsr case of .*: \([0-9]*\) facts.*/\1/p' "$C")"
check "--help exits 0" bash -c "\"$BIN/cdsr-qsr\" --help > /dev/null"
"$BIN/cdsr-qsr" --world "$CDSR_RUN_DIR/missing.world" --print 2>/dev/null
check "a missing world exits 3" test $? = 3
"$BIN/cdsr-qsr" --square-deg 50 2>/dev/null
check "--square-deg over 45 is a usage error (2)" test $? = 2
check "--square-deg 0 leaves a true (square) room's case as it is" \
  cmp -s "$C" <("$BIN/cdsr-qsr" --world "$W" --print --with-regions --square-deg 0)
