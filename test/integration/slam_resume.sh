#!/usr/bin/env bash
# cdsr-slam killed -9 mid-tour resumes from its checkpoint (issue 18): the
# supervisor restarts it, it replays its journal, and the answer after the
# tour equals an uninterrupted run's within the SLAM's tolerance: the same
# taught room answers, and every corner of FrontRegion is within 0.25 m
# (the scans sent while it was down are lost: the simulator waits for
# them up to --ack-timeout, 4 s here).
source "$(dirname "$0")/lib.sh"
trap finish EXIT
L=$ROOT/tools/cdsr-launch
WORLD=$ROOT/data/worlds/classroom-rows16.world
export CDSR_SME_ARGS="--exclude-base classroom-rows16" CDSR_SIM_ARGS="--ack-timeout 4000"

# in_count NAME: the 'in' counter of NAME's heartbeat.
in_count() {
  "$BIN/cdsr-status" --seconds 1.2 2>/dev/null |
    awk -v n="$1" '$1 == n { for (i = 2; i < NF; i++) if ($i == "in") { print $(i + 1); exit } }'
}

# tour [kill]: one tour at full speed, cdsr-slam killed at about a third
# when asked; prints the FrontRegion answer as JSON.
tour() {
  "$L" start --world "$WORLD" --speed max >/dev/null 2>&1 || { echo "start failed" >&2; return 1; }
  if [ "${1:-}" = kill ]; then
    for _ in $(seq 120); do [ "$(in_count cdsr-slam)" -gt 3000 ] 2>/dev/null && break; done
    kill -9 "$(cat "$CDSR_RUN_DIR/cdsr-slam.pid")"
  fi
  "$BIN/cdsr-status" --wait-tour --timeout "$(scaled 240)" --quiet
  sleep 2
  "$BIN/cdsr-query" --no-log --json --timeout "$(scaled 10)" FrontRegion
  "$L" stop >/dev/null 2>&1
}

a=$(tour); echo "# uninterrupted: $a"
cp "$CDSR_RUN_DIR/cdsr-slam.log" "$CDSR_RUN_DIR/uninterrupted-slam.log"
b=$(tour kill); echo "# killed and resumed: $b"
check "cdsr-slam was restarted" grep -q "supervisor: restart 1 of cdsr-slam" "$CDSR_RUN_DIR/cdsr-slam.log"
check "... and resumed from its checkpoint" grep -q "resumed from .*: [1-9][0-9]* scans" "$CDSR_RUN_DIR/cdsr-slam.log"
grep "resumed from" "$CDSR_RUN_DIR/cdsr-slam.log" | sed 's/^/# /'
check "both runs answer ok" test -n "$(grep '"status":0,' <<<"$a")" -a -n "$(grep '"status":0,' <<<"$b")"
check "the same taught room answers" test "$(grep -o '"base_room":"[^"]*"' <<<"$a")" = "$(grep -o '"base_room":"[^"]*"' <<<"$b")"
check "every corner within 0.25 m of the uninterrupted run's" python3 -c '
import json, sys, math
a, b = (json.loads(x)["polygon"] for x in sys.argv[1:3])
assert len(a) == len(b), (a, b)
d = max(math.dist(p, q) for p, q in zip(a, b))
print("# largest corner difference %.3f m" % d)
assert d <= 0.25, d' "$a" "$b"
