#!/usr/bin/env bash
# cdsr-sme over a real bus: teach a region, kill -9 cdsr-sme, restart it,
# and the query still answers from the taught region; the bus error paths
# (no current room, unknown type, bad request, no cdsr-sme: exit 3); every
# query logged as one JSON line.
set -u
BIN=${BIN:-build/bin}
here=$(cd "$(dirname "$0")" && pwd)
port=$((20000 + (4 * $$) % 20000)) # the pid's, as test/integration/lib.sh says why
export LCM_DEFAULT_URL="udpm://239.255.76.67:$port?ttl=0&recv_buf_size=4194304"
tmp=$(mktemp -d /tmp/cdsr-teach-restart-XXXXXX)
lib=$tmp/library
qlog=$tmp/queries.jsonl
pid=
cleanup() { [ -n "$pid" ] && { kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; }; rm -rf "$tmp"; }
trap cleanup EXIT
fails=0
ok() { echo "ok - $*"; }
bad() { echo "not ok - $*"; fails=$((fails + 1)); }
check() { local what=$1; shift; if "$@"; then ok "$what"; else bad "$what"; fi; }

start_sme() {
  "$BIN/cdsr-sme" --library "$lib" 2>>"$tmp/sme.log" &
  pid=$!
  for _ in $(seq 50); do
    "$BIN/cdsr-query" --no-log --timeout 0.2 --list >/dev/null 2>&1 && return 0
  done
  return 1
}
query() { "$BIN/cdsr-query" --log "$qlog" --timeout 2 "$@"; }

check "cdsr-sme starts with an empty library" start_sme

out=$(query FrontRegion --json); rc=$?
check "no current room yet: no-target-case, exit 1" test "$rc" = 1 -a -n "$(echo "$out" | grep '"status":1,')"

out=$(query --teach room-a FrontRegion --target-case "$here/data/room-a.case" \
  --segment '(XMinYMostFn Desk1) (XMaxYMostFn Desk2)' \
  --segment '(XMaxYMostFn Desk2) (XMaxYFewestFn Desk2)' \
  --segment '(XMaxYFewestFn Desk2) (XMinYFewestFn Desk1)' \
  --segment '(XMinYFewestFn Desk1) (XMinYMostFn Desk1)'); rc=$?
check "teach answers ok" test "$rc" = 0
check "the taught room is on disk" test -s "$lib/room-a.case"
check "no temporary file is left" test -z "$(ls -A "$lib" | grep '\.tmp$')"

out=$(query --target-case "$here/data/room-b.case" FrontRegion --json); rc=$?
area=$(echo "$out" | sed -n 's/.*"area":\([0-9.]*\).*/\1/p')
check "query before the kill: ok from room-a, area 2 (hand-computed)" \
  test "$rc" = 0 -a "$area" = "2.000000" -a -n "$(echo "$out" | grep '"base_room":"room-a"')"

kill -9 "$pid"; wait "$pid" 2>/dev/null; pid=
out=$(query --timeout 0.3 FrontRegion 2>&1); rc=$?
check "no cdsr-sme: exit 3 after the timeout, with a message" test "$rc" = 3 -a -n "$(echo "$out" | grep 'no answer')"

check "cdsr-sme restarts" start_sme
out=$(query --target-case "$here/data/room-b.case" FrontRegion --json); rc=$?
area2=$(echo "$out" | sed -n 's/.*"area":\([0-9.]*\).*/\1/p')
check "query after kill -9 and restart: the same answer" test "$rc" = 0 -a "$area2" = "$area"
check "--list knows FrontRegion after the restart" test "$(query --list 2>/dev/null)" = "FrontRegion"

# The current room from the bus: QSR_CASE, then a query without a target.
"$BIN/cdsr-query" --send-case "$here/data/room-b.case"
tries=0
for _ in $(seq 20); do
  out=$(query --timeout 0.5 FrontRegion --json); rc=$?
  tries=$((tries + 1))
  [ "$rc" = 0 ] && break
  "$BIN/cdsr-query" --send-case "$here/data/room-b.case"
done
area3=$(echo "$out" | sed -n 's/.*"area":\([0-9.]*\).*/\1/p')
check "the latest QSR_CASE is the target of a query without one" test "$rc" = 0 -a "$area3" = "$area"

out=$(query --target-case "$here/data/room-b.case" KitchenRegion --json); rc=$?
check "unknown region type: status 2, exit 1" test "$rc" = 1 -a -n "$(echo "$out" | grep '"status":2,')"
out=$(query --target-case "$here/data/room-b.case" --base no-such-room FrontRegion --json); rc=$?
check "named base not in the library: status 3" test "$rc" = 1 -a -n "$(echo "$out" | grep '"status":3,')"
out=$(query --target-case "$here/data/room-b.case" 'Front/Region' --json); rc=$?
check "malformed region type: bad-request (6)" test "$rc" = 1 -a -n "$(echo "$out" | grep '"status":6,')"
out=$(query --teach room-c FrontRegion --target-case "$here/data/room-a.case" \
  --segment '(XMinYMostFn Desk1) (XMaxYMostFn Desk9)' --segment '(XMaxYMostFn Desk9) (XMinYMostFn Desk1)' --json); rc=$?
check "teach naming an entity the room lacks: bad-request, nothing written" \
  test "$rc" = 1 -a -n "$(echo "$out" | grep '"status":6,')" -a ! -e "$lib/room-c.case"

# Every query above through `query` (10 and the QSR_CASE ones, the
# timed-out one too) is one line.
lines=$(wc -l <"$qlog")
check "the query log has one JSON line per query ($lines)" test "$lines" = $((10 + ${tries:-1}))
check "the timed-out query is logged as such" test -n "$(grep '"outcome":"timeout"' "$qlog")"
echo "# cdsr-sme log:"; sed 's/^/#   /' "$tmp/sme.log"
[ "$fails" = 0 ]
