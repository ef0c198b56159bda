#!/bin/sh
# CLI suite of malformed inputs found in review: every parser refuses them with exit 2 and one
# line naming file/line/problem, and a failed run leaves no stale results in its --out directory.
# Prints "ok - name" / "not ok - name"; run by tests/run_suites.sh ($HEVLAB = the binary).
set -u
. "$(dirname "$0")/lib/common.sh"
D=${HEVLAB_DATA:-data}
A="$D/vehicles/bench_a.ini"
mkdir "$T/adir"

# --- INI files (host/util/ini_file.c, shared by vehicle, plant and car loaders)
printf '[vehicle]\nmass_kg = 400\nmass_kg = 500\n' >"$T/dup.ini"
expect_exit "ini: duplicate key names both lines" 2 "dup.ini:3: duplicate key 'mass_kg' in \[vehicle\] (first given on line 2)" \
  "$H" road --vehicle "$T/dup.ini" --cycle udds
printf '[vehicle]\nmass_kg = 400\n  500\n' >"$T/cont.ini"
expect_exit "ini: continuation line is refused, not a silent second value" 2 "cont.ini:3: indented line" \
  "$H" road --vehicle "$T/cont.ini" --cycle udds
python3 -c "print('[vehicle]'); print('; ' + 'x' * 300); print('mass_kg = abc')" >"$T/longc.ini"
expect_exit "ini: over-long line named at its own line" 2 "longc.ini:2: line longer than" \
  "$H" road --vehicle "$T/longc.ini" --cycle udds
python3 -c "print('[vehicle]'); print('mass_kg = 400' + ' ' * 300 + 'x')" >"$T/longk.ini"
expect_exit "ini: over-long key line is not split into a second key" 2 "longk.ini:2: line longer than" \
  "$H" road --vehicle "$T/longk.ini" --cycle udds
printf '[road]\nmodel = coastdown\ncoast_a_n = 100\n' >"$T/coast.ini"
expect_exit "vehicle: coastdown with only coast_a_n is refused, as its message says" 2 "coast.ini: road.model = coastdown needs" \
  "$H" road --vehicle "$T/coast.ini" --cycle udds
expect_exit "road: a directory as --vehicle is a read error" 2 "cannot read: Is a directory" \
  "$H" road --vehicle "$T/adir/" --cycle udds
expect_exit "hev sim: a directory as --car is a read error" 2 "cannot read: Is a directory" \
  "$H" hev sim --config electric --cycle udds --car "$T/adir/" --out "$T/h0" --no-plots
# the appended section's first key is three lines past the file's last line (the loader names it)
key_line=$(($(wc -l <"$A") + 3))
{ cat "$A"; printf '\n[dyno]\ntorque_max_nm = 1\n'; } >"$T/dyno.ini"
expect_exit "bench: a section neither loader reads is unknown, not skipped" 2 "dyno.ini:$key_line: unknown section \[dyno\]" \
  "$H" bench sim --bench "$T/dyno.ini" --cycle udds --duration 2 --out "$T/b0" --no-plots
{ cat "$A"; printf '\n[solver]\nmax_steps = 10.5\n'; } >"$T/steps.ini"
expect_exit "plant: max_steps must be a whole number" 2 "steps.ini:$key_line: max_steps must be an integer" \
  "$H" bench sim --bench "$T/steps.ini" --cycle udds --duration 2 --out "$T/b0" --no-plots
printf '[battery]\ncells = 6.5\n' >"$T/cells.ini"
expect_exit "car: cells must be a whole number" 2 "cells.ini:2: cells must be a whole number" \
  "$H" hev sim --config electric --cycle udds --car "$T/cells.ini" --out "$T/h0" --no-plots
printf 'x = 1\n' >"$T/nosec.ini"
expect_exit "car: key before any section says so" 2 "nosec.ini:1: key 'x' before any \[section\]" \
  "$H" hev sim --config electric --cycle udds --car "$T/nosec.ini" --out "$T/h0" --no-plots

# --- cycle files: values a float cannot hold, runs that would never end
printf 'time_s,speed_mps\n0,0\n1e39,1\n' >"$T/t39.csv"
expect_exit "cycle: time beyond float range refused (was inf/null in JSON)" 2 "t39.csv:3: time 1e39 s is beyond" \
  "$H" cycle info "$T/t39.csv" --json
printf 'time_s,speed_mps\n0,0\n1e9,1\n' >"$T/t9.csv"
expect_exit "cycle: a 1e9 s cycle refused" 2 "t9.csv:3: time 1e9 s is beyond the" \
  "$H" road --vehicle bench_a --cycle "$T/t9.csv" --json
