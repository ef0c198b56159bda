#!/bin/sh
# CLI suite of [fidelity]: hevlab vehicle import fastsim, and the imported Leaf against FASTSim's
# published kWh/mi (data/fastsim/README.md: UDDS 0.16093, HWFET 0.20754; band +-1 %).
# Prints "ok - name" / "not ok - name"; run by tests/run_suites.sh ($HEVLAB = the binary).
set -u
H=${HEVLAB:-build/host/hevlab}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
CSV=data/fastsim/leaf24_veh_db_row.csv

ok() { echo "ok - $1"; }
no() { echo "not ok - $1"; }
expect_bad() { # NAME PATTERN cmd...: exit 2, nothing on stdout, one line on stderr matching
  name=$1; pat=$2; shift 2
  "$@" >"$T/out" 2>"$T/err"
  rc=$?
  if [ "$rc" -eq 2 ] && [ ! -s "$T/out" ] && [ "$(wc -l <"$T/err")" -eq 1 ] && grep -q -- "$pat" "$T/err"; then
    ok "$name"
  else
    no "$name (rc=$rc, stderr: $(head -c 300 "$T/err"))"
  fi
}

if "$H" vehicle import fastsim "$CSV" --select 19 --out "$T/leaf.ini" 2>"$T/err" && [ -s "$T/leaf.ini" ]; then
  ok "import the Leaf by --select"
else
  no "import the Leaf by --select: $(cat "$T/err")"
fi
"$H" vehicle import fastsim "$CSV" --name "2016 Leaf 24 kWh" >"$T/leaf2.ini" 2>"$T/err"
if cmp -s "$T/leaf.ini" "$T/leaf2.ini"; then ok "--name writes the same file to stdout"; else no "--name writes the same file to stdout"; fi
expect_bad "no such row" "no row with selection 3" "$H" vehicle import fastsim "$CSV" --select 3
expect_bad "no pick" "select N or --name" "$H" vehicle import fastsim "$CSV"
expect_bad "--out exists" "exists" "$H" vehicle import fastsim "$CSV" --select 19 --out "$T/leaf.ini"
sed 's/,BEV,0.315/,HEV,0.315/' "$CSV" >"$T/hev.csv"
expect_bad "a hybrid is refused" "HEV.*engine" "$H" vehicle import fastsim "$T/hev.csv" --select 19
printf 'selection,Scenario name\n1,"open\n' >"$T/broken.csv"
expect_bad "CSV errors name file:line:column" "broken.csv:2:3: quoted field is never closed" "$H" vehicle import fastsim "$T/broken.csv" --select 1

for pair in udds:0.16092936 hwfet:0.20753653; do
  c=${pair%%:*}; ref=${pair##*:}
  if "$H" road --vehicle "$T/leaf.ini" --cycle "$c" --json >"$T/$c.json" 2>"$T/err" &&
     python3 - "$T/$c.json" "$ref" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); ref = float(sys.argv[2]); k = d["kwh_per_mi"]
m = d["mechanical_wh"]
ok = abs(k / ref - 1) <= 0.01 and abs(m["closure_residual"]) <= 1e-4 * d["energy_wh"]["consumed"] \
     and min(m["losses_battery"], m["losses_motor"], m["losses_driveline"]) >= 0
print("kWh/mi %.5f vs FASTSim %.5f (%+.2f %%)" % (k, ref, 100 * (k / ref - 1)))
sys.exit(0 if ok else 1)
PY
  then ok "Leaf $c within 1 % of FASTSim, ledger closed, losses >= 0 ($(python3 -c 'import json,sys; print("%.5f" % json.load(open(sys.argv[1]))["kwh_per_mi"])' "$T/$c.json") kWh/mi)"
  else no "Leaf $c within 1 % of FASTSim: $(cat "$T/err")"; fi
done
# The project's example EVs under the physical drivetrain law against the source's law on the same
# file (docs/validation.md): traction unchanged, the recovered energy by about eta^2 = 0.941
# (eta = 0.97; measured 0.931 and 0.937 at the battery), and the net Wh the page records (0.1 %).
for pair in ev_compact:1538.6:1561.4 ev_coastdown:1700.3:1729.7; do
  v=${pair%%:*}; rest=${pair#*:}; before=${rest%%:*}; after=${rest##*:}
  sed '/^\[vehicle\]/a drivetrain_law = source' "data/vehicles/$v.ini" >"$T/${v}_source.ini"
  if "$H" road --vehicle "data/vehicles/$v.ini" --cycle udds --json >"$T/$v.phys.json" 2>"$T/err" &&
     "$H" road --vehicle "$T/${v}_source.ini" --cycle udds --json >"$T/$v.src.json" 2>>"$T/err" &&
     python3 - "$T/$v.phys.json" "$T/$v.src.json" "$before" "$after" >"$T/msg" <<'PY'
import json, sys
p, s = (json.load(open(f)) for f in sys.argv[1:3]); before, after = map(float, sys.argv[3:5])
ep, es = p["energy_wh"], s["energy_wh"]
ratio = ep["recovered"] / es["recovered"]
ok = p["drivetrain_law"] == "physical" and s["drivetrain_law"] == "source" \
     and abs(ep["consumed"] - es["consumed"]) < 0.5 and 0.92 < ratio < 0.945 \
     and abs(es["net"] / before - 1) < 1e-3 and abs(ep["net"] / after - 1) < 1e-3 \
     and p["mechanical_wh"]["losses_driveline"] >= 0
print("net %.1f -> %.1f Wh, recovered x %.3f" % (es["net"], ep["net"], ratio))
sys.exit(0 if ok else 1)
PY
  then ok "$v UDDS, physical vs source law: $(cat "$T/msg")"
  else no "$v UDDS, physical vs source law: $(cat "$T/msg") $(head -c 300 "$T/err")"; fi
done
