#!/bin/sh
# CLI suite of [sweep]: hevlab sweep run/status/report on the local engine (road end to end,
# resume after a kill and after extending the file, a failing case recorded, bench and hev
# sims) and on a real single-node Slurm cluster started here (tests/sweep/slurm_cluster.sh):
# the same table as the local engine, options passed to sbatch, resume.
# Prints "ok - name" / "not ok - name"; run by tests/run_suites.sh ($HEVLAB = the binary).
set -u
. "$(dirname "$0")/lib/common.sh"
H=$(cd "$(dirname "$H")" && pwd)/$(basename "$H")
S=tests/sweep

rows() { tail -n +2 "$1" | wc -l; }
# col FILE NAME: the column's values, one per line
col() { python3 -c 'import csv,sys; [print(r[sys.argv[2]]) for r in csv.DictReader(open(sys.argv[1]))]' "$1" "$2" 2>/dev/null; }
jget() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2" 2>/dev/null; }

# ---- local engine, road end to end ----
"$H" sweep run data/sweeps/road_small.ini --out "$T/small" --jobs 2 >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 0 ] && [ "$(rows "$T/small/results.csv")" -eq 48 ] && [ -z "$(col "$T/small/results.csv" status | grep -v '^ok$')" ] &&
  ok "local: road_small.ini gives 48 ok rows, exit 0" || no "local: road_small.ini gives 48 ok rows, exit 0 (rc=$rc: $(head -c 300 "$T/err"))"
grep -q "48 cases: 48 ok, 0 failed, 0 missing" "$T/out" && ok "local: the run says 48 ok" || no "local: the run says 48 ok"
! grep -q "$(printf '\r')" "$T/err" && ok "local: no progress bar when stderr is not a terminal" || no "local: no progress bar when stderr is not a terminal"
if command -v script >/dev/null 2>&1; then
  script -qc "'$H' sweep run data/sweeps/road_small.ini --out '$T/tty'" /dev/null </dev/null >"$T/tty.out" 2>&1
  grep -q "sweep \[##############################\] 100% 48/48 cases, 0 failed" "$T/tty.out" &&
    ok "local: a progress bar on a terminal" || no "local: a progress bar on a terminal ($(tr '\r' '\n' <"$T/tty.out" | tail -2))"
else
  no "local: a progress bar on a terminal (script, util-linux, is missing)"
fi
head -1 "$T/small/results.csv" | grep -q '^case,id,status,cycle,brake.regen_limit_nm,brake.regen_cutoff_rpm,vehicle.mass_kg,duration_s,' &&
  head -1 "$T/small/results.csv" | grep -q ',energy_wh.recovered,.*,kwh_per_mi,.*error$' &&
  ok "local: table columns: case, id, status, cycle, parameters, figures, error" || no "local: table columns: case, id, status, cycle, parameters, figures, error"
# one row against hevlab road on the same vehicle file
python3 - "$T/small/results.csv" "$T" <<'PY' >"$T/case.txt" 2>&1
import csv, sys
r = [x for x in csv.DictReader(open(sys.argv[1])) if x["cycle"] == "hwfet"][5]
src = open("data/vehicles/bench_b.ini").read().splitlines()
out = []
for line in src:
    k = line.split("=")[0].strip()
    if k == "regen_limit_nm": line = "regen_limit_nm = " + r["brake.regen_limit_nm"]
    if k == "regen_cutoff_rpm": line = "regen_cutoff_rpm = " + r["brake.regen_cutoff_rpm"]
    if k == "mass_kg": line = "mass_kg = " + r["vehicle.mass_kg"]
    out.append(line)
