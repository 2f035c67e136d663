#!/usr/bin/env bash
# Issue 18 D1 over the real bus: crafted messages (the 84-byte huge and
# negative array counts, huge string lengths), truncated ones and random
# ones, on every channel each real process receives. Each must keep
# running, still answer, and count in its CDSR_STATUS heartbeat exactly as
# many invalid messages as were sent to it. Then issue 23 item 10: 1,000
# truncated MAPs to a cdsr-qsr do not grow its memory.
source "$(dirname "$0")/lib.sh"
trap 'kill $qpid $stpid $qsr 2>/dev/null; finish' EXIT
qpid= stpid= qsr=
WORLD=$ROOT/data/worlds/classroom-rows16.world
SEND=$BIN/cdsr-wire-send

# The heartbeats heard in 2.5 s; `field NAME KEY` reads one counter of them.
snapshot() { status=$("$BIN/cdsr-status" --seconds 2.5 2>/dev/null); }
field() {
  # The first KEY: the counters come before an "error: ..." text.
  awk -v s="$1" -v k="$2" '$1 == s { v = ""; for (i = 2; i < NF && v == ""; i++) if ($i == k) v = $(i + 1) }
                           END { print v }' <<<"$status"
}
count() { local v; v=$(field "$1" "$2"); echo "${v:-0}"; } # 0 when not heard

check "cdsr-launch start" "$ROOT/tools/cdsr-launch" start --world "$WORLD"
declare -A receives=([cdsr-sim]="SIM_CMD" [cdsr-slam]="LASER ODOMETRY DETECTIONS" [cdsr-qsr]="MAP"
                     [cdsr-sme]="QSR_CASE REGION_QUERY REGION_TEACH")
services="cdsr-sim cdsr-slam cdsr-qsr cdsr-sme"
declare -A before lost sent busy
snapshot
for s in $services; do before[$s]=$(field "$s" invalid); lost[$s]=$(field "$s" dropped); sent[$s]=0; done
echo "$status" | sed 's/^/# before: /'

# Each run sends other random messages; the seed printed reproduces a run.
seed=${CDSR_WIRE_SEED:-$RANDOM}
echo "# seed $seed (CDSR_WIRE_SEED=$seed repeats this run's messages)"
# send SERVICE CHANNEL KIND COUNT: adds what was sent to SERVICE's tally.
send() {
  local n rc
  seed=$((seed + 1))
  n=$("$SEND" "$2" "$3" "$4" --seed "$seed" 2>> "$CDSR_RUN_DIR/send.err"); rc=$?
  [ "$rc" -eq 3 ] && return 0 # the type has no count or string
  [ "$rc" -eq 0 ] || not_ok "cdsr-wire-send $2 $3 $4 (exit $rc, sent ${n:-0})"
  sent[$1]=$((${sent[$1]} + ${n:-0}))
}
for s in $services; do
  for ch in ${receives[$s]}; do
    for kind in huge-count negative-count huge-string; do send "$s" "$ch" "$kind" 5; done
    send "$s" "$ch" truncated 20
    send "$s" "$ch" random 40
  done
done
sleep 1.5
snapshot
echo "$status" | sed 's/^/# after: /'
# A service whose heartbeat is not heard reads as "none", and fails.
for s in $services; do
  got=$(field "$s" invalid)
  check "$s counted ${got:-none} invalid, ${before[$s]} before and ${sent[$s]} sent on ${receives[$s]}" \
    test "${got:-none}" = "$((${before[$s]:-0} + ${sent[$s]}))"
  # An invalid message's sequence number (MAP) says nothing of losses:
  # counted as one, a garbage number once wrapped the counter negative and
  # every later heartbeat was dropped as invalid.
  check "... and no message lost (dropped ${lost[$s]} -> $(field "$s" dropped))" \
    test "$(field "$s" dropped)" = "${lost[$s]:-0}"
  check "$s is still running" kill -0 "$(cat "$CDSR_RUN_DIR/$s.pid")"
  busy[$s]=$(( $(count "$s" in) + $(count "$s" out) ))
done
check "cdsr-qsr logged the first bad MAP by its field" \
  grep -q "invalid message on MAP: segments count 2147483647 > MAX_SEGMENTS 4096" "$CDSR_RUN_DIR/cdsr-qsr.log"
check "cdsr-slam logged the first bad LASER by its field" \
  grep -q "invalid message on LASER: ranges count 2147483647 > MAX_RANGES 4096" "$CDSR_RUN_DIR/cdsr-slam.log"

