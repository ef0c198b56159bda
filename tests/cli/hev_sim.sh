#!/bin/sh
# CLI suite of [hev-sim]: hevlab hev sim and hevlab ocv-fit (help, JSON, files, plots, bad input).
# Prints "ok - name" / "not ok - name"; run by tests/run_suites.sh ($HEVLAB = the binary).
set -u
H=${HEVLAB:-build/host/hevlab}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

ok() { echo "ok - $1"; }
no() { echo "not ok - $1"; }
check() { # name, command...: passes when the command succeeds
  name=$1; shift
  if "$@" >"$T/out" 2>"$T/err"; then ok "$name"; else no "$name"; sed 's/^/    /' "$T/err" | head -5; fi
}
# expect_bad NAME PATTERN cmd...: exit status 2, nothing on stdout, one line on stderr matching
expect_bad() {
  name=$1; pat=$2; shift 2
  "$@" >"$T/out" 2>"$T/err"
  rc=$?
  lines=$(wc -l <"$T/err")
  if [ "$rc" -eq 2 ] && [ ! -s "$T/out" ] && [ "$lines" -eq 1 ] && grep -q -- "$pat" "$T/err"; then
    ok "$name"
  else
    no "$name (rc=$rc, stderr: $(head -c 300 "$T/err"))"
  fi
}

# a 60 s cycle: accelerate, cruise, brake (mph)
{ echo "time_s,speed_mph"; for t in $(seq 0 60); do
    if [ "$t" -le 10 ]; then v=$t; elif [ "$t" -le 45 ]; then v=10; else v=$(( (60 - t) * 10 / 15 )); fi
    echo "$t,$v"; done; } >"$T/short.csv"

check "hev --help" "$H" hev --help
check "hev sim --help" "$H" hev sim --help
grep -q -- "--config" "$T/out" && ok "hev sim --help lists --config" || no "hev sim --help lists --config"

"$H" hev sim --config series --cycle "$T/short.csv" --soc0 0.38 --out "$T/run1" --json >"$T/json" 2>"$T/err"
rc=$?
if [ "$rc" -eq 0 ] && python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); [d[k] for k in ("soc_start","soc_end","soc_min","soc_max","engine_on_s","engine_starts","fuel_g","speed_error_rms_mps","energy_j")]; assert d["engine_starts"]>=1 and d["fuel_g"]>0' "$T/json"; then
  ok "hev sim --json prints one summary object (series starts its engine below the window)"
else
  no "hev sim --json (rc=$rc: $(head -c 300 "$T/err"))"
fi
if cmp -s "$T/json" "$T/run1/summary.json"; then ok "summary.json equals the --json output"; else no "summary.json equals the --json output"; fi
head -1 "$T/run1/trace.csv" | grep -q '^t_s,ref_speed_mps,speed_mps,motor_rpm,engine_rpm,generator_rpm,motor_current_a,generator_current_a,battery_current_a,soc,' \
  && ok "trace.csv header" || no "trace.csv header"
n=$(wc -l <"$T/run1/trace.csv")
[ "$n" -ge 600 ] && [ "$n" -le 620 ] && ok "trace.csv at 10 Hz ($n lines)" || no "trace.csv at 10 Hz ($n lines)"
for p in plot_a_speed plot_b_component_speeds plot_c_currents plot_d_soc; do
  if [ -s "$T/run1/$p.png" ] && head -c 4 "$T/run1/$p.png" | grep -q PNG; then ok "plot $p.png"; else no "plot $p.png"; fi
done

python3 - "$T/run1/trace.csv" >"$T/track" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
err = max(abs(float(r["ref_speed_mps"]) - float(r["speed_mps"])) for r in rows)
print("ok" if err < 0.1 else "bad %.3f" % err)
PY
grep -q '^ok' "$T/track" && ok "series follows the short cycle within 0.1 m/s" || no "series tracking: $(cat "$T/track")"

{ echo "time_s,dial_frac"; echo "0,0"; echo "10,0.5"; echo "30,0.5"; echo "40,0"; } >"$T/dial.csv"
check "driver mode with a dial trace" "$H" hev sim --config electric --mode driver --dial "$T/dial.csv" --out "$T/run2" --no-plots
# an empty battery (2 %: the VCU reads it from the rested OCV at or below its 2 % empty level):
# the VCU holds its reference at 0, so only the error against the cycle shows it
"$H" hev sim --config electric --cycle "$T/short.csv" --soc0 0.02 --no-plots --out "$T/empty" --json >"$T/empty.json" 2>"$T/err"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["flags_seen"] & 2 and d["speed_error_cycle_rms_mps"] > 0.5 > 0.1 > d["speed_error_rms_mps"], d' "$T/empty.json" 2>"$T/err" \
  && ok "empty battery: the error against the cycle shows it (the VCU-reference error does not)" \
  || { no "empty battery: the error against the cycle shows it"; tail -1 "$T/err"; }
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert abs(d["speed_error_cycle_rms_mps"] - d["speed_error_rms_mps"]) < 0.002, d' "$T/json" 2>"$T/err" \
  && ok "normal run: the errors against the cycle and against the VCU reference agree" \
  || { no "normal run: the errors against the cycle and against the VCU reference agree"; tail -1 "$T/err"; }
