#!/bin/sh
# CLI suite of [hil] on the virtual bus: hevlab drives sim and hevlab bench run as two processes
# on udp: (python-can's udp_multicast) inside a private network namespace (unshare -n, as root:
# no datagram leaves the machine), a python-can observer (Debian's python3-can) checking the SYNC
# period and the PDO counts, and fault injection: NMT stop and EMCY from the observer, a short
# RPDO, garbage datagrams, frames delayed (drives sim --delay-ms), the drives process killed, the
# master killed. Each ends in the safe state of docs/hil.md. HIL_UDP_DURATION (default 300 s of
# UDDS) sets the long normal run.
# The runs that must complete (the normal run, garbage, a small delay) use bench A with
# [hil] tpdo_timeout_syncs = 10 (100 ms, the drives' own RPDO timeout): on this loaded 2-core VM
# a SCHED_FIFO process still sees stalls of up to 30 ms (hypervisor steal; the network softirq
# deferred to ksoftirqd, which is SCHED_OTHER); the default of 2 SYNCs tripped a 300 s run at
# 134 s with load 17, and 5 SYNCs a run beside another HIL run (docs/hil.md). Frames lost are
# gated on the observer's counts. The injected trips (NMT stop, EMCY, short RPDO) use bench A too:
# they trip at the next tick whatever the timeout. The TPDO-timeout cases (8 ms delay, drives
# killed) and the master-killed case keep the default of 2 SYNCs.
# A CI run on a shared VM once stalled these processes for over 100 ms (no load of ours: the
# suites run one after another), which tripped four cases on a TPDO timeout before what they
# inject. A case that fails on a TPDO timeout it did not inject is run again, at most 3 times in
# all, each retry said in a "# retry" line with the trip report; any other failure fails at once.
set -u
if [ "${HIL_NETNS:-}" != 1 ]; then
  if [ "$(id -u)" != 0 ] || ! command -v unshare >/dev/null 2>&1 || ! command -v ip >/dev/null 2>&1; then
    echo "not ok - hil_udp: needs root, unshare and ip for its private network namespace (make deps)"
    exit 0
  fi
  HIL_NETNS=1 exec unshare -n sh "$0" "$@"
fi
. "$(dirname "$0")/lib/common.sh"
PY=/usr/bin/python3
OBS="$PY $(dirname "$0")/../hil/pycan_observer.py"
G=239.74.163.2
BUS=udp:$G
DUR=${HIL_UDP_DURATION:-300}

if ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo; then
  ok "namespace: lo up with multicast and a 224.0.0.0/4 route"
else
  no "namespace set-up"; exit 0
fi
$PY -c "import can" 2>/dev/null && ok "python3-can importable" || { no "python3-can importable (make deps)"; exit 0; }
# the observer at SCHED_FIFO 60 when permitted (below the drives' 70 and the master's 80): a
# python process at normal priority lost 3 % of the SYNCs of a 300 s run under load 17
if chrt -f 60 true 2>/dev/null; then OBS="chrt -f 60 $OBS"; fi
CI="$T/bench_ci.ini"
{ cat "$(dirname "$0")/../../data/vehicles/bench_a.ini"; printf '\n[hil]\ntpdo_timeout_syncs = 10\n'; } >"$CI"

DP=""
BENCH=bench_a
start_drives() { # extra drives-sim options... (the bench file: $BENCH)
  "$H" drives sim --bus $BUS --bench "$BENCH" "$@" >"$T/drives.log" 2>&1 &
  DP=$!
  sleep 0.3
}
stop_drives() {
  [ -n "$DP" ] && kill -INT "$DP" 2>/dev/null && wait "$DP" 2>/dev/null
  DP=""
}
trap 'stop_drives; rm -rf "$T"' EXIT

# observe NAME SECONDS IDLE [args]: the observer in the background (op), once its bus is open
observe() {
  name=$1; secs=$2; idle=$3; shift 3
  : >"$T/$name.ready"
  $OBS $G "$secs" --until-idle "$idle" "$@" >"$T/$name.obs" 2>"$T/$name.ready" &
  op=$!
  i=0
  while ! grep -q ready "$T/$name.ready" && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
}

# run NAME DURATION [observer args] : bench run against the drives process, the observer beside
run() {
  name=$1; dur=$2; shift 2
  observe "$name" $((dur + 20)) 1.5 "$@"
  "$H" bench run --bus $BUS --bench "$BENCH" --cycle udds --duration "$dur" --out "$T/$name" \
    --no-plots >"$T/$name.out" 2>"$T/$name.err"
  rc=$?
  wait $op
}

