#!/usr/bin/env bash
# The skeleton's promise: four real processes come up on a real LCM bus,
# publish heartbeats that decode with the generated code, show up in
# `cdsr-launch status`, and `stop` leaves none of them running.
source "$(dirname "$0")/lib.sh"
trap finish EXIT
LOGDIR=$CDSR_RUN_DIR/bus
WORLD=$ROOT/data/worlds/classroom-rows16.world

check "cdsr-launch start brings the pipeline up" "$ROOT/tools/cdsr-launch" start --world "$WORLD" --log "$LOGDIR"
status=$("$ROOT/tools/cdsr-launch" status); echo "$status" | sed 's/^/# /'
for s in cdsr-sim cdsr-slam cdsr-qsr cdsr-sme; do
  check "status shows $s up" grep -Eq "^up +$s +pid" <<<"$status"
done
pids=$(cat "$CDSR_RUN_DIR"/cdsr-*.pid)
sleep 3
check "cdsr-launch stop" "$ROOT/tools/cdsr-launch" stop
left=""
for p in $pids; do kill -0 "$p" 2>/dev/null && left="$left $p"; done
check "no process of the pipeline is left (pids $(echo $pids))" test -z "$left"

log=$(ls "$LOGDIR"/*.lcmlog | head -1)
report=$("$BIN/cdsr-logcheck" "$log" --require CDSR_STATUS,LASER,ODOMETRY,POSE --require-status cdsr-sim,cdsr-slam,cdsr-qsr,cdsr-sme)
rc=$?
echo "$report" | sed 's/^/# /'
check "the log holds heartbeats of all four, and every event decodes" test "$rc" -eq 0
