#!/bin/sh
# Small-scale hybrid car demo: the four configurations on UDDS scaled to 10 mph, with plots;
# writes RESULTS/report_hev.md (called by host/scripts/demo.sh).
#   host/scripts/demo_hev.sh BUILD RESULTS
# The hybrid runs drive the scaled UDDS twice back to back (2 x 1369 s) so that the SOC reaches the
# thermostat window (series, from 50 %) and the CS level (series-parallel, from 60 %); all-electric
# drives it once from a full pack (the dyno calibration: about 48 points drawn); see docs/hev-sim.md.
set -eu
build="$1"
out="$2"
H="$build/host/hevlab"
mkdir -p "$out/hev"
report="$out/report_hev.md"

json_get() { # file key
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); v=d[sys.argv[2]]
print(("%.3f" % v) if isinstance(v, float) or sys.argv[2].startswith("soc") else v)' "$@"
}

run() { # config soc0 passes extra...
  c=$1; s=$2; n=$3; shift 3
  "$H" hev sim --config "$c" --cycle udds --scale-max-mph 10 --repeat "$n" --soc0 "$s" \
    --out "$out/hev/$c" --json "$@" >"$out/hev/$c.json"
}
run electric 1.00 1
run series 0.50 2
run parallel 0.50 2
run split 0.60 2

row() { # config soc0 strategy
  j="$out/hev/$1.json"
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %.0fx |\n' "$1" "$3" "$2" \
    "$(json_get "$j" soc_start)" "$(json_get "$j" soc_end)" "$(json_get "$j" soc_min)" "$(json_get "$j" soc_max)" \
    "$(json_get "$j" engine_on_s)" "$(json_get "$j" engine_starts)" "$(json_get "$j" fuel_g)" \
    "$(json_get "$j" speed_error_rms_mps)" "$(json_get "$j" speed_error_max_mps)" "$(json_get "$j" realtime_ratio)"
}

{
  echo "## Small-scale hybrid car [hev-sim]"
  echo
  echo "\`hevlab hev sim\`: the common/ vehicle control unit (the code the VCU board runs) in closed loop"
  echo "at 100 Hz with the simulated car on its chassis dynamometer (SUNDIALS CVODE plant, sim/hev/hev_car,"
  echo "parameters data/hev/car.ini). Cycle: UDDS scaled to a 10 mph maximum (source), driven twice"
  echo "(2,738 s) so the SOC reaches the series window (40-60 %) and the series-parallel CS level (50 %);"
  echo "all-electric once (1,369 s) from a full pack, the case the dyno's load is calibrated on (the"
  echo "source's car drew about 48 points of SOC)."
  echo "SOC is the VCU's coulomb counter, SOC_0 found from the rested pack voltage through the OCV fit."
  echo "Currents in the plots: + consuming, - generating; battery + charging, - discharging."
  echo
  echo "| configuration | strategy | true SOC_0 | SOC start | SOC end | SOC min | SOC max | engine on (s) | starts | fuel (g) | speed error rms (m/s) | max (m/s) | speed vs real time |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  row electric 1.00 "all-electric"
  row series 0.50 "thermostat 40-60 %"
  row parallel 0.50 "power follower, base 5,000 rpm"
  row split 0.60 "CD then CS at 50 %"
  echo
  echo "Expected (SPEC 5): SOC falls in all-electric; stays inside the window in series once there;"
  echo "mostly held in series-parallel once CS is reached. With the calibrated load (docs/hev-sim.md) the"
  echo "series thermostat's 3 A charge set-point does not cover the 10 mph stretch, so SOC dips below 40 %"
  echo "before the engine-generator brings it back to 60 %; the split dips below its level on the same"
  echo "stretch and ends the run at it. The parallel baseline idles its engine below the base speed, which"
  echo "the scaled UDDS is under most of the time, so its SOC falls."
  echo
  for c in electric series parallel split; do
    echo "### $c"
    echo
    for p in plot_a_speed plot_b_component_speeds plot_c_currents plot_d_soc; do
      echo "![$c $p](hev/$c/$p.png)"
    done
    echo
  done
} >"$report"

printf '%-9s %7s %7s %7s %7s %9s %6s %8s\n' config soc0 end min max engine_s starts x_rt
for c in electric series parallel split; do
  j="$out/hev/$c.json"
  printf '%-9s %7s %7s %7s %7s %9s %6s %8s\n' "$c" "$(json_get "$j" soc_start)" "$(json_get "$j" soc_end)" \
    "$(json_get "$j" soc_min)" "$(json_get "$j" soc_max)" "$(json_get "$j" engine_on_s)" \
    "$(json_get "$j" engine_starts)" "$(json_get "$j" realtime_ratio)"
done
