#!/usr/bin/env bash
# The build's layout and the libraries' names, checked statically: a
# module.mk under services/ or tools/ builds only sources of its own
# directory (a service's programs and libraries are defined beside its
# code), and the engine's library exports only cdsr_-prefixed globals
# (nm; C has one namespace); no lower floor includes an upper one. No bus.
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BIN=${BIN:-$ROOT/build/bin}
case $BIN in /*) ;; *) BIN=$ROOT/$BIN ;; esac
LIBDIR=$(dirname "$BIN")/lib
FAILED=0
ok() { echo "ok - $*"; }
not_ok() { echo "not ok - $*"; FAILED=1; }

cd "$ROOT" || exit 1
for mk in services/*/module.mk services/*/*/module.mk tools/*/module.mk; do
  dir=${mk%/module.mk}
  # every source path the file names (variables are defined with literal paths)
  stray=$(grep -v '^[[:space:]]*#' "$mk" | grep -oE '(services|tools|lib)/[A-Za-z0-9_./-]+\.(c|cpp)\b' |
          grep -v "^$dir/" | sort -u)
  if [ -z "$stray" ]; then ok "$mk builds only $dir/ sources"
  else not_ok "$mk builds sources of other modules: $(echo $stray)"; fi
done

# Floors: lib/ at the bottom, services/ above it, tools/ on top. A lower
# floor never includes an upper one (what both need moves down).
up=$(grep -rnE '#[[:space:]]*include[[:space:]]*"([./]*/)?(services|tools)/' lib --include='*.[ch]' --include='*.cpp' --include='*.hpp')
if [ -z "$up" ]; then ok "lib/ includes nothing of services/ or tools/"
else not_ok "lib/ reaches up: $up"; fi
up=$(grep -rnE '#[[:space:]]*include[[:space:]]*"([./]*/)?tools/' services --include='*.[ch]' --include='*.cpp' --include='*.hpp')
if [ -z "$up" ]; then ok "services/ include nothing of tools/"
else not_ok "services/ reach up into tools/: $up"; fi

# services/sme's floors: the engine knows nothing of the library or the
# transfer, the library nothing of either; the transfer stands on both.
for pair in "engine:library transfer" "library:engine transfer"; do
  floor=${pair%%:*}
  for other in ${pair#*:}; do
    up=$(grep -rnE "#[[:space:]]*include[[:space:]]*\"services/sme/$other/" "services/sme/$floor")
    if [ -z "$up" ]; then ok "services/sme/$floor includes nothing of services/sme/$other"
    else not_ok "services/sme/$floor reaches into $other: $up"; fi
  done
done

for lib in libcdsr_sme.a; do
  a=$LIBDIR/$lib
  if [ ! -f "$a" ]; then not_ok "$lib: not built ($a)"; continue; fi
  # defined globals (T D B R ...), lower-case types are local
  bad=$(nm -g --defined-only "$a" 2>/dev/null | awk 'NF == 3 && $2 ~ /[A-Z]/ {print $3}' | grep -v '^cdsr_' | sort -u)
  if [ -z "$bad" ]; then ok "$lib exports only cdsr_ names"
  else not_ok "$lib exports unprefixed globals: $(echo $bad)"; fi
done
exit $FAILED
