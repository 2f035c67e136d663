#!/usr/bin/env bash
# End to end over the real bus: launch the four services on a classroom that
# the library was not taught, let the robot drive its whole tour, ask for
# FrontRegion with cdsr-query, and judge the answer against the room's
# annotations. Thresholds (mean over the three annotators): p >= 0.5 and
# r >= 0.5, against the paper's transferred .32/.49 for the front; measured
# here at the time of writing: p 0.74, r 0.90.
source "$(dirname "$0")/lib.sh"
trap finish EXIT
WORLD=$ROOT/data/worlds/classroom-rows16.world
LIB=$CDSR_RUN_DIR/library
QLOG=$CDSR_RUN_DIR/queries.jsonl

check "a library without the target room" "$BIN/cdsr-library" --quiet --out "$LIB" --exclude classroom-rows16 "$ROOT"/data/worlds/*.world
check "cdsr-launch start" "$ROOT/tools/cdsr-launch" start --world "$WORLD" --speed max --library "$LIB"
check "the tour finishes" "$BIN/cdsr-status" --wait-tour --timeout "$(scaled 120)" --quiet
sleep 1
answer=$("$BIN/cdsr-query" --json --timeout "$(scaled 10)" --log "$QLOG" FrontRegion); rc=$?
echo "# $answer"
check "cdsr-query FrontRegion answers ok (exit 0)" test "$rc" -eq 0
score=$("$BIN/cdsr-score" "$WORLD" FrontRegion <<<"$answer")
echo "$score" | sed 's/^/# /'
read -r p r < <(awk '$1 == "mean" { print $3, $5 }' <<<"$score")
check "precision ${p:-none} >= 0.5" awk -v v="${p:-0}" 'BEGIN { exit !(v >= 0.5) }'
check "recall ${r:-none} >= 0.5" awk -v v="${r:-0}" 'BEGIN { exit !(v >= 0.5) }'
check "the query log has the query and its result" grep -q '"region_type":"FrontRegion"' "$QLOG"
check "the answer came from a taught classroom" grep -q '"base_room":"classroom-' <<<"$answer"
