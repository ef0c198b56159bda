#!/bin/sh
# Demo of the simulated full-scale bench [bench-sim]: runs, plots, the source's energy table and
# the report section RESULTS/report_bench.md (stitched into report.md by host/scripts/demo.sh).
#   host/scripts/demo_bench.sh BUILD RESULTS
# Runs: bench A on UDDS in drive-cycle mode, then in driver mode replaying that run's DM torque
# (duality); bench B on UDDS with and without the braking model (regen limit -50 N m, cut-off
# 200 rpm); the forward simulation against the backward calculation (hevlab road).
set -eu
build="$1"
out="$2"
H="$build/host/hevlab"
B="$out/bench"
mkdir -p "$B"

sim() { # tag args...
  tag=$1; shift
  echo "  bench sim $tag"
  "$H" bench sim --cycle udds --out "$B/$tag" --json "$@" >"$B/$tag.json"
}
sim a_drive_cycle --bench bench_a --mode drive-cycle --brake off
sim a_driver_replay --bench bench_a --mode driver --brake off --driver "replay:$B/a_drive_cycle/trace.csv"
sim b_brake_off --bench bench_b --mode drive-cycle --brake off
sim b_brake_on --bench bench_b --mode drive-cycle --brake on
sim b_driver_model --bench bench_b --mode driver --brake on --driver model
"$H" road --vehicle bench_a --cycle udds --brake off --csv "$B/road_a.csv" --json >"$B/road_a.json"
"$H" road --vehicle bench_b --cycle udds --brake on --csv "$B/road_b_on.csv" --json >"$B/road_b_on.json"
"$H" compare "$B/a_drive_cycle/trace.csv" "$B/a_driver_replay/trace.csv" --signal speed_mps --json >"$B/duality_speed.json"
"$H" compare "$B/a_drive_cycle/trace.csv" "$B/a_driver_replay/trace.csv" --signal dyno_torque_nm --json >"$B/duality_dyno.json"

# Forward (1 s means of the 10 ms trace) against backward DM torque, fit (sim - backward) = m x + c.
fwd_bwd() { # trace.csv road.csv
  python3 - "$1" "$2" <<'PY'
import csv, sys
def rows(p):
    with open(p) as f:
        return list(csv.DictReader(l for l in f if not l.startswith('#')))
sim, road = rows(sys.argv[1]), rows(sys.argv[2])
acc = {}
for r in sim:
    k = int(float(r['time_s']))
    acc.setdefault(k, []).append(float(r['dm_torque_nm']))
xs, ys = [], []
for i, r in enumerate(road[:-1]):
    k = int(float(r['time_s']))
    if float(road[i]['speed_mps']) <= 0 or k not in acc or len(acc[k]) < 100:
        continue
    x = float(r['dm_torque_nm']); xs.append(x); ys.append(sum(acc[k]) / len(acc[k]) - x)
n = len(xs); mx = sum(xs) / n; my = sum(ys) / n
m = sum((a - mx) * (b - my) for a, b in zip(xs, ys)) / sum((a - mx) ** 2 for a in xs)
rms = (sum(b * b for b in ys) / n) ** 0.5
print("%d | %.4f | %.3f | %.3f" % (n, m, my - m * mx, rms))
PY
}
fb_a=$(fwd_bwd "$B/a_drive_cycle/trace.csv" "$B/road_a.csv")
fb_b=$(fwd_bwd "$B/b_brake_on/trace.csv" "$B/road_b_on.csv")

