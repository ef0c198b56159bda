#!/bin/sh
# CAN bus suite [can-bus]: hevlab can dump/send/stats/budget, the udp: virtual bus against python-can
# (Debian's python3-can, an independent peer) and against itself, captures read back by tshark.
# Runs inside a private network namespace that it makes (unshare -n, as root): no datagram can
# leave the machine. Prints "ok - name" / "not ok - name" lines (tests/run_suites.sh counts them).
set -u

if [ "${CAN_BUS_NETNS:-}" != 1 ]; then
  if [ "$(id -u)" != 0 ]; then
    echo "not ok - can_bus: needs root for its private network namespace (unshare -n)"
    exit 0
  fi
  if ! command -v unshare >/dev/null 2>&1 || ! command -v ip >/dev/null 2>&1; then
    echo "not ok - can_bus: private network namespace (missing unshare or ip: make deps)"
    exit 0
  fi
  CAN_BUS_NETNS=1 exec unshare -n sh "$0" "$@"
fi

. "$(dirname "$0")/lib/common.sh"
B=${HEVLAB_BUILD:-build}
PY=/usr/bin/python3 # Debian's interpreter: python3-can lives there, not in a PATH shim
PEER="$PY tests/can/pycan_peer.py"
NODES="$B/host/can/can_udp_nodes"

# The namespace: lo with multicast and a route for 224.0.0.0/4 (IPv4); IPv6 multicast does not
# loop back over lo, so a veth pair carries ff00::/8. Both ends live in this namespace only.
if ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo &&
    ip link add can-v6a type veth peer name can-v6b && ip link set can-v6a up &&
    ip link set can-v6b up && ip -6 route add ff00::/8 dev can-v6a table local; then
  ok "private network namespace with multicast on lo (IPv4) and a veth pair (IPv6)"
else
  no "private network namespace with multicast routes"
fi
sleep 1 # IPv6 duplicate address detection on the veth pair

have_py=0
if $PY -c 'import can, msgpack' 2>/dev/null; then have_py=1; else no "python-can peer (missing python3-can or python3-msgpack: make deps)"; fi
have_tshark=0
if command -v tshark >/dev/null 2>&1; then have_tshark=1; else no "captures read by tshark (missing tshark: make deps)"; fi

# wait_udp N: until N sockets listen on the bus port (43113), at most 5 s.
wait_udp() {
  i=0
  while [ "$(ss -Huln 'sport = :43113' 2>/dev/null | wc -l)" -lt "$1" ] && [ $i -lt 50 ]; do
    sleep 0.1; i=$((i + 1))
  done
}
# wait_ready FILE: until a python peer wrote 'ready' to FILE, at most 5 s.
wait_ready() {
  i=0
  while ! grep -q ready "$1" 2>/dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
}
# frames_of FILE: the frame field of candump -L lines.
frames_of() { awk '{print $3}' "$1"; }

# Every field: standard and extended ids at their limits, RTR with and without a length, DLC 0..8,
# an error frame (controller: rx error passive).
FRAMES="000# 7FF#0011223344556677 123#R 123#R8 1F334455# 00000001#DEADBEEF 1FFFFFFF#R3 \
100# 101#11 102#1122 103#112233 104#11223344 105#1122334455 106#112233445566 107#11223344556677 \
108#1122334455667788 20000004#0010000000000000"
N=$(echo $FRAMES | wc -w)
printf '%s\n' $FRAMES >"$T/want"

# ---- command line -----------------------------------------------------------------------------
for sub in "" dump send stats budget; do
  if "$H" can $sub --help >"$T/out" 2>&1 && grep -q "usage: hevlab can dump" "$T/out"; then
    ok "can $sub --help"; else no "can $sub --help"; fi
done
expect_exit "can: no subcommand" 2 "can: no subcommand" "$H" can
expect_exit "can: unknown subcommand" 2 "unknown subcommand 'fly'" "$H" can fly
expect_exit "can send: bad frame named with its column" 2 "frame 2 '12G#00': column 3: 'G' is not a hex digit" \
  "$H" can send mem:x 123#00 12G#00
