#!/usr/bin/env bash
# cdsr-library --with-annotations (README, Teaching by drawing, "Taught
# twice"): each world region is written twice, its hand-written boundary
# and beside it the drawings' encoding under the region's name plus
# "Drawn"; a type nobody drew keeps its hand-written teaching alone, said
# on stderr, and the room is still written.
source "$(dirname "$0")/../integration/lib.sh"
trap finish EXIT
D=$CDSR_RUN_DIR
W=$ROOT/data/worlds/studio-long.world
L=$BIN/cdsr-library

"$L" --quiet --with-annotations --out "$D/both" "$W" 2> "$D/both.err"
check "a world with drawings: exit 0, nothing on stderr" bash -c "[ $? = 0 ] && [ ! -s '$D/both.err' ]"
for r in CDSR1 CDSR2 CDSR3 CDSR4; do
  t=$(sed -n "s/^region $r \([A-Za-z]*\)$/\1/p" "$W")
  check "$r: taught by hand ($r) and from the drawings (${r}Drawn), both $t" \
    bash -c "grep -qx '(regionType $r $t)' '$D/both/studio-long.case' && grep -qx '(regionType ${r}Drawn $t)' '$D/both/studio-long.case'"
done
"$L" --quiet --out "$D/hand" "$W"
check "the hand-written teachings are the ones cdsr-library writes without the option" bash -c \
  "diff <(grep -v 'Drawn' '$D/both/studio-long.case' | grep '^(\(regionType\|boundarySegment\)') \
        <(grep '^(\(regionType\|boundarySegment\)' '$D/hand/studio-long.case')"

mkdir -p "$D/worlds"
grep -v '^annotation OfficeRegion ' "$W" > "$D/worlds/studio-long.world"
"$L" --quiet --with-annotations --out "$D/nooffice" "$D/worlds/studio-long.world" 2> "$D/nooffice.err"
rc=$?
sed 's/^/# /' "$D/nooffice.err"
check "a type nobody drew: still exit 0, the room written" bash -c "[ $rc = 0 ] && [ -s '$D/nooffice/studio-long.case' ]"
check "... and stderr names the file and the type" \
  grep -q "studio-long.world: no teaching from the drawings beside the hand-written one: region OfficeRegion" "$D/nooffice.err"
check "... which keeps its hand-written teaching alone" bash -c \
  "grep -qx '(regionType CDSR3 OfficeRegion)' '$D/nooffice/studio-long.case' && ! grep -q 'CDSR3Drawn' '$D/nooffice/studio-long.case' && grep -q 'CDSR1Drawn' '$D/nooffice/studio-long.case'"

"$L" --quiet --with-annotations --from-annotations --out "$D/x" "$W" 2> "$D/x.err"
check "--with-annotations and --from-annotations together: a usage error (2) that says so" \
  bash -c "[ $? = 2 ] && grep -q 'give one' '$D/x.err'"
