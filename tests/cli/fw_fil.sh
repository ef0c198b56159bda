#!/bin/sh
# Firmware-in-the-loop suite [firmware]: both unmodified AVR images (build/avr/vcu.elf, speed.elf)
# in simavr with the simulated car, through `hevlab hev fil`: every configuration over the first
# 120 s of the scaled UDDS (speed tracking, SOC behaviour, telemetry integrity, host/AVR
# conformance, FIL vs `hev sim`), dead-man (PC silent, I/O set-points stop), watchdog recovery,
# hostile serial input, I/O mode vs stand-alone, driver mode (dial), the pseudo-terminal with
# `hevlab hev monitor`. Prints "ok - name" / "not ok - name". About 90 s on 2 cores.
set -u
. "$(dirname "$0")/lib/common.sh"
B=${HEVLAB_BUILD:-build}

if [ ! -f "$B/avr/vcu.elf" ] || [ ! -f "$B/avr/speed.elf" ]; then
  no "firmware images exist ($B/avr/vcu.elf, speed.elf: run make firmware)"
  exit 1
fi
ok "firmware images exist"

# fil NAME ARGS...: runs hevlab hev fil into $T/NAME (background-friendly), status in $T/NAME.rc
fil() {
  n=$1; shift
  "$H" hev fil --cycle udds --build "$B" --no-plots --out "$T/$n" "$@" >"$T/$n.log" 2>&1
  echo $? >"$T/$n.rc"
}

# checks NAME PYTHON: runs assertions on $T/NAME/summary.json (d = summary, f = d["fil"]);
# the Python code calls t(name, condition, detail) for each assertion.
checks() {
  n=$1; code=$2
  if [ "$(cat "$T/$n.rc" 2>/dev/null)" != 0 ]; then
    no "fil $n runs"; sed 's/^/    /' "$T/$n.log" | tail -5; return
  fi
  ok "fil $n runs"
  python3 - "$T/$n/summary.json" "$T/$n/trace.csv" "$T" "$n" <<PYEOF
import csv, json, sys
d = json.load(open(sys.argv[1])); f = d["fil"]; T = sys.argv[3]; N = sys.argv[4]
rows = list(csv.DictReader(open(sys.argv[2])))
def t(name, cond, detail=""):
    print(("ok - " if cond else "not ok - ") + "$n: " + name + ("" if cond else "   (" + str(detail) + ")"))
def link_clean():
    t("telemetry: no CRC/length errors at the PC", f["crc_errors"] == 0 and f["length_errors"] == 0, f)
    t("telemetry: no sequence gaps", f["seq_gaps"] == 0, f["seq_gaps"])
def conformance():
    # bound: bit-exact (the step is integer arithmetic on both targets: vcu_coef_t, fix_math)
    n, e = f["conf_steps"], f["conf_bitexact"]
    t("conformance: every AVR step replayed on the host", n >= f["steps"] > 0, (n, f["steps"]))
    t("conformance: discrete outputs identical", f["conf_discrete_mismatch"] == 0, f["conf_discrete_mismatch"])
    t("conformance: every step bit-exact (%d/%d)" % (e, n), e == n, (e, n))
    t("conformance: no output differs", max(f["conf_max_throttle"], f["conf_max_duty"], f["conf_max_ref_mps"]) == 0
      and f["conf_max_motor_rpm"] == 0 and f["conf_max_soc_ppm"] == 0, f)
def step_cycles(mean_cycles):
    # every step (cycle-exact, interrupts excluded: deterministic) within [boards]' headroom
    # target of 1,700 (1,683 measured in split, a generator-loop step; the budget is 2,000), and the mean
    # as a regression guard (measured + about 10 %)
    t("control step: max %d <= 1700 AVR cycles (worst 1,683 measured; budget 2,000)" % f["step_cycles_max"], 0 < f["step_cycles_max"] <= 1700, f)
    t("control step: mean %.0f <= %d AVR cycles" % (f["step_cycles_mean"], mean_cycles), f["step_cycles_mean"] <= mean_cycles, f)
$code
PYEOF
}