expect_exit "can send: nine data bytes" 2 "more than 8 data bytes" "$H" can send mem:x 123#001122334455667788
expect_exit "can send: no frame" 2 "at least one frame" "$H" can send mem:x
expect_exit "can send: at most 256 frames" 2 "at most 256 frames in one call" "$H" can send mem:x $(yes 123#00 | head -n 257)
expect_exit "can dump: unknown bus kind" 2 "bus 'serial:x': unknown kind" "$H" can dump serial:x
expect_exit "can dump: unicast group refused" 2 "10.0.0.1 is not a multicast group" "$H" can dump udp:10.0.0.1
expect_exit "can dump: bad port" 2 "port '70000' is not a number 1..65535" "$H" can dump udp:239.74.163.2:70000
expect_exit "can dump: IPv6 without ']'" 2 "wants a closing ']'" "$H" can dump "udp:[ff15::1"
expect_exit "can dump: unknown option" 2 "unknown option '--bogus'" "$H" can dump udp:ipv4 --bogus
expect_exit "can dump: --count 0" 2 "--count '0' is not a whole number 1..1e+12" "$H" can dump udp:ipv4 --count 0
expect_exit "can dump: --capture with another extension" 2 "ends in .log (candump -L) or .pcap" \
  "$H" can dump udp:ipv4 --capture "$T/x.txt"
expect_exit "can dump: unwritable capture" 2 "/nonexistent/x.pcap: cannot write" \
  "$H" can dump udp:ipv4 --capture /nonexistent/x.pcap
expect_exit "can stats: hop limit out of range" 2 "--hop-limit '256'" "$H" can stats udp:ipv4 --hop-limit 256
# This kernel may have no SocketCAN (exit 1) or no such interface (exit 2): either way one line.
timeout -k 5 10 "$H" can dump socketcan:can-absent9 --count 1 >"$T/out" 2>"$T/err"
rc=$?
if { [ $rc -eq 1 ] || [ $rc -eq 2 ]; } && [ "$(wc -l <"$T/err")" -eq 1 ] && grep -q "socketcan:can-absent9: " "$T/err"; then
  ok "can dump socketcan: a missing interface or kernel support is named ($(cut -c1-80 "$T/err"))"
else no "can dump socketcan: missing interface (rc=$rc: $(cat "$T/err"))"; fi

# ---- budget -------------------------------------------------------------------------------------
if "$H" can budget --bench bench_a --period-ms 10 >"$T/out" 2>"$T/err" &&
    grep -q "total per period  *5  *491  *595  *1190.0" "$T/out" && grep -q "11.9 % worst case" "$T/out"; then
  ok "can budget: SYNC + 4 PDOs at 500 kbit/s, 10 ms: 1190 us, 11.9 %"
else no "can budget 10 ms"; cat "$T/out" "$T/err"; fi
expect_exit "can budget: 1 ms refused with the figures" 2 "1190.0 us per 1.000 ms period at 500000 bit/s (worst-case stuffing): 119.0 % bus load, above the 70 % ceiling" \
  "$H" can budget --bench bench_a --period-ms 1
if "$H" can budget --bench data/vehicles/bench_a.ini --period-ms 1 --bitrate 1000000 --json >"$T/b.json" &&
    $PY -c 'import json, sys; d = json.load(open(sys.argv[1])); sys.exit(0 if d["worst_load_pct"] == 59.5 and d["worst_bits"] == 595 else 1)' "$T/b.json"; then
  ok "can budget: 1 ms at 1 Mbit/s carried (59.5 %), --json"
else no "can budget 1 Mbit/s json"; cat "$T/b.json"; fi
expect_exit "can budget: lower ceiling refuses" 2 "above the 50 % ceiling" \
  "$H" can budget --bench bench_a --period-ms 1 --bitrate 1000000 --ceiling 50
expect_exit "can budget: bench file missing" 2 "can budget: " "$H" can budget --bench "$T/none.ini" --period-ms 10
expect_exit "can budget: no period" 2 "--period-ms P is required" "$H" can budget --bench bench_a
expect_exit "can budget: bit rate too high" 2 "--bitrate '2000000'" "$H" can budget --bench bench_a --period-ms 10 --bitrate 2000000

# ---- python-can -> hevlab (every field), captured --------------------------------------------
if [ $have_py = 1 ]; then
  timeout -k 5 20 "$H" can dump udp:ipv4 --count "$N" --timeout 10 --log "$T/in.log" --capture "$T/in.pcap" \
    >"$T/dump.out" 2>"$T/dump.err" &
  dump=$!
  wait_udp 1
  $PEER send ipv4 $FRAMES 2>/dev/null
  wait $dump
  rc=$?
  frames_of "$T/dump.out" >"$T/got"
  if [ $rc -eq 0 ] && cmp -s "$T/want" "$T/got"; then
    ok "python-can -> hevlab: $N frames, every field (std/ext id, RTR, DLC 0..8, error flag)"
  else no "python-can -> hevlab (rc=$rc)"; diff "$T/want" "$T/got" | head; head -3 "$T/dump.err"; fi
  if grep -q "error frame: error passive; controller: rx-error-passive" "$T/dump.err"; then
    ok "can dump decodes the error frame on stderr"; else no "error frame decoded"; cat "$T/dump.err"; fi
  if frames_of "$T/in.log" | cmp -s "$T/want" - && awk '$2 != "udp" || $1 !~ /^\([0-9]+\.[0-9][0-9][0-9][0-9][0-9][0-9]\)$/ {bad=1} END {exit bad}' "$T/in.log"; then
    ok "--log: candump -L lines, as sent"; else no "--log as sent"; head -3 "$T/in.log"; fi
  if [ $have_tshark = 1 ]; then
    # tshark's view of each frame, rebuilt into cansend text, must equal what was sent
    tshark -r "$T/in.pcap" -T fields -E separator=, -e can.id -e can.flags.xtd -e can.flags.rtr \
      -e can.flags.err -e can.len -e data.data -e can.err.ctrl -e can.err.ctrl.rx_passive \
      2>"$T/tshark.err" >"$T/tshark.out"
    # the one error frame sent is controller / rx error passive: tshark must decode it so
    awk -F, '{
      if ($4 == "1") { print ($7 == "1" && $8 == "1") ? "20000004#0010000000000000" : "error?" $0; next }
      s = ($2 == "1") ? sprintf("%08X#", $1) : sprintf("%03X#", $1)
      if ($3 == "1") { s = s "R"; if ($5 > 0) s = s $5; print s; next }
      print s toupper($6) }' "$T/tshark.out" >"$T/tshark.frames"
    if [ "$(wc -l <"$T/tshark.out")" -eq "$N" ] && cmp -s "$T/want" "$T/tshark.frames"; then
      ok "--capture .pcap read by tshark: $N frames, ids, flags, lengths and data as sent"
    else no "pcap read by tshark"; diff "$T/want" "$T/tshark.frames" | head; head -3 "$T/tshark.err"; fi
  fi
