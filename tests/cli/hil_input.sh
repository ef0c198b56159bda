#!/bin/sh
# CLI suite of [hil]'s user-facing run: --capture (.log read back by can-utils' log2asc, .pcap
# by tshark's CANopen dissector: their counts equal summary.json's), driver mode's live input
# (a timed stdin stream in lockstep, the dead-man, bad lines), the E-stops (estop line, SIGTERM,
# SIGINT, the e key and Ctrl-C on a pseudo-terminal), each ending in the safe state with the cause
# in summary.json and whole trace rows. About 30 s (the key runs are real time).
set -u
. "$(dirname "$0")/lib/common.sh"
HERE=$(dirname "$0")
RUN="bench run --bus mem:in --drives sim --bench bench_a --cycle udds --no-plots"

# whole DIR: trace.csv rows as wide as its header, ending in a newline; summary.json parses
whole() {
  python3 - "$1" <<'PY'
import json, sys
d = sys.argv[1]
json.load(open(d + "/summary.json"))
raw = open(d + "/trace.csv").read()
assert raw.endswith("\n"), "trace.csv ends inside a row"
rows = [r for r in raw.splitlines() if not r.startswith("#")]
n = rows[0].count(",")
assert all(r.count(",") == n for r in rows[1:]), "a row of another width"
PY
}

# ---- captures ----
"$H" $RUN --duration 10 --out "$T/cl" --capture "$T/c.log" >"$T/out" 2>"$T/err" ||
  no "bench run --capture c.log runs ($(head -c 300 "$T/err"))"
if command -v log2asc >/dev/null; then
  log2asc -I "$T/c.log" -O "$T/c.asc" in >"$T/err" 2>&1 || no "log2asc reads the capture"
  python3 - "$T/cl/summary.json" "$T/c.log" "$T/c.asc" <<'PY' && ok "capture .log: candump -L lines, log2asc reads every frame, counts = summary.json's" || no "capture .log counts"
import json, re, sys
h = json.load(open(sys.argv[1]))["hil"]
lines = open(sys.argv[2]).read().splitlines()
pat = re.compile(r"^\(\d{10}\.\d{6}\) in [0-9A-F]{3}#([0-9A-F]{2}){0,8}$")
bad = [l for l in lines if not pat.match(l)]
assert not bad, bad[:3]
n = h["bus_frames_in"] + h["bus_frames_out"]
assert len(lines) == n == h["capture"]["frames"] and h["capture"]["dropped"] == 0, (len(lines), n, h["capture"])
asc = [l for l in open(sys.argv[3]) if " Rx " in l]
assert len(asc) == n, (len(asc), n)
syncs = sum(1 for l in lines if l.endswith(" 080#"))
assert syncs == h["syncs"], (syncs, h["syncs"])
PY
else
  no "log2asc (can-utils, docs/packages.txt) is installed"
fi
"$H" $RUN --duration 10 --out "$T/cp" --capture "$T/c.pcap" >"$T/out" 2>"$T/err" ||
  no "bench run --capture c.pcap runs ($(head -c 300 "$T/err"))"
tshark -r "$T/c.pcap" -d can.subdissector,canopen -T fields -e canopen.function_code \
  -e can.id >"$T/pcap.txt" 2>"$T/err" || no "tshark reads the capture ($(head -c 200 "$T/err"))"
python3 - "$T/cp/summary.json" "$T/pcap.txt" <<'PY' && ok "capture .pcap: tshark's CANopen dissector reads every frame; SYNCs and TPDO1s = summary.json's" || no "capture .pcap counts"
import json, sys
h = json.load(open(sys.argv[1]))["hil"]
rows = [r.split("\t") for r in open(sys.argv[2]).read().splitlines()]
n = h["bus_frames_in"] + h["bus_frames_out"]
assert len(rows) == n == h["capture"]["frames"], (len(rows), n)
fc = [int(r[0], 16) if r[0] else -1 for r in rows]
assert fc.count(0x1) == h["syncs"], (fc.count(0x1), h["syncs"])       # SYNC: function code 0001b
assert fc.count(0x3) == 3 * h["syncs"], (fc.count(0x3), h["syncs"])   # TPDO1 of nodes 1, 2, 3
PY