j() { # file key [subkey...]
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1]))
for k in sys.argv[2:]: d=d[k]
print(("%.2f" % d) if isinstance(d, float) else d)' "$@"
}
j4() { # file key [subkey...] with 4 decimals
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1]))
for k in sys.argv[2:]: d=d[k]
print("%.4f" % d)' "$@"
}
energy_row() { # tag label
  f="$B/$1.json"
  printf '| %s | %s | %s | %s | %s |\n' "$2" "$(j "$f" energy_wh consumed)" \
    "$(j "$f" energy_wh recovered)" "$(j "$f" energy_wh net)" "$(j "$f" energy_wh friction)"
}
run_row() { # tag label
  f="$B/$1.json"
  printf '| %s | %s | %s | %s | %s | %s | %s | %s (%s s) | %s | %s | %.0fx |\n' "$2" \
    "$(j "$f" min_dm_torque_nm)" "$(j "$f" max_dm_torque_nm)" "$(j "$f" min_dyno_torque_nm)" \
    "$(j "$f" max_dyno_torque_nm)" "$(j4 "$f" speed_error_rms_mps)" "$(j4 "$f" speed_error_max_mps)" \
    "$(j "$f" epa_tolerance excursions)" "$(j "$f" epa_tolerance excursion_s)" \
    "$(j "$f" cvode steps)" "$(j "$f" cvode rhs_evals)" "$(j "$f" realtime_ratio)"
}
dq_row() { # tag label
  f="$B/$1.json"
  printf '| %s | %s | %s | %s | %s | %s | %s |\n' "$2" "$(j "$f" drive_quality ER_pct)" \
    "$(j "$f" drive_quality DR_pct)" "$(j "$f" drive_quality EER_pct)" \
    "$(j "$f" drive_quality ASCR_pct)" "$(j "$f" drive_quality IWR_pct)" \
    "$(j4 "$f" drive_quality RMSSE_kmh)"
}
fig() { # tag caption
  for p in speed torque braking energy; do
    [ -f "$B/$1/$p.png" ] && printf '![%s: %s](bench/%s/%s.png)\n' "$2" "$p" "$1" "$p"
  done
  echo
}