fi

# ---- hevlab -> python-can -----------------------------------------------------------------------
if [ $have_py = 1 ]; then
  $PEER recv ipv4 "$N" 10 >"$T/py.out" 2>"$T/py.err" &
  py=$!
  wait_ready "$T/py.err"
  "$H" can send udp:ipv4 $FRAMES --capture "$T/out.log" 2>"$T/send.err"
  src=$?
  wait $py
  rc=$?
  if [ $src -eq 0 ] && [ $rc -eq 0 ] && cmp -s "$T/want" "$T/py.out"; then
    ok "hevlab -> python-can: $N frames, every field"
  else no "hevlab -> python-can (send rc=$src, recv rc=$rc)"; diff "$T/want" "$T/py.out" | head; cat "$T/send.err"; fi
  if frames_of "$T/out.log" | cmp -s "$T/want" -; then ok "can send --capture: the frames sent"; else no "send --capture"; fi
fi

# ---- python-can's own tools: can.player replays a hevlab capture into hevlab ---------------------
if [ $have_py = 1 ]; then
  grep -v ' 20000004#' "$T/out.log" >"$T/replay.log" # the data and remote frames (python-can 4.1's reader
  nrep=$(wc -l <"$T/replay.log")             # keeps only bus-error error frames)
  timeout -k 5 30 "$H" can dump udp:ipv4 --count "$nrep" --timeout 20 >"$T/rp" 2>"$T/erp" &
  rp=$!
  wait_udp 1
  timeout -k 5 25 $PY -m can.player -i udp_multicast -c 239.74.163.2 --hop-limit=0 "$T/replay.log" >/dev/null 2>"$T/player.err"
  prc=$?
  wait $rp
  rc=$?
  if [ $prc -eq 0 ] && [ $rc -eq 0 ] && [ "$(frames_of "$T/rp")" = "$(frames_of "$T/replay.log")" ]; then
    ok "python3 -m can.player replays a hevlab .log capture into hevlab can dump ($nrep frames)"
  else no "can.player replay (player rc=$prc, dump rc=$rc)"; tail -n 2 "$T/player.err" "$T/erp"; fi