# ---- the stdin stream in lockstep ----
printf '# pedals\n0 accel 0.3\n0.5 accel 0.3\n1 accel 0.3\n1.5 brake 0.05\n1.5 accel 0\n2 release\n' |
  "$H" $RUN --duration 4 --mode driver --driver stdin --out "$T/s" >"$T/out" 2>"$T/err"
rc=$?
python3 - "$T/s" <<'PY' && [ $rc -eq 0 ] && [ "$(grep -c 'live input silent for 1.0 s at t = 3.01 s' "$T/err")" -eq 1 ] && ok "stdin stream: pedals at their bench times, the dead-man once at 3.01 s" || no "stdin stream (rc=$rc: $(head -c 300 "$T/err"))"
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
assert s["driver"] == "stdin" and not s["hil"]["tripped"], s["hil"]
li = s["live_input"]
assert li["lines"] == 7 and li["deadman_entries"] == 1 and abs(li["deadman_first_t_s"] - 3.01) < 1e-6, li
rows = list(csv.DictReader(r for r in open(d + "/trace.csv") if not r.startswith("#")))
at = {round(float(r["time_s"]), 2): r for r in rows}
peak = 120.0  # bench A's DM: the accelerator's full travel; the brake pedal reaches 4x
assert abs(float(at[0.2]["dm_torque_ref_nm"]) - 0.3 * peak) < 1e-3, at[0.2]
assert abs(float(at[1.7]["dm_torque_ref_nm"]) + 0.05 * 4 * peak) < 1e-3, at[1.7]
assert float(at[2.5]["dm_torque_ref_nm"]) == 0.0, at[2.5]
v = float(at[3.0]["vehicle_speed_mps"])
assert v > 0.1, v  # still rolling when the dead-man takes over...
assert float(at[3.01]["dm_torque_ref_nm"]) < 0, at[3.01]  # ...and brakes gently
PY
whole "$T/s" || no "stdin stream: whole outputs"

# a bad line: an E-stop that names it; safe state, outputs kept, exit 1
printf '0 accel 0.3\n0.5 accel 0.3\n0.7 acel 0.3\n1 accel 0.3\n' |
  "$H" $RUN --duration 4 --mode driver --driver stdin --out "$T/b" >"$T/out" 2>"$T/err"
rc=$?
python3 - "$T/b" <<'PY' && [ $rc -eq 1 ] && grep -q "stdin line 3: unknown command 'acel'" "$T/err" && whole "$T/b" && ok "a bad stdin line: E-stop naming line 3, quick stop, outputs whole, exit 1" || no "bad stdin line (rc=$rc: $(head -c 300 "$T/err"))"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
h = s["hil"]
assert h["tripped"] and h["estop"] and s["safety_stop"], h
assert h["trip_cause"].startswith("E-stop: live input: stdin line 3: unknown command 'acel'"), h
assert h["trip_t_s"] <= 0.51, h  # the run waits for the stream: it never passes line 2's time
PY

# the estop command
printf '0 accel 0.3\n0.5 accel 0.3\n1 estop\n2 accel 0.3\n' |
  "$H" $RUN --duration 4 --mode driver --driver stdin --out "$T/e" --capture "$T/e.log" >"$T/out" 2>"$T/err"
rc=$?
python3 - "$T/e" "$T/e.log" <<'PY' && [ $rc -eq 1 ] && whole "$T/e" && ok "estop line: trip at the next tick (1.01 s), cause in summary.json, capture whole" || no "estop line (rc=$rc: $(head -c 300 "$T/err"))"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
h = s["hil"]
assert h["estop"] and h["trip_cause"] == "E-stop: estop on stdin line 3 (bench time 1.000 s)", h
assert abs(h["trip_t_s"] - 1.01) < 1e-9, h
rows = [r for r in open(sys.argv[1] + "/trace.csv") if not r.startswith("#")]
col = rows[0].split(",").index("dm_torque_ref_nm")
last = rows[-1].split(",")
assert abs(float(last[0]) - 1.01) < 1e-9 and float(last[col]) == 0.0, last[:9]
n = sum(1 for _ in open(sys.argv[2]))
assert n == h["bus_frames_in"] + h["bus_frames_out"] == h["capture"]["frames"], (n, h)
PY

