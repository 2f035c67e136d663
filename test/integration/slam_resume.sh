#!/usr/bin/env bash
# cdsr-slam killed -9 mid-tour resumes from its checkpoint (issue 18): the
# supervisor restarts it, it replays its journal, and the answer after the
# tour equals an uninterrupted run's within the SLAM's tolerance: the same
# taught room answers, and the outlines of the two FrontRegion answers are
# within 0.25 m of each other (the scans sent while it was down are lost:
# the simulator waits for them up to --ack-timeout, 4 s here). An answer
# that combines bases is outlined on a raster, so a small change can add
# or drop a corner of its staircase: outlines are compared, not corners.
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
check "the outline within 0.25 m of the uninterrupted run's" python3 -c '
import json, sys, math
a, b = (json.loads(x)["polygon"] for x in sys.argv[1:3])
def points(poly):  # the outline every 5 cm, corners included
    for p, q in zip(poly, poly[1:] + poly[:1]):
        n = max(1, int(math.dist(p, q) / 0.05))
        for k in range(n):
            yield (p[0] + (q[0] - p[0]) * k / n, p[1] + (q[1] - p[1]) * k / n)
def to_outline(x, poly):
    best = math.inf
    for p, q in zip(poly, poly[1:] + poly[:1]):
        dx, dy = q[0] - p[0], q[1] - p[1]
        L = dx * dx + dy * dy
        t = 0 if L == 0 else max(0, min(1, ((x[0] - p[0]) * dx + (x[1] - p[1]) * dy) / L))
        best = min(best, math.dist(x, (p[0] + t * dx, p[1] + t * dy)))
    return best
d = max(max(to_outline(x, b) for x in points(a)), max(to_outline(x, a) for x in points(b)))
print("# largest distance between the outlines %.3f m (%d and %d corners)" % (d, len(a), len(b)))
assert d <= 0.25, d' "$a" "$b"
