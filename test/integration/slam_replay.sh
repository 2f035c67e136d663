#!/usr/bin/env bash
# cdsr-slam on a replayed log gives the map it gave live, to the last bit:
# a live sim -> slam run is recorded; its LASER, ODOMETRY and DETECTIONS
# are played at the same speed with lcm-logplayer to a fresh cdsr-slam on
# another bus, and the final MAP of both runs is compared byte for byte.
source "$(dirname "$0")/lib.sh"
PIDS=()
trap 'for p in "${PIDS[@]}"; do kill $p 2>/dev/null; done; finish' EXIT
WORLD=$ROOT/data/worlds/classroom-seminar6.world
LIVE=$CDSR_RUN_DIR/live.lcmlog REPLAY=$CDSR_RUN_DIR/replay.lcmlog
URL2="udpm://239.255.76.67:$(cdsr_test_port 1)?ttl=0&recv_buf_size=4194304"

# One attempt: a live run recorded, then replayed; 0 when the final MAPs match.
attempt() {
  "$BIN/cdsr-slam" 2> "$CDSR_RUN_DIR/slam-live.log" & PIDS+=($!)
  lcm-logger --lcm-url="$LCM_DEFAULT_URL" -f "$LIVE" > /dev/null 2>&1 & PIDS+=($!)
  sleep 0.5
  # Real-time speed x4 keeps the run short and the pacing free of
  # acknowledgements; a sanitized cdsr-slam keeps up with x4 / CDSR_TIME_FACTOR
  # (with ASan at x4 it took 2267 of 2849 scans, the rest lost in LCM's queue).
  "$BIN/cdsr-sim" --world "$WORLD" --speed "$(awk -v f="$CDSR_TIME_FACTOR" 'BEGIN { print 4 / f }')" \
    --exit-when-done 2> "$CDSR_RUN_DIR/sim.log" || return 2
  sleep 1
  kill -INT "${PIDS[@]}"; wait "${PIDS[@]}" 2>/dev/null; PIDS=()

  "$BIN/cdsr-slam" --lcm-url "$URL2" 2> "$CDSR_RUN_DIR/slam-replay.log" & PIDS+=($!)
  lcm-logger --lcm-url="$URL2" -f "$REPLAY" > /dev/null 2>&1 & PIDS+=($!)
  sleep 0.5
  lcm-logplayer --lcm-url="$URL2" --speed=1 --regexp='^(LASER|ODOMETRY|DETECTIONS)$' "$LIVE" > /dev/null 2>&1 || return 2
  sleep 1
  kill -INT "${PIDS[@]}"; wait "${PIDS[@]}" 2>/dev/null; PIDS=()
  echo "# live MAPs (count, last size): $(python3 "$ROOT/test/integration/lcmlog.py" "$LIVE" MAP)"
  echo "# replayed MAPs: $(python3 "$ROOT/test/integration/lcmlog.py" "$REPLAY" MAP)"
  PYTHONPATH=$ROOT/test/integration python3 -c "
import sys, lcmlog
a, b = lcmlog.last(sys.argv[1], 'MAP'), lcmlog.last(sys.argv[2], 'MAP')
sys.exit(0 if a is not None and a == b else 1)" "$LIVE" "$REPLAY"
}

# lcm-logger, a third process on a loaded 2-core machine, can miss a message
# of the live run (seen once in CI), and then the replay is fed other data
# than the live cdsr-slam was: such an attempt proves nothing either way, so
# up to three are made. Intermediate MAPs are not compared: the flush when
# the data stops depends on wall time.
result=1
for try in 1 2 3; do
  attempt; result=$?
  echo "# attempt $try: $([ $result -eq 0 ] && echo same final map || echo different or failed)"
  [ $result -eq 0 ] && break
done
check "the replayed run's final MAP equals the live run's, byte for byte" test "$result" -eq 0