printf 'time_s,speed_mps\n0,1e30\n1,1e30\n' >"$T/v30.csv"
expect_exit "cycle: speed beyond 200 m/s refused (first sample too)" 2 "v30.csv:2: speed 1e30 is beyond" \
  "$H" road --vehicle bench_a --cycle "$T/v30.csv" --json
printf 'time_s,speed_mps\n0,0\n1,1e308\n' >"$T/v308.csv"
"$H" cycle info "$T/v308.csv" >/dev/null 2>"$T/err"
[ "$(wc -c <"$T/err")" -lt 200 ] && ok "cycle: error line stays short for huge values" ||
  no "cycle: error line stays short for huge values ($(wc -c <"$T/err") bytes)"

printf 'time_min,speed_mps\n0,0\n1,1\n' >"$T/tmin.csv"
expect_exit "cycle: a time column in minutes is refused (was read as seconds)" 2 "tmin.csv:1: time column 'time_min' does not say seconds" \
  "$H" cycle info "$T/tmin.csv"
printf 'time_ms,speed_mps\n0,0\n1000,1\n' >"$T/tms.csv"
expect_exit "cycle: a time column in ms is refused" 2 "time column 'time_ms' does not say seconds" \
  "$H" road --vehicle bench_a --cycle "$T/tms.csv"

# --- dial traces
python3 -c "print('time_s,dial_frac'); print('#' + 'x' * 300); print('0,0'); print('1,1')" >"$T/dlong.csv"
expect_exit "dial: over-long line named at its own line" 2 "dlong.csv:2: line longer than" \
  "$H" hev sim --config electric --mode driver --dial "$T/dlong.csv" --out "$T/h0" --no-plots
printf 'time_s,dial_frac\n0,0\n1e9,0.5\n' >"$T/dhuge.csv"
expect_exit "dial: a 1e9 s trace refused (was a hang)" 2 "dhuge.csv:3: time_s beyond" \
  "$H" hev sim --config electric --mode driver --dial "$T/dhuge.csv" --out "$T/h0" --no-plots
: >"$T/dempty.csv"
expect_exit "dial: empty file says so" 2 "dempty.csv: empty file" \
  "$H" hev sim --config electric --mode driver --dial "$T/dempty.csv" --out "$T/h0" --no-plots
expect_exit "dial: a directory is a read error" 2 "cannot read: Is a directory" \
  "$H" hev sim --config electric --mode driver --dial "$T/adir" --out "$T/h0" --no-plots
expect_exit "dial: missing file gives the reason" 2 "nope.csv: cannot open: No such file" \
  "$H" hev sim --config electric --mode driver --dial "$T/nope.csv" --out "$T/h0" --no-plots

# --- ocv-fit and compare CSVs
expect_exit "ocv-fit: a directory is a read error" 2 "cannot read: Is a directory" "$H" ocv-fit "$T/adir"
printf 'time_s,x\n0,1\n1,2\n2,3\n' >"$T/a.csv"
printf 'time_s,x\n0,1\n2,2\n1,3\n' >"$T/back.csv"
expect_exit "compare: decreasing time in B refused (was a silent wrong fit)" 2 "back.csv: 'time_s' decreases at data row 3" \
  "$H" compare "$T/a.csv" "$T/back.csv" --signal x --json
printf 'time_s,x\n0,1e308\n1,-1e308\n2,1e308\n' >"$T/big.csv"
expect_exit "compare: overflowing sums refused (was null in JSON)" 2 "too large" \
  "$H" compare "$T/a.csv" "$T/big.csv" --signal x --json
expect_exit "compare: a directory is a read error" 2 "cannot read: Is a directory" \
  "$H" compare "$T/a.csv" "$T/adir" --signal x
: >"$T/empty.csv"
expect_exit "compare: empty file says so" 2 "empty.csv: empty file" "$H" compare "$T/a.csv" "$T/empty.csv" --signal x
# a trace cut inside its last row (a kill -9 between pages of a write): the cut line is not read,
# and compare says so; 3.7 read as a row would have moved the last point from x = 4 to 3.7
printf 'time_s,x\n0,1\n1,2\n2,3\n3,3.7' >"$T/cut.csv"
printf 'time_s,x\n0,1\n1,2\n2,3\n' >"$T/whole.csv"
"$H" compare "$T/whole.csv" "$T/cut.csv" --signal x --json >"$T/cut.out" 2>"$T/cut.err"
rc=$?
if [ $rc -eq 0 ] && grep -q "cut.csv:5: the last line has no newline .*: not read" "$T/cut.err" &&
    [ "$(wc -l <"$T/cut.err")" -eq 1 ] && python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d["max_abs_difference"] == 0 and d["points"] == 3 else 1)' "$T/cut.out"; then
  ok "compare: a last line without its newline (a cut row) is not read, with a note"