open(sys.argv[2] + "/case.ini", "w").write("\n".join(out) + "\n")
print(r["energy_wh.net"], r["energy_wh.recovered"], r["kwh_per_mi"], r["max_dm_torque_nm"])
PY
"$H" road --vehicle "$T/case.ini" --cycle hwfet --brake on --json >"$T/road.json" 2>"$T/err"
python3 - "$T/road.json" "$T/case.txt" <<'PY' && ok "local: a row equals hevlab road on the case's vehicle" || no "local: a row equals hevlab road on the case's vehicle ($(cat "$T/case.txt"))"
import json, sys
d = json.load(open(sys.argv[1])); want = [float(x) for x in open(sys.argv[2]).read().split()]
got = [d["energy_wh"]["net"], d["energy_wh"]["recovered"], d["kwh_per_mi"], d["max_dm_torque_nm"]]
assert all(abs(a - b) <= 1e-6 * max(1, abs(a)) for a, b in zip(got, want)), (got, want)
PY
python3 - "$T/small/summary.json" <<'PY' && ok "local: summary.json has the counts and each figure's extremes" || no "local: summary.json has the counts and each figure's extremes"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["cases"] == 48 and d["ok"] == 48 and d["failed"] == 0 and d["missing"] == 0
f = d["figures"]["energy_wh.recovered"]
assert f["min"] <= f["mean"] <= f["max"] and len(f["min_case"]) == 16
PY
"$H" sweep run data/sweeps/road_small.ini --out "$T/small" >"$T/out" 2>&1 &&
  grep -q "ran 0 now" "$T/out" && ok "local: a finished sweep run again runs nothing" || no "local: a finished sweep run again runs nothing ($(cat "$T/out"))"

# ---- resume: extend the file; kill a run part-way ----
"$H" sweep run "$S/road_part.ini" --out "$T/ext" >/dev/null 2>&1
cp data/sweeps/road_small.ini "$T/ext.ini"
"$H" sweep run "$T/ext.ini" --out "$T/ext" >"$T/out" 2>&1
grep -q "48 cases: 48 ok.*ran 36 now" "$T/out" && cmp -s "$T/ext/results.csv" "$T/small/results.csv" &&
  ok "resume: an extended sweep runs only its new cases (36 of 48), same table" || no "resume: an extended sweep runs only its new cases (36 of 48), same table ($(cat "$T/out"))"

setsid "$H" sweep run "$S/road_resume.ini" --out "$T/kill" --jobs 2 >/dev/null 2>&1 &
pid=$!
i=0
until [ "$(cat "$T"/kill/parts/*.tsv 2>/dev/null | wc -l)" -ge 200 ] || [ $i -ge 400 ]; do sleep 0.05; i=$((i + 1)); done
kill -9 -"$pid" 2>/dev/null
wait "$pid" 2>/dev/null
"$H" sweep status "$T/kill" --json >"$T/st.json" 2>"$T/err"
okn=$(jget "$T/st.json" ok 2>/dev/null || echo 0)
miss=$(jget "$T/st.json" missing 2>/dev/null || echo 0)
[ "$okn" -gt 0 ] && [ "$miss" -gt 0 ] && [ $((okn + miss)) -eq 8000 ] &&
  ok "resume: after kill -9, status counts $okn done and $miss missing" || no "resume: after kill -9, status counts done and missing (ok=$okn missing=$miss: $(head -c 200 "$T/err"))"
python3 - "$T/kill/results.csv" "$okn" <<'PY' && ok "resume: the killed sweep's table has every finished row, whole" || no "resume: the killed sweep's table has every finished row, whole"
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
assert len(rows) - 1 == int(sys.argv[2]) and all(len(r) == len(rows[0]) for r in rows)
PY
"$H" sweep run "$S/road_resume.ini" --out "$T/kill" >"$T/out" 2>&1
grep -q "8000 cases: 8000 ok.*ran $miss now" "$T/out" && ok "resume: the second run runs only the $miss missing cases" || no "resume: the second run runs only the missing cases ($(cat "$T/out"))"
"$H" sweep run "$S/road_resume.ini" --out "$T/whole" >/dev/null 2>&1
cmp -s "$T/kill/results.csv" "$T/whole/results.csv" && ok "resume: killed + resumed table = uninterrupted table" || no "resume: killed + resumed table = uninterrupted table"

# ---- a failing case is recorded, the others go on ----
"$H" sweep run "$S/road_fail.ini" --out "$T/fail" >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 1 ] && [ "$(col "$T/fail/results.csv" status | tr '\n' ' ')" = "ok failed ok ok " ] &&
  ok "failure: one failed case of 4, the others ok, exit 1" || no "failure: one failed case of 4, the others ok, exit 1 (rc=$rc)"
