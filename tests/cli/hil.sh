#!/bin/sh
# CLI suite of [hil]: hevlab bench run over the CANopen path in lockstep on mem: with the
# simulated drives in-process (--drives sim) against hevlab bench sim on 300 s of UDDS (the
# differences are the PDO scaling: torque in per mille of rated, velocity in 0.1 rpm); the EDS
# files; fault injection (drive fault, 1 % frames lost); boot-up timeout and bad input. About 15 s.
set -u
. "$(dirname "$0")/lib/common.sh"
DATA=$(dirname "$0")/../../data
DUR=${HIL_DURATION:-300}

check "bench run --help" "$H" bench run --help
check "drives --help" "$H" drives --help

# The shipped EDS files are what the simulated nodes' dictionaries say.
mkdir -p "$T/eds"
if "$H" drives eds --out "$T/eds" && diff -r "$T/eds" "$DATA/eds" >"$T/diff"; then
  ok "data/eds/ is what hevlab drives eds writes"
else
  no "data/eds/ is what hevlab drives eds writes"; head -5 "$T/diff"
fi

"$H" bench sim --bench bench_a --cycle udds --duration "$DUR" --out "$T/sim" --no-plots >/dev/null 2>"$T/err.sim" ||
  no "bench sim runs"
if "$H" bench run --bus mem:hil --drives sim --bench bench_a --cycle udds --duration "$DUR" \
    --out "$T/run" --no-plots >"$T/run.out" 2>"$T/err.run"; then
  ok "bench run --drives sim (lockstep, mem:) runs ${DUR} s of UDDS"
else
  no "bench run --drives sim (lockstep, mem:) runs"; head -3 "$T/err.run"
fi
# the same trace columns and summary keys as bench sim, plus the hil object
python3 - "$T/sim" "$T/run" <<'PY' && ok "same trace.csv columns and summary keys as bench sim, no lost TPDO" || no "same trace.csv columns and summary keys, no lost TPDO"
import json, sys
a, b = sys.argv[1], sys.argv[2]
ha = open(a + "/trace.csv").readline(); hb = open(b + "/trace.csv").readline()
assert ha == hb, (ha, hb)
sa = json.load(open(a + "/summary.json")); sb = json.load(open(b + "/summary.json"))
missing = set(sa) - set(sb)
assert not missing, missing
h = sb["hil"]
assert h["tpdo_missed_dm"] == 0 and h["tpdo_missed_dyno"] == 0 and h["tpdo_missed_source"] == 0, h
assert h["syncs"] >= 100 * float(sys.argv[1] and sa["duration_s"]), h
assert not h["tripped"], h
for k in ("consumed", "recovered", "net"):
    x, y = sa["energy_wh"][k], sb["energy_wh"][k]
    assert abs(y - x) <= 0.002 * abs(x) + 0.02, (k, x, y)
PY
# hevlab compare: slope and offset near zero; the rest is the PDO scaling (rated torque / 1000)
for sig in dm_torque_nm dyno_torque_nm speed_mps; do
  if "$H" compare "$T/sim/trace.csv" "$T/run/trace.csv" --signal $sig --json >"$T/cmp.json" 2>"$T/err"; then
    python3 - "$T/cmp.json" $sig <<'PY' && ok "compare $sig (CANopen vs bench sim): slope, offset near zero" || no "compare $sig: slope, offset near zero ($(cat "$T/cmp.json"))"
import json, sys
d = json.load(open(sys.argv[1])); sig = sys.argv[2]
lim = {"dm_torque_nm": (1e-3, 0.02, 0.2), "dyno_torque_nm": (1e-3, 0.02, 0.2),
       "speed_mps": (1e-3, 0.001, 0.01)}[sig]
m, c, rms = abs(d["slope"]), abs(d["offset"]), d["rms_difference"]
assert m < lim[0] and c < lim[1] and rms < lim[2], d
PY
  else
    no "compare $sig runs"; head -2 "$T/err"
  fi
