#!/usr/bin/env bash
# cdsr-slam heartbeats while it replays its checkpoint journal at start
# (issue 18): a tour's journal takes tens of seconds to replay, and a
# process silent that long is taken for dead by `cdsr-launch status` and
# by a start that waits for it. A short journal is recorded live, then a
# new cdsr-slam replays it: its first heartbeat must come while the replay
# is still going (the log not yet saying "resumed"), the replay must fold
# in every scan the first process took, and SIGTERM must stop a replay.
source "$(dirname "$0")/lib.sh"
PIDS=()
trap 'for p in "${PIDS[@]}"; do kill $p 2>/dev/null; done; finish' EXIT
J=$CDSR_RUN_DIR/slam.checkpoint
LOG1=$CDSR_RUN_DIR/slam-live.log LOG2=$CDSR_RUN_DIR/slam-resumed.log LOG3=$CDSR_RUN_DIR/slam-stopped.log

# About 350 scans (4.4 kB each): a replay of a second or more here.
"$BIN/cdsr-slam" --checkpoint "$J" 2> "$LOG1" & PIDS+=($!)
"$BIN/cdsr-sim" --world "$ROOT/data/worlds/classroom-seminar6.world" --speed max --start-after cdsr-slam \
  2> "$CDSR_RUN_DIR/sim.log" & PIDS+=($!)
for _ in $(seq 300); do [ "$(stat -c %s "$J" 2>/dev/null || echo 0)" -ge 1500000 ] && break; sleep 0.1; done
kill -INT "${PIDS[@]}"; wait "${PIDS[@]}" 2>/dev/null; PIDS=()
size=$(stat -c %s "$J")
echo "# journal: $size bytes; $(grep -o 'stopped: [0-9]* scans, [0-9]* failed' "$LOG1")"

"$BIN/cdsr-status" --wait cdsr-slam --timeout 10 --quiet & waiter=$!
sleep 0.3 # the listener subscribed before cdsr-slam's first heartbeat
"$BIN/cdsr-slam" --checkpoint "$J" 2> "$LOG2" & PIDS+=($!)
check "a heartbeat of cdsr-slam is heard" wait "$waiter"
check "... while it still replays its journal" eval '! grep -q "resumed from" "$LOG2"'
for _ in $(seq 600); do grep -q "resumed from" "$LOG2" && break; sleep 0.1; done
live=$(sed -n 's/.*stopped: \([0-9]*\) scans, \([0-9]*\) failed.*/\1 + \2/p' "$LOG1")
[ -z "$live" ] || live=$((live))
replayed=$(sed -n 's/.*resumed from .*: \([0-9]*\) scans.*/\1/p' "$LOG2")
echo "# scans taken live $live, replayed $replayed"
check "the replay folds in every scan the first process took" test -n "$live" -a "$live" = "$replayed"
kill -INT "${PIDS[@]}"; wait "${PIDS[@]}" 2>/dev/null; PIDS=()

# SIGTERM in the middle of a replay: a prompt, clean exit; the journal as it was.
size=$(stat -c %s "$J")
"$BIN/cdsr-status" --wait cdsr-slam --timeout 10 --quiet & waiter=$!
sleep 0.3
"$BIN/cdsr-slam" --checkpoint "$J" 2> "$LOG3" & pid=$!
wait "$waiter"
kill -TERM "$pid"; rc=0; wait "$pid" || rc=$?
check "SIGTERM during the replay exits 0 (got $rc)" test "$rc" -eq 0
check "... before the replay ended" eval '! grep -q "resumed from" "$LOG3"'
check "... and leaves the journal as it was" test "$(stat -c %s "$J")" = "$size"