col "$T/fail/results.csv" error | grep -q "cg_to_front_m < wheelbase_m" && ok "failure: the row holds the loader's error" || no "failure: the row holds the loader's error"
"$H" sweep status "$T/fail" >"$T/out" 2>&1
rc=$?
[ $rc -eq 1 ] && grep -q "done 4 (ok 3, failed 1), running 0, missing 0" "$T/out" && grep -q "failed: case 1 " "$T/out" &&
  ok "status: done / failed / missing, the failed case named" || no "status: done / failed / missing, the failed case named ($(cat "$T/out"))"
"$H" sweep run "$S/road_fail.ini" --out "$T/fail" --retry-failed >"$T/out" 2>&1
grep -q "ran 1 now" "$T/out" && ok "failure: --retry-failed runs the failed case again" || no "failure: --retry-failed runs the failed case again"
expect_exit "status of a directory that is not a sweep" 2 "not a sweep directory" "$H" sweep status "$T"

# ---- bad sweep files: one line naming file:line ----
printf '[sweep]\ncommand = road\nbase = bench_b\ncycles = udds\n[vary]\nbrake.no_such_key = list 1 2\n' >"$T/unk.ini"
expect_exit "bad sweep file: unknown base-file key refused by name" 2 "unk.ini:6: brake.no_such_key = 1: refused by the vehicle file bench_b: unknown key 'no_such_key'" \
  "$H" sweep run "$T/unk.ini" --out "$T/unk"
printf '[sweep]\ncommand = road\nbase = bench_b\ncycles = udds\n[vary]\nvehicle.mass_kg = range 1 2\n' >"$T/rng.ini"
expect_exit "bad sweep file: range without a step" 2 "rng.ini:6: vehicle.mass_kg: expected range LO HI step S" "$H" sweep run "$T/rng.ini" --out "$T/rng"
expect_exit "sweep run without --out" 2 "--out DIR is required" "$H" sweep run data/sweeps/road_small.ini
expect_exit "sweep run bad --engine" 2 "--engine takes local or slurm" "$H" sweep run data/sweeps/road_small.ini --out "$T/x" --engine cloud

# ---- report ----
"$H" sweep report "$T/small" --x brake.regen_limit_nm --y energy_wh.recovered >"$T/out" 2>"$T/err" &&
  grep -q "1\. case" "$T/out" && [ -s "$T/small/energy_wh_recovered_vs_brake_regen_limit_nm.png" ] &&
  ok "report: best cases and a PNG of a figure against a parameter" || no "report: best cases and a PNG ($(head -c 200 "$T/err"))"
expect_exit "report: unknown --x" 2 "is not a varied parameter" "$H" sweep report "$T/small" --x vehicle.nothing

# ---- bench sim and hev sim cases (in child processes) ----
"$H" sweep run "$S/sims_tiny.ini" --out "$T/hev" >"$T/out" 2>"$T/err" &&
  [ "$(col "$T/hev/results.csv" config | tr '\n' ' ')" = "electric series " ] &&
  [ -n "$(col "$T/hev/results.csv" true_soc_end | head -1)" ] && ! col "$T/hev/results.csv" fuel_g | grep -q '^$' &&
  [ ! -e "$T/hev/cases/$(col "$T/hev/results.csv" id | head -1)/trace.csv" ] &&
  ok "hev sim: two cases with their summary figures (SOC, fuel), traces removed" || no "hev sim: two cases with their summary figures ($(head -c 300 "$T/err"))"
"$H" sweep run "$S/bench_tiny.ini" --out "$T/bench" >"$T/out" 2>"$T/err" &&
  [ "$(col "$T/bench/results.csv" braking_model | tr '\n' ' ')" = "1 0 " ] && ! col "$T/bench/results.csv" energy_wh.net | grep -q '^$' &&
  ! head -1 "$T/bench/results.csv" | grep -q 'wall_s' &&
  ok "bench sim: two cases (braking model on/off) with energies, no timings in the table" || no "bench sim: two cases with energies ($(head -c 300 "$T/err"))"

