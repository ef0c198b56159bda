#!/bin/sh
# make demo, [fidelity] section: the 2016 Leaf imported from FASTSim's vehicle database and run by
# `hevlab road` on UDDS and HWFET against FASTSim's published kWh/mi. Writes RESULTS/report_fidelity.md
# (demo.sh appends it to report.md).
#   host/scripts/demo_fidelity.sh BUILD RESULTS
set -eu
build="$1"
out="$2"
H="$build/host/hevlab"
mkdir -p "$out"
rm -f "$out/leaf.ini"
"$H" vehicle import fastsim data/fastsim/leaf24_veh_db_row.csv --select 19 --out "$out/leaf.ini"
for c in udds hwfet; do
  "$H" road --vehicle "$out/leaf.ini" --cycle "$c" --json >"$out/leaf_$c.json"
done
python3 - "$out" <<'PY' >"$out/report_fidelity.md"
import json, sys
out = sys.argv[1]
ref = {"udds": 0.16092936, "hwfet": 0.20753653}
print("## FASTSim's 2016 Leaf 24 kWh through `hevlab road`\n")
print("`hevlab vehicle import fastsim data/fastsim/leaf24_veh_db_row.csv --select 19` (FASTSim's vehicle")
print("database row, its mass rule, default motor curve, logistic regen share, trans_eff as the physical")
print("drivetrain law), then `hevlab road --vehicle leaf.ini --cycle C --json`. Reference: FASTSim's")
print("archived results (res_excel.json, SOC-based battery energy per mile). Band: 1 %. docs/validation.md.\n")
print("| cycle | hevlab kWh/mi | FASTSim kWh/mi | difference | losses battery / motor / driveline (Wh) | closure residual (Wh) |")
print("|---|---|---|---|---|---|")
for c in ("udds", "hwfet"):
    d = json.load(open("%s/leaf_%s.json" % (out, c)))
    m = d["mechanical_wh"]; k = d["kwh_per_mi"]
    print("| %s | %.5f | %.5f | %+.2f %% | %.1f / %.1f / %.1f | %.4f |" % (
        c.upper(), k, ref[c], 100 * (k / ref[c] - 1), m["losses_battery"], m["losses_motor"],
        m["losses_driveline"], m["closure_residual"]))
print()
PY
cat "$out/report_fidelity.md"
