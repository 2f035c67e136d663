#!/usr/bin/env bash
# cdsr-query's refusals and its timeout, on a private bus with no cdsr-sme
# (issue 18): a region type over 63 characters is bad usage at once (it used
# to wait for the timeout and blame cdsr-sme); --json on a timeout prints a
# JSON error object (it printed nothing).
source "$(dirname "$0")/lib.sh"
trap finish EXIT
long=$(printf 'A%.0s' $(seq 64))
t0=$(date +%s%N)
out=$("$BIN/cdsr-query" --no-log --timeout 5 "$long" 2>&1); rc=$?
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
check "a 64-character region type: exit 2 ($rc) in under 1 s ($ms ms)" test "$rc" = 2 -a "$ms" -lt 1000
check "... saying how long and the bound" grep -q "is 64 characters; at most 63" <<<"$out"
out=$("$BIN/cdsr-query" --no-log --timeout 5 --base "$long" FrontRegion 2>&1); rc=$?
check "a 64-character --base: exit 2" test "$rc" = 2
out=$("$BIN/cdsr-query" --no-log --timeout 0.3 "${long:1}" 2>&1); rc=$?
check "63 characters are asked (no cdsr-sme: exit 3)" test "$rc" = 3
out=$("$BIN/cdsr-query" --no-log --json --timeout 0.3 FrontRegion 2>/dev/null); rc=$?
echo "# $out"
check "--json timeout: exit 3" test "$rc" = 3
check "--json timeout: one JSON object, status timeout" python3 -c '
import json, sys
o = json.loads(sys.argv[1])
assert o["status"] is None and o["status_name"] == "timeout" and o["region_type"] == "FrontRegion", o
assert "no answer within 0.3 s" in o["message"], o' "$out"
