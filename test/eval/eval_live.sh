#!/usr/bin/env bash
# The scoreboard measures what a user gets (issue 13). For each room (three
# by default), the pipeline is started exactly as the README says,
#   tools/cdsr-launch start --world W --speed max
# (plus --library: the shipped library without the room, so that the room is
# one cdsr has never seen, as the evaluation leaves it out as a base), and
# nothing else: no --no-autostart, no --world for cdsr-qsr. After the tour:
#   - the last QSR_CASE cdsr-qsr published equals the target case cdsr-eval
#     --source pipeline builds in process for the same room and seed (the
#     same facts, strengths and anchor points: the same map, and nothing of
#     the world file in either);
#   - cdsr-query answers, for every region type the room is annotated with,
#     the base of cdsr-eval's chosen column and the polygon (its area) of its
#     combined column (the bases' answers combined, as cdsr-sme answers).
# CDSR_EVAL_LIVE_ROOMS overrides the rooms (names in data/worlds).
source "$(dirname "$0")/../integration/lib.sh"
trap finish EXIT
cd "$ROOT"
export CDSR_TYPES=$ROOT/data/types.txt
ROOMS=${CDSR_EVAL_LIVE_ROOMS:-classroom-seminar6 meeting-board studio-ell}
D=$CDSR_RUN_DIR

cat > "$D/answer.py" <<'PY'
# answer.py EVAL_CSV ROOM TYPE QUERY_JSON: the query's base and polygon area
# against the evaluation's combined row (which names the chosen base).
import csv, json, sys
rows = [r for r in csv.DictReader(open(sys.argv[1]))
        if r["room"] == sys.argv[2] and r["region_type"] == sys.argv[3] and r["kind"] == "combined"]
q = json.load(open(sys.argv[4]))
def area(pts):
    return abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]))) / 2
poly = q.get("polygon") or []
pts = [(p["x"], p["y"]) if isinstance(p, dict) else (p[0], p[1]) for p in poly]
qa = area(pts) if len(pts) >= 3 else 0.0
ea = float(rows[0]["found_area"]) if rows else -1
eb = rows[0]["base"] if rows else "?"
print("eval %s %.6f, query %s %.6f" % (eb, ea, q.get("base_room", q.get("base", "")), qa))
# the query prints its vertices to 1e-6 m
print("status %s, %.0f ms" % (q.get("status_name"), q.get("elapsed_us", 0) / 1000))
ok = rows and q.get("status") == 0 and eb == q.get("base_room") and abs(ea - qa) <= 1e-4 * max(1.0, ea)
sys.exit(0 if ok else 1)
PY

for ROOM in $ROOMS; do
  W=data/worlds/$ROOM.world
  name=$(sed -n 's/^room //p' "$W")
  R=$D/$ROOM
  mkdir -p "$R/lib" "$R/targets"
  for c in data/library/*.case; do [ "$(basename "$c" .case)" = "$name" ] || cp "$c" "$R/lib/"; done
  cp "$W" "$R/targets/"
  export CDSR_RUN_DIR=$R/run
  "$ROOT/tools/cdsr-launch" start --world "$ROOT/$W" --speed max --library "$R/lib" > "$R/launch.txt" 2>&1
  check "$ROOM: the pipeline comes up as the README starts it" test $? = 0
  t0=$(date +%s)
  "$BIN/cdsr-eval-grab-case" --no-start --out "$R/bus.case" --timeout 600 --settle 3 > "$R/grab.txt"
  check "$ROOM: a final QSR_CASE arrives after the tour ($(( $(date +%s) - t0 )) s)" test $? = 0
  types=$(sed -n 's/^annotation \([A-Za-z]*\) .*/\1/p' "$W" | uniq)
  for t in $types; do
    "$BIN/cdsr-query" "$t" --json --timeout 600 --no-log > "$R/q-$t.json" 2> "$R/q-$t.err"
  done
  if grep -q "releasing the window" "$R/run/cdsr-sim.log"; then
    echo "# $ROOM: cdsr-sim released its window (a scan went unacknowledged):"; grep "releasing" "$R/run/cdsr-sim.log" | sed 's/^/#   /'
  fi
  "$ROOT/tools/cdsr-launch" stop > /dev/null 2>&1
  export CDSR_RUN_DIR=$D
  "$BIN/cdsr-eval" --source pipeline --targets "$R/targets" --library "$R/lib" --case-out "$R/cases" \
    --csv "$R/eval.csv" --quiet > "$R/eval.txt" 2> "$R/eval.err"
  check "$ROOM: cdsr-eval --source pipeline runs on it" test -s "$R/cases/$name.case"
  python3 test/eval/case_diff.py "$R/cases/$name.case" "$R/bus.case" > "$R/cmp.txt"
  rc=$?
  sed 's/^/# /' "$R/cmp.txt"
  check "$ROOM: the evaluation's target case is the QSR_CASE cdsr-qsr published" test $rc = 0
  for t in $types; do
    python3 "$D/answer.py" "$R/eval.csv" "$name" "$t" "$R/q-$t.json" > "$R/a-$t.txt" 2>&1
    rc=$?
    check "$ROOM $t: cdsr-query answers ok (not cut by the budget) the evaluation's chosen base and combined polygon ($(tr '\n' ' ' < "$R/a-$t.txt"))" test $rc = 0
  done
done