else
  no "compare: a cut last line (rc=$rc: $(head -c 300 "$T/cut.err"); $(head -c 300 "$T/cut.out"))"
fi

# --soc-window LO,HI: one parser (cli_parse_soc_window) for hev sim, hev fil and hev monitor
expect_exit "hev fil: --soc-window inverted refused" 2 "hev fil: --soc-window needs LO,HI" \
  "$H" hev fil --config series --cycle udds --soc-window 0.3,0.2 --out "$T/x"
expect_exit "hev fil: --soc-window without a comma refused" 2 "hev fil: --soc-window needs LO,HI" \
  "$H" hev fil --config series --cycle udds --soc-window 0.3 --out "$T/x"
expect_exit "hev sim: --soc-window of 71 characters refused (was cut to 63 and read)" 2 \
  "hev sim: --soc-window needs LO,HI" "$H" hev sim --config series --cycle udds \
  --soc-window "0.3,0.8$(printf '%064d' 0)" --out "$T/x"
sed 's/^policy = .*/policy = none/' "$D/vehicles/bench_b.ini" >"$T/none.ini"
expect_exit "bench sim: [brake] policy none is refused (was silently all-regen)" 2 "policy = none (friction only) is not emulated" \
  "$H" bench sim --bench "$T/none.ini" --cycle udds --duration 2 --out "$T/b0" --no-plots
check "bench sim: policy none with an explicit --brake runs" \
  "$H" bench sim --bench "$T/none.ini" --cycle udds --duration 2 --brake on --out "$T/b0" --no-plots

# An infeasible cycle (bench B on US06 needs more than the DM's 120 N m): the dyno law would drive
# the bench backwards; the supervisor's safety monitor stops it at -1 m/s with both drives at
# 0 N m, exit 1, one line, the trace up to the stop kept.
expect_exit "bench sim: an infeasible cycle (bench B, US06) ends in a safety stop" 1 \
  "safety stop at t = .* the bench ran backwards" \
  "$H" bench sim --bench bench_b --cycle us06 --duration 15 --brake on --out "$T/us" --no-plots --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["safety_stop"] and d["min_speed_mps"] > -1.5 and d["dm_torque_saturated_s"] > 0.05' "$T/us/summary.json" &&
  [ "$(tail -1 "$T/us/trace.csv" | cut -d, -f2)" = "0.00000" ] &&
  ok "bench sim: safety stop keeps trace and summary (stopped before -1.5 m/s)" ||
  no "bench sim: safety stop keeps trace and summary"
"$H" bench sim --bench bench_b --cycle udds --duration 60 --out "$T/ud" --no-plots --json >"$T/ud.json" 2>"$T/err"
[ ! -s "$T/err" ] && python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["min_speed_mps"] > -0.1 and d["dm_torque_saturated_s"] == 0' "$T/ud.json" &&
  ok "bench sim: a feasible cycle gives no warning, no saturation" || no "bench sim: a feasible cycle gives no warning"

expect_exit "bench sim: a cycle beyond the drives' speed limits refused (was a 'loosen tolerances' solver failure)" 2 \
  "needs 7027 rpm at the motor; the simulated drives reach 4500 rpm (DM) and 3000 rpm (dyno)" \
  "$H" bench sim --bench ev_compact --cycle udds --out "$T/b0" --no-plots
expect_exit "bench sim: --period-ms 100 refused (it tripped the 100 ms dead-man at once)" 2 "period-ms must be a number in \[0.1, 50\]" \
  "$H" bench sim --bench bench_a --cycle udds --duration 2 --period-ms 100 --out "$T/b0" --no-plots
check "bench sim: --period-ms 50 runs" "$H" bench sim --bench bench_a --cycle udds --duration 5 --period-ms 50 --out "$T/b0" --no-plots

# --- replay traces (bench sim --driver replay:FILE)
printf 'time_s,dm_torque_nm\n0,0\n1,1e300\n2,0\n' >"$T/rhuge.csv"
expect_exit "replay: torque beyond float range refused (was silently zero)" 2 "rhuge.csv: dm_torque_nm beyond" \
  "$H" bench sim --bench bench_a --cycle udds --duration 2 --mode driver --driver "replay:$T/rhuge.csv" --out "$T/b0" --no-plots
