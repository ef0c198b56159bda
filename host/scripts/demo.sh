#!/bin/sh
# make demo: runs the demonstration into RESULTS (default results/) and writes RESULTS/report.md.
#   host/scripts/demo.sh BUILD RESULTS
# Sections: the backward calculation of benches A and B (this script), then the sections of the
# simulated bench, the HIL host's CANopen path, the small hybrid car, firmware-in-the-loop, fidelity
# (FASTSim) and sweeps when their scripts exist.
set -eu
build="$1"
out="$2"
H="$build/host/hevlab"
here=$(dirname "$0")
mkdir -p "$out"
report="$out/report.md"

json_get() { # file key [subkey]
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1]))
for k in sys.argv[2:]: d=d[k]
print("%.2f" % d if isinstance(d,float) else d)' "$@"
}

run_road() { # tag vehicle brake
  "$H" road --vehicle "$2" --cycle udds --brake "$3" --json --csv "$out/road_$1.csv" >"$out/road_$1.json"
}
run_road a_off bench_a off
run_road a_on bench_a on
run_road b_off bench_b off
run_road b_on bench_b on

row() { # tag label
  j="$out/road_$1.json"
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$2" \
    "$(json_get "$j" inertia_wheel_effective_kgm2)" \
    "$(json_get "$j" min_dm_torque_nm)" "$(json_get "$j" max_dm_torque_nm)" \
    "$(json_get "$j" min_dyno_torque_nm)" "$(json_get "$j" max_dyno_torque_nm)" \
    "$(json_get "$j" energy_wh consumed)" "$(json_get "$j" energy_wh recovered)" \
    "$(json_get "$j" energy_wh net) / $(json_get "$j" energy_wh friction)"
}

{
  echo "# hevlab demonstration report"
  echo
  echo "Made by \`make demo\` on $(date -u '+%Y-%m-%d %H:%M UTC') with $("$H" --help >/dev/null && echo "$H")."
  echo
  echo "## Backward (quasi-static) calculation on UDDS"
  echo
  echo "\`hevlab road\` for each bench on the UDDS (1369 s, 11.99 km): the DM torque the trace needs,"
  echo "the dynamometer command of the drive-cycle mode (SPEC 3.1) and the energy ledger at the DC"
  echo "source (motor+inverter efficiency 0.90, project default). 'brake on' is the brake controller"
  echo "of SPEC 3.3 (I-curve split, regen limit -50 N m, no regen below 200 rpm, fade to 300 rpm);"
  echo "'brake off' lets the DM do all the braking."
  echo
  echo "| run | J_ew used (kg m^2) | DM min (N m) | DM max (N m) | dyno min (N m) | dyno max (N m) | consumed (Wh) | recovered (Wh) | net / lost to friction (Wh) |"
  echo "|---|---|---|---|---|---|---|---|---|"
  row a_off "bench A, brake off"
  row a_on "bench A, brake on"
  row b_off "bench B, brake off"
  row b_on "bench B, brake on"
  echo
  echo "Bench B's J_ew: computed from its parameters $(json_get "$out/road_b_on.json" inertia_wheel_computed_kgm2) kg m^2,"
  echo "in effect $(json_get "$out/road_b_on.json" inertia_wheel_effective_kgm2) kg m^2 (the source's listed value, an override; SPEC 3.4)."
  echo
  echo "Per-step traces: \`road_*.csv\` beside this report."
  echo
} >"$report"

# Terminal table
echo
echo "hevlab demo: backward calculation on UDDS (energy at the DC source, Wh)"
printf '%-20s %9s %9s %9s %9s %9s %9s\n' run "DM min" "DM max" consumed recovered net friction
for t in a_off a_on b_off b_on; do
  j="$out/road_$t.json"
  printf '%-20s %9s %9s %9s %9s %9s %9s\n' "$t" "$(json_get "$j" min_dm_torque_nm)" \
    "$(json_get "$j" max_dm_torque_nm)" "$(json_get "$j" energy_wh consumed)" \
    "$(json_get "$j" energy_wh recovered)" "$(json_get "$j" energy_wh net)" \
    "$(json_get "$j" energy_wh friction)"
done

for part in bench hil hev fil fidelity sweep; do
  script="$here/demo_$part.sh"
  if [ -f "$script" ]; then
    echo
    echo "hevlab demo: $part"
    sh "$script" "$build" "$out"
    [ -f "$out/report_$part.md" ] && cat "$out/report_$part.md" >>"$report"
  fi
done
echo
echo "report: $report"
