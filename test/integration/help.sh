#!/usr/bin/env bash
# Every program and tool answers --help: exit 0, its usage on stdout, and no
# shell code (issue 18: cdsr-launch and cdsr-spy printed their own code,
# cdsr-bench printed nothing, two probes exited 2).
source "$(dirname "$0")/lib.sh"
trap finish EXIT
for p in "$BIN"/* "$ROOT"/tools/cdsr-*; do
  name=$(basename "$p")
  case $name in test-*|*.jar) continue ;; esac
  [ -x "$p" ] || continue
  out=$(timeout 10 "$p" --help 2>/dev/null </dev/null); rc=$?
  check "$name --help: exit 0 ($rc), usage on stdout, no shell code" \
    test "$rc" = 0 -a -n "$(grep -i 'usage\|^[a-z-]*:' <<<"$out" | head -1)" -a -z "$(grep -E '^(set -eu|here=|case |esac)' <<<"$out")"
done