printf 'time_s,dm_torque_nm\n0,0\n10,120\n' >"$T/rshort.csv"
expect_exit "replay: trace shorter than the run refused (was its last torque held)" 2 "replay trace ends at 10 s, the run at 200 s" \
  "$H" bench sim --bench bench_a --cycle udds --duration 200 --mode driver --driver "replay:$T/rshort.csv" --out "$T/b0" --no-plots
check "replay: a trace covering the run is accepted" \
  "$H" bench sim --bench bench_a --cycle udds --duration 10 --mode driver --driver "replay:$T/rshort.csv" --out "$T/b1" --no-plots

# --- a UTF-8 byte-order mark (spreadsheet CSV exports) was read as part of the first column name
printf '\357\273\277time_s,speed_mps\r\n0,0\r\n1,1\r\n' >"$T/bom.csv"
check "cycle: UTF-8 BOM before the header accepted" "$H" cycle info "$T/bom.csv"
printf '\357\273\277time_s,dial_frac\n0,0\n1,1\n' >"$T/bomd.csv"
check "dial: UTF-8 BOM before the header accepted" "$H" hev sim --config electric --mode driver --dial "$T/bomd.csv" --out "$T/hb" --no-plots
printf '\357\273\277soc_frac,v_per_cell\n0,1.2\n0.5,1.3\n1,1.4\n' >"$T/bomo.csv"
check "ocv-fit: UTF-8 BOM before the header accepted" "$H" ocv-fit "$T/bomo.csv" --degree 1
printf '\357\273\277time_s,x\n0,1\n1,2\n' >"$T/bomc.csv"
check "compare: UTF-8 BOM before the header accepted" "$H" compare "$T/bomc.csv" "$T/bomc.csv" --signal x

# --- command lines
expect_exit "bench sim: unknown last option is unknown (not 'needs a value')" 2 "unknown option '--frobnicate'" \
  "$H" bench sim --bench bench_a --cycle udds --out "$T/b0" --frobnicate
expect_exit "bench sim: --duration beyond the cycle refused" 2 "longer than the cycle (1369 s)" \
  "$H" bench sim --bench bench_a --cycle udds --out "$T/b0" --duration 5000
expect_exit "bench: no subcommand is one line" 2 "no subcommand" "$H" bench
expect_exit "hev: no subcommand is one line" 2 "no subcommand" "$H" hev
expect_exit "cycle: unknown subcommand is one line" 2 "unknown subcommand 'frob'" "$H" cycle frob
expect_exit "cycle list: --json is not silently ignored" 2 "takes no arguments" "$H" cycle list --json

printf 'time_s,speed_mps\n0,0\n10,5\n20,5\n' >"$T/endfast.csv"
expect_exit "road: --repeat of a cycle not ending at its start speed refused (was a false 5->0 segment)" 2 \
  "needs a cycle that ends at its starting speed" "$H" road --vehicle bench_a --cycle "$T/endfast.csv" --repeat 2
expect_exit "hev sim: same --repeat rule" 2 "needs a cycle that ends at its starting speed" \
  "$H" hev sim --config electric --cycle "$T/endfast.csv" --repeat 2 --out "$T/h0" --no-plots
check "road: --repeat 2 of udds still runs" "$H" road --vehicle bench_a --cycle udds --repeat 2 --json
printf 'time_s,dial_frac\n0,0\n2,0.2\n' >"$T/dial0.csv"
expect_exit "hev sim: --dial outside driver mode is refused, not ignored" 2 "--dial applies to --mode driver only" \
  "$H" hev sim --config electric --cycle udds --dial "$T/dial0.csv" --out "$T/h0" --no-plots
: >"$T/afile"
expect_exit "hev sim: --out naming a file says so" 2 "is not a directory" \
  "$H" hev sim --config electric --cycle udds --out "$T/afile" --no-plots

# --- a failed run leaves no stale results
"$H" bench sim --bench bench_a --cycle udds --duration 2 --out "$T/stale" --no-plots >/dev/null 2>&1
{ cat "$A"; printf '\n[solver]\nrtol = 1e-12\natol_current_a = 1e-12\nmax_steps = 10\n'; } >"$T/solver.ini"
expect_exit "bench sim: solver failure exits 1" 1 "SUNDIALS" \
  "$H" bench sim --bench "$T/solver.ini" --cycle udds --duration 30 --out "$T/stale" --no-plots