# 1. the normal run: no frame lost, SYNC period and PDO counts as the observer sees them
normal_run() {
  BENCH=$CI
  start_drives
  run normal "$DUR"
  stop_drives
  BENCH=bench_a
  cp "$T/normal.err" "$T/last.err"
  [ $rc -eq 0 ] && return 0
  why="$(head -c 300 "$T/normal.err"); drives: $(tail -c 300 "$T/drives.log")"
  stalled "$T/normal.err" && return 2
  return 1
}
attempts normal_run "bench run over udp: ${DUR} s of UDDS, drives in another process"
$PY - "$T/normal/summary.json" <<'PY' 2>/dev/null || echo "# normal run: no summary.json"
import json, sys
h = json.load(open(sys.argv[1]))["hil"]
print("# normal run: %d SYNCs; TPDOs missed DM %d, dyno %d, source %d (longest run %d/%d SYNCs), "
      "outside the window %d/%d; %d overruns (%d in a row); wake-up late p50 %g p99 %g p99.9 %g "
      "max %g us; compute p50 %g p99 %g us; sched_fifo %s, mlockall %s"
      % (h["syncs"], h["tpdo_missed_dm"], h["tpdo_missed_dyno"], h["tpdo_missed_source"],
         h["tpdo_misses_in_row_max_dm"], h["tpdo_misses_in_row_max_dyno"],
         h["tpdo_outside_window_dm"], h["tpdo_outside_window_dyno"], h["overruns"],
         h["overruns_in_row_max"], h["late_us"]["p50"], h["late_us"]["p99"],
         h["late_us"]["p99_9"], h["late_us"]["max"], h["compute_us"]["p50"],
         h["compute_us"]["p99"], h["sched_fifo"], h["mlockall"]))
PY
$PY - "$T/normal" "$T/normal.obs" "$DUR" <<'PY' && ok "no frame lost (observer: one TPDO1/TPDO2 per node per SYNC), SYNC period 10 ms" || no "no frame lost, SYNC period, PDO counts"
import json, sys
h = json.load(open(sys.argv[1] + "/summary.json"))["hil"]
o = json.load(open(sys.argv[2])); dur = float(sys.argv[3])
# lost frames are gated on the observer's counts below (every TPDO of every SYNC was on the bus);
# the master's own "missed" also counts TPDOs that came a period late after a late wake-up (seen
# here with 2.7 ms of lateness and no overrun): reported in the summary, not gated (wall time)
n = o["syncs"]
assert n == h["syncs"] == int(dur * 100) + 1, (n, h["syncs"])
assert abs(o["period_ms_mean"] - 10.0) < 0.05, o
for cob in ("181", "182", "183", "281", "282", "283"):
    assert o["counts"][cob] == n, (cob, o["counts"].get(cob), n)
for cob in ("201", "202", "301", "302"):  # RPDO1/2 once per tick, + the enable steps and the stop
    assert n <= o["counts"][cob] <= n + 12, (cob, o["counts"].get(cob), n)
PY

# 2.-4. the observer injects: the master trips, both drives to quick stop, outputs kept, exit 1
trip_run() { # uses tc_name tc_kind tc_pat
  BENCH=$CI
  start_drives
  run "$tc_name" 8 --inject "$tc_kind" 3
  stop_drives
  BENCH=bench_a
  cp "$T/$tc_name.err" "$T/last.err"
  if [ $rc -eq 1 ] && grep -q "$tc_pat" "$T/$tc_name.err" &&
      grep -q '"tripped": *true' "$T/$tc_name/summary.json" && [ -s "$T/$tc_name/trace.csv" ]; then
    return 0
  fi
  why="rc=$rc: $(head -c 400 "$T/$tc_name.err")"
  stalled "$T/$tc_name.err" && return 2
  return 1
}
trip_case() { # name kind pattern title
  tc_name=$1; tc_kind=$2; tc_pat=$3
  attempts trip_run "$4"
}
trip_case nmt nmt-stop "NMT command 0x02 to node 1\|left operational" "observer's NMT stop of node 1 trips the master"
trip_case emcy emcy "EMCY from dyno drive (node 2): 0x1000" "observer's EMCY (node 2, 0x1000) trips the master"
trip_case short short-pdo "EMCY from DM drive (node 1): 0x8210" "a short RPDO: the drive's EMCY 0x8210 trips the master"
grep -q "dyno drive: quick stop\|quick stop, 0 N m" "$T/emcy.err" && ok "trip report says both drives quick stop at 0 N m" || no "trip report says quick stop"

# 5. garbage datagrams on the bus: counted and dropped by the CAN layer, the run goes on
garbage_run() {
  BENCH=$CI
  start_drives
  run garbage 6 --inject garbage 2
  stop_drives
  BENCH=bench_a
  cp "$T/garbage.err" "$T/last.err"
  [ $rc -eq 0 ] && return 0
  why="$(head -c 300 "$T/garbage.err")"
  stalled "$T/garbage.err" && return 2
  return 1
}
attempts garbage_run "garbage datagrams: dropped, the run completes"

