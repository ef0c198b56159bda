#!/bin/sh
# make demo, [hil] section: the CANopen path of `hevlab bench run` (master, CiA 402 drives and DC
# source as CANopen nodes on an in-process mem: bus, lockstep) on the same run as the simulated
# bench section's bench A drive-cycle run, compared with it; the bus and timing figures; a capture
# of the first 20 s. Needs RESULTS/bench/a_drive_cycle from demo_bench.sh. Writes
# RESULTS/report_hil.md (demo.sh appends it).
#   host/scripts/demo_hil.sh BUILD RESULTS
set -eu
build="$1"
out="$2"
H="$build/host/hevlab"
B="$out/bench"
D="$out/hil"
rm -rf "$D"
mkdir -p "$D"
[ -f "$B/a_drive_cycle/trace.csv" ] || {
  echo "demo_hil: $B/a_drive_cycle/trace.csv missing (demo_bench.sh runs first)" >&2
  exit 1
}
echo "  bench run a_drive_cycle (mem:, lockstep)"
"$H" bench run --bus mem:demo --drives sim --bench bench_a --cycle udds --mode drive-cycle \
  --brake off --out "$D/a_drive_cycle" --json >"$D/a_drive_cycle.json"
echo "  bench run, first 20 s with --capture"
"$H" bench run --bus mem:demo --drives sim --bench bench_a --cycle udds --mode drive-cycle \
  --brake off --duration 20 --no-plots --capture "$D/first_20s.log" --out "$D/capture_run" \
  --json >"$D/capture_run.json"
for s in dm_torque_nm speed_mps; do
  "$H" compare "$B/a_drive_cycle/trace.csv" "$D/a_drive_cycle/trace.csv" --signal "$s" --json \
    >"$D/compare_$s.json"
done
python3 - "$B" "$D" <<'PY' >"$out/report_hil.md"
import json, sys
b, d = sys.argv[1], sys.argv[2]
sim = json.load(open(b + "/a_drive_cycle.json"))
run = json.load(open(d + "/a_drive_cycle.json"))
cap = json.load(open(d + "/capture_run.json"))
h = run["hil"]
print("## The HIL host's CANopen path (`hevlab bench run`) [hil]\n")
print("`hevlab bench run --bus mem:demo --drives sim --bench bench_a --cycle udds --mode drive-cycle")
print("--brake off`: the master boots and configures the three nodes by SDO (PMSM drive, dynamometer")
print("drive, DC source), then per 10 ms period sends SYNC, takes their TPDOs, runs the supervisor")
print("and sends the RPDOs (CiA 301/402, docs/hil.md). On `mem:` the simulated drives run in")
print("lockstep in the same process; on a real bus (`socketcan:can0`) or on `udp:` against `hevlab")
print("drives sim` the same program runs in real time. Against the simulated bench section's run")
print("(the same supervisor and plant without the bus):\n")
print("| figure | bench sim | bench run (CANopen) |")
print("|---|---|---|")
for k, label in (("consumed", "energy consumed (Wh)"), ("recovered", "energy recovered (Wh)"),
                 ("net", "net (Wh)")):
    print("| %s | %.2f | %.2f |" % (label, sim["energy_wh"][k], run["energy_wh"][k]))
print("| DM torque min / max (N m) | %.2f / %.2f | %.2f / %.2f |" % (
    sim["min_dm_torque_nm"], sim["max_dm_torque_nm"], run["min_dm_torque_nm"], run["max_dm_torque_nm"]))
print("| speed error RMS (m/s) | %.4f | %.4f |" % (sim["speed_error_rms_mps"], run["speed_error_rms_mps"]))
print()
print("`hevlab compare` of the two traces, (run - sim) = m sim + c (the PDO scaling: torque in per")
print("mille of the rated torque, 0.15 N m a count on bench A; velocity in 0.1 rpm):\n")
print("| signal | m | c | RMS | max |")
print("|---|---|---|---|---|")
for s in ("dm_torque_nm", "speed_mps"):
    c = json.load(open("%s/compare_%s.json" % (d, s)))
    print("| %s | %.2e | %.2e | %.4f | %.4f |" % (s, c["slope"], c["offset"], c["rms_difference"],
                                                c["max_abs_difference"]))
print()
print("Bus and timing (summary.json's `hil` object): {:,} SYNCs, {:,} frames in and {:,} out, {} TPDOs".format(
    h["syncs"], h["bus_frames_in"], h["bus_frames_out"],
    h["tpdo_missed_dm"] + h["tpdo_missed_dyno"] + h["tpdo_missed_source"]))
print("missed, %d late, %d malformed; bus load %.1f %% of 500 kbit/s; master compute per tick p50 %.1f us," % (
    h["tpdo_late"], h["malformed"], 100.0 * h["bus_load_500k"], h["compute_us"]["p50"]))
print("p99 %.1f us (wall-clock figures of a shared machine); %d SDO transfers at start-up; tripped: %s." % (
    h["compute_us"]["p99"], h["sdo_transfers"], "yes, " + h["trip_cause"] if h["tripped"] else "no"))
c = cap["hil"]
print("\nThe first 20 s with `--capture hil/first_20s.log` (candump -L format, readable by can-utils'")
print("`canplayer` and `log2asc`): {:,} frames, the bus's {:,} in + {:,} out.\n".format(
    c.get("capture", {}).get("frames", c["bus_frames_in"] + c["bus_frames_out"]),
    c["bus_frames_in"], c["bus_frames_out"]))
print("Traces and plots: `hil/a_drive_cycle/` beside this report.\n")
PY