[ ! -e "$T/stale/summary.json" ] && [ ! -e "$T/stale/trace.csv" ] &&
  ok "bench sim: failed run removed the earlier summary.json and trace.csv" ||
  no "bench sim: failed run left $(ls "$T/stale" | tr '\n' ' ')"
printf 'time_s,dial_frac\n0,0\n2,0.2\n' >"$T/dial.csv"
"$H" hev sim --config electric --mode driver --dial "$T/dial.csv" --out "$T/hs" --no-plots >/dev/null 2>&1
[ -s "$T/hs/summary.json" ] || no "hev sim: setup run wrote no summary"
"$H" hev sim --config electric --mode driver --dial "$T/dial.csv" --out "$T/hs" --no-plots --car "$T/nosec.ini" >/dev/null 2>&1
[ ! -e "$T/hs/summary.json" ] && ok "hev sim: refused run removed the earlier summary.json" ||
  no "hev sim: refused run left a stale summary.json"

# --- physics against closed forms (the road ledger's closure is an identity: losses are its
# remainder, so it cannot catch an efficiency error; these can)
"$H" road --vehicle bench_a --cycle udds --brake off --json >"$T/ra.json" 2>"$T/err"
python3 - "$T/ra.json" "$D/cycles/udds.csv" <<'PY' && ok "road bench A: DM torque range and battery energy equal the SPEC 2-3 closed form" ||
import csv, json, sys
d = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith('#')))
t = [float(r['time_s']) for r in rows]; v = [float(r['speed_mps']) for r in rows]
m, g, fr, rho, cda, r, G, eta, em = 400, 9.81, 0.01, 1.22, 0.19 * 1.6, 0.28, 2.3, 0.9, 0.9
jew = m * (1 + 0.04 + 0.0025 * G * G) * r * r          # SPEC 2.2: 33.029 kg m^2
assert abs(jew - 33.029) < 1e-3 and abs(d['inertia_wheel_computed_kgm2'] - jew) < 1e-3
cons = rec = 0.0; tmax = -1e9; tmin = 1e9
for i in range(len(t) - 1):
    dt = t[i + 1] - t[i]; vm = (v[i] + v[i + 1]) / 2; a = (v[i + 1] - v[i]) / dt
    f = 0.0 if (vm <= 0 and a == 0) else m * g * fr * min(1.0, vm / 0.05) + 0.5 * rho * cda * vm * vm
    T = jew / (eta * G * G) * (G * a / r) + f * r / (eta * G)     # SPEC 3.1 T_DM_expected
    tmax = max(tmax, T); tmin = min(tmin, T)
    P = T * G * vm / r
    Pb = P / em if P >= 0 else P * em
    if Pb >= 0: cons += Pb * dt
    else: rec += Pb * dt
e = d['energy_wh']
assert abs(d['max_dm_torque_nm'] - tmax) < 1e-3 * abs(tmax), (d['max_dm_torque_nm'], tmax)
assert abs(d['min_dm_torque_nm'] - tmin) < 1e-3 * abs(tmin), (d['min_dm_torque_nm'], tmin)
assert abs(e['consumed'] - cons / 3600) < 1e-3 * cons / 3600, (e['consumed'], cons / 3600)
assert abs(e['recovered'] - rec / 3600) < 1e-3 * abs(rec) / 3600, (e['recovered'], rec / 3600)
PY
  no "road bench A: DM torque range and battery energy equal the SPEC 2-3 closed form"
"$H" road --vehicle bench_b --cycle udds --brake on --csv "$T/rb.csv" >/dev/null 2>"$T/err"
python3 - "$T/rb.csv" <<'PY' && ok "road bench B: friction and regen follow the I curve (SPEC 3.3) on every braking step" ||
import csv, sys
m, g, L, h, la, r, G, eta = 600, 9.81, 2.2, 0.5, 0.95, 0.28, 2.6, 0.95
n = 0
for R in csv.DictReader(open(sys.argv[1])):
    rear = float(R['friction_rear_wheel_nm'])
    if rear <= 0:
        continue
    n += 1
    j = -float(R['wheel_torque_nm']) / r / (m * g)
    f_front = j * m * g * (L - la + h * j) / L; f_rear = j * m * g * (la - h * j) / L
    front = float(R['friction_front_wheel_nm']) - float(R['regen_torque_nm']) * eta * G
    assert abs(rear - f_rear * r) < 0.01 and abs(front - f_front * r) < 0.01, R['time_s']
    assert float(R['dm_torque_nm']) >= -50.0001
assert n > 100
PY
  no "road bench B: friction and regen follow the I curve (SPEC 3.3) on every braking step"