# a stream that stalls in lockstep (the run waits for it): a signal still E-stops at once
mkfifo "$T/fifo"
"$H" $RUN --duration 6 --mode driver --driver stdin --out "$T/w" <"$T/fifo" >"$T/out" 2>"$T/err" &
pid=$!
(printf '0 accel 0.3\n0.5 accel 0.3\n'; exec sleep 20) >"$T/fifo" &
feeder=$!
sleep 2
kill -TERM $pid
wait $pid
kill $feeder 2>/dev/null
python3 - "$T/w" <<'PY' && whole "$T/w" && ok "a lockstep run waiting for its stream: SIGTERM E-stops at the tick it waits in (0.51 s)" || no "stalled stream and SIGTERM ($(head -c 300 "$T/err"))"
import json, sys
h = json.load(open(sys.argv[1] + "/summary.json"))["hil"]
assert h["trip_cause"] == "E-stop: SIGTERM" and abs(h["trip_t_s"] - 0.51) < 1e-9, h
PY

# the replay driver on bench run: bench sim's driver-mode trace replayed over the CANopen path
"$H" bench sim --bench bench_a --cycle udds --duration 30 --mode driver --out "$T/rs" --no-plots >"$T/out" 2>"$T/err" &&
  "$H" $RUN --duration 30 --mode driver --driver "replay:$T/rs/trace.csv" --out "$T/rr" >"$T/out" 2>"$T/err" &&
  "$H" compare "$T/rs/trace.csv" "$T/rr/trace.csv" --signal speed_mps --json >"$T/cmp.json" 2>"$T/err"
rc=$?
python3 - "$T/rs" "$T/rr" "$T/cmp.json" <<'PY' && [ $rc -eq 0 ] && ok "--driver replay on bench run: bench sim's driver trace replayed, speed RMS < 0.01 m/s, energies within 0.5 %" || no "--driver replay on bench run (rc=$rc: $(head -c 300 "$T/err"))"
import json, sys
a = json.load(open(sys.argv[1] + "/summary.json")); b = json.load(open(sys.argv[2] + "/summary.json"))
assert b["driver"].startswith("replay:") and not b["hil"]["tripped"], b["hil"]
for k in ("consumed", "recovered"):
    x, y = a["energy_wh"][k], b["energy_wh"][k]
    assert abs(y - x) <= 0.005 * abs(x) + 0.01, (k, x, y)
assert json.load(open(sys.argv[3]))["rms_difference"] < 0.01
PY

# ---- signals: E-stops in any mode ----
# UDDS ten times over (13,690 s, minutes of lockstep even on a fast machine: a 600 s run once
# ended in under 2 s, before the signal); the signal goes once the trace has rows (booted)
python3 - "$T/udds10.csv" <<'PY'
import sys
rows = [l.split(",") for l in open("data/cycles/udds.csv").read().split()[1:]]
with open(sys.argv[1], "w") as f:
    f.write("time_s,speed_mps\n")
    for k in range(10):
        for t, v in rows[1 if k else 0:]:
            f.write("%d,%s\n" % (int(t) + k * int(rows[-1][0]), v))
PY
for sig in TERM INT; do
  "$H" bench run --bus mem:in --drives sim --bench bench_a --cycle "$T/udds10.csv" --no-plots --out "$T/sig$sig" --capture "$T/sig$sig.pcap" >"$T/out" 2>"$T/err$sig" &
  pid=$!
  i=0
  while [ $i -lt 300 ] && [ "$(cat "$T/sig$sig/trace.csv" 2>/dev/null | wc -l)" -lt 50 ]; do
    sleep 0.1; i=$((i + 1))
  done
  kill -$sig $pid
  wait $pid
  rc=$?
  n=$(tshark -r "$T/sig$sig.pcap" 2>/dev/null | wc -l)
  python3 - "$T/sig$sig" $sig "$n" <<'PY' && [ $rc -eq 1 ] && whole "$T/sig$sig" && ok "SIG$sig: E-stop at the next tick, cause in summary.json, trace and capture whole" || no "SIG$sig E-stop (rc=$rc: $(head -c 300 "$T/err$sig"))"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
