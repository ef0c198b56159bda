#!/bin/sh
# Long firmware-in-the-loop suite [firmware] (make test-long): every configuration over the whole
# scaled UDDS (1369 s) with both AVR images in simavr: tracking, SOC behaviour, telemetry
# integrity, host/AVR conformance and FIL vs `hev sim` at the end. About 7 min on 2 cores.
set -u
. "$(dirname "$0")/../cli/lib/common.sh"
B=${HEVLAB_BUILD:-build}

run() { # name config soc0
  "$H" hev fil --config "$2" --cycle udds --soc0 "$3" --build "$B" --no-plots --out "$T/$1" >"$T/$1.log" 2>&1
  echo $? >"$T/$1.rc"
  "$H" hev sim --config "$2" --cycle udds --soc0 "$3" --vcu-soc0-exact --no-plots --out "$T/sim_$1" >/dev/null 2>&1
}
check_run() { # name extra-python
  if [ "$(cat "$T/$1.rc")" != 0 ]; then no "full fil $1 runs"; tail -3 "$T/$1.log"; return; fi
  ok "full fil $1 runs"
  python3 - "$T/$1/summary.json" "$T/sim_$1/summary.json" "$1" <<PYEOF
import json, sys
d = json.load(open(sys.argv[1])); f = d["fil"]; s = json.load(open(sys.argv[2])); n = sys.argv[3]
def t(name, cond, detail=""):
    print(("ok - " if cond else "not ok - ") + "full " + n + ": " + name + ("" if cond else "  (" + str(detail) + ")"))
t("whole cycle driven", abs(d["duration_s"] - s["duration_s"]) < 0.1, (d["duration_s"], s["duration_s"]))
t("rms speed error < 0.02 m/s", d["speed_error_rms_mps"] < 0.02, d["speed_error_rms_mps"])
t("distance within 0.5 % of hev sim", abs(d["distance_m"] - s["distance_m"]) < 0.005 * s["distance_m"], (d["distance_m"], s["distance_m"]))
t("final SOC within 0.01 of hev sim (%.4f vs %.4f)" % (d["soc_end"], s["soc_end"]), abs(d["soc_end"] - s["soc_end"]) < 0.01, "")
t("coulomb counter within 0.5 % SOC of the plant", abs(d["soc_end"] - d["true_soc_end"]) < 0.005, (d["soc_end"], d["true_soc_end"]))
t("telemetry clean (no CRC errors, no gaps, none dropped)", f["crc_errors"] == 0 and f["seq_gaps"] == 0 and f["vcu_bad_frames"] == 0, f)
t("no fault, no I2C error", f["faults_seen"] == 0 and f["vcu_i2c_errors"] == 0, f)
t("conformance: every step bit-exact (%d/%d)" % (f["conf_bitexact"], f["conf_steps"]),
  f["conf_discrete_mismatch"] == 0 and f["conf_bitexact"] == f["conf_steps"] > 0, f)
t("control step within 2,000 AVR cycles in every step (max %d)" % f["step_cycles_max"], 0 < f["step_cycles_max"] <= 2000, f)
$2
PYEOF
}
run electric electric 0.7 & run series series 0.5; wait
run parallel parallel 0.6 & run split split 0.6; wait
check_run electric 't("SOC falls", d["soc_end"] < d["soc_start"] - 0.05, d["soc_end"])'
check_run series 't("thermostat keeps SOC in the 40-60 % window", d["soc_min"] > 0.39 and d["soc_max"] < 0.61, (d["soc_min"], d["soc_max"]))'
check_run parallel 't("SOC above the minimum", d["soc_min"] > 0.39, d["soc_min"])'
check_run split 't("charge depleting to the CS level then sustaining", 0.485 < d["soc_end"] < 0.52 and d["soc_min"] > 0.48, (d["soc_min"], d["soc_end"]))'
