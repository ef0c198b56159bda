#!/bin/sh
# make demo, firmware section: both unmodified AVR images in simavr with the simulated car.
#   host/scripts/demo_fil.sh BUILD RESULTS   -> RESULTS/fil/, RESULTS/report_fil.md
set -eu
build="$1"
out="$2"
H="$build/host/hevlab"
dir="$out/fil/series"
mkdir -p "$out/fil"
echo "  hev fil series, 300 s of the scaled UDDS (two simulated ATmega328P + the car)"
"$H" hev fil --config series --cycle udds --seconds 300 --soc0 0.42 --build "$build" --out "$dir" \
  --json >"$out/fil/series.json"
python3 - "$out/fil/series.json" "$out/report_fil.md" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); f = d["fil"]
rows = [
    ("SOC start / end / min / max (VCU counter)", "%.3f / %.3f / %.3f / %.3f" % (d["soc_start"], d["soc_end"], d["soc_min"], d["soc_max"])),
    ("engine on / starts", "%.0f s / %d" % (d["engine_on_s"], d["engine_starts"])),
    ("speed error rms / max", "%.4f / %.4f m/s" % (d["speed_error_rms_mps"], d["speed_error_max_mps"])),
    ("telemetry frames / CRC errors / sequence gaps", "%d / %d / %d" % (f["telemetry"], f["crc_errors"], f["seq_gaps"])),
    ("I2C transactions / errors", "%d / %d" % (f["twi_transactions"], f["vcu_i2c_errors"])),
    ("vcu_step cycles min / mean / max, interrupts excluded (budget 2,000)", "%d / %.0f / %d" % (f["step_cycles_min"], f["step_cycles_mean"], f["step_cycles_max"])),
    ("interrupt cycles inside one step (max)", "%d" % f["step_isr_cycles_max"]),
    ("VCU static RAM + peak stack", "%d + %d B" % (f["vcu_static_ram"], f["vcu_stack_bytes"])),
    ("AVR vs host, bit-exact steps", "%d of %d" % (f["conf_bitexact"], f["conf_steps"])),
    ("speed vs real time", "%.1fx" % d["realtime_ratio"]),
]
with open(sys.argv[2], "w") as o:
    o.write("## Firmware in the loop [firmware]\n\n")
    o.write("`hevlab hev fil --config series --seconds 300 --soc0 0.42`: the VCU and speed-board ELF\n"
            "images, unmodified, in two simulated ATmega328P cores (libsimavr), their I2C bridged, the\n"
            "simulated car attached to their pins, ADC and PWM; every AVR control step replayed on the\n"
            "host for the cross-target check (docs/firmware.md).\n\n| quantity | value |\n|---|---|\n")
    for k, v in rows:
        o.write("| %s | %s |\n" % (k, v))
    o.write("\n![speed](fil/series/plot_a_speed.png)\n![SOC](fil/series/plot_d_soc.png)\n\n")
for k, v in rows:
    print("  %-48s %s" % (k, v))
PY
