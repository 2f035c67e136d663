#!/usr/bin/env bash
# cdsr-sme gives back the memory its matches freed once requests stop
# (--idle-release-ms, lib/heap.h), and keeps it with --idle-release-ms 0.
# The request: classroom-hall40's perceived case (its library entry
# without its regions) and its FrontRegion, matched against the dataset's
# other classrooms, whose scratch is about 15 MB on this machine.
source "$(dirname "$0")/../integration/lib.sh"
trap 'sme_stop; finish' EXIT
start_sme() { sme_start --library "$ROOT/data/library" --exclude-base classroom-hall40 "$@"; }
rss_kb() { awk '/^VmRSS:/ { print $2 }' "/proc/$SME_PID/status"; }
target=$CDSR_RUN_DIR/hall40.case
grep -v -e '^(regionType ' -e '^(boundarySegment ' "$ROOT/data/library/classroom-hall40.case" > "$target"

# An instrumented build (make SAN=...) has its sanitizer's allocator, not
# glibc's: what it keeps is its own, and only the answers are checked.
sanitized=false
case $BIN in */san-*) sanitized=true ;; esac

for release in 1000 0; do
  check "cdsr-sme --idle-release-ms $release starts" start_sme --idle-release-ms $release
  "$BIN/cdsr-query" --no-log --timeout "$(scaled 120)" --target-case "$target" FrontRegion > /dev/null; rc=$?
  after=$(rss_kb)
  sleep 1.8 # over the second of quiet, plus a tick
  idle=$(rss_kb)
  check "--idle-release-ms $release: the query answers" test "$rc" = 0
  if $sanitized; then
    ok "# skip: resident ${after} -> ${idle} kB under a sanitizer's allocator"
  elif [ "$release" = 0 ]; then
    check "kept: resident ${after} kB after the answer, ${idle} kB a second later (within 1 MB)" \
      test $((after - idle)) -lt 1024 -a $((idle - after)) -lt 1024
  else
    check "given back: resident ${after} kB after the answer, ${idle} kB a second later (5 MB less at least)" \
      test $((after - idle)) -gt 5120
  fi
  sme_stop
done
"$BIN/cdsr-sme" --idle-release-ms -5 >/dev/null 2>&1; rc=$?
check "--idle-release-ms -5 is bad usage (exit 2)" test "$rc" = 2