# hev sim SOC at t (the reference for FIL vs host closed loop)
simsoc() { # config soc0 t
  "$H" hev sim --config "$1" --cycle udds --soc0 "$2" --vcu-soc0-exact --no-plots --out "$T/sim_$1" >/dev/null 2>&1 &&
    awk -F, -v t="$3" 'NR > 1 && $1 >= t - 0.06 { print $10; exit }' "$T/sim_$1/trace.csv"
}

COMMON='
t("120 s driven", abs(d["duration_s"] - 120) < 0.05, d["duration_s"])
t("trace rows at 10 Hz", 1195 <= len(rows) <= 1205, len(rows))
t("speed tracking: rms error < 0.02 m/s", d["speed_error_rms_mps"] < 0.02, d["speed_error_rms_mps"])
t("speed tracking: max error < 0.1 m/s", d["speed_error_max_mps"] < 0.1, d["speed_error_max_mps"])
t("speed tracking against the drive cycle: rms error < 0.02 m/s", d["speed_error_cycle_rms_mps"] < 0.02, d["speed_error_cycle_rms_mps"])
t("telemetry: 10 frames/s", 1190 <= f["telemetry"] <= 1225, f["telemetry"])
t("VCU dropped no frame", f["vcu_bad_frames"] == 0, f["vcu_bad_frames"])
t("no fault", f["faults_seen"] == 0 and f["last_run_state"] == 1, (f["faults_seen"], f["last_run_state"]))
t("I2C link: no errors, no bridge timeouts", f["vcu_i2c_errors"] == 0 and f["twi_timeouts"] == 0, f)
t("coulomb counter within 0.3 % SOC of the plant", abs(d["soc_end"] - d["true_soc_end"]) < 0.003, (d["soc_end"], d["true_soc_end"]))
link_clean(); conformance()
sim = float(open(T + "/simsoc_" + N).read())
t("FIL SOC at 120 s within 0.005 of hev sim (%.4f vs %.4f)" % (d["soc_end"], sim), abs(d["soc_end"] - sim) < 0.005, sim)
'

run_config() { # name config soc0 python
  fil "$1" --config "$2" --seconds 120 --soc0 "$3"
  simsoc "$2" "$3" 120 >"$T/simsoc_$1"
  checks "$1" "$COMMON$4"
}

run_config electric electric 0.6 '
t("electric: SOC falls", d["soc_end"] < d["soc_start"] - 0.01, d["soc_end"])
t("electric: engine never on", d["engine_on_s"] == 0 and d["engine_starts"] == 0, d["engine_on_s"])
step_cycles(1320)' &
run_config series series 0.405 '
t("series: thermostat starts the engine at the 40 % limit", d["engine_starts"] >= 1 and d["soc_min"] > 0.39, (d["engine_starts"], d["soc_min"]))
t("series: then charges (SOC rises 1 %+ above its minimum)", d["soc_end"] > d["soc_min"] + 0.01, (d["soc_min"], d["soc_end"]))
step_cycles(1620)'
wait
run_config parallel parallel 0.6 '
t("parallel: engine runs (idles below base speed)", d["engine_on_s"] > 60, d["engine_on_s"])
t("parallel: SOC above the 40 % minimum", d["soc_min"] > 0.4, d["soc_min"])
step_cycles(1430)' &
run_config split split 0.505 '
t("split: charge sustaining holds SOC within +/- 1.5 % of the 50 % level", 0.485 < d["soc_min"] and d["soc_max"] < 0.52, (d["soc_min"], d["soc_max"]))
t("split: engine started in CS mode", d["engine_starts"] >= 1, d["engine_starts"])
step_cycles(1650)'
wait

