#!/usr/bin/env bash
# cdsr-slam on a real bus: bad messages (a LASER shorter than it declares, a
# NaN ODOMETRY, an empty LASER) are dropped and counted and the process goes
# on; then a simulated tour at --speed max (paced by POSE): one POSE per
# scan, a MAP with walls and every object, and the accuracy cdsr-slam-eval
# measures from the log.
source "$(dirname "$0")/../integration/lib.sh"
trap 'kill $slam $logger 2>/dev/null; wait $slam $logger 2>/dev/null; finish' EXIT
WORLD=$ROOT/data/worlds/classroom-u12.world
val() { sed -n "s/^$1 \([^ ]*\).*/\1/p" "$2"; }

"$BIN/cdsr-slam" 2> "$CDSR_RUN_DIR/cdsr-slam.log" &
slam=$!
"$BIN/cdsr-status" --wait cdsr-slam --timeout 10 --quiet
check "cdsr-slam heartbeats" test $? = 0
"$BIN/cdsr-slam-probe" --timeout 10 > "$CDSR_RUN_DIR/probe.txt"
check "after the bad messages a good scan is acknowledged on POSE" test $? = 0
S=$CDSR_RUN_DIR/status.txt
sleep 1.2
"$BIN/cdsr-status" --seconds 1.5 > "$S"
sed 's/^/# /' "$S"
check "the three bad messages were counted as invalid" \
  bash -c "grep '^cdsr-slam ' '$S' | grep -q ' invalid 3 '"
check "cdsr-slam is still running" kill -0 $slam
kill $slam; wait $slam 2>/dev/null

LOG=$CDSR_RUN_DIR/tour.lcmlog
"$BIN/cdsr-slam" 2> "$CDSR_RUN_DIR/cdsr-slam-tour.log" &
slam=$!
lcm-logger --lcm-url="$LCM_DEFAULT_URL" -f "$LOG" > /dev/null 2>&1 &
logger=$!
sleep 0.5
"$BIN/cdsr-sim" --world "$WORLD" --speed max --exit-when-done 2> "$CDSR_RUN_DIR/cdsr-sim.log"
check "the tour ran to its end" test $? = 0
sleep 0.5
kill -INT $logger; wait $logger 2>/dev/null
E=$CDSR_RUN_DIR/eval.txt
"$BIN/cdsr-slam-eval" "$LOG" --world "$WORLD" > "$E"
check "cdsr-slam-eval read the log" test $? = 0
sed 's/^/# /' "$E"
kill -INT $slam; wait $slam 2>/dev/null
scans=$(sed -n 's/.*tour done: \([0-9]*\) scans.*/\1/p' "$CDSR_RUN_DIR/cdsr-sim.log")
# cdsr-slam counts the scans it folded in; lcm-logger, a third process on a
# loaded 2-core machine at --speed max, misses some messages (0.1% to 1.8%
# seen), so the log only has to hold 90% of the POSEs for the accuracy
# checks below (the acknowledgement pacing itself is tested in
# test/sim/sim_bus.sh).
slam_scans=$(sed -n 's/.*stopped: \([0-9]*\) scans.*/\1/p' "$CDSR_RUN_DIR/cdsr-slam-tour.log")
check "cdsr-slam folded in every scan ($slam_scans of $scans)" test "$slam_scans" = "$scans"
check "the log holds a POSE for at least 90% of the scans ($(val slam_eval_poses "$E") of $scans)" \
  awk -v n="$(val slam_eval_poses "$E")" -v m="$scans" 'BEGIN { exit !(n >= 0.90 * m && n <= m) }'

check "ATE below 0.05 m" awk -v v="$(val slam_eval_ate_m "$E")" 'BEGIN { exit !(v < 0.05) }'
check "the MAP has the room's walls (at least 4 segments)" test "$(val slam_eval_map_segments "$E")" -ge 4
check "map segment ends within 0.1 m RMS of the true walls" \
  awk -v v="$(val slam_eval_map_endpoint_rms_m "$E")" 'BEGIN { exit !(v < 0.1) }'
check "every object placed" bash -c "grep -q '^slam_eval_objects 31 of 31' '$E'"
check "objects within 0.1 m RMS" awk -v v="$(val slam_eval_object_rms_m "$E")" 'BEGIN { exit !(v < 0.1) }'
check "--help exits 0" bash -c "\"$BIN/cdsr-slam\" --help > /dev/null"
"$BIN/cdsr-slam" --set no_such_param=1 2>/dev/null
check "an unknown parameter exits 2" test $? = 2
