# The HIL checks of the qemu SocketCAN guest, sourced by guest-init.sh (its ok/no/detail/up,
# entries, more_entries, wait_for, candump_stop). hevlab itself (the host's binary, the shared
# objects ldd names and the host's loader in /opt/hevlab; /bin/hevlab runs it) puts the simulated
# drives on vcan0 (`drives sim`) and closes the loop on vcan0 (`bench run`), two processes, with
# `candump -L` as the observer; then a second run where `cansend vcan0 000#0201` (NMT stop of
# node 1) must trip the master. docs/socketcan-tests.md lists the checks.
# Kernel command line: hevlab.hil=CYCLE:SECONDS (the loop run), hevlab.trip=SECONDS (the trip
# run's --duration; the NMT stop comes 2 s after its first SYNC).
hil_spec=$(sed -n 's/.*hevlab\.hil=\([a-z0-9]*:[0-9]*\).*/\1/p' /proc/cmdline)
hil_cycle=${hil_spec%%:*}
hil_s=${hil_spec##*:}
hil_trip_s=$(sed -n 's/.*hevlab\.trip=\([0-9]*\).*/\1/p' /proc/cmdline)
hil_trip_s=${hil_trip_s:-10}
hil_bench=bench_a
hil_bus=socketcan:vcan0

# jget FILE KEY: the number after "KEY": in a summary.json (the keys asked for occur once).
jget() { sed -n "s/.*\"$2\":\(-\{0,1\}[0-9.e+-]*\).*/\1/p" "$1" | head -n 1; }

# An awk function for both readers below: 1 for an id#data the master sends (NMT 0x000, SYNC
# 0x080, RPDO1-4 and SDO requests: CANOPEN function codes 4-12 even, its heartbeat 0x77F), else 0;
# worked out once per id (busybox awk under TCG is slow per operation).
MASTER_AWK='
function master_frame(f,  h, id, v, fc) {
  h = index(f, "#"); id = substr(f, 1, h - 1)
  if (!(id in cls_)) {
    v = -1
    if (h == 4) v = (index(H_, substr(id, 1, 1)) - 1) * 256 + (index(H_, substr(id, 2, 1)) - 1) * 16 + index(H_, substr(id, 3, 1)) - 1
    fc = int(v / 128)
    cls_[id] = (v == 0 || v == 128 || v == 1919 || (fc >= 4 && fc <= 12 && fc % 2 == 0)) ? 1 : 0
  }
  return cls_[id]
}
BEGIN { H_ = "0123456789ABCDEF" }'

# observe LOG: candump -L's log counted, as KEY=VALUE lines (sourced by the checks): syncs,
# sync_first/sync_last (s), c_<ID> (frames per id), master (the frames the master sends: NMT,
# SYNC, RPDOs, SDO requests, its heartbeat 0x77F), drops (candump -d's DROPCOUNT lines), nmt_t
# (the time of the first 000#0201, "none"), qs_syncs_1/qs_syncs_2 (SYNCs from that frame to the
# first RPDO1 of node 1/2 with controlword 0x0002 and 0 torque, quick stop at 0 N m; -1: none).
observe() {
  awk "$MASTER_AWK"'
  /^DROPCOUNT/ { drops++; next }
  /^\(/ {
    n++
    h = index($3, "#"); id = substr($3, 1, h - 1)
    c[id]++
    if (master_frame($3)) nm++
    if (id == "080") { t = $1; syncs++; if (syncs == 1) sf = t; sl = t; since++ }
    else if (id == "000" && nmt_t == "" && substr($3, 5) == "0201") { nmt_t = substr($1, 2, length($1) - 2); since = 0 }
    else if (nmt_t != "" && (id == "201" || id == "202") && substr($3, 5, 8) == "02000000") {
      if (id == "201" && q1 == "") q1 = since
      if (id == "202" && q2 == "") q2 = since
    }
  }
  END {
    sf = substr(sf, 2, length(sf) - 2); sl = substr(sl, 2, length(sl) - 2)
    printf "syncs=%d\nsync_first=%s\nsync_last=%s\nmaster=%d\ndrops=%d\nframes=%d\n", syncs, sf, sl, nm, drops, n
    printf "nmt_t=%s\nqs_syncs_1=%s\nqs_syncs_2=%s\n", nmt_t == "" ? "none" : nmt_t, q1 == "" ? -1 : q1, q2 == "" ? -1 : q2
    for (k in c) printf "c_%s=%d\n", k, c[k]
  }' "$1"
}

# mframes LOG: the frames the master sends, id#data one per line, in the log's order.
mframes() {
  awk "$MASTER_AWK"' /^\(/ && master_frame($3) { print $3 }' "$1"
}

# observer_start LOG: the observer, candump -L of vcan0 with drop monitoring (-d) and a 4 MiB
# receive buffer (SO_RCVBUFFORCE), in the background; returns once it is bound.
observer_start() {
  before=$(entries vcan0)
  candump -L -d -r 4194304 vcan0 >"$1" 2>/tmp/candump.err &
  cd_pid=$!
  wait_for more_entries vcan0 "$before"
}
# drives_start: hevlab drives sim on vcan0 in the background; returns once its socket is bound
# (or it has ended).
drives_up() { more_entries vcan0 "$before" || ! kill -0 "$dp" 2>/dev/null; }
drives_start() {
  before=$(entries vcan0)
  hevlab drives sim --bus $hil_bus --bench $hil_bench >/tmp/drives.log 2>&1 &
  dp=$!
  wait_for drives_up
}
drives_stop() { kill -INT "$dp" 2>/dev/null; wait "$dp" 2>/dev/null; }
# e_run TRACE: consumed and recovered energy (Wh) over the run: the last row less the first (the
# DC source's meter counts from the drives' start; before the first SYNC it meters the standby)
e_run() {
  awk -F, '/^time_s,/ { for (i = 1; i <= NF; i++) { if ($i == "consumed_wh") kc = i; if ($i == "recovered_wh") kr = i } }
           /^[0-9]/ && kc && kr { if (!n++) { c0 = $kc; r0 = $kr } c = $kc; r = $kr }
           END { if (n) printf "%.5f %.5f\n", c - c0, r - r0 }' "$1"
}

# ---- 1. hevlab runs here -------------------------------------------------------------------------
nlib=$(ls /opt/hevlab/lib | wc -l)
if hevlab --help >/tmp/out 2>&1 && grep -q '^usage: hevlab COMMAND' /tmp/out; then
  ok "hevlab runs in the guest (the host's binary, $nlib shared objects named by ldd, its loader)"
  hil_run=1
else
  no "hevlab runs in the guest: $(grep -v '^ *$' /tmp/out | head -n 1)"
  detail /tmp/out
  # the eight checks below, each a failure that says why (the host counts them)
  for c in "loop run on vcan0" "candump: SYNCs and TPDOs" "no frame lost" "energies against the mem: run" \
           "NMT stop trips the master" "quick stop within two SYNCs" "trace and summary up to the trip" \
           "--capture against candump"; do
    no "$c: not run (hevlab does not run in the guest)"
  done
  hil_run=0
fi
# checks 2-9 (their variables stay global: the console shows them on a failure)
hil_checks() {

# ---- 2. the loop on vcan0: drives sim + bench run, candump the observer --------------------------
t0=$(cut -d' ' -f1 /proc/uptime)
observer_start /tmp/hil.log
drives_start
hevlab bench run --bus $hil_bus --bench $hil_bench --cycle "$hil_cycle" --duration "$hil_s" \
  --out /tmp/hil --no-plots >/tmp/hil.out 2>/tmp/hil.err
hil_rc=$?
usleep 200000   # the last frames reach candump
drives_stop
candump_stop
t1=$(cut -d' ' -f1 /proc/uptime)
up "loop run: $hil_s s of $hil_cycle in $(echo "$t0 $t1" | awk '{printf "%.1f", $2 - $1}') s of guest time"
hs=/tmp/hil/summary.json
{ cat /tmp/hil.err /tmp/drives.log; grep -o '"hil":.*' $hs; } >/dev/console 2>&1
if [ $hil_rc -eq 0 ] && grep -q '"tripped":false' $hs && [ -s /tmp/hil/trace.csv ]; then
  ok "bench run + drives sim on socketcan:vcan0: $hil_s s of $hil_cycle, two processes, not tripped ($(grep -o '"sched_fifo":[a-z]*' $hs | tr -d '"'), $(grep -o '"overruns":[0-9]*' $hs | tr -d '"'), compute p99 $(grep -o '"compute_us":{[^}]*' $hs | sed 's/.*"p99":\([0-9.]*\).*/\1/') us)"
else
  no "bench run + drives sim on socketcan:vcan0 ($hil_s s of $hil_cycle): exit $hil_rc"
  cat /tmp/hil.err /tmp/drives.log >/tmp/d 2>&1; detail /tmp/d 16
fi
observe /tmp/hil.log >/tmp/hil.obs
. /tmp/hil.obs
m_syncs=$(jget $hs syncs)
d_syncs=$(sed -n 's/.*: \([0-9]*\) SYNCs,.*/\1/p' /tmp/drives.log)
d_in=$(sed -n 's/.*SYNCs, \([0-9]*\) frames in.*/\1/p' /tmp/drives.log)
# 3. every SYNC on the bus, and each node's TPDO1 and TPDO2 once per SYNC
tp_bad=""
for cob in 181 182 183 281 282 283; do
  eval "n=\${c_$cob:-0}"
  [ "$n" = "$syncs" ] || tp_bad="$tp_bad $cob:$n"
done
period=$(echo "$sync_first $sync_last $syncs" | awk '$3 > 1 {printf "%.4f", ($2 - $1) * 1000 / ($3 - 1)}')
if [ "$syncs" -gt 0 ] && [ "$syncs" = "$m_syncs" ] && [ "$syncs" = "$d_syncs" ] && [ -z "$tp_bad" ] &&
   [ "$drops" = 0 ] && echo "$period" | awk '{exit !($1 > 9.99 && $1 < 10.01)}'; then
  ok "candump sees every SYNC ($syncs = the master's = the drives'; mean period $period ms) and each node's TPDO1/TPDO2 once per SYNC; candump dropped none"
else
  no "candump: SYNCs $syncs (master $m_syncs, drives $d_syncs), mean period $period ms, TPDOs not one per SYNC:${tp_bad:- none}, candump drops $drops"
fi
# 4. no frame lost either way: the drives took every frame the master sent, the master every TPDO
missed=$(for k in tpdo_missed_dm tpdo_missed_dyno tpdo_missed_source tpdo_late; do jget $hs $k; done | tr '\n' ' ')
missed=${missed% }
if [ -n "$d_in" ] && [ "$d_in" = "$master" ] && [ "$missed" = "0 0 0 0" ]; then
  ok "no frame lost: drives sim received the $master frames the master sent (candump's count), the master every TPDO of every SYNC (missed DM, dyno, source, late: $missed)"
else
  no "frames lost: drives sim received ${d_in:-?} frames, candump saw $master from the master; the master's missed DM, dyno, source, late: $missed"
  grep '^c_' /tmp/hil.obs | sort | tr '\n' ' ' >/tmp/d; detail /tmp/d
fi
# 5. the energies of the same run on mem: (lockstep, the drives in-process, this same CPU)
hevlab bench run --bus mem:ref --drives sim --bench $hil_bench --cycle "$hil_cycle" --duration "$hil_s" \
  --out /tmp/ref --no-plots >/tmp/ref.out 2>&1
ref_rc=$?
e_can=$(e_run /tmp/hil/trace.csv)
e_mem=$(e_run /tmp/ref/trace.csv)
# rows where the DM torque of the two traces differs (by one PDO quantum, 0.13 N m, where seen)
qrows=$(awk -F, 'FNR == 1 { f++ } /^time_s,/ { for (i = 1; i <= NF; i++) if ($i == "dm_torque_nm") k[f] = i }
                 /^[0-9]/ && f == 1 { a[$1] = $k[1] } /^[0-9]/ && f == 2 { n++; if (a[$1] != $k[2]) d++ }
                 END { printf "%d of %d", d, n }' /tmp/hil/trace.csv /tmp/ref/trace.csv)
# within 0.05 % of the consumed energy each (6 J on NEDC's 32 s): real time and lockstep differ by
# a torque or velocity quantum on a few rows (the count is in the line); 1.5 J was seen here
if [ $ref_rc -eq 0 ] && [ -n "$e_can" ] && [ -n "$e_mem" ] &&
   echo "$e_can $e_mem" | awk '{d = $1 - $3; r = $2 - $4; t = 0.0005 * $3
                                exit !(d < t && -d < t && r < t && -r < t && $1 > 0)}'; then
  ok "energies over the run equal the same run on mem: within 0.05 % (consumed, recovered in Wh: socketcan $e_can, mem $e_mem; DM torque apart on $qrows rows)"
else
  no "energies over the run against the same run on mem: (consumed, recovered in Wh: socketcan ${e_can:-?}, mem ${e_mem:-?}; DM torque apart on $qrows rows; mem: exit $ref_rc)"
  detail /tmp/ref.out
fi

# ---- 6. cansend of an NMT stop of node 1 trips the master ----------------------------------------
observer_start /tmp/trip.log
drives_start
hevlab bench run --bus $hil_bus --bench $hil_bench --cycle udds --duration "$hil_trip_s" --out /tmp/trip \
  --no-plots --capture /tmp/trip.cap.log >/tmp/trip.out 2>/tmp/trip.err &
mp=$!
# two seconds after the first SYNC: the nodes are operational and enabled
wait_for grep -q ' 080#' /tmp/trip.log && sleep 2 && cansend vcan0 000#0201
wait $mp
trip_rc=$?
usleep 200000
drives_stop
candump_stop
cat /tmp/trip.err /tmp/drives.log >/dev/console
ht=/tmp/trip/summary.json
cause=$(sed -n 's/.*"trip_cause":"\([^"]*\)".*/\1/p' $ht)
if [ $trip_rc -eq 1 ] && grep -q '"tripped":true' $ht &&
   [ "$cause" = "NMT command 0x02 to node 1 seen on the bus (another master?)" ] &&
   grep -q 'trip at t = .*NMT command 0x02 to node 1' /tmp/trip.err; then
  ok "cansend vcan0 000#0201 (NMT stop, node 1) trips the master: exit 1, cause '$cause' at $(jget $ht trip_t_s) s"
else
  no "cansend vcan0 000#0201 trips the master (exit $trip_rc, cause '$cause')"
  cat /tmp/trip.err >/tmp/d; detail /tmp/d
fi
observe /tmp/trip.log >/tmp/trip.obs
. /tmp/trip.obs
# 7. the safe state on the bus: both drives commanded quick stop at 0 N m within two SYNCs
if [ "$nmt_t" != none ] && [ "$qs_syncs_1" -ge 0 ] && [ "$qs_syncs_1" -le 2 ] && [ "$qs_syncs_2" -ge 0 ] &&
   [ "$qs_syncs_2" -le 2 ]; then
  ok "candump: after the NMT stop both drives get RPDO1 quick stop (0x0002) at 0 N m within two SYNCs (node 1 after $qs_syncs_1, node 2 after $qs_syncs_2)"
else
  no "candump: quick stop at 0 N m within two SYNCs of the NMT stop (NMT frame at $nmt_t s; SYNCs before the quick stop: node 1 $qs_syncs_1, node 2 $qs_syncs_2; -1: none)"
fi
# 8. trace and summary complete up to the trip
tt=$(jget $ht trip_t_s)
last=$(tail -n 1 /tmp/trip/trace.csv | cut -d, -f1)
rows=$(grep -c '^[0-9]' /tmp/trip/trace.csv)
if [ -n "$tt" ] && [ -n "$last" ] && grep -q '"energy_wh"' $ht &&
   echo "$tt $last $rows" | awk '{d = $1 - $2; if (d < 0) d = -d; exit !(d < 0.011 && $3 >= $2 * 100 && $2 > 1)}'; then
  ok "trace.csv and summary.json complete up to the trip ($rows rows, the last at $last s; trip at $tt s)"
else
  no "trace.csv and summary.json up to the trip (trip at ${tt:-?} s, last row ${last:-?} s, ${rows:-?} rows)"
fi
# 9. hevlab's own capture (--capture) of the trip run against candump and summary.json's counts
# (in the trip run: its writer thread wakes every millisecond, which doubles the guest's work in
# a long run; here it also shows the capture complete up to the trip). The NMT frame cansend
# injected is received by the master, not sent: left out of the comparison of its frames.
b_out=$(jget $ht bus_frames_out)
b_in=$(jget $ht bus_frames_in)
cap_n=$(sed -n 's/.*"capture":{[^}]*"frames":\([0-9]*\).*/\1/p' $ht)
cap_drop=$(sed -n 's/.*"capture":{[^}]*"dropped":\([0-9]*\).*/\1/p' $ht)
mframes /tmp/trip.log | grep -vx '000#0201' >/tmp/trip.m.cd
mframes /tmp/trip.cap.log | grep -vx '000#0201' >/tmp/trip.m.cap
m_sent=$(wc -l </tmp/trip.m.cd)
cap_lines=$(grep -c '^(' /tmp/trip.cap.log)
nodes_cd=$((frames - master))
if [ -n "$b_out" ] && [ "$b_out" = "$m_sent" ] && cmp -s /tmp/trip.m.cd /tmp/trip.m.cap && [ "$cap_drop" = 0 ] &&
   [ "$cap_n" = "$cap_lines" ] && [ "$cap_n" = $((b_in + b_out)) ] && [ "$b_in" -le $((nodes_cd + 1)) ] &&
   grep -q ' 000#0201$' /tmp/trip.cap.log; then
  ok "hevlab's --capture against candump, up to the trip: the master's $b_out frames (summary's bus_frames_out) line for line as candump saw them; $cap_n frames = bus_frames_in + bus_frames_out, none dropped, the NMT stop among them; $b_in received of the nodes' $nodes_cd + 1 on the bus"
else
  no "hevlab's --capture against candump: bus_frames_out ${b_out:-?} (candump: $m_sent), capture ${cap_n:-?} frames ($cap_lines lines, ${cap_drop:-?} dropped), bus_frames_in ${b_in:-?} (candump's node frames: $nodes_cd + 1)"
  diff /tmp/trip.m.cd /tmp/trip.m.cap >/tmp/d; detail /tmp/d
fi
}
[ "$hil_run" = 1 ] && hil_checks