fi

# ---- two hevlab processes (and two listeners at once), IPv4 and IPv6 ----------------------------
for grp in ipv4 ipv6 "[ff15::4856]:43113"; do
  timeout -k 5 20 "$H" can dump "udp:$grp" --count "$N" --timeout 10 >"$T/d1" 2>"$T/e1" &
  d1=$!
  timeout -k 5 20 "$H" can dump "udp:$grp" --count "$N" --timeout 10 >"$T/d2" 2>"$T/e2" &
  d2=$!
  wait_udp 2
  "$H" can send "udp:$grp" $FRAMES 2>"$T/send.err"
  src=$?
  wait $d1; r1=$?
  wait $d2; r2=$?
  frames_of "$T/d1" >"$T/g1"
  frames_of "$T/d2" >"$T/g2"
  if [ $src -eq 0 ] && [ $r1 -eq 0 ] && [ $r2 -eq 0 ] && cmp -s "$T/want" "$T/g1" && cmp -s "$T/want" "$T/g2"; then
    ok "hevlab -> two hevlab listeners on udp:$grp: $N frames each"
  else no "hevlab -> hevlab on udp:$grp (send $src, dumps $r1 $r2)"; head -2 "$T/e1" "$T/send.err"; fi
done
if [ $have_py = 1 ]; then
  timeout -k 5 20 "$H" can dump udp:ipv6 --count 3 --timeout 10 >"$T/d6" 2>"$T/e6" &
  d6=$!
  wait_udp 1
  $PEER send ipv6 123#01 1F334455#R2 7FF# 2>/dev/null
  wait $d6
  if [ $? -eq 0 ] && [ "$(frames_of "$T/d6" | tr '\n' ' ')" = "123#01 1F334455#R2 7FF# " ]; then
    ok "python-can -> hevlab on python-can's IPv6 default group"; else no "python-can IPv6"; cat "$T/e6"; fi
fi

# ---- two nodes in one process: own frames filtered, receive_own, kernel drop counts -------------
if [ -x "$NODES" ]; then
  "$NODES" udp:ipv4 >"$T/nodes" 2>&1
  cat "$T/nodes"
  grep -q '^ok - ' "$T/nodes" || no "udp nodes ran"
else
  no "udp nodes: own-frame filter and drop counts (missing $NODES: make)"
fi

# ---- malformed, oversized and CAN FD datagrams are counted and dropped, never decoded ----------
if [ $have_py = 1 ]; then
  timeout -k 5 60 "$H" can stats udp:ipv4 --seconds 50 --json >"$T/stats.json" 2>"$T/stats.err" &
  st=$!
  timeout -k 5 20 "$H" can dump udp:ipv4 --count 1 --timeout 10 >"$T/dm" 2>"$T/em" &
  dm=$!
  wait_udp 2
  # garbage, 5000 bytes (longer than python-can's 4096-byte buffer), a map with dlc 9, a nested
  # array, 32 bytes of map32 header; then a CAN FD frame; then one good frame
  bad_dlc=$($PY -c 'import msgpack; print(msgpack.packb({"arbitration_id": 1, "is_extended_id": False, "dlc": 9, "data": bytes(9)}, use_bin_type=True).hex())')
  $PEER raw ipv4 68656c6c6f @5000 "$bad_dlc" 81a464617461dd7fffffff dfffffffff 2>/dev/null
  $PEER fd ipv4 2>/dev/null
  "$H" can send udp:ipv4 321#C0FFEE
  wait $dm # it stops at the first good frame: everything before it has arrived too
  sleep 0.2
  kill -TERM $st # can stats prints its counters when stopped
  wait $st
  if $PY - "$T/stats.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