# safety scenarios (series, first 45 s)
fil deadman --config series --seconds 45 --deadman-at 30 &
fil wdt --config series --seconds 45 --hang-at 30 --restart-at 35
wait
checks deadman '
link_clean()
t("dead-man: fault 2.0-2.2 s after the PC went silent", 31.95 <= f["deadman_fault_s"] <= 32.3, f["deadman_fault_s"])
t("dead-man: motor command 0 at once", 0 <= f["motor_zero_s"] - f["deadman_fault_s"] < 0.15, (f["motor_zero_s"], f["deadman_fault_s"]))
t("dead-man: fault state latched", f["last_run_state"] == 2 and f["faults_seen"] & 1, f)
t("dead-man: the car stops (last 5 s below 0.05 m/s)", max(float(r["speed_mps"]) for r in rows if float(r["t_s"]) > 40) < 0.05 if any(float(r["t_s"]) > 40 for r in rows) else True, "")'
checks wdt '
link_clean()
t("watchdog: one reset, reported with the watchdog cause", f["watchdog_resets"] == 1 and f["vcu_resets"] == 1, f)
t("watchdog: reset 120-250 ms after the hang", 30.1 <= f["watchdog_info_s"] <= 30.3, f["watchdog_info_s"])
t("watchdog: restarts stopped (safe state)", f["run_state_after_reset"] == 0, f["run_state_after_reset"])
t("watchdog: the coulomb counter is kept across the reset (SOC %d -> %d ppm)" % (f["soc_before_reset_ppm"], f["soc_after_reset_ppm"]),
  f["soc_before_reset_ppm"] > 0 and abs(f["soc_after_reset_ppm"] - f["soc_before_reset_ppm"]) <= 100, f)
t("watchdog: SOC at the end still within 0.3 % of the plant", abs(d["soc_end"] - d["true_soc_end"]) < 0.003, (d["soc_end"], d["true_soc_end"]))
t("watchdog: fault visible in telemetry", f["faults_seen"] & 2, f["faults_seen"])
t("watchdog: runs again after STOP+START", f["last_run_state"] == 1, f["last_run_state"])'

fil garbage --config series --seconds 45 --garbage-at 30 --garbage-bytes 3000 &
fil iostop --config series --seconds 40 --mode io --io-stop-at 30
wait
checks garbage '
link_clean()
t("hostile input: every bad frame counted by the VCU (>= 150)", f["vcu_bad_frames"] >= 150, f["vcu_bad_frames"])
t("hostile input: nothing misparsed (still running, no fault)", f["last_run_state"] == 1 and f["faults_seen"] == 0, f)
t("hostile input: tracking unaffected", d["speed_error_rms_mps"] < 0.02, d["speed_error_rms_mps"])'
checks iostop '
link_clean()
t("I/O dead-man: fault 0.2-0.3 s after the set-points stopped", 30.15 <= f["deadman_fault_s"] <= 30.35, f["deadman_fault_s"])
t("I/O dead-man: motor command 0", 0 <= f["motor_zero_s"] - f["deadman_fault_s"] < 0.05, (f["motor_zero_s"], f["deadman_fault_s"]))
t("I/O dead-man: fault state", f["last_run_state"] == 2, f["last_run_state"])'

# the speed board resets (reset line: it boots again at once), or loses power for 0.5 s
fil spdreset --config series --seconds 40 --speed-reset-at 30 &
fil spdoff --config series --seconds 45 --speed-reset-at 30 --speed-off 0.5 --restart-at 35
wait
checks spdreset '
link_clean(); conformance()
t("speed-board reset: one reset, ridden through (no fault, still running)", f["speed_resets"] == 1 and f["faults_seen"] == 0 and f["last_run_state"] == 1, f)
t("speed-board reset: at most 3 failed reads", 1 <= f["vcu_i2c_errors"] <= 3, f["vcu_i2c_errors"])
t("speed-board reset: tracking held (max error < 0.2 m/s)", d["speed_error_max_mps"] < 0.2, d["speed_error_max_mps"])'
checks spdoff '
link_clean(); conformance()
t("speed board off: speed-link fault 50-150 ms after the power went", 30.05 <= f["speed_link_fault_s"] <= 30.15, f["speed_link_fault_s"])
t("speed board off: motor command 0 with the fault", 0 <= f["motor_zero_s"] - f["speed_link_fault_s"] < 0.02, (f["motor_zero_s"], f["speed_link_fault_s"]))
t("speed board off: fault visible in telemetry", f["faults_seen"] & 4, f["faults_seen"])
t("speed board back: the link is clean again (no I2C error after STOP+START)", f["i2c_errors_at_restart"] == f["vcu_i2c_errors"] > 0, (f["i2c_errors_at_restart"], f["vcu_i2c_errors"]))
t("speed board back: runs again after STOP+START", f["last_run_state"] == 1, f["last_run_state"])'

