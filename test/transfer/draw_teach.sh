#!/usr/bin/env bash
# Teaching by drawing over a real bus (issue 22): cdsr-query --teach
# --polygon, cdsr-sme encodes the drawing on the room's anchor points and
# stores the encoding; a drawing no encoding reproduces is refused (exit 5);
# a malformed one never leaves cdsr-query (exit 2).
set -u
BIN=${BIN:-build/bin}
here=$(cd "$(dirname "$0")" && pwd)
port=$((20000 + (4 * $$) % 20000)) # the pid's, as test/integration/lib.sh says why
export LCM_DEFAULT_URL="udpm://239.255.76.67:$port?ttl=0&recv_buf_size=4194304"
tmp=$(mktemp -d /tmp/cdsr-draw-teach-XXXXXX)
lib=$tmp/library
pid=
cleanup() { [ -n "$pid" ] && { kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; }; rm -rf "$tmp"; }
trap cleanup EXIT
fails=0
ok() { echo "ok - $*"; }
bad() { echo "not ok - $*"; fails=$((fails + 1)); }
check() { local what=$1; shift; if "$@"; then ok "$what"; else bad "$what"; fi; }

"$BIN/cdsr-sme" --library "$lib" 2>>"$tmp/sme.log" &
pid=$!
up=1
for _ in $(seq 50); do
  "$BIN/cdsr-query" --no-log --timeout 0.2 --list >/dev/null 2>&1 && { up=0; break; }
done
check "cdsr-sme starts" test "$up" = 0
teach() { "$BIN/cdsr-query" --no-log --timeout 20 --teach office "$@" --target-case "$here/data/office-draw.case"; }

# The area around the desk, drawn by hand half a metre out.
out=$(teach OfficeRegion --polygon '1.52,2.49 4.5,2.5 4.49,3.6 4.5,4.52 1.5,4.5'); rc=$?
echo "$out" | sed 's/^/# /'
check "a drawing around the desk is taught (exit 0)" test "$rc" = 0
iou=$(echo "$out" | sed -n 's/^encoding: IoU \([0-9.]*\).*/\1/p')
check "its encoding's IoU is printed and above 0.98" awk -v v="${iou:-0}" 'BEGIN { exit !(v > 0.98) }'
check "the library stores it on the desk's anchors pushed out 50 cm" \
  grep -q 'boundarySegment CDSROfficeRegionDrawn (.*Out50CmFn Desk1)' "$lib/office.case"

# A small triangle in the empty middle of the room: refused.
out=$(teach EmptyRegion --polygon '6,5 7,5 6.5,6'); rc=$?
echo "$out" | sed 's/^/# /'
check "a drawing no encoding reproduces is refused (exit 5, not-encodable, best IoU)" \
  test "$rc" = 5 -a -n "$(echo "$out" | grep 'not-encodable.*IoU 0\.')"
check "the refused region is not in the library" test -z "$(grep EmptyRegion "$lib/office.case")"

# A region type too long for its drawn teaching's name (CDSR<type>Drawn, at
# most 63 characters): refused, the message says the limit (54).
long=$(printf 'R%.0s' $(seq 56))Region
out=$(teach "$long" --polygon '1.52,2.49 4.5,2.5 4.49,3.6 4.5,4.52 1.5,4.5' 2>&1); rc=$?
check "a region type of 62 characters is refused for its drawn name (exit 1, the limit said)" \
  test "$rc" = 1 -a -n "$(echo "$out" | grep 'bad-request: region_type .* is 62 characters.*may have 54')"
check "nothing of it is in the library" test -z "$(grep "$long" "$lib/office.case")"

out=$(teach OfficeRegion --polygon '1,2 3' 2>&1); rc=$?
check "a malformed polygon is bad usage (exit 2)" test "$rc" = 2

[ "$fails" = 0 ] && echo "draw-teach: all passed" || echo "draw-teach: $fails failed"
exit $((fails > 0))
