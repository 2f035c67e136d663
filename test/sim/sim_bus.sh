#!/usr/bin/env bash
# cdsr-sim on a real bus: a tour at --speed max paced by a slow acknowledging
# consumer (nothing lost, every scan with its odometry and truth, detections
# with their scan's utime); --speed 20 keeps the clock; --no-autostart waits
# for SIM_CMD START; the same seed gives the same messages whatever the pacing;
# after the tour it keeps heartbeating; a blocked tour exits 3 naming the
# waypoint.
source "$(dirname "$0")/../integration/lib.sh"
trap finish EXIT
export CDSR_TYPES=$ROOT/data/types.txt
W=$CDSR_RUN_DIR/room.world
cat > "$W" <<'EOF'
room sim-bus-test
kind classroom
outline 0 0 8 0 8 6 0 6
door 7 0 0.9
object Desk1 Desk 3 2 90
object Desk2 Desk 5 2 90
object Desk3 Desk 3 4 90
object Desk4 Desk 5 4 90
object TDesk TeacherDesk 4 5.2 -90
object Bin1 Bin 7.5 5.5 0
start 1 1 0
waypoint 7 1
waypoint 7 3
waypoint 1 3
EOF
val() { sed -n "s/^$1 //p" "$2"; }
# ge A B / le A B on decimals
ge() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a >= b) }'; }
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }
between() { ge "$1" "$2" && le "$1" "$3"; }

run() { # run OUT PROBE_ARGS -- SIM_ARGS
  local out=$1; shift
  local pargs=()
  while [ "$1" != "--" ]; do pargs+=("$1"); shift; done; shift
  "$BIN/cdsr-sim-probe" "${pargs[@]}" --timeout "$(scaled 60)" > "$out" &
  local probe=$!
  sleep 0.3
  "$BIN/cdsr-sim" --world "$W" --exit-when-done "$@" 2>> "$CDSR_RUN_DIR/cdsr-sim.log"
  local rc=$?
  wait $probe
  return $rc
}

P1=$CDSR_RUN_DIR/max.txt
check "--speed max with a slow acknowledging consumer runs the tour and exits 0" \
  run "$P1" --ack --ack-delay-ms 5 -- --speed max --seed 7
sed 's/^/# /' "$P1"
check "no scan lost: every LASER published was heard" test "$(val laser "$P1")" = "$(val status_scans "$P1")"
check "tour long enough to mean something (> 800 scans)" test "$(val laser "$P1")" -gt 800
check "1081 beams, 25 ms apart in sim time, no gap" \
  test "$(val nranges "$P1")/$(val step_us "$P1")/$(val bad_steps "$P1")" = "1081/25000/0"
check "every LASER follows its ODOMETRY; SIM_TRUTH and DETECTIONS carry its utime" \
  test "$(val odom_missing "$P1")/$(val truth_missing "$P1")/$(val detections_unmatched "$P1")" = "0/0/0"
check "detections seen" test "$(val detections "$P1")" -gt 0
check "ranges plausible for an 8 x 6 m room (0.2 .. 10 m)" \
  bash -c "awk -v a=$(val range_min "$P1") -v b=$(val range_max "$P1") 'BEGIN { exit !(a > 0.2 && b < 10) }'"
rate=$(awk -v n="$(val laser "$P1")" -v t="$(val wall_s "$P1")" 'BEGIN { print n / t }')
check "paced by the consumer: $rate scans/s with 5 ms acknowledgements (<= 210)" le "$rate" 210
check "final status DONE with progress 1" test "$(val state "$P1")/$(val progress "$P1")" = "3/1.000"

# 20x real time; an instrumented build (make SAN=...) cannot keep that
# pace, so it is asked for 20 / CDSR_TIME_FACTOR.
X=$(awk -v f="$CDSR_TIME_FACTOR" 'BEGIN { print 20 / f }')
P2=$CDSR_RUN_DIR/x20.txt
check "--speed $X --no-autostart starts on SIM_CMD START" run "$P2" --start -- --speed "$X" --seed 7 --no-autostart
check "the probe sent START" test "$(val started "$P2")" = 1
ratio=$(awk -v s="$(val sim_s "$P2")" -v w="$(val wall_s "$P2")" 'BEGIN { print s / w }')
check "sim time runs ${X}x wall time (measured $ratio)" between "$ratio" "$(awk -v x="$X" 'BEGIN { print x * 0.85 }')" \
  "$(awk -v x="$X" 'BEGIN { print x * 1.15 }')"
check "LASER at 40 Hz of sim time" test "$(val sim_rate_hz "$P2")" = "40.000"
check "same seed, same messages, whatever the pacing" test "$(val digest "$P1")" = "$(val digest "$P2")"

P3=$CDSR_RUN_DIR/seed8.txt
run "$P3" -- --speed 50 --seed 8 >/dev/null
check "another seed, other messages" test "$(val digest "$P1")" != "$(val digest "$P3")"

# Without --exit-when-done the simulator stays up after the tour.
"$BIN/cdsr-sim" --world "$W" --speed max --ack-timeout 20 2>> "$CDSR_RUN_DIR/cdsr-sim.log" &
sim=$!
"$BIN/cdsr-sim-probe" --timeout "$(scaled 60)" > "$CDSR_RUN_DIR/stay.txt"
check "tour done without a consumer (window released on timeouts)" test "$(val state "$CDSR_RUN_DIR/stay.txt")" = 3
check "still heartbeating after the tour" "$BIN/cdsr-status" --wait cdsr-sim --timeout 3 --quiet
check "still running" kill -0 $sim
kill -TERM $sim; wait $sim
check "SIGTERM ends it with 0" test $? -eq 0

B=$CDSR_RUN_DIR/blocked.world
sed "s/^waypoint 1 3$/waypoint 1 3\nwaypoint 3 4.5/" "$W" > "$B"
msg=$("$BIN/cdsr-sim" --world "$B" 2>&1); rc=$?
echo "# $msg"
check "a tour through a desk exits 3" test $rc -eq 3
check "... naming the waypoint and the desk" grep -q "waypoint 3 (3.00, 4.50).*Desk3" <<<"$msg"

# --start-after (the launcher's start): no scan until every named service
# heartbeats, then the whole tour, no scan lost.
"$BIN/cdsr-sim" --world "$W" --speed max --exit-when-done --start-after cdsr-slam 2>> "$CDSR_RUN_DIR/cdsr-sim.log" &
sim=$!
"$BIN/cdsr-sim-probe" --timeout 3 > "$CDSR_RUN_DIR/before.txt"
check "--start-after cdsr-slam: no scan while cdsr-slam is not heard" test "$(val laser "$CDSR_RUN_DIR/before.txt")" = 0
"$BIN/cdsr-sim-probe" --timeout "$(scaled 60)" > "$CDSR_RUN_DIR/after.txt" &
probe=$!
sleep 0.3
"$BIN/cdsr-slam" 2>> "$CDSR_RUN_DIR/cdsr-slam.log" &
slam=$!
wait $probe
check "... the tour runs once its heartbeat is heard, no scan lost" \
  test "$(val state "$CDSR_RUN_DIR/after.txt")/$(val laser "$CDSR_RUN_DIR/after.txt")" = "3/$(val laser "$P1")"
wait $sim
check "... and exits 0 when done" test $? -eq 0
kill -TERM $slam; wait $slam