# I/O mode (host strategy on telemetry, board applies set-points) vs stand-alone, 60 s
fil standalone --config series --seconds 60 --soc0 0.405 &
fil io --config series --seconds 60 --soc0 0.405 --mode io
wait
checks io '
link_clean()
s = json.load(open(T + "/standalone/summary.json"))
t("io: telemetry every 10 ms", f["telemetry"] >= 5900, f["telemetry"])
t("io: tracks like stand-alone (rms < 0.02 m/s)", d["speed_error_rms_mps"] < 0.02, d["speed_error_rms_mps"])
# bound: the host sees integer rpm and int16 mA a step later than the board would: SOC within 0.005
t("io: SOC at 60 s within 0.005 of stand-alone (%.4f vs %.4f)" % (d["soc_end"], s["soc_end"]), abs(d["soc_end"] - s["soc_end"]) < 0.005, "")
t("io: same engine starts as stand-alone", d["engine_starts"] == s["engine_starts"], (d["engine_starts"], s["engine_starts"]))
t("io: distance within 1 % of stand-alone", abs(d["distance_m"] - s["distance_m"]) < 0.01 * s["distance_m"], (d["distance_m"], s["distance_m"]))'

# the ocv run also takes the timing options (the profiler only reads the cores: its checks are unchanged)
fil ocv --config electric --seconds 20 --soc0 0.6 --vcu-soc0-ocv \
  --steps "$T/ocv.steps" --isr-timing --profile "$T/ocv.prof" --profile-min 1000 &
fil driver --config electric --seconds 60 --mode driver
wait
# bound: the pack OCV rises 4 mV per 1 % of SOC at 60 % and one ADC step is 9.8 mV of pack
# (10 bits of 5 V, divider 2): 2.4 % of SOC, plus the VCU's table of the fit against the plant's
# data table (a few mV)
checks ocv '
link_clean(); conformance()
t("SOC_0 from the rested voltage within 6 %% of the true 0.6 (VCU %.3f)" % d["soc_start"], abs(d["soc_start"] - 0.6) < 0.06, d["soc_start"])
t("SOC_0 from the rested voltage: no fault", f["faults_seen"] == 0, f["faults_seen"])
st = [[int(v) for v in l.split()] for l in open(T + "/ocv.steps")]
cyc = [x[1] for x in st]
t("--steps: one line per counted step (%d)" % len(st), len(st) == f["steps"] > 0, (len(st), f["steps"]))
t("--steps: its cycles give the summary min/max/mean", (min(cyc), max(cyc)) == (f["step_cycles_min"], f["step_cycles_max"])
  and abs(sum(cyc) / len(cyc) - f["step_cycles_mean"]) < 1e-6 * f["step_cycles_mean"], (min(cyc), max(cyc), f))
log = open(T + "/ocv.log").read()
t("--isr-timing: worst case per interrupt vector of both cores", "isr vcu vector" in log and "isr speed vector" in log, log[-300:])
prof = open(T + "/ocv.prof").read().split("\n")
head = prof[0].split()
t("--profile --profile-min 1000: the steps of 1000 cycles or more profiled", prof[0].startswith("# steps of 1000 cycles or more:")
  and int(head[-1]) >= sum(1 for c in cyc if c >= 1000) > 0 and len([l for l in prof[1:] if l]) > 100, prof[:3])'
checks driver '
link_clean(); conformance()
t("driver: the dial (ADC2) sets the reference (max ref 1.5-2.5 m/s in the first 60 s)", 1.5 < max(float(r["ref_speed_mps"]) for r in rows) < 2.5, "")
t("driver: tracking rms < 0.02 m/s", d["speed_error_rms_mps"] < 0.02, d["speed_error_rms_mps"])'