h = s["hil"]
assert h["estop"] and h["tripped"] and h["trip_cause"].startswith("E-stop: SIG" + sys.argv[2]), h
assert s["safety_stop"] and 0 < h["trip_t_s"] < 13690, h  # the signal came after the boot
assert int(sys.argv[3]) == h["bus_frames_in"] + h["bus_frames_out"] == h["capture"]["frames"], (sys.argv[3], h)
rows = [r for r in open(sys.argv[1] + "/trace.csv") if not r.startswith("#")]
col = rows[0].split(",").index("dm_torque_ref_nm")
last = rows[-1].split(",")
assert abs(float(last[0]) - h["trip_t_s"]) < 1e-9, (last[:3], h)
assert float(last[col]) == 0.0, last[col]  # the trip's tick commands 0 N m (quick stop)
PY
done

# ---- keys on a pseudo-terminal (real time, 20 ms period: 5 overruns in a row are unlikely) ----
KEYS="bench run --bus mem:k --drives sim --realtime --period-ms 20 --bench bench_a --cycle udds --duration 30 --mode driver --driver keys --no-plots"
python3 "$HERE/../hil/pty_keys.py" "$T/k1.log" 1.0:3 0.5:w 0.5:e -- "$H" $KEYS --out "$T/k1" --capture "$T/k1.log.pcap" >"$T/k1.res" 2>&1
python3 - "$T/k1" <<'PY' && grep -q "rc 1" "$T/k1.res" && grep -q "terminal restored" "$T/k1.res" && grep -q "accelerator  40 %" "$T/k1.log" && whole "$T/k1" && ok "keys: 3 then w = 40 %, the e key E-stops, terminal restored" || no "keys: e key E-stop ($(cat "$T/k1.res"; tail -c 300 "$T/k1.log"))"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
h = s["hil"]
assert h["estop"] and h["trip_cause"] == "E-stop: key 'e'" and s["driver"] == "keys", h
c = h["capture"]  # real time: dated CLOCK_REALTIME at the tap, through the ring, none dropped
assert c["dropped"] == 0 and c["frames"] == h["bus_frames_in"] + h["bus_frames_out"] > 0, h
PY
n=$(tshark -r "$T/k1.log.pcap" 2>/dev/null | wc -l)
[ "$n" -eq "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["hil"]["capture"]["frames"])' "$T/k1/summary.json")" ] &&
  ok "keys: the real-time capture holds every frame (tshark: $n)" || no "keys: real-time capture ($n frames read by tshark)"
python3 "$HERE/../hil/pty_keys.py" "$T/k2.log" 1.0:5 1.5:. '0.8:\x03' -- "$H" $KEYS --deadman-ms 500 --out "$T/k2" >"$T/k2.res" 2>&1
python3 - "$T/k2" <<'PY' && grep -q "rc 1" "$T/k2.res" && grep -q "terminal restored" "$T/k2.res" && grep -q "live input silent for 0.5 s" "$T/k2.log" && whole "$T/k2" && ok "keys: the dead-man when the keys go silent, Ctrl-C E-stops (SIGINT), terminal restored" || no "keys: dead-man and Ctrl-C ($(cat "$T/k2.res"; tail -c 300 "$T/k2.log"))"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
h = s["hil"]
assert h["estop"] and h["trip_cause"] == "E-stop: SIGINT (Ctrl-C)", h
assert s["live_input"]["deadman_entries"] >= 2, s["live_input"]  # before the first key, after '5'
PY

# ---- bad options ----
expect_exit "--driver keys needs real time" 2 "needs a real-time run" \
  "$H" $RUN --mode driver --driver keys --out "$T/x"
expect_exit "--driver keys needs a terminal" 2 "needs a terminal on stdin" \
  "$H" $KEYS --out "$T/x" </dev/null
expect_exit "--capture needs .log or .pcap" 2 "ends in .log (candump -L) or .pcap" \
  "$H" $RUN --capture "$T/c.txt" --out "$T/x"
expect_exit "--deadman-ms needs live input" 2 "is for --driver keys or stdin" \
  "$H" $RUN --mode driver --deadman-ms 500 --out "$T/x"
expect_exit "--deadman-ms range" 2 "from 100 to 60000" \
  "$H" $RUN --mode driver --driver stdin --deadman-ms 5 --out "$T/x"
expect_exit "bench sim has no live input" 2 "keys and stdin are bench run's" \
  "$H" bench sim --bench bench_a --cycle udds --mode driver --driver stdin --out "$T/x"
expect_exit "bench run's messages say bench run" 2 "^hevlab: bench run: --mode must be" \
  "$H" $RUN --mode nope --out "$T/x"
