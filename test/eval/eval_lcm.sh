#!/usr/bin/env bash
# The evaluation's in-process pipeline (sim -> SLAM -> QSR as libraries) must
# build the case the LCM processes build: one room's tour through cdsr-sim,
# cdsr-slam and cdsr-qsr (without --world, as a user runs it: the target
# case is perception only) on a private bus; the last QSR_CASE after the tour against
# cdsr-eval --source pipeline --case-out for the same room and seed, with the
# tour cut at that case's utime (--tour-until-us); then the final in-process
# case (the one the evaluation scores) against it: cdsr-slam flushes its map
# when the data stops, so the last QSR_CASE describes the whole tour.
source "$(dirname "$0")/../integration/lib.sh"
trap finish EXIT
cd "$ROOT"
export CDSR_TYPES=$ROOT/data/types.txt
ROOM=${CDSR_EVAL_LCM_ROOM:-classroom-seminar6}
W=data/worlds/$ROOM.world
if [ ! -f "$W" ]; then W=$(ls data/worlds/*.world | head -1); ROOM=$(basename "$W" .world); fi
D=$CDSR_RUN_DIR
mkdir -p "$D/worlds"
cp "$W" "$D/worlds/"

CDSR_SIM_ARGS="--no-autostart" "$ROOT/tools/cdsr-launch" start --world "$ROOT/$W" --speed max > "$D/launch.txt" 2>&1
check "the pipeline comes up" test $? = 0
"$BIN/cdsr-eval-grab-case" --out "$D/bus.case" --timeout 150 --settle 3 > "$D/grab.txt"
check "a final QSR_CASE arrives after the tour" test $? = 0
sed 's/^/# /' "$D/grab.txt"
"$ROOT/tools/cdsr-launch" stop > /dev/null 2>&1
utime=$(sed -n 's/^utime //p' "$D/grab.txt")
name=$(sed -n 's/^room //p' "$W")
"$BIN/cdsr-eval" --source pipeline --worlds "$D/worlds" --case-out "$D/cut" --tour-until-us "${utime:-1}" --quiet \
  > "$D/eval-cut.txt" 2> "$D/eval-cut.err"
check "cdsr-eval builds the case in process up to sim time $utime us" test -s "$D/cut/$name.case"
"$BIN/cdsr-eval" --source pipeline --worlds "$D/worlds" --case-out "$D/final" --quiet > "$D/eval.txt" 2> "$D/eval.err"
check "cdsr-eval builds the case of the whole tour" test -s "$D/final/$name.case"

python3 test/eval/case_diff.py "$D/cut/$name.case" "$D/bus.case" > "$D/cmp.txt"
sed 's/^/# /' "$D/cmp.txt" | grep -v '^# # ' ; grep '^# ' "$D/cmp.txt"
val() { sed -n "s/^$1 //p" "$D/cmp.txt"; }
check "the same facts in process and over the bus" test "$(val only_a)/$(val only_b)" = "0/0"
check "the same strengths (within 1e-9)" python3 -c "assert float('$(val max_strength_diff)') <= 1e-9"
check "the same anchor points (within 1e-9 m)" python3 -c "assert $(val anchors_missing) == 0 and float('$(val max_anchor_diff)') <= 1e-9"
python3 test/eval/case_diff.py "$D/final/$name.case" "$D/bus.case" > "$D/final.txt"
echo "# the tour ends at $(sed -n 's/.*tour done: \(.*\) of sim time/\1/p' "$D/cdsr-sim.log"); the last MAP cdsr-slam published is at $utime us"
fval() { sed -n "s/^$1 //p" "$D/final.txt"; }
check "the whole tour's case in process equals the last QSR_CASE (strengths $(fval max_strength_diff), anchors $(fval max_anchor_diff) m)" \
  python3 -c "assert '$(fval only_a)/$(fval only_b)' == '0/0' and float('$(fval max_strength_diff)') <= 1e-9 and $(fval anchors_missing) == 0 and float('$(fval max_anchor_diff)') <= 1e-9"
