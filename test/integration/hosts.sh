#!/usr/bin/env bash
# The pipeline across three hosts on one machine: Linux network namespaces
# "robot" (cdsr-sim, cdsr-slam), "station" (cdsr-qsr, cdsr-sme) and "laptop"
# (cdsr-query), each with its own host name (a UTS namespace per process),
# joined by veth pairs to a bridge in a fourth namespace, multicast routed
# over the links, the bus a udpm URL with ttl=1. Two more namespaces with only
# loopback run the whole pipeline on one host for the reference answers.
#
# Checks: each host's `cdsr-launch start --only` brings its part up; status
# lists every service of the bus by the host in its heartbeat; the answer
# asked from the laptop equals the single host's for the same room and seed;
# with the station's link cut mid-tour, cdsr-query on the laptop exits 3 with
# its message, and once the link is back the same processes carry on and the
# answer is again the single host's, cdsr-qsr counting the MAPs it lost; with
# ~5 % of the robot's packets lost, the map and the answer still come (the
# single host's for that seed) and cdsr-qsr's heartbeat counts lost MAPs
# (gaps in MAP's seq).
#
# Containment: the addresses (10.213.20.0/24) exist only on the veths inside
# the namespaces made here; no namespace has a default route; the host's own
# interfaces are never touched. Every wait is bounded; the trap stops the
# processes of the namespaces and deletes them and their links on any exit.
# Needs root and network namespaces; skips with a message otherwise.
source "$(dirname "$0")/lib.sh"

skip() { echo "# SKIP: $*"; rm -rf "$CDSR_RUN_DIR"; exit 0; }
[ "$(id -u)" -eq 0 ] || skip "needs root for network namespaces (ip netns); run as root"
for t in ip unshare hostname; do command -v "$t" >/dev/null || skip "needs '$t' (iproute2, util-linux)"; done