expect_exit "drives sim --delay-ms on mem: refused" 2 "not on a mem: bus" \
  "$H" drives sim --bus mem:x --bench bench_a --delay-ms 3
expect_exit "drives sim --delay-ms -1 refused" 2 "--delay-ms must be 0 to 1000 ms, not '-1'" \
  "$H" drives sim --bus $BUS --bench bench_a --delay-ms -1
expect_exit "drives sim --jitter-ms abc refused" 2 "--jitter-ms must be 0 to 1000 ms, not 'abc'" \
  "$H" drives sim --bus $BUS --bench bench_a --jitter-ms abc
# 5b. frames delayed on their way into the drives (SYNC and RPDOs): 2 ms +- 1 ms of jitter is well
# inside the 5 ms SYNC window: the run completes with every TPDO in its window; 8 ms puts every
# reply outside the window: TPDO timeout after 2 SYNCs (bench A's default), the late TPDOs counted
delay2_run() {
  BENCH=$CI
  start_drives --delay-ms 2 --jitter-ms 1
  run delay2 25
  stop_drives
  BENCH=bench_a
  cp "$T/delay2.err" "$T/last.err"
  if [ $rc -eq 0 ] && grep -q "held by --delay-ms" "$T/drives.log" &&
      $PY -c "import json,sys; h=json.load(open(sys.argv[1]))['hil']; sys.exit(0 if h['tpdo_misses_in_row_max_dm'] < 5 and not h['tripped'] else 1)" "$T/delay2/summary.json"; then
    return 0
  fi
  why="$(head -c 300 "$T/delay2.err"); $(tail -c 200 "$T/drives.log")"
  stalled "$T/delay2.err" && return 2
  return 1
}
attempts delay2_run "frames delayed 2-3 ms: the run completes (25 s)"
start_drives --delay-ms 8
run delay8 8
stop_drives
if [ $rc -eq 1 ] && grep -q "TPDO timeout: no TPDO1 from .* for 2 SYNCs ([1-9][0-9]* TPDOs so far received outside the SYNC window)" "$T/delay8.err" &&
    grep -q '"tripped": *true' "$T/delay8/summary.json" && [ -s "$T/delay8/trace.csv" ]; then
  ok "frames delayed 8 ms (beyond the 5 ms SYNC window): TPDO timeout after 2 SYNCs, outputs kept"
else
  no "frames delayed 8 ms ($(head -c 400 "$T/delay8.err"))"
fi

# 6. the drives process killed: TPDO timeout within two periods, exit 1, trace up to the trip
start_drives
observe kill 30 1.5
"$H" bench run --bus $BUS --bench bench_a --cycle udds --duration 20 --out "$T/kill" --no-plots \
  >"$T/kill.out" 2>"$T/kill.err" &
mp=$!
sleep 6
kill -KILL "$DP"; wait "$DP" 2>/dev/null; DP=""
wait $mp; rc=$?
wait $op
$PY - "$T/kill" <<'PY' && [ $rc -eq 1 ] && grep -q "TPDO timeout" "$T/kill.err" && ok "drives process killed: TPDO timeout trips within two periods" || no "drives process killed (rc=$rc: $(head -c 300 "$T/kill.err"))"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
h = s["hil"]
assert h["tripped"] and "TPDO timeout" in h["trip_cause"], h
rows = open(sys.argv[1] + "/trace.csv").read().splitlines()
t_end = float(rows[-1].split(",")[0])
assert abs(t_end - h["trip_t_s"]) < 0.011, (t_end, h["trip_t_s"])
PY

# 7. the master killed: the simulated drives stop on their own (heartbeat consumer 100 ms / RPDO
# dead-man 100 ms): quick stop, then fault, with their EMCYs on the bus
master_run() {
  start_drives
  observe master 40 2
  "$H" bench run --bus $BUS --bench bench_a --cycle udds --duration 40 --out "$T/master" \
    --no-plots >/dev/null 2>"$T/master.err" &
  mp=$!
  sleep 25   # UDDS moves from 20 s on
  kill -KILL $mp; wait $mp 2>/dev/null
  wait $op
  sleep 0.5
  stop_drives
  cp "$T/master.err" "$T/last.err"
  if $PY - "$T/master.obs" <<'PY' && grep -q "DM fault, dyno fault" "$T/drives.log"; then
import json, sys
o = json.load(open(sys.argv[1]))
last = o["last_sync_s"]
nodes = {e["node"] for e in o["emcys"] if e["code"] in ("0x8130", "0x8250") and e["t_s"] - last < 0.2}
assert nodes == {1, 2}, o["emcys"]
PY
    return 0
  fi
  why="$(tail -c 300 "$T/drives.log")"
  stalled "$T/master.err" && return 2   # the master tripped before it was killed
  return 1
}
attempts master_run "master killed: both drives stop on their own (fault, EMCYs within 200 ms)"
