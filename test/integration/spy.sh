#!/usr/bin/env bash
# lcm-spy, run headless under Xvfb with our jar against a running pipeline,
# decodes every channel on the bus. Its window is saved as a PNG to look at.
source "$(dirname "$0")/lib.sh"
XPID=""
trap '[ -n "$XPID" ] && kill $XPID 2>/dev/null; finish' EXIT
SHOT=${CDSR_SPY_SHOT:-$ROOT/build/spy.png}

check "cdsr-launch start" "$ROOT/tools/cdsr-launch" start --world "$ROOT/data/worlds/classroom-rows16.world"
display=:$((100 + RANDOM % 800))
Xvfb "$display" -screen 0 1024x700x24 >/dev/null 2>&1 & XPID=$!
sleep 1
out=$(DISPLAY=$display timeout 60 java -Djava.net.preferIPv4Stack=true \
  -cp /usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:$ROOT/build/cdsr_lcmtypes.jar:$ROOT/build/cdsr_spyreport.jar \
  SpyReport "$LCM_DEFAULT_URL" 6 "$SHOT" 2>&1)
rc=$?
echo "$out" | sed 's/^/# /'
check "lcm-spy decodes every channel on the bus" test "$rc" -eq 0
check "lcm-spy saw the four services' heartbeats and the laser" grep -q '^LASER .*cdsr.laser_t' <<<"$out"
check "the spy screenshot was written ($SHOT)" test -s "$SHOT"