ok = d["malformed"] == 5 and d["unsupported"] == 1 and d["frames_in"] == 1
print(d)
sys.exit(0 if ok else 1)
EOF
  then ok "5 malformed and 1 CAN FD datagram counted and dropped, the good frame kept"
  else no "malformed datagrams counted"; cat "$T/stats.json" "$T/stats.err"; fi
  problem=$($PY -c 'import json, sys; print(json.load(open(sys.argv[1]))["last_problem"])' "$T/stats.json" 2>/dev/null)
  case "$problem" in
  "datagram of "*) ok "can stats names the last problem ($problem)" ;;
  *) no "can stats names the last problem ('$problem')" ;;
  esac
  if [ "$(frames_of "$T/dm")" = "321#C0FFEE" ]; then ok "a listener sees only the good frame"
  else no "listener after malformed"; cat "$T/dm" "$T/em"; fi
fi

# ---- a peer that vanishes ---------------------------------------------------------------------
if [ $have_py = 1 ]; then
  timeout -k 5 30 "$H" can dump udp:ipv4 >"$T/dv" 2>"$T/ev" &
  dv=$!
  wait_udp 1
  $PEER flood ipv4 2>"$T/flood.err" &
  fl=$!
  wait_ready "$T/flood.err"
  sleep 0.5
  kill -9 $fl
  wait $fl 2>/dev/null
  sleep 0.3
  "$H" can send udp:ipv4 7FF#CAFE
  src=$?
  i=0
  while ! grep -q ' 7FF#CAFE' "$T/dv" && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
  kill -TERM $dv
  wait $dv
  rc=$?
  nflood=$(grep -c ' 0F0#' "$T/dv")
  if [ $rc -eq 0 ] && [ $src -eq 0 ] && [ "$nflood" -gt 10 ] && [ "$(tail -n 1 "$T/dv" | awk '{print $3}')" = "7FF#CAFE" ]; then
    ok "a python-can sender killed mid-stream: hevlab keeps listening ($nflood frames, then the next sender's)"
  else no "peer vanishes (dump rc=$rc, $nflood flood frames)"; tail -n 3 "$T/dv" "$T/ev"; fi
  $PEER recv ipv4 100 10 >/dev/null 2>"$T/pr.err" &
  pr=$!
  wait_ready "$T/pr.err"
  kill -9 $pr
  wait $pr 2>/dev/null
  if "$H" can send udp:ipv4 123#01 123#02 2>"$T/err"; then ok "hevlab sends on after its receiver was killed"
  else no "send after receiver killed"; cat "$T/err"; fi
fi

# ---- a killed run leaves a readable capture ---------------------------------------------------
"$H" can dump udp:ipv4 --capture "$T/k.pcap" --log "$T/k.log" >/dev/null 2>&1 &
dk=$!
wait_udp 1
"$H" can send udp:ipv4 111#01 222#0202 333#R
i=0
while [ "$(wc -l <"$T/k.log" 2>/dev/null || echo 0)" -lt 3 ] && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
kill -9 $dk
wait $dk 2>/dev/null
if [ "$(frames_of "$T/k.log" | tr '\n' ' ')" = "111#01 222#0202 333#R " ]; then
  ok "killed dump (SIGKILL): the .log holds every frame"; else no "killed dump .log"; cat "$T/k.log"; fi
if [ $have_tshark = 1 ]; then
  if [ "$(tshark -r "$T/k.pcap" -T fields -e can.id 2>/dev/null | tr '\n' ' ')" = "273 546 819 " ]; then
    ok "killed dump (SIGKILL): tshark reads the .pcap's 3 frames"; else no "killed dump .pcap"; fi
fi

# ---- SIGTERM ends a dump cleanly ----------------------------------------------------------------
"$H" can dump udp:ipv4 >/dev/null 2>"$T/err" &
dt=$!
wait_udp 1
kill -TERM $dt
wait $dt
rc=$?
[ $rc -eq 0 ] && ok "can dump ends with exit 0 on SIGTERM" || no "can dump SIGTERM (rc=$rc)"

# ---- count and timeout --------------------------------------------------------------------------
expect_exit "can dump: --count not reached by --timeout" 1 "0 of 2 frames in 0.5 s" "$H" can dump udp:ipv4 --count 2 --timeout 0.5