# Still answering: the pipeline goes on moving messages, and a REGION_QUERY
# gets its REGION_RESULT (exit 0 ok or 1 an error status; 3 is no answer).
"$BIN/cdsr-query" --timeout "$(scaled 10)" --no-log FrontRegion > /dev/null 2>&1; rc=$?
check "cdsr-sme still answers a REGION_QUERY (exit $rc)" test "$rc" -le 1
sleep 2
snapshot
for s in $services; do
  now=$(( $(count "$s" in) + $(count "$s" out) ))
  check "$s still handles messages (in+out ${busy[$s]} -> $now)" test "$now" -gt "${busy[$s]}"
done

# cdsr-status itself, on CDSR_STATUS: its heartbeat, named apart so that
# another cdsr-status lists it, carries its count.
"$BIN/cdsr-status" --name cdsr-status-victim --seconds 8 > /dev/null 2> "$CDSR_RUN_DIR/status-victim.log" & stpid=$!
sleep 2
n=0
for kind in huge-count negative-count huge-string truncated random; do
  k=$("$SEND" CDSR_STATUS "$kind" 10 --seed "$RANDOM" 2>> "$CDSR_RUN_DIR/send.err")
  n=$((n + ${k:-0})) # status_t has no array count: 0 of those
done
sleep 1.5
snapshot
check "cdsr-status counted the $n bad CDSR_STATUS: invalid $(field cdsr-status-victim invalid)" \
  test "$n" -gt 0 -a "$(field cdsr-status-victim invalid)" = "$n"
wait "$stpid"; rc=$?; stpid=
check "and it ran to its end (exit $rc)" test "$rc" -eq 0

# A cdsr-query waiting for its answer, on REGION_RESULT: cdsr-sme is held
# stopped while the bad results arrive, then lets the real one through.
sme=$(cat "$CDSR_RUN_DIR/cdsr-sme.pid")
kill -STOP "$sme"
"$BIN/cdsr-query" --timeout "$(scaled 30)" --no-log FrontRegion > "$CDSR_RUN_DIR/query.out" 2> "$CDSR_RUN_DIR/query.err" & qpid=$!
sleep 1
for kind in huge-count negative-count huge-string truncated random; do "$SEND" REGION_RESULT "$kind" 10 > /dev/null; done
check "cdsr-query survives bad REGION_RESULTs while it waits" kill -0 "$qpid"
kill -CONT "$sme"
wait "$qpid"; rc=$?; qpid=
check "then it prints cdsr-sme's answer (exit $rc)" test "$rc" -le 1
check "and it said it dropped an invalid REGION_RESULT" grep -q "dropped an invalid REGION_RESULT" "$CDSR_RUN_DIR/query.err"
check "cdsr-launch stop" "$ROOT/tools/cdsr-launch" stop

# Issue 23 item 10: truncated MAPs leaked what the generated decoder had
# allocated. A cdsr-qsr of its own gets 1,000 after a warm-up of 200; its
# resident memory must not grow with them. (valgrind cannot run cdsr-qsr:
# CGAL's start-up check of the rounding mode fails under it; the unit test
# test-wire measures the same path's heap exactly.)
# Under AddressSanitizer its quarantine keeps freed blocks on purpose:
# off for this process, so that its resident memory means what it does unsanitized.
ASAN_OPTIONS="${ASAN_OPTIONS:-}:quarantine_size_mb=0" "$BIN/cdsr-qsr" 2> "$CDSR_RUN_DIR/qsr-alone.log" & qsr=$!
check "a cdsr-qsr alone comes up" "$BIN/cdsr-status" --wait cdsr-qsr --timeout "$(scaled 20)" --quiet
"$SEND" MAP truncated 200 > /dev/null
sleep 1.5; snapshot; rss0=$(field cdsr-qsr rss)
"$SEND" MAP truncated 1000 > /dev/null
sleep 1.5; snapshot; rss1=$(field cdsr-qsr rss)
check "it counted the 1200 truncated MAPs invalid ($(field cdsr-qsr invalid))" test "$(field cdsr-qsr invalid)" = 1200
check "its resident memory grew by less than 64 kB with 1,000 of them (${rss0:-?} -> ${rss1:-?} kB)" \
  test "$(( ${rss1:-999999} - ${rss0:-0} ))" -lt 64
kill -TERM "$qsr"; wait "$qsr"; qsr=
