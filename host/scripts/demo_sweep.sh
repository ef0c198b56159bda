#!/bin/sh
# make demo, [sweep] section: two questions the source left open, swept with `hevlab sweep`:
# bench B's regen limit and cut-off speed against recovered energy and the friction share of
# braking (hevlab road, 48 cases), and the series car's thermostat window against fuel and SOC
# swing (hevlab hev sim, 6 cases). Writes RESULTS/report_sweep.md (demo.sh appends it).
#   host/scripts/demo_sweep.sh BUILD RESULTS
set -eu
build="$1"
out="$2"
H="$build/host/hevlab"
S="$out/sweep"
rm -rf "$S"
mkdir -p "$S"
"$H" sweep run data/sweeps/road_small.ini --out "$S/road" --jobs 2
"$H" sweep report "$S/road" --y energy_wh.recovered --x brake.regen_limit_nm --max --best 3 >"$S/road_best.txt"
"$H" sweep run data/sweeps/hev_thermostat.ini --out "$S/hev" --jobs 2
"$H" sweep report "$S/hev" --y fuel_g --x thermostat.soc_low --best 3 >"$S/hev_best.txt"
python3 - "$S" <<'PY' >"$out/report_sweep.md"
import csv, sys
s = sys.argv[1]
road = [r for r in csv.DictReader(open(s + "/road/results.csv")) if r["status"] == "ok"]
hev = [r for r in csv.DictReader(open(s + "/hev/results.csv")) if r["status"] == "ok"]
print("## Parameter studies (`hevlab sweep`)\n")
print("`hevlab sweep run data/sweeps/road_small.ini`: bench B with the brake controller, regen limit")
print("x cut-off speed x mass on UDDS and HWFET (%d cases). Friction share = friction / (friction +" % len(road))
print("|recovered|) of the braking energy at the DC source. UDDS, 1,500 kg:\n")
lims = sorted({float(r["brake.regen_limit_nm"]) for r in road})
cuts = sorted({float(r["brake.regen_cutoff_rpm"]) for r in road})
print("| regen limit (N m) | " + " | ".join("cut-off %g rpm: recovered Wh / friction share" % c for c in cuts) + " |")
print("|---|" + "---|" * len(cuts))
for l in lims:
    cells = []
    for c in cuts:
        r = [x for x in road if x["cycle"] == "udds" and float(x["vehicle.mass_kg"]) == 1500
             and float(x["brake.regen_limit_nm"]) == l and float(x["brake.regen_cutoff_rpm"]) == c][0]
        rec, fr = -float(r["energy_wh.recovered"]), -float(r["energy_wh.friction"])
        cells.append("%.1f / %.0f %%" % (rec, 100 * fr / (fr + rec)))
    print("| %g | %s |" % (l, " | ".join(cells)))
print("\nPlot: `sweep/road/energy_wh_recovered_vs_brake_regen_limit_nm.png`.\n")
print("`hevlab sweep run data/sweeps/hev_thermostat.ini`: the series car's thermostat window on UDDS")
print("scaled to 10 mph from SOC 0.45 (%d cases):\n" % len(hev))
print("| SOC window | fuel (g) | engine on (s) | starts | SOC min / max (VCU) |")
print("|---|---|---|---|---|")
for r in sorted(hev, key=lambda r: (float(r["thermostat.soc_low"]), float(r["thermostat.soc_high"]))):
    print("| %s-%s | %.2f | %.0f | %s | %.3f / %.3f |" % (r["thermostat.soc_low"], r["thermostat.soc_high"],
          float(r["fuel_g"]), float(r["engine_on_s"]), r["engine_starts"], float(r["soc_min"]), float(r["soc_max"])))
print("\nPlot: `sweep/hev/fuel_g_vs_thermostat_soc_low.png`. Tables: `sweep/*/results.csv`.\n")
PY
cat "$out/report_sweep.md"
