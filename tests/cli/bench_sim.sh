#!/bin/sh
# CLI suite of [bench-sim]: hevlab bench sim and hevlab compare: help, outputs (trace columns,
# summary keys, no NaN), the duality replay, bad input (exit 2, one line naming what and where),
# a solver failure (exit 1, never a hang). Prints "ok - name" / "not ok - name";
# run by tests/run_suites.sh ($HEVLAB = the binary). About 10 s.
set -u
. "$(dirname "$0")/lib/common.sh"
DATA=$(dirname "$0")/../../data

py() { python3 -c "$@"; }

check "bench --help" "$H" bench --help
check "bench sim --help" "$H" bench sim --help
check "compare --help" "$H" compare --help
grep -q -- "--period-ms" "$T/out" 2>/dev/null || "$H" bench sim --help | grep -q -- "--period-ms" &&
  ok "bench sim --help lists --period-ms" || no "bench sim --help lists --period-ms"

# A 120 s segment of UDDS on bench A, drive-cycle mode, JSON on stdout.
if "$H" bench sim --bench bench_a --cycle udds --duration 120 --out "$T/a" --json \
    >"$T/a.json" 2>"$T/err"; then
  ok "bench sim drive-cycle runs"
else
  no "bench sim drive-cycle runs"; head -3 "$T/err"
fi
py '
import json, sys
d = json.load(open(sys.argv[1]))
s = json.load(open(sys.argv[2]))
assert d == s, "stdout JSON differs from summary.json"
for k in ("consumed", "recovered", "net", "friction"): d["energy_wh"][k]
for k in ("max_dm_torque_nm", "min_dm_torque_nm", "max_dyno_torque_nm", "min_dyno_torque_nm",
          "speed_error_rms_mps", "speed_error_max_mps"): float(d[k])
for k in ("ER_pct", "DR_pct", "EER_pct", "ASCR_pct", "IWR_pct", "RMSSE_kmh"): float(d["drive_quality"][k])
d["epa_tolerance"]["excursions"]; d["epa_tolerance"]["excursion_s"]
assert d["cvode"]["steps"] > 0 and d["cvode"]["rhs_evals"] > 0
assert abs(d["inertia_wheel_kgm2"]["computed"] - 33.029) < 0.01
' "$T/a.json" "$T/a/summary.json" 2>"$T/err" && ok "summary.json has every key and equals --json" ||
  { no "summary.json has every key and equals --json"; tail -2 "$T/err"; }
grep -q null "$T/a.json" && no "summary has no NaN (null)" || ok "summary has no NaN (null)"
head -2 "$T/a/trace.csv" | tail -1 | grep -q "^time_s,speed_ref_mps,speed_mps,.*dm_torque_ref_nm,dm_torque_nm,dyno_torque_ref_nm,dyno_torque_nm,regen_torque_nm,friction_front_wheel_nm,friction_rear_wheel_nm.*dc_voltage_v,dc_current_a,dc_power_w,consumed_wh,recovered_wh,net_wh,friction_wh,dc_power_mean_w$" &&
  ok "trace.csv header names the signals with units" || no "trace.csv header names the signals with units"
rows=$(grep -vc '^#' "$T/a/trace.csv")
[ "$rows" -eq 12002 ] && ok "trace.csv has one row per 10 ms tick" || no "trace.csv has one row per 10 ms tick ($rows)"
grep -qi nan "$T/a/trace.csv" && no "trace.csv has no NaN" || ok "trace.csv has no NaN"
# the interval-mean DC power integrates to the ledger's net energy (the instant dc_power_w does not)
python3 - "$T/a/trace.csv" <<'PY' && ok "trace: dc_power_mean_w integrates to net_wh (within 0.01 %)" || no "trace: dc_power_mean_w integrates to net_wh"
import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")))
e = 0.0
for a, b in zip(rows, rows[1:]):
    e += float(b["dc_power_mean_w"]) * (float(b["time_s"]) - float(a["time_s"])) / 3600.0
net = float(rows[-1]["net_wh"]) - float(rows[0]["net_wh"])
sys.exit(0 if abs(e - net) <= 1e-4 * max(1e-3, abs(float(rows[-1]["consumed_wh"]))) else 1)
PY
# gnuplot is in docs/packages.txt: a missing one fails here rather than skipping.
n=0; for p in speed torque braking energy; do [ -s "$T/a/$p.png" ] && n=$((n + 1)); done
[ "$n" -eq 4 ] && ok "four PNG plots written" || no "four PNG plots written ($n; is gnuplot-nox installed?)"

