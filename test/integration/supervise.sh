#!/usr/bin/env bash
# The launcher over a real bus (issue 18): its option errors and help; a bad
# world fails at once with the simulator's own error; launched from another
# directory the pipeline still knows its library; the supervisor restarts
# each service after kill -9, during the tour and during queries, logs it,
# and `status` counts the restarts.
source "$(dirname "$0")/lib.sh"
trap finish EXIT
L=$ROOT/tools/cdsr-launch

out=$("$L" --help); rc=$?
check "cdsr-launch --help: exit 0, no shell code" test "$rc" = 0 -a -z "$(grep -E 'set -eu|here=|^ *\}' <<<"$out")"
out=$("$ROOT/tools/cdsr-spy" --help); rc=$?
check "cdsr-spy --help: exit 0, no shell code" test "$rc" = 0 -a -z "$(grep -E 'set -eu|here=' <<<"$out")"
out=$("$ROOT/tools/cdsr-bench" --help); rc=$?
check "cdsr-bench --help prints its usage" test "$rc" = 0 -a -n "$(grep Usage <<<"$out")"
out=$("$L" start --world 2>&1); rc=$?
check "start --world without a value: exit 2, says so" test "$rc" = 2 -a -n "$(grep -- '--world needs a value' <<<"$out")"
check "... and not 'parameter not set'" test -z "$(grep 'parameter not set' <<<"$out")"

printf 'room x\n' > "$CDSR_RUN_DIR/bad.world"
t0=$(date +%s%N)
out=$("$L" start --world "$CDSR_RUN_DIR/bad.world" 2>&1); rc=$?
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
echo "# bad world: exit $rc after $ms ms"
check "a bad world: exit 1 within 5 s" test "$rc" = 1 -a "$ms" -lt "$(scaled 5000)"
check "... with the simulator's own error" grep -q "bad.world:1:.*kind" <<<"$out"
check "... and no 'no heartbeat from'" test -z "$(grep 'no heartbeat' <<<"$out")"

# Launched from an empty directory (the run directory given by name).
elsewhere=$(mktemp -d /tmp/cdsr-elsewhere.XXXXXX)
check "start from another directory" bash -c "cd '$elsewhere' && '$L' start --speed 2"
check "cdsr-sme there knows the installation's library" \
  grep -q "library $ROOT/data/library, [1-9][0-9]* taught rooms" "$CDSR_RUN_DIR/cdsr-sme.log"
out=$("$BIN/cdsr-query" --no-log --timeout 5 --list 2>&1)
check "--list from there names FrontRegion" grep -qx FrontRegion <<<"$out"
check "cdsr-slam journals into the run directory" test -s "$CDSR_RUN_DIR/cdsr-slam.checkpoint"
check "the supervisor is up" bash -c "'$L' status | grep -q '^up   supervisor'"

# heard_again NAME OLDPID SECONDS: within SECONDS (scaled), NAME's pid file
# names a new pid and a heartbeat of NAME is heard (OLDPID was killed, so
# one heard now is the new one's; a resumed cdsr-slam heartbeats while it
# replays its journal). Once the pid is new, one listener waits out the
# rest of the time: a heartbeat comes once a second, and a 0.5 s listen
# tried again every 1.01-1.03 s slid so slowly past it (10-20 ms a try)
# that it missed a restarted cdsr-sim, heartbeating from 1 s after the
# kill, up to 32 times in a row (of the 60 tries it had).
heard_again() {
  local t0 deadline left new
  t0=$(( $(date +%s%N) / 1000000 ))
  deadline=$(( t0 + $(awk -v s="$(scaled "$3")" 'BEGIN { printf "%d", s * 1000 }') ))
  while left=$(( deadline - $(date +%s%N) / 1000000 )); [ "$left" -gt 0 ]; do
    new=$(cat "$CDSR_RUN_DIR/$1.pid" 2>/dev/null)
    if [ -n "$new" ] && [ "$new" != "$2" ]; then
      if "$BIN/cdsr-status" --wait "$1" --timeout "$(awk -v ms="$left" 'BEGIN { print ms / 1000 }')" --quiet 2>/dev/null; then
        echo "# $1 (pid $new) heard after $(( $(date +%s%N) / 1000000 - t0 )) ms of waiting"
        return 0
      fi
      break
    fi
    sleep 0.25
  done
  # Not heard: say what there was.
  echo "# $1 not heard again within $3 s: its pid file says '$(cat "$CDSR_RUN_DIR/$1.pid" 2>/dev/null)' (was '$2');" \
    "running: $(ps -o pid=,stat=,etime= -C "$1" | tr -s ' \n' ' ')"
  "$BIN/cdsr-status" --seconds 3 2>&1 | sed 's/^/# on the bus for 3 s: /'
  return 1
}