# ---- the Slurm engine on a private single-node cluster ----
C=$(mktemp -d /tmp/sweep-slurm-XXXXXX)
trap 'sh "$S/slurm_cluster.sh" stop "$C"; rm -rf "$T" "$C"' EXIT
if env=$(sh "$S/slurm_cluster.sh" start "$C" 2>"$T/cl.err"); then
  ok "slurm: a single-node cluster starts (munge, slurmctld, slurmd)"
  eval "$env"
  "$H" sweep run data/sweeps/road_small.ini --out "$T/sl" --engine slurm --chunk 12 --partition p --time 5 \
    --cpus-per-task 1 --wait >"$T/out" 2>"$T/err"
  rc=$?
  [ $rc -eq 0 ] && grep -q "4 tasks of up to 12 cases" "$T/out" && ok "slurm: 48 cases as an array of 4 tasks, exit 0" ||
    no "slurm: 48 cases as an array of 4 tasks, exit 0 (rc=$rc: $(head -c 300 "$T/err") $(cat "$T/sl"/slurm/task-*.out 2>/dev/null | head -c 300))"
  cmp -s "$T/sl/results.csv" "$T/small/results.csv" && ok "slurm: the same table as the local engine" || no "slurm: the same table as the local engine"
  cp -r "$T/sl" "$T/slc" && k=$(ls "$T/slc/slurm" | sed -n 's/^tasks-\([0-9]*\)\.txt$/\1/p' | head -1)
  sed -i '3s/.*/0-18446744073709551616/' "$T/slc/slurm/tasks-$k.txt"
  expect_exit "slurm: a task line that is not cases is refused, naming file and line" 2 "tasks-$k.txt:3: '0-18446744073709551616' is not a case or range" \
    "$H" sweep task "$T/slc" "$k" 0
  job=$(awk '{print $2}' "$T/sl/slurm/jobs.txt" | head -1)
  scontrol show job "$job" 2>/dev/null >"$T/job.txt"
  grep -q "Partition=p " "$T/job.txt" && grep -q "TimeLimit=00:05:00" "$T/job.txt" && grep -q "NumCPUs=1 \|MinCPUsNode=1" "$T/job.txt" &&
    ok "slurm: --partition, --time, --cpus-per-task reach the job" || no "slurm: --partition, --time, --cpus-per-task reach the job ($(grep -o 'Partition=[^ ]*\|TimeLimit=[^ ]*' "$T/job.txt" | tr '\n' ' '))"
  "$H" sweep status "$T/sl" --json >"$T/st.json" 2>&1 && [ "$(jget "$T/st.json" ok)" -eq 48 ] && [ "$(jget "$T/st.json" active)" = none ] &&
    ok "slurm: status from the outputs: 48 done, no job active" || no "slurm: status from the outputs ($(cat "$T/st.json"))"
  "$H" sweep run "$S/road_fail.ini" --out "$T/slf" --engine slurm --wait >"$T/out" 2>"$T/err"
  rc=$?
  [ $rc -eq 1 ] && [ "$(col "$T/slf/results.csv" status | tr '\n' ' ')" = "ok failed ok ok " ] &&
    ok "slurm: a failing case recorded, the others ok" || no "slurm: a failing case recorded (rc=$rc $(head -c 200 "$T/err"))"
  "$H" sweep run "$T/ext.ini" --out "$T/slx" --engine slurm --wait >/dev/null 2>&1
  "$H" sweep run "$S/road_part.ini" --out "$T/sly" --engine slurm --wait >/dev/null 2>&1
  "$H" sweep run "$T/ext.ini" --out "$T/sly" --engine slurm --wait >"$T/out" 2>&1
  grep -q "up to 36 cases" "$T/out" && grep -q "48 ok" "$T/out" && cmp -s "$T/sly/results.csv" "$T/slx/results.csv" &&
    ok "slurm: resume submits only the missing cases" || no "slurm: resume submits only the missing cases ($(cat "$T/out"))"
else
  no "slurm: a single-node cluster starts: $(cat "$T/cl.err")"
fi
