# Shared by the integration tests: a private bus, a private run directory,
# TAP-style checks, and a cleanup that stops whatever a test started.
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BIN=${BIN:-$ROOT/build/bin}
case $BIN in /*) ;; *) BIN=$ROOT/$BIN ;; esac
export CDSR_BIN=$BIN
# A port of its own, so that tests run at the same time do not hear each
# other: from the script's pid, which no other running test has, not from
# $RANDOM, which gave slam_resume.sh and supervise.sh, started together, the
# same port (28934, 2026-12-24: each heard the other's services). K (0..3)
# numbers a test's further buses.
cdsr_test_port() { echo $((20000 + (4 * $$ + ${1:-0}) % 20000)); }
export LCM_DEFAULT_URL="udpm://239.255.76.67:$(cdsr_test_port 0)?ttl=0&recv_buf_size=4194304"
export CDSR_RUN_DIR=$(mktemp -d /tmp/cdsr-itest.XXXXXX)
# Under a sanitizer (the Makefile sets CDSR_TIME_FACTOR) every program is
# slower: a time limit is `$(scaled S)`, and the launcher's start waits so.
CDSR_TIME_FACTOR=${CDSR_TIME_FACTOR:-1}
scaled() { awk -v s="$1" -v f="$CDSR_TIME_FACTOR" 'BEGIN { print s * f }'; }
export CDSR_START_TIMEOUT=${CDSR_START_TIMEOUT:-$(scaled 15)}
FAILED=0

ok() { echo "ok - $*"; }
not_ok() { echo "not ok - $*"; FAILED=1; }
check() { local what=$1; shift; if "$@"; then ok "$what"; else not_ok "$what"; fi; }
# eventually SECONDS CMD...: CMD succeeds within SECONDS (scaled), tried every 0.1 s.
eventually() {
  local until=$(( $(date +%s%N) / 1000000 + $(awk -v s="$(scaled "$1")" 'BEGIN { printf "%d", s * 1000 }') ))
  shift
  until "$@"; do
    [ $(( $(date +%s%N) / 1000000 )) -ge "$until" ] && return 1
    sleep 0.1
  done
}

# sme_start ARGS...: a cdsr-sme with ARGS in the background (its pid in
# SME_PID, its stderr appended to $CDSR_RUN_DIR/sme.log), up once it
# answers a list query; sme_stop stops it.
SME_PID=
sme_start() {
  "$BIN/cdsr-sme" "$@" 2>>"$CDSR_RUN_DIR/sme.log" &
  SME_PID=$!
  for _ in $(seq 100); do
    "$BIN/cdsr-query" --no-log --timeout 0.2 --list >/dev/null 2>&1 && return 0
  done
  return 1
}
sme_stop() { [ -n "$SME_PID" ] && { kill "$SME_PID" 2>/dev/null; wait "$SME_PID" 2>/dev/null; }; SME_PID=; }

cleanup_pipeline() {
  "$ROOT/tools/cdsr-launch" stop >/dev/null 2>&1 || true
}

finish() {
  cleanup_pipeline
  if [ "$FAILED" -ne 0 ]; then
    echo "# logs kept in $CDSR_RUN_DIR"
    for f in "$CDSR_RUN_DIR"/*.log; do [ -f "$f" ] && { echo "# --- $f"; tail -n 15 "$f" | sed 's/^/# /'; }; done
  else
    rm -rf "$CDSR_RUN_DIR"
  fi
  exit "$FAILED"
}

# Multicast must reach this host's own sockets; as root, try the usual fix.
if ! "$BIN/cdsr-status" --wait cdsr-status --timeout 2 --quiet 2>/dev/null; then
  echo "# LCM multicast does not work on this host"
  if [ "$(id -u)" -eq 0 ] && ip route add 224.0.0.0/4 dev lo 2>/dev/null; then
    echo "# added the route: ip route add 224.0.0.0/4 dev lo"
  else
    echo "# could not add the route; as root: ip route add 224.0.0.0/4 dev lo"
  fi
fi
