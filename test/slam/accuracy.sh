#!/usr/bin/env bash
# The issue's accuracy targets with the default noise, measured by
# cdsr-slam-eval --run (sim and SLAM libraries in one process) on the two
# largest rooms with two seeds, and one more run named below: ATE <= 0.05 m,
# map endpoint error <= 0.05 m, object error <= 0.10 m, every object the
# recogniser reported placed; and raw odometry far worse, so the figures
# say something.
source "$(dirname "$0")/../integration/lib.sh"
trap finish EXIT
val() { sed -n "s/^$1 \([^ ]*\).*/\1/p" "$2"; }
below() { awk -v v="$1" -v t="$2" 'BEGIN { exit !(v != "" && v <= t) }'; }
# lab-computers seed 3: its bookshelf stands 0.15 m behind the cupboard
# beside it, and a far look took the shelf's face in as the cupboard's line
# (0.06 m endpoint error before extent_max_offset).
for run in classroom-islands24:1 classroom-islands24:2 classroom-hall40:1 classroom-hall40:2 lab-computers:3; do
  world=${run%:*} seed=${run#*:}
  {
    E=$CDSR_RUN_DIR/$world-$seed.txt
    "$BIN/cdsr-slam-eval" --run --seed $seed --world "$ROOT/data/worlds/$world.world" > "$E"
    check "$world seed $seed: cdsr-slam-eval --run" test $? = 0
    sed 's/^/# /' "$E"
    n=$(grep -c '^object ' "$ROOT/data/worlds/$world.world")
    seen=$(sed -n 's/^slam_eval_objects_detected \([0-9]*\) of.*/\1/p' "$E")
    check "$world seed $seed: ATE $(val slam_eval_ate_m "$E") m <= 0.05" below "$(val slam_eval_ate_m "$E")" 0.05
    check "$world seed $seed: map endpoint RMS $(val slam_eval_map_endpoint_rms_m "$E") m <= 0.05" \
      below "$(val slam_eval_map_endpoint_rms_m "$E")" 0.05
    check "$world seed $seed: object RMS $(val slam_eval_object_rms_m "$E") m <= 0.10" \
      below "$(val slam_eval_object_rms_m "$E")" 0.10
    # (hall40's tour never shows the recogniser Desk13 and Chair14.)
    check "$world seed $seed: every object the recogniser reported ($seen of $n) placed" \
      grep -q "^slam_eval_objects $seen of $n" "$E"
    check "$world seed $seed: the recogniser reported at least 95% of the objects" \
      awk -v a="$seen" -v b="$n" 'BEGIN { exit !(a >= 0.95 * b) }'
    check "$world seed $seed: odometry alone is worse than 0.2 m" \
      awk -v v="$(val odometry_eval_ate_m "$E")" 'BEGIN { exit !(v > 0.2) }'
  }
done
# Issue 17's cluttered room: hall40's 40 desks and 80 chairs with the range
# noise at 3 cm, 5% of the beams dropped and 3x the odometry noise, recorded
# as a dataset (--write-scans) and replayed: MRPT icp-slam (LM) had 0.0731 m
# ATE on these files (tools/mrpt/icp-slam-compare.sh, 2026-12-24), cdsr-slam
# 0.0060 m in the run and 0.0063 m replayed.
C=$CDSR_RUN_DIR/hall40-cluttered
"$BIN/cdsr-slam-eval" --run --world "$ROOT/data/worlds/classroom-hall40.world" --laser-sigma 0.03 \
  --laser-dropout 0.05 --odom-noise 3 --write-scans "$C" > "$C.eval.txt"
check "cluttered hall40: cdsr-slam-eval --run --write-scans" test $? = 0
check "cluttered hall40: ATE $(val slam_eval_ate_m "$C.eval.txt") m below icp-slam's 0.0731" \
  below "$(val slam_eval_ate_m "$C.eval.txt")" 0.0731
check "cluttered hall40: the recording has a line per scan and a true pose per scan" \
  test "$(grep -vc '^#' "$C.scans.txt")" = "$(grep -vc '^#' "$C.gt.txt")"
"$BIN/cdsr-slam-replay" "$C.scans.txt" --gt "$C.gt.txt" > "$C.replay.txt"
check "cluttered hall40: the recording replays, ATE $(val slam_ate_m "$C.replay.txt") m below 0.0731" \
  below "$(val slam_ate_m "$C.replay.txt")" 0.0731
rm -f "$C.scans.txt"
"$BIN/cdsr-slam-eval" --world "$ROOT/data/worlds/classroom-hall40.world" --write-scans "$C" x.log 2>/dev/null
check "--write-scans without --run exits 2" test $? = 2
"$BIN/cdsr-slam-eval" --run --world "$ROOT/data/worlds/classroom-u12.world" --set no_such_param=1 2>/dev/null
check "an unknown --set exits 2" test $? = 2
"$BIN/cdsr-slam-eval" --run 2>/dev/null
check "--run without --world exits 2" test $? = 2
