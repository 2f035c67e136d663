#!/usr/bin/env bash
# The build's layout and the libraries' names, checked statically: a
# module.mk under services/ or tools/ builds only sources of its own
# directory (a service's programs and libraries are defined beside its
# code). No bus.
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BIN=${BIN:-$ROOT/build/bin}
case $BIN in /*) ;; *) BIN=$ROOT/$BIN ;; esac
FAILED=0
ok() { echo "ok - $*"; }
not_ok() { echo "not ok - $*"; FAILED=1; }

cd "$ROOT" || exit 1
for mk in services/*/module.mk tools/*/module.mk; do
  dir=${mk%/module.mk}
  # every source path the file names (variables are defined with literal paths)
  stray=$(grep -v '^[[:space:]]*#' "$mk" | grep -oE '(services|tools|lib)/[A-Za-z0-9_./-]+\.(c|cpp)\b' |
          grep -v "^$dir/" | sort -u)
  if [ -z "$stray" ]; then ok "$mk builds only $dir/ sources"
  else not_ok "$mk builds sources of other modules: $(echo $stray)"; fi
done

exit $FAILED