# Duality through the CLI: replay the recorded DM torque in driver mode.
if "$H" bench sim --bench bench_a --cycle udds --duration 120 --mode driver \
    --driver "replay:$T/a/trace.csv" --out "$T/b" --no-plots --json >"$T/b.json" 2>"$T/err"; then
  ok "bench sim driver mode replay runs"
else
  no "bench sim driver mode replay runs"; head -3 "$T/err"
fi
"$H" compare "$T/a/trace.csv" "$T/b/trace.csv" --signal speed_mps --json >"$T/c.json" 2>"$T/err" &&
py '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["points"] > 10000
assert abs(d["slope"]) < 0.01 and abs(d["offset"]) < 0.01 and d["rms_difference"] < 0.02, d
' "$T/c.json" && ok "duality: replayed speed trace matches (compare slope/offset ~ 0)" ||
  { no "duality: replayed speed trace matches"; cat "$T/c.json"; }
"$H" compare "$T/a/trace.csv" "$T/b/trace.csv" --signal dyno_torque_nm --json >"$T/d.json" 2>"$T/err" &&
py '
import json, sys
d = json.load(open(sys.argv[1]))
assert abs(d["slope"]) < 0.02 and abs(d["offset"]) < 0.2 and d["rms_difference"] < 1.0, d
' "$T/d.json" && ok "duality: dyno torque matches (slope < 0.02, offset < 0.2 N m)" ||
  { no "duality: dyno torque matches"; cat "$T/d.json"; }
"$H" compare "$T/a/trace.csv" "$T/a/trace.csv" --signal dm_torque_nm >"$T/out" 2>"$T/err" &&
  grep -q "slope m 0 " "$T/out" && ok "compare of a trace with itself: slope 0" ||
  no "compare of a trace with itself: slope 0 ($(cat "$T/out"))"

# Driver model with the braking model on bench B.
"$H" bench sim --bench bench_b --cycle udds --duration 120 --mode driver --brake on --out "$T/m" \
  --no-plots --json >"$T/m.json" 2>"$T/err" &&
py '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["braking_model"] and d["speed_error_rms_mps"] < 0.15 and d["min_dm_torque_nm"] >= -50.5, d
assert d["energy_wh"]["friction"] < 0
assert abs(d["inertia_wheel_kgm2"]["effective"] - 33.029) < 0.01 and d["inertia_wheel_kgm2"]["computed"] > 49
' "$T/m.json" && ok "driver model + braking model: tracks, regen limit, friction, both J_ew" ||
  { no "driver model + braking model"; head -c 600 "$T/m.json"; cat "$T/err"; }

