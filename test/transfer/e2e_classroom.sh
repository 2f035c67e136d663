#!/usr/bin/env bash
# End to end over a real bus: a library of every room but classroom-rows16,
# the pipeline (sim -> SLAM -> QSR -> SME) launched on classroom-rows16, its
# tour driven at full speed, then `cdsr-query FrontRegion` against the map
# the robot built. The answer must overlap the annotators' front with mean
# precision and recall of at least 0.5 each (a whole-room answer has p about
# .17; on the truth map this transfer scores p .76 r .93), and the query
# must be in the query log.
set -u
BIN=${BIN:-build/bin}
root=$(cd "$(dirname "$0")/../.." && pwd)
world=$root/data/worlds/classroom-rows16.world
room=$(basename "$world" .world)
tmp=$(mktemp -d /tmp/cdsr-e2e-XXXXXX)
export CDSR_BIN=$BIN CDSR_RUN_DIR=$tmp/run
export LCM_DEFAULT_URL="udpm://239.255.76.67:$((20000 + (4 * $$) % 20000))?ttl=0&recv_buf_size=4194304" # test/integration/lib.sh says why
fails=0
# Time limits scale under a sanitizer, as in test/integration/lib.sh.
scaled() { awk -v s="$1" -v f="${CDSR_TIME_FACTOR:-1}" 'BEGIN { print s * f }'; }
export CDSR_START_TIMEOUT=${CDSR_START_TIMEOUT:-$(scaled 15)}
ok() { echo "ok - $*"; }
bad() { echo "not ok - $*"; fails=$((fails + 1)); }
cleanup() { "$root/tools/cdsr-launch" stop >/dev/null 2>&1; rm -rf "$tmp"; }
trap cleanup EXIT

if "$BIN/cdsr-library" --quiet --out "$tmp/library" --exclude "$room" "$root"/data/worlds/*.world &&
   [ ! -e "$tmp/library/$room.case" ]; then
  ok "library of $(ls "$tmp/library" | wc -l) rooms without $room"
else
  bad "library without $room"
fi
if "$root/tools/cdsr-launch" start --world "$world" --speed max --library "$tmp/library" >/dev/null; then
  ok "pipeline up"
else
  bad "pipeline up"; exit 1
fi
if "$BIN/cdsr-status" --wait-tour --timeout "$(scaled 100)" >/dev/null 2>&1; then ok "tour driven"; else bad "tour driven"; fi

answer=$tmp/front.json
rc=1
for _ in $(seq 20); do
  rc=0
  "$BIN/cdsr-query" --json --timeout "$(scaled 5)" --log "$tmp/queries.jsonl" FrontRegion >"$answer" || rc=$?
  # No QSR_CASE yet (status 1): the last map is on its way.
  if [ "$rc" = 1 ] && grep -q '"status":1,' "$answer"; then sleep 0.5; continue; fi
  break
done
if [ "$rc" = 0 ]; then ok "FrontRegion answered ($(sed -n 's/.*"base_room":"\([^"]*\)".*/\1/p' "$answer"))"; else bad "FrontRegion answered: $(cat "$answer")"; fi

mean=$("$BIN/cdsr-score" "$world" FrontRegion <"$answer" | awk '$1 == "mean" { print $3, $5 }')
read -r p r <<<"${mean:-0 0}"
if awk -v p="$p" -v r="$r" 'BEGIN { exit !(p >= 0.5 && r >= 0.5) }'; then
  ok "overlaps the annotators' front: mean p $p r $r (>= 0.5 each)"
else
  bad "overlaps the annotators' front: mean p $p r $r (need >= 0.5 each)"
fi
if grep -q '"region_type":"FrontRegion".*"outcome":"answered"' "$tmp/queries.jsonl" 2>/dev/null; then
  ok "query log line written"
else
  bad "query log line written"
fi
[ "$fails" = 0 ]