TAG=cdsr-$$
HOSTS="robot station laptop"
NET=10.213.20
PORT=${LCM_DEFAULT_URL#udpm://239.255.76.67:}; PORT=${PORT%%\?*}
URL="udpm://239.255.76.67:$PORT?ttl=1"
WORLD=$ROOT/data/worlds/classroom-seminar6.world
LIB=$CDSR_RUN_DIR/library
# Every base tried, whatever the load: the answers must be comparable.
export CDSR_SME_ARGS="--budget-ms 0 --orientations 1"
# The final map again every second once the tour is over: a receiver that
# lost it on the way (loss, a cut link) gets it when the link carries it.
export CDSR_SLAM_ARGS="--republish 1000"

teardown() {
  for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep "^$TAG-"); do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -CONT "$p" 2>/dev/null; kill -TERM "$p" 2>/dev/null; done
  done
  sleep 0.5
  for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep "^$TAG-"); do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
    ip netns del "$ns" 2>/dev/null
  done
}
# finish shows the run directory's logs; the hosts' are one level down.
host_logs() {
  [ "$FAILED" -ne 0 ] || return 0
  for f in "$CDSR_RUN_DIR"/*/*.log; do [ -f "$f" ] && { echo "# --- $f"; tail -n 15 "$f" | sed 's/^/# /'; }; done
}
trap 'teardown; host_logs; finish' EXIT

# on HOST CMD...: CMD in HOST's network namespace, under HOST's host name, with
# HOST's own run directory and the shared bus.
on() {
  local h=$1; shift
  local url=$URL; case $h in solo*) url="udpm://239.255.76.67:$PORT?ttl=0" ;; esac
  CDSR_RUN_DIR=$CDSR_RUN_DIR/$h LCM_DEFAULT_URL="$url&recv_buf_size=4194304" \
    ip netns exec "$TAG-$h" unshare --uts -- sh -c 'hostname "$0" && exec "$@"' "$h" "$@"
}
launch() { local h=$1; shift; on "$h" "$ROOT/tools/cdsr-launch" "$@"; }
# The answer without what differs between two asks (its id, its time).
answer_of() { sed -E 's/"query_id":[0-9]+,//; s/,"elapsed_us":[0-9]+//' <<<"$1"; }
# heartbeat HOST NAME FIELD...: the FIELDs' values in NAME's heartbeat, heard on HOST.
heartbeat() {
  local h=$1 n=$2; shift 2
  on "$h" "$BIN/cdsr-status" --seconds 1.5 | awk -v n="$n" -v fs="$*" '$1 == n {
    k = split(fs, want, " "); out = ""
    for (j = 1; j <= k; j++) for (i = 2; i < NF; i++) if ($i == want[j]) { out = out (j > 1 ? " " : "") $(i + 1); break }
    print out; exit }'
}

# --- the hosts -----------------------------------------------------------
ip netns add "$TAG-br" 2>/dev/null || skip "cannot create a network namespace (ip netns add failed)"
ip -n "$TAG-br" link add br0 type bridge || skip "no bridge support in this kernel"
# Without an IGMP querier a snooping bridge may stop forwarding the groups.
ip -n "$TAG-br" link set br0 type bridge mcast_snooping 0
ip -n "$TAG-br" link set br0 up
i=1
for h in $HOSTS; do
  ip netns add "$TAG-$h"
  ip link add lan0 netns "$TAG-$h" type veth peer name "p-$h" netns "$TAG-br" || skip "no veth support in this kernel"
  ip -n "$TAG-br" link set "p-$h" master br0 up
  ip -n "$TAG-$h" addr add "$NET.$i/24" dev lan0
  ip -n "$TAG-$h" link set lo up
  ip -n "$TAG-$h" link set lan0 up
  ip -n "$TAG-$h" route add 224.0.0.0/4 dev lan0
  mkdir -p "$CDSR_RUN_DIR/$h"
  i=$((i + 1))
done
for h in solo1 solo2; do
  ip netns add "$TAG-$h"
  ip -n "$TAG-$h" link set lo up
  ip -n "$TAG-$h" route add 224.0.0.0/4 dev lo
  mkdir -p "$CDSR_RUN_DIR/$h"
done
routes=$(for h in $HOSTS; do ip -n "$TAG-$h" route show; done)
check "no namespace has a default route" test -z "$(grep '^default' <<<"$routes")"
on laptop "$BIN/cdsr-status" --wait cdsr-status@robot --timeout 5 --quiet & w=$!
on robot "$BIN/cdsr-status" --seconds 3 --quiet
wait $w; rc=$?
check "multicast goes from the robot to the laptop over the bridge" test "$rc" -eq 0

check "a library without the room asked about" "$BIN/cdsr-library" --quiet --out "$LIB" --exclude classroom-seminar6 \
  "$ROOT"/data/worlds/classroom-u12.world "$ROOT"/data/worlds/classroom-rows16.world "$ROOT"/data/worlds/classroom-pairs30.world

# --- the references: the whole pipeline on one host -----------------------
# reference K SIM_ARGS...: in namespace soloK, the tour and the answer, into
# soloK/answer.json and soloK/rc (0 answered; else the step that failed).
reference() {
  local h=solo$1; shift
  ( export CDSR_SIM_ARGS="$*"; d=$CDSR_RUN_DIR/$h
    if ! launch "$h" start --world "$WORLD" --speed max --library "$LIB" >"$d/start.out" 2>&1; then echo start > "$d/rc"
    elif ! on "$h" "$BIN/cdsr-status" --wait-tour --timeout "$(scaled 90)" --quiet; then echo tour > "$d/rc"
    else
      sleep 1.5
      on "$h" "$BIN/cdsr-query" --json --timeout "$(scaled 30)" --log "$d/q.jsonl" FrontRegion > "$d/answer.json"; echo $? > "$d/rc"
    fi
    launch "$h" stop >/dev/null 2>&1 )
}
# Both at once, beside each other in their own namespaces: every base is
# tried (--budget-ms 0), so the load does not change the answers.
reference 1 & r1=$!
reference 2 --seed 2 & r2=$!
wait $r1 $r2
for k in 1 2; do
  check "single host ($( [ $k = 1 ] && echo default seed || echo seed 2 )): the tour and an ok answer (got $(cat "$CDSR_RUN_DIR/solo$k/rc" 2>/dev/null))" \
    test "$(cat "$CDSR_RUN_DIR/solo$k/rc" 2>/dev/null)" = 0
done
ref=$(cat "$CDSR_RUN_DIR/solo1/answer.json"); ref2=$(cat "$CDSR_RUN_DIR/solo2/answer.json")
echo "# single host: $ref"
echo "# single host, seed 2: $ref2"

# --- three hosts, the station's link cut during the tour ------------------
check "station: cdsr-launch start --only qsr,sme" launch station start --only qsr,sme --library "$LIB"
check "robot: cdsr-launch start --only sim,slam" launch robot start --only sim,slam --world "$WORLD" --speed max
pids_before=$(cat "$CDSR_RUN_DIR"/station/cdsr-*.pid | tr '\n' ' ')
# Frozen while the link is cut, so that the cut falls inside the tour however
# fast the machine; it runs on, still cut, before the link comes back.
sim=$(cat "$CDSR_RUN_DIR/robot/cdsr-sim.pid")
on robot "$BIN/cdsr-status" --wait-tour --timeout 0.4 --quiet; rc=$?
check "the tour is still running when the link is cut" test "$rc" -eq 1
kill -STOP "$sim"
ip -n "$TAG-br" link set p-station down
out=$(on laptop "$BIN/cdsr-query" --timeout 2 --log "$CDSR_RUN_DIR/laptop/q.jsonl" FrontRegion 2>&1); rc=$?
echo "# link cut: $out"
check "link cut: cdsr-query on the laptop exits 3 (got $rc)" test "$rc" -eq 3
check "link cut: it says no answer came" grep -q "no answer within 2 s: is cdsr-sme running" <<<"$out"
kill -CONT "$sim"
sleep 1.5
ip -n "$TAG-br" link set p-station up
# While the tour goes on: every host's part, seen from the station and from
# the laptop.
status=$(launch station status); echo "$status" | sed 's/^/# station$ cdsr-launch status: /'
for s in cdsr-qsr cdsr-sme; do check "status: $s up on station" grep -Eq "^up +$s +pid [0-9]+ host station " <<<"$status"; done
for s in cdsr-sim cdsr-slam; do check "status: $s on the bus from robot" grep -Eq "^bus +$s +pid [0-9]+ host robot " <<<"$status"; done
status=$(launch laptop status 2>/dev/null); echo "$status" | sed 's/^/# laptop$ cdsr-launch status: /'
for s in cdsr-sim:robot cdsr-slam:robot cdsr-qsr:station cdsr-sme:station; do
  check "status on the laptop: ${s%:*} on the bus from ${s#*:}" grep -Eq "^bus +${s%:*} +pid [0-9]+ host ${s#*:} " <<<"$status"
done
check "status on the laptop, which started nothing, lists no service as down" test -z "$(grep '^down' <<<"$status")"

check "link back: the tour finishes" on robot "$BIN/cdsr-status" --wait-tour --timeout "$(scaled 60)" --quiet
sleep 2.5
got=$(on laptop "$BIN/cdsr-query" --json --timeout "$(scaled 30)" --log "$CDSR_RUN_DIR/laptop/q.jsonl" FrontRegion); rc=$?
echo "# three hosts: $got"
check "three hosts: cdsr-query on the laptop answers ok" test "$rc" -eq 0
check "three hosts: the answer equals the single host's" test "$(answer_of "$got")" = "$(answer_of "$ref")"
status=$(launch station status)
check "the station's services are the ones started before the cut ($pids_before)" \
  test "$(awk '$1 == "up" && $2 ~ /^cdsr-/ { print $4 }' <<<"$status" | tr '\n' ' ')" = "$pids_before"
lost_cut=$(heartbeat laptop cdsr-qsr dropped)
echo "# cdsr-qsr counted ${lost_cut:-?} MAPs lost while the link was cut"
check "link cut: cdsr-qsr's heartbeat counts lost MAPs (${lost_cut:-none})" test "${lost_cut:-0}" -gt 0

# --- three hosts, ~5 % of the robot's packets lost ------------------------
launch robot stop >/dev/null 2>&1
tx_packets() { ip netns exec "$TAG-robot" cat /sys/class/net/lan0/statistics/tx_packets; }
tx0=$(tx_packets)
how=""
if ip netns exec "$TAG-robot" tc qdisc add dev lan0 root netem loss 5% 2>/dev/null; then
  how="netem loss 5%"
else
  # Without sch_netem: an htb class whose queue holds nothing drops what a u32
  # filter sends it, the packets whose IP header checksum ends in one of three
  # bit patterns, 1/32 + 1/64 + 1/256 of them (5.1 %): per packet, as netem.
  T="ip netns exec $TAG-robot tc"
  if $T qdisc add dev lan0 root handle 1: htb default 1 2>/dev/null &&
     $T class add dev lan0 parent 1: classid 1:1 htb rate 10gbit 2>/dev/null &&
     $T class add dev lan0 parent 1: classid 1:2 htb rate 10gbit 2>/dev/null &&
     $T qdisc add dev lan0 parent 1:2 handle 20: pfifo limit 0 &&
     $T filter add dev lan0 parent 1: protocol ip prio 1 u32 match u16 0x0001 0x001f at 10 flowid 1:2 &&
     $T filter add dev lan0 parent 1: protocol ip prio 2 u32 match u16 0x0002 0x003f at 10 flowid 1:2 &&
     $T filter add dev lan0 parent 1: protocol ip prio 3 u32 match u16 0x0003 0x00ff at 10 flowid 1:2; then
    how="no sch_netem here: htb + u32 on the IP checksum, 5.1% of packets"
  fi
fi
if [ -z "$how" ]; then
  echo "# SKIP the packet-loss part: neither tc netem (sch_netem) nor htb with u32 works in this kernel"
else
  echo "# packet loss on the robot's link: $how"
  read -r in0 lost0 < <(heartbeat laptop cdsr-qsr in dropped)
  export CDSR_SIM_ARGS="--seed 2"
  check "loss: robot: cdsr-launch start --only sim,slam (seed 2)" launch robot start --only sim,slam --world "$WORLD" --speed max
  check "loss: the tour finishes" on robot "$BIN/cdsr-status" --wait-tour --timeout "$(scaled 60)" --quiet
  sleep 3
  got=$(on laptop "$BIN/cdsr-query" --json --timeout "$(scaled 30)" --log "$CDSR_RUN_DIR/laptop/q.jsonl" FrontRegion); rc=$?
  echo "# with loss: $got"
  check "loss: cdsr-query on the laptop still answers ok" test "$rc" -eq 0
  check "loss: the answer equals the single host's for seed 2" test "$(answer_of "$got")" = "$(answer_of "$ref2")"
  read -r in1 lost1 < <(heartbeat laptop cdsr-qsr in dropped)
  sent=$(heartbeat robot cdsr-slam out)
  # The largest drop count of the qdiscs: htb's root may or may not add in
  # its child's.
  stats=$(ip netns exec "$TAG-robot" tc -s qdisc show dev lan0 | grep -o 'dropped [0-9]*' | awk '$2 > m { m = $2 } END { print m + 0 }')
  tx1=$(tx_packets)
  pct=$(awk -v d="$stats" -v t="$((tx1 - tx0))" 'BEGIN { if (d + t > 0) printf "%.1f", 100 * d / (d + t) }')
  echo "# loss: the link dropped $stats of $((tx1 - tx0 + stats)) packets ($pct %); cdsr-qsr took ${in0:-?} -> ${in1:-?} MAPs, lost ${lost0:-?} -> ${lost1:-?} (cdsr-slam sent $sent messages, POSE and MAP)"
  check "loss: the link dropped packets ($stats)" test "${stats:-0}" -gt 0
  check "loss: new maps reached cdsr-qsr (${in0:-?} -> ${in1:-?})" test "${in1:-0}" -gt "${in0:-0}"
  check "loss: cdsr-qsr's heartbeat counts more lost MAPs (${lost0:-?} -> ${lost1:-?})" test "${lost1:-0}" -gt "${lost0:-0}"
fi