done

# A drive fault (injected at 20 s): EMCY 0x2310 trips the master; both drives to quick stop;
# exit 1; trace and summary kept up to the trip.
"$H" bench run --bus mem:hil --drives sim --bench bench_a --cycle udds --duration 60 \
  --out "$T/fault" --no-plots --fault-at 20 >"$T/out" 2>"$T/err"
rc=$?
python3 - "$T/fault" <<'PY' && [ $rc -eq 1 ] && grep -q "0x2310" "$T/err" && ok "drive fault: EMCY trips, exit 1, outputs up to the trip" || no "drive fault: EMCY trips (rc=$rc: $(head -c 300 "$T/err"))"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["safety_stop"] and s["hil"]["tripped"], s["hil"]
assert "0x2310" in s["hil"]["trip_cause"], s["hil"]
assert abs(s["hil"]["trip_t_s"] - 20.0) < 0.021, s["hil"]
rows = open(sys.argv[1] + "/trace.csv").read().splitlines()
assert abs(float(rows[-1].split(",")[0]) - 20.0) < 0.021, rows[-1]
PY

# 1 % of the frames lost at the drives (a fixed pseudo-random sequence): over 30 s the run goes
# on; lost SYNCs are counted as missed TPDOs, a lost RPDO holds the last command one period.
if "$H" bench run --bus mem:hil --drives sim --bench bench_a --cycle udds --duration 30 \
    --out "$T/drop" --no-plots --drop-pct 1 >"$T/out" 2>"$T/err"; then
  python3 - "$T/drop" <<'PY' && ok "1 % of frames lost: the run completes, the losses are counted" || no "1 % frames lost: counted"
import json, sys
h = json.load(open(sys.argv[1] + "/summary.json"))["hil"]
assert h["tpdo_missed_dm"] > 0 and not h["tripped"], h
PY
else
  no "1 % of frames lost: the run completes ($(head -c 300 "$T/err"))"
fi
# 30 % lost: two SYNCs in a row go missing at once: TPDO timeout, both drives to quick stop.
"$H" bench run --bus mem:hil --drives sim --bench bench_a --cycle udds --duration 30 \
  --out "$T/drop30" --no-plots --drop-pct 30 >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 1 ] && grep -q "TPDO timeout: no TPDO1 from" "$T/err" && grep -q '"tripped": *true' "$T/drop30/summary.json" &&
  ok "30 % of frames lost: TPDO timeout trips the run, outputs kept" || no "30 % frames lost: TPDO timeout (rc=$rc: $(head -c 300 "$T/err"))"

# No drives on the bus: the boot-up wait names the missing nodes; nothing left in --out.
expect_exit "no drives: boot-up timeout names the nodes" 1 "no boot-up or heartbeat in 200 ms from DM drive (node 1)" \
  "$H" bench run --bus mem:nobody --bench bench_a --cycle udds --out "$T/none" --boot-timeout-ms 200
[ ! -e "$T/none/trace.csv" ] && ok "a failed start leaves no trace" || no "a failed start leaves no trace"
expect_exit "bench run without --bus" 2 "bus is required" "$H" bench run --bench bench_a --cycle udds --out "$T/x"
expect_exit "--drives sim needs mem:" 1 "needs a mem: bus" \
  "$H" bench run --bus udp:239.74.163.2 --drives sim --bench bench_a --cycle udds --out "$T/x"
expect_exit "--drop-pct needs --drives sim" 2 "need --drives sim" \
  "$H" bench run --bus mem:x --drop-pct 1 --bench bench_a --cycle udds --out "$T/x"
expect_exit "drives sim without --bench" 2 "are required" "$H" drives sim --bus mem:x
expect_exit "drives sim: bad bus" 1 "drives sim" "$H" drives sim --bus bogus:x --bench bench_a
