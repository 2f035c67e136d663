#!/usr/bin/env bash
# cdsr-match from the command line: text and JSON output, constraints,
# errors and exit codes. No bus.
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BIN=${BIN:-$ROOT/build/bin}
case $BIN in /*) ;; *) BIN=$ROOT/$BIN ;; esac
M=$BIN/cdsr-match
T=$(mktemp -d /tmp/cdsr-match.XXXXXX)
trap 'rm -rf "$T"' EXIT
FAILED=0
ok() { echo "ok - $*"; }
not_ok() { echo "not ok - $*"; FAILED=1; }
check() { local what=$1; shift; if "$@"; then ok "$what"; else not_ok "$what"; fi; }

cat > "$T/base.case" <<'CASE'
; the paper's Figure 3
(group Desk1 Desk2)
(xMinusYZero Desk1 Desk2)
(xMinusYZero Desk3 Desk4)
(regionType CDSR1 FrontRegion)
(boundarySegment CDSR1 (XMaxYMostFn Desk1) (XMinYMostFn Desk2))
(touches Desk3 Desk4)
CASE
cat > "$T/target.case" <<'CASE'
(group Desk11 Desk12)
(xMinusYZero Desk11 Desk12)
(regionType CDSR2 FrontRegion)
CASE
printf '(isa Desk1 Desk)\n(isa Desk2 Desk\n' > "$T/bad.case"

out=$("$M" "$T/base.case" "$T/target.case"); rc=$?
check "text: exit 0" [ "$rc" -eq 0 ]
check "text: one mapping, score 0.0255" grep -q "^mapping 1: score 0.0255," <<<"$out"
check "text: the boundarySegment inference" grep -q "(boundarySegment CDSR2 (XMaxYMostFn Desk11) (XMinYMostFn Desk12))" <<<"$out"
check "text: Desk1 <-> Desk11" grep -q "^  Desk1 <-> Desk11 " <<<"$out"

json=$("$M" "$T/base.case" "$T/target.case" --json)
check "json: parses, one mapping with one inference" python3 -c '
import json, sys
d = json.loads(sys.argv[1])
m = d["mappings"]
assert len(m) == 1 and abs(m[0]["score"] - 0.0255) < 1e-12, m
assert [i["inference"] for i in m[0]["inferences"]] == ["(boundarySegment CDSR2 (XMaxYMostFn Desk11) (XMinYMostFn Desk12))"]
' "$json"

out=$("$M" "$T/base.case" "$T/target.case" --must-map Desk3)
check "must-map Desk3: the other xMinusYZero maps" grep -q "^  Desk3 <-> Desk11 " <<<"$out"
out=$("$M" "$T/base.case" "$T/target.case" --exclude Desk1=Desk11 --cutoff 0)
check "exclude Desk1=Desk11: no mapping pairs them" bash -c '! grep -q "^  Desk1 <-> Desk11 " <<<"$1"' _ "$out"

# try-map: a name the base lacks is no error, and the mapping stays the best
out=$("$M" "$T/base.case" "$T/target.case" --try-map Desk3 --try-map Nobody); rc=$?
check "try-map Desk3 and Nobody: exit 0, Desk1 <-> Desk11 kept" bash -c '[ "$1" -eq 0 ] && grep -q "^  Desk1 <-> Desk11 " <<<"$2"' _ "$rc" "$out"
out=$("$M" "$T/base.case" "$T/target.case" --infer-only regionType)
check "infer-only regionType: no boundarySegment inference" bash -c '! grep -q "from (boundarySegment" <<<"$1"' _ "$out"

err=$("$M" "$T/bad.case" "$T/target.case" 2>&1 >/dev/null); rc=$?
check "malformed case: exit 1" [ "$rc" -eq 1 ]
check "malformed case: names line and column" grep -q "bad.case:2:1: unbalanced" <<<"$err"
err=$("$M" "$T/base.case" "$T/target.case" --must-map Nobody 2>&1 >/dev/null); rc=$?
check "missing constraint item: exit 1 and named" bash -c '[ "$1" -eq 1 ] && grep -q Nobody <<<"$2"' _ "$rc" "$err"
# The best mapping does not depend on -n (issue 23 item 7). On these library
# rooms, before the fixed-seed search, -n 1, 3 and 8 gave 0.5647, 0.6222 and
# 0.6746 (u12 -> studio-ell) and 0.8072, 1.2257, 1.2257 (rows3-uneven ->
# seminar6). Equal, not fixed values: a rebuilt library changes them.
for pair in "classroom-u12 studio-ell" "classroom-rows3-uneven classroom-seminar6"; do
  set -- $pair
  scores=$(for n in 1 3 8; do "$M" "$ROOT/data/library/$1.case" "$ROOT/data/library/$2.case" -n "$n" |
           sed -n 's/^mapping 1: score \([^,]*\),.*/\1/p'; done | tr '\n' ' ')
  set -- $1 $2 $scores
  check "$1 -> $2: -n 1, 3, 8 give one best score (${*:3})" [ $# -eq 5 -a "${3:-}" = "${4:-}" -a "${4:-}" = "${5:-}" ]
done

"$M" "$T/base.case" >/dev/null 2>&1; rc=$?
check "one file: usage, exit 2" [ "$rc" -eq 2 ]
"$M" --help | grep -q "^usage: cdsr-match"
check "--help" [ $? -eq 0 ]
exit "$FAILED"