# hev traces have t_s (bench traces time_s): compare finds it without --time
"$H" hev sim --config electric --cycle "$T/short.csv" --out "$T/run3" --no-plots >/dev/null 2>&1
if "$H" compare "$T/run3/trace.csv" "$T/run3/trace.csv" --signal speed_mps --json >"$T/cmp" 2>"$T/err" &&
   python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["points"] > 500 and d["max_abs_difference"] == 0' "$T/cmp"; then
  ok "compare two hev traces without --time (t_s found)"
else
  no "compare two hev traces without --time (t_s found)"; head -3 "$T/err"
fi
expect_bad "compare --time time_s on a hev trace: no such column" "no column 'time_s'" \
  "$H" compare "$T/run3/trace.csv" "$T/run3/trace.csv" --signal speed_mps --time time_s
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert abs(d["duration_s"]-40)<0.1 and d["distance_m"]>50' "$T/run2/summary.json" \
  && ok "driver mode drives the dial's 40 s" || no "driver mode drives the dial's 40 s"

expect_bad "bad --config" "config 'hybrid'" "$H" hev sim --config hybrid --cycle udds --out "$T/x"
expect_bad "missing --out" "--out DIR is required" "$H" hev sim --config series --cycle udds
expect_bad "unknown cycle" "nosuchcycle" "$H" hev sim --config series --cycle nosuchcycle --out "$T/x"
expect_bad "--soc0 out of range" "--soc0" "$H" hev sim --config series --cycle udds --soc0 2 --out "$T/x"
expect_bad "inverted --soc-window" "--soc-window" "$H" hev sim --config series --cycle udds --soc-window 0.6,0.4 --out "$T/x"
expect_bad "driver mode without a dial" "--dial" "$H" hev sim --config electric --mode driver --out "$T/x"
printf '[motor]\nmax_power_w = 131\nkt_nm_per_a = lots\n' >"$T/bad.ini"
expect_bad "bad car file names file and line" "bad.ini:3: not a number" "$H" hev sim --config series --cycle udds --car "$T/bad.ini" --out "$T/x"
printf 'time_s,dial_frac\n0,0\n5,1.5\n' >"$T/baddial.csv"
expect_bad "bad dial file names file and line" "baddial.csv:3: dial_frac outside" "$H" hev sim --config electric --mode driver --dial "$T/baddial.csv" --out "$T/x"
expect_bad "unknown hev subcommand" "unknown subcommand 'fly'" "$H" hev fly

D=${HEVLAB_DATA:-data}
check "ocv-fit on the shipped NiMH data" "$H" ocv-fit "$D/battery/nimh_ocv.csv" --cells 6 --degree 7
grep -q "rms residual 0.12" "$T/out" && grep -q "monotone on \[0,1\]: yes" "$T/out" \
  && ok "ocv-fit degree 7: 0.13 mV rms, monotone" || no "ocv-fit degree 7 residuals: $(tail -2 "$T/out")"
"$H" ocv-fit "$D/battery/nimh_ocv.csv" --degree 6 --json >"$T/json" 2>"$T/err"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d["coef_v_per_cell"])==7 and 0.7<d["rms_residual_mv_per_cell"]<0.8' "$T/json" \
  && ok "ocv-fit --json degree 6 (0.75 mV rms as in the data README)" || no "ocv-fit --json degree 6"
printf 'soc_frac,ocv_v\n0.0,7.2\n0.5,x\n' >"$T/bad_ocv.csv"
expect_bad "ocv-fit bad row names file and line" "bad_ocv.csv:3:" "$H" ocv-fit "$T/bad_ocv.csv"
printf 'soc_frac,ocv_v\n0.0,7.2\n0.5,7.6\n1.0,8.3\n' >"$T/few.csv"
expect_bad "ocv-fit too few points for the degree" "cannot determine a degree-7" "$H" ocv-fit "$T/few.csv"
expect_bad "ocv-fit unknown option" "unknown option '--fast'" "$H" ocv-fit "$T/few.csv" --fast
# several voltage columns (the shipped alternates): --column picks one, without it a clear error
check "ocv-fit --column on a multi-column file" "$H" ocv-fit "$D/battery/nimh_ocv_alternates.csv" --column ovonic93_burke_v_per_cell --degree 5 --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["rms_residual_mv_per_cell"] > 0' "$T/out" 2>/dev/null \
  && ok "ocv-fit --column: JSON fit of that column" || no "ocv-fit --column: JSON fit of that column ($(head -c 200 "$T/out"))"
expect_bad "ocv-fit several columns without --column" "name one with --column" "$H" ocv-fit "$D/battery/nimh_ocv_alternates.csv"
expect_bad "ocv-fit --column that is not there" "no voltage column 'nope'" "$H" ocv-fit "$D/battery/nimh_ocv_alternates.csv" --column nope