# kill -9 of each service in turn during the tour; each comes back.
for s in cdsr-sme cdsr-qsr cdsr-slam cdsr-sim; do
  old=$(cat "$CDSR_RUN_DIR/$s.pid")
  kill -9 "$old"
  check "$s killed -9 during the tour: restarted with a new pid, heard again" heard_again "$s" "$old" 30
  check "... the supervisor logged it" grep -q "$s (pid $old) is gone; restart 1" "$CDSR_RUN_DIR/supervisor.log"
  check "... its log says so and keeps the old lines" grep -q "supervisor: restart 1 of $s" "$CDSR_RUN_DIR/$s.log"
  # It heartbeats while it replays (so it is heard before), and says so when done.
  [ "$s" = cdsr-slam ] && check "... cdsr-slam resumed from its checkpoint" eventually 10 \
    grep -q "resumed from $CDSR_RUN_DIR/cdsr-slam.checkpoint: [1-9][0-9]* scans" "$CDSR_RUN_DIR/$s.log"
done
st=$("$L" status); echo "$st" | sed 's/^/# /'
for s in cdsr-sim cdsr-slam cdsr-qsr cdsr-sme; do
  check "status shows $s up with restarts 1" grep -q "^up   $s .* restarts 1\$" <<<"$st"
done

# Back-off: two quick deaths of cdsr-qsr; the second restart waits >= 1 s.
first=$(cat "$CDSR_RUN_DIR/cdsr-qsr.pid")
kill -9 "$first"
# The second kill must hit the restarted process: wait for restart 2 in
# the log and a new, live pid in the pid file (the log line can come first).
for _ in $(seq 40); do
  sleep 0.25
  new=$(cat "$CDSR_RUN_DIR/cdsr-qsr.pid" 2>/dev/null)
  grep -q "cdsr-qsr .*restart 2" "$CDSR_RUN_DIR/supervisor.log" && [ -n "$new" ] && [ "$new" != "$first" ] &&
    kill -0 "$new" 2>/dev/null && break
done
kill -9 "$(cat "$CDSR_RUN_DIR/cdsr-qsr.pid")"
for _ in $(seq 60); do sleep 0.25; grep -q "cdsr-qsr .*restart 3" "$CDSR_RUN_DIR/supervisor.log" && break; done
check "a second and a third restart of cdsr-qsr" grep -q "cdsr-qsr .*restart 3 (next back-off 4 s)" "$CDSR_RUN_DIR/supervisor.log"

# kill -9 of each service in turn during queries, after the tour (no new
# MAP comes): the queries go on answering; those after cdsr-sme's restart
# too (cdsr-qsr sends its last case again). cdsr-sim last: it starts a new
# tour.
"$BIN/cdsr-status" --wait-tour --timeout "$(scaled 300)" --quiet
"$L" status | sed 's/^/# before the queries: /'
"$BIN/cdsr-query" --no-log --timeout 2 FrontRegion 2>&1 | head -2 | sed 's/^/# first query: /'
for s in cdsr-qsr cdsr-slam cdsr-sme; do
  old=$(cat "$CDSR_RUN_DIR/$s.pid")
  kill -9 "$old"
  answered=0
  for i in 1 2 3; do "$BIN/cdsr-query" --no-log --timeout 5 FrontRegion >/dev/null 2>&1 && answered=$((answered + 1)); done
  check "$s killed -9 during queries: back within 120 s" heard_again "$s" "$old" 120
  sleep 3 # cdsr-qsr sends its case again within 2 s
  for i in 1 2 3; do "$BIN/cdsr-query" --no-log --timeout 5 FrontRegion >/dev/null 2>&1 && answered=$((answered + 1)); done
  echo "# queries: $answered of 6 answered around a kill -9 of $s"
  if [ "$s" = cdsr-sme ]; then
    check "the 3 queries after cdsr-sme is back answer" test "$answered" -ge 3
  else
    check "all 6 queries answer: cdsr-sme keeps the room" test "$answered" = 6
  fi
done
old=$(cat "$CDSR_RUN_DIR/cdsr-sim.pid")
kill -9 "$old"
check "cdsr-sim killed -9 after the tour: back, a new tour" heard_again cdsr-sim "$old" 30
sleep 3
check "status: every service up again" bash -c "'$L' status >/dev/null"
"$L" restart qsr >/dev/null 2>&1
sleep 1.5
check "restart by hand while supervised: one cdsr-qsr" test "$(pgrep -fc "^$BIN/cdsr-qsr --lcm-url ${LCM_DEFAULT_URL%%\?*}")" = 1
check "stop ends the supervisor too" bash -c "'$L' stop && ! kill -0 $(cat "$CDSR_RUN_DIR/supervisor.pid") 2>/dev/null"
rm -rf "$elsewhere"