# Bad input: exit 2, one line naming what and where.
expect_exit "missing --out" 2 "required" "$H" bench sim --bench bench_a --cycle udds
expect_exit "bad --mode" 2 "mode" "$H" bench sim --bench bench_a --cycle udds --out "$T/x" --mode fly
expect_exit "bad --period-ms" 2 "period-ms" "$H" bench sim --bench bench_a --cycle udds --out "$T/x" --period-ms 0
expect_exit "unknown cycle" 2 "unknown cycle" "$H" bench sim --bench bench_a --cycle nosuch --out "$T/x"
expect_exit "missing replay trace" 2 "nosuch.csv" "$H" bench sim --bench bench_a --cycle udds --out "$T/x" --mode driver --driver replay:"$T/nosuch.csv"
sed 's/^inertia_dm_kgm2 = .*/inertia_dm_kgm2 = -0.016/' "$DATA/vehicles/bench_a.ini" >"$T/neg.ini"
expect_exit "negative inertia names the file" 2 "neg.ini" "$H" bench sim --bench "$T/neg.ini" --cycle udds --out "$T/x"
sed 's/^gear_ratio = .*/gear_ratio = 0/' "$DATA/vehicles/bench_a.ini" >"$T/g0.ini"
expect_exit "zero gear ratio names the file" 2 "g0.ini" "$H" bench sim --bench "$T/g0.ini" --cycle udds --out "$T/x"
{ cat "$DATA/vehicles/bench_a.ini"; printf '\n[pmsm]\nflux_wb = -1\n'; } >"$T/flux.ini"
expect_exit "bad plant key names file:line" 2 "flux.ini:[0-9]*: flux_wb" "$H" bench sim --bench "$T/flux.ini" --cycle udds --out "$T/x"
{ cat "$DATA/vehicles/bench_a.ini"; printf '\n[pmsm]\nwarp = 9\n'; } >"$T/key.ini"
expect_exit "unknown plant key" 2 "unknown key 'warp'" "$H" bench sim --bench "$T/key.ini" --cycle udds --out "$T/x"
# Solver failure: tolerances too tight for the allowed steps -> exit 1, one line, no hang.
{ cat "$DATA/vehicles/bench_a.ini"; printf '\n[solver]\nrtol = 1e-12\natol_current_a = 1e-12\nmax_steps = 10\n'; } >"$T/solver.ini"
expect_exit "solver failure: exit 1 with the SUNDIALS message" 1 "SUNDIALS" "$H" bench sim --bench "$T/solver.ini" --cycle udds --duration 30 --out "$T/x" --no-plots
expect_exit "compare: missing column" 2 "no column 'nosuch'" "$H" compare "$T/a/trace.csv" "$T/b/trace.csv" --signal nosuch
printf 'time_s,x\n0,1\n1,oops\n' >"$T/bad.csv"
expect_exit "compare: bad number names file:line" 2 "bad.csv:3" "$H" compare "$T/bad.csv" "$T/a/trace.csv" --signal x
expect_exit "--period-ms not a whole number of microseconds" 2 "whole number of microseconds" "$H" bench sim --bench bench_a --cycle udds --out "$T/x" --period-ms 1.0005
# bench sim uses neither [hil] nor [canopen*] but checks them: a mistake is found by either command
{ cat "$DATA/vehicles/bench_a.ini"; printf '\n[hil]\ntpdo_timout_syncs = 5\n'; } >"$T/typo_hil.ini"
expect_exit "bench sim checks the bench file's [hil] section" 2 "typo_hil.ini:[0-9]*: unknown key 'tpdo_timout_syncs' in \[hil\]" \
  "$H" bench sim --bench "$T/typo_hil.ini" --cycle udds --duration 1 --out "$T/x"
{ cat "$DATA/vehicles/bench_a.ini"; printf '\n[canopen.dm]\nnode_id = 200\n'; } >"$T/bad_co.ini"
expect_exit "bench sim checks the bench file's [canopen*] sections" 2 "bad_co.ini:[0-9]*: \[canopen.dm\] node_id must be a node id 1 to 127" \
  "$H" bench sim --bench "$T/bad_co.ini" --cycle udds --duration 1 --out "$T/x"

# Paced to the wall clock (real-time clock seam, outputs through the ring and its thread): the
# same trace as the unpaced run of the same 3 s (the clock only waits; the plant is the same).
"$H" bench sim --bench bench_a --cycle udds --duration 3 --out "$T/u" --no-plots --json >"$T/u.json" 2>"$T/err"
if timeout 30 "$H" bench sim --bench bench_a --cycle udds --duration 3 --out "$T/rt" --no-plots --realtime >"$T/rt.txt" 2>"$T/err" &&
   cmp -s "$T/u/trace.csv" "$T/rt/trace.csv" && grep -q "paced: 300 ticks" "$T/rt.txt" &&
   grep -q " 0 samples dropped" "$T/rt.txt"; then
  ok "bench sim --realtime: paced run, trace identical to the unpaced one, nothing dropped ($(grep paced "$T/rt.txt" | sed 's/^ *//'))"
else
  no "bench sim --realtime (stdout: $(head -c 300 "$T/rt.txt"); stderr: $(head -c 300 "$T/err"))"
fi
wall=$(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(d["duration_s"])' "$T/u.json" 2>/dev/null)
[ "$wall" = "3" ] && ok "bench sim --duration 3 summary says 3 s" || no "bench sim --duration 3 summary says 3 s (got $wall)"

# Ctrl-C during a paced run: exit 1 with one line, the trace ends in a whole row, summary kept.
timeout 30 "$H" bench sim --bench bench_a --cycle udds --duration 20 --out "$T/int" --no-plots --realtime >"$T/int.txt" 2>"$T/err" &
pid=$!
sleep 2
kill -INT $pid
wait $pid
rc=$?
last=$(tail -n 1 "$T/int/trace.csv")
fields=$(printf '%s\n' "$last" | awk -F, '{print NF}')
if [ "$rc" -eq 1 ] && grep -q "interrupted at t = " "$T/err" && [ "$fields" -eq 26 ] &&
   [ -s "$T/int/summary.json" ] && json_ok "$T/int/summary.json" energy_wh; then
  ok "bench sim: SIGINT ends the run with exit 1, a whole last row ($(printf '%s' "$last" | cut -d, -f1) s) and a summary"
else
  no "bench sim: SIGINT (rc=$rc, fields=$fields, stderr: $(head -c 300 "$T/err"))"
fi