# pseudo-terminal: a host program (hevlab hev monitor) is the PC, in real time
"$H" hev fil --config electric --cycle udds --build "$B" --no-plots --pty --seconds 8 --out "$T/pty" >"$T/pty.log" 2>&1 &
pid=$!
i=0
while [ $i -lt 50 ] && ! grep -q "serial port on" "$T/pty.log" 2>/dev/null; do sleep 0.1; i=$((i + 1)); done
port=$(sed -n 's/^fil: VCU serial port on //p' "$T/pty.log")
if [ -n "$port" ]; then
  ok "fil --pty prints the pseudo-terminal"
  timeout 20 "$H" hev monitor --port "$port" --stop --start --seconds 3 --json >"$T/mon.json" 2>"$T/mon.err"
  rc=$?
  python3 - "$T/mon.json" "$rc" <<'PYEOF'
import json, sys
ok = sys.argv[2] == "0"
d = json.load(open(sys.argv[1])) if ok else {}
def t(name, cond, detail=""):
    print(("ok - " if cond else "not ok - ") + "pty monitor: " + name + ("" if cond else "   (" + str(detail) + ")"))
t("commands acknowledged, telemetry read", ok, sys.argv[2])
if ok:
    t("about 10 telemetry frames/s for 3 s", 25 <= d["telemetry"] <= 35, d["telemetry"])
    t("no CRC errors, no sequence gaps", d["crc_errors"] == 0 and d["seq_gaps"] == 0, d)
    t("the board runs after --start", d["run_state"] == 1, d["run_state"])
PYEOF
else
  no "fil --pty prints the pseudo-terminal"; tail -3 "$T/pty.log"
fi
wait $pid

expect_exit "fil: an unknown cycle (exit 2)" 2 "nope: unknown cycle" "$H" hev fil --config series --cycle nope --out "$T/x"
printf 'time_s,speed_mps\n0,0\n0.5,1\n1,2\n' >"$T/half.csv"
expect_exit "fil: a cycle the VCU cannot take, not at 1 Hz (exit 2)" 2 "half.csv: sample 2 is at 0.5 s, not 1 s" \
  "$H" hev fil --config series --cycle "$T/half.csv" --out "$T/x"
# another cycle than vcu.elf's: written into the simulated EEPROM as hev monitor --load-cycle does
fil nycc --config series --cycle nycc --seconds 60 --soc0 0.6
checks nycc '
conformance()
t("the cycle is nycc", d["cycle"] == "nycc", d["cycle"])
# its reference is NYCC scaled to 10 mph (bound: half a 0.1 mph step x 0.224 = 0.005 m/s, and
# the 3 decimals of the trace)
cyc = [float(r["speed_mps"]) for r in csv.DictReader(open("data/cycles/nycc.csv"))]
k = 4.4704 / max(cyc)
err = 0.0
for r in rows:
    x = float(r["t_s"])
    i = min(int(x), len(cyc) - 2)
    want = k * (cyc[i] + (cyc[i + 1] - cyc[i]) * (x - i))
    err = max(err, abs(float(r["ref_speed_mps"]) - want))
t("its reference is NYCC scaled to 10 mph (max error %.4f m/s <= 0.006)" % err, 0 < len(rows) and err <= 0.006, err)
'
expect_exit "fil: unknown config (exit 2)" 2 "config" "$H" hev fil --config hybrid --cycle udds --out "$T/x"
expect_exit "fil: --profile-min needs --profile (exit 2)" 2 "profile" "$H" hev fil --config series --cycle udds --profile-min 10 --out "$T/x"
expect_exit "monitor: missing port (exit 2)" 2 "port" "$H" hev monitor --seconds 1
expect_exit "monitor: port that does not exist (exit 2)" 2 "/nonexistent" "$H" hev monitor --port /nonexistent/tty --seconds 1
check "fil --help" "$H" hev fil --help
check "monitor --help" "$H" hev monitor --help
