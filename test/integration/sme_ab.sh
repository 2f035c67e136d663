#!/usr/bin/env bash
# tools/cdsr-sme-ab times two builds of the SME engine in one process: the
# working tree against itself reads about 1 (the ratio is per pair of
# matches, so a machine that slows down meanwhile slows both), a revision
# from git builds and times too, and what is not a revision is refused by
# name.
source "$(dirname "$0")/lib.sh"
trap finish EXIT
grids=$ROOT/../shared/bench-cases
pair=("$grids/classroom-8-base.case" "$grids/classroom-8-target.case")
ratio_of() { sed -n 's/.*B\/A \([0-9.]*\) .*/\1/p' <<<"$1"; }
within() { awk -v r="$1" -v lo="$2" -v hi="$3" 'BEGIN { exit !(r != "" && r >= lo && r <= hi) }'; }

out=$("$ROOT/tools/cdsr-sme-ab" --pairs 100 . . -- "${pair[@]}" 2>/dev/null); rc=$?
r=$(ratio_of "$out")
check "the working tree against itself: exit 0 ($rc), B/A ${r:-none} within 0.7..1.4" \
  eval 'test "$rc" = 0 && within "$r" 0.7 1.4'

out=$("$ROOT/tools/cdsr-sme-ab" --pairs 5 HEAD . -- "${pair[@]}" 2>/dev/null); rc=$?
r=$(ratio_of "$out")
check "HEAD (from git) against the working tree: exit 0 ($rc), a ratio (${r:-none})" \
  eval 'test "$rc" = 0 && within "$r" 0.01 100'

err=$("$ROOT/tools/cdsr-sme-ab" no-such-revision . 2>&1 >/dev/null); rc=$?
check "an unknown revision: exit 1 ($rc), named in the error" \
  eval 'test "$rc" = 1 && grep -q "no-such-revision is not a revision" <<<"$err"'
