#!/usr/bin/env bash
# The shipped library (data/library, its README aside) is what
# `make library` writes from the worlds with the current code (each type
# taught by hand and from the drawings, --with-annotations): a change to
# the QSR or the worlds that alters a case must come with the rebuilt
# library, or cdsr-sme would answer from stale bases.
source "$(dirname "$0")/../integration/lib.sh"
trap finish EXIT
OUT=$CDSR_RUN_DIR/library
"$BIN/cdsr-library" --quiet --with-annotations --out "$OUT" $(ls "$ROOT"/data/worlds/*.world | sort)
check "cdsr-library wrote the library" test $? = 0
diff -r -x README.md "$ROOT/data/library" "$OUT" > "$CDSR_RUN_DIR/diff.txt"
check "data/library equals a fresh build (else: make library)" test $? = 0
head -n 20 "$CDSR_RUN_DIR/diff.txt" | sed 's/^/# /'