{
  echo
  echo "## Simulated full-scale bench [bench-sim]"
  echo
  echo "\`hevlab bench sim\`: the supervisory controller (host/bench/supervisor.c, 10 ms period) against"
  echo "the simulated bench: PMSM drive (d-q model, analytic FOC current loop 1 kHz, own speed loop"
  echo "20 Hz) + separately excited DC-machine dynamometer (averaged 4-quadrant chopper, current"
  echo "loop 500 Hz) + torsional shaft (5e3 N m/rad, 2 N m s/rad) + battery emulator (320 V),"
  echo "integrated with SUNDIALS CVODE (BDF, analytic Jacobian). Energies are measured at the"
  echo "battery emulator, so they include the PMSM copper, inverter and standby losses of the model"
  echo "(docs/bench-sim.md); the backward calculation above uses a constant 0.90 efficiency instead."
  echo
  echo "### Energy on UDDS, bench B, with and without the braking model (the source's table)"
  echo
  echo "| run | consumed (Wh) | recovered through regen braking (Wh) | net consumption (Wh) | lost to friction (Wh) |"
  echo "|---|---|---|---|---|"
  energy_row b_brake_off "bench B, without braking model (DM does all braking)"
  energy_row b_brake_on "bench B, with braking model (I curve, -50 N m, 200 rpm)"
  energy_row b_driver_model "bench B, driver mode (driver model), with braking model"
  energy_row a_drive_cycle "bench A, drive-cycle mode, without braking model"
  energy_row a_driver_replay "bench A, driver mode replaying the DM torque"
  echo
  echo "### Torques, speed tracking and solver cost"
  echo
  echo "| run | DM min (N m) | DM max (N m) | dyno min (N m) | dyno max (N m) | speed error rms (m/s) | max (m/s) | EPA +-2 mph/+-1 s excursions | CVODE steps | RHS evals | x real time |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  run_row a_drive_cycle "A drive-cycle"
  run_row a_driver_replay "A driver, replay"
  run_row b_brake_off "B drive-cycle, brake off"
  run_row b_brake_on "B drive-cycle, brake on"
  run_row b_driver_model "B driver model, brake on"
  echo
  echo "SAE J2951 drive-quality ratings (driven = bench DM speed, target = UDDS):"
  echo
  echo "| run | ER (%) | DR (%) | EER (%) | ASCR (%) | IWR (%) | RMSSE (km/h) |"
  echo "|---|---|---|---|---|---|---|"
  dq_row a_drive_cycle "A drive-cycle"
  dq_row a_driver_replay "A driver, replay"
  dq_row b_brake_on "B drive-cycle, brake on"
  dq_row b_driver_model "B driver model, brake on"
  echo
  echo "### Duality and agreement with the backward calculation"
  echo
  echo "Driver mode replaying the drive-cycle run's DM torque (SPEC 3.2), \`hevlab compare\` of the"
  echo "two traces, (replay - drive-cycle) = m x drive-cycle + c:"
  echo
  echo "| signal | slope m | offset c | rms difference | max difference |"
  echo "|---|---|---|---|---|"
  for s in speed dyno; do
    f="$B/duality_$s.json"
    printf '| %s | %s | %s | %s | %s |\n' "$(j "$f" signal)" "$(j4 "$f" slope)" "$(j4 "$f" offset)" \
      "$(j4 "$f" rms_difference)" "$(j4 "$f" max_abs_difference)"
  done
  echo
  echo "Forward simulation against the backward calculation (\`hevlab road\`), DM torque, 1 s means of"
  echo "the simulated trace against each backward interval (intervals starting from rest skipped),"
  echo "(sim - backward) = m x backward + c:"
  echo
  echo "| run | intervals | slope m | offset c (N m) | rms (N m) |"
  echo "|---|---|---|---|---|"
  echo "| bench A, brake off | $fb_a |"
  echo "| bench B, brake on | $fb_b |"
  echo
  echo "J_ew: bench A computed $(j "$B/a_drive_cycle.json" inertia_wheel_kgm2 computed), in effect $(j "$B/a_drive_cycle.json" inertia_wheel_kgm2 effective) kg m^2;"
  echo "bench B computed $(j "$B/b_brake_on.json" inertia_wheel_kgm2 computed), in effect $(j "$B/b_brake_on.json" inertia_wheel_kgm2 effective) kg m^2 (override, SPEC 3.4)."
  echo "Ledger closure of the plant (DC energy = dyno work + losses + stored): residual"
  echo "$(j "$B/b_brake_on.json" ledger_closure_wh residual_pct_of_consumed) % of the consumed energy (bench B, brake on)."
  echo
  echo "### Figures"
  echo
  echo "Bench A, UDDS, drive-cycle mode:"
  echo
  fig a_drive_cycle "bench A drive-cycle"
  echo "Bench A, UDDS, driver mode replaying the DM torque:"
  echo
  fig a_driver_replay "bench A driver replay"
  echo "Bench B, UDDS, without the braking model:"
  echo
  fig b_brake_off "bench B brake off"
  echo "Bench B, UDDS, with the braking model:"
  echo
  fig b_brake_on "bench B brake on"
  echo "Traces and summaries: \`bench/*/trace.csv\`, \`bench/*/summary.json\`. Details: docs/bench-sim.md."
  echo
} >"$out/report_bench.md"

printf '%-28s %9s %9s %9s %9s %8s %8s\n' run consumed recovered net friction "DM min" "DM max"
for t in a_drive_cycle a_driver_replay b_brake_off b_brake_on b_driver_model; do
  f="$B/$t.json"
  printf '%-28s %9s %9s %9s %9s %8s %8s\n' "$t" "$(j "$f" energy_wh consumed)" \
    "$(j "$f" energy_wh recovered)" "$(j "$f" energy_wh net)" "$(j "$f" energy_wh friction)" \
    "$(j "$f" min_dm_torque_nm)" "$(j "$f" max_dm_torque_nm)"
done
echo "report section: $out/report_bench.md"
