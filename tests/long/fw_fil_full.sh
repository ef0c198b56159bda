#!/bin/sh
# Long firmware-in-the-loop suite [firmware] (make test-long): every configuration over the whole
# scaled UDDS (1369 s) with both AVR images in simavr: tracking, SOC behaviour against each
# strategy's own rules and parameters, telemetry integrity, host/AVR conformance and FIL vs
# `hev sim` at the end. About 7 min on 2 cores.
set -u
. "$(dirname "$0")/../cli/lib/common.sh"
B=${HEVLAB_BUILD:-build}

run() { # name config soc0
  "$H" hev fil --config "$2" --cycle udds --soc0 "$3" --build "$B" --no-plots --out "$T/$1" >"$T/$1.log" 2>&1
  echo $? >"$T/$1.rc"
  "$H" hev sim --config "$2" --cycle udds --soc0 "$3" --vcu-soc0-exact --no-plots --out "$T/sim_$1" >/dev/null 2>&1
}

# The SOC checks of each hybrid, from its strategy's rules and default parameters
# (common/hev/strategy_*.c, docs/hev-sim.md "Strategies") and what the cycle asks of the car, on the
# FIL trace at 10 Hz (soc = the VCU's coulomb counter, phase = the strategy's phase). The bands of
# the source (series 40-60 %, split 48.5-52 %) are not what this plant does with these parameters:
# the calibrated dyno ([fidelity]) takes 48 points of SOC a pass all-electric, and on the 10 mph
# stretch (200-310 s) the car needs more than the series' 3 A charge and the split's engine power
# give. Decisions are taken every 10 ms on the 5 Hz SOC read; the trace is sampled at 10 Hz, so
# thresholds get 0.1 % of SOC and an edge's reference the two rows around it.
cat >"$T/soc_checks.py" <<'PYEOF'
import csv
import json

Q_C = 1.2 * 3600.0  # the pack, 1,200 mAh (vcu_defaults)
ETA_CHARGE = 0.905  # the coulomb counter's charge efficiency (vcu_defaults)
TOL = 0.001         # SOC: the 5 Hz read and the 10 Hz trace


def rows_of(path):
    r = list(csv.DictReader(open(path)))
    return [{k: float(v) for k, v in x.items()} for x in r]


def stints(rows):
    """[(phase, t_start, t_end, index_start)] of the strategy phase."""
    out, i0 = [], 0
    for i in range(1, len(rows) + 1):
        if i == len(rows) or rows[i]["phase"] != rows[i0]["phase"]:
            out.append((int(rows[i0]["phase"]), rows[i0]["t_s"], rows[i - 1]["t_s"] + 0.1, i0))
            i0 = i
    return out


def series(t, d, rows):
    # Thermostat (strategy_thermostat): the engine-generator starts at SOC <= 40 % and stops at
    # >= 60 %, each state held at least 20 s; while on, the generator holds the engine at 12,000
    # rpm with 3 A into the bus. From 50 % the cycle draws the pack below 40 % (48 points a pass
    # all-electric), so the run must show a start and a stop.
    st = stints(rows)
    on = [x for x in st if x[0] == 1]
    starts = [rows[x[3]]["soc"] for x in on]
    stops = [rows[x[3]]["soc"] for x in st[1:] if x[0] == 0]
    t("thermostat: the engine starts at its low threshold (SOC %s <= 40 %%)" % starts,
      len(starts) >= 1 and max(starts) <= 0.40 + TOL, starts)
    t("thermostat: the engine stops at its high threshold (SOC %s >= 60 %%)" % stops,
      len(stops) >= 1 and min(stops) >= 0.60 - TOL, stops)
    short = [x for x in st[1:-1] if x[2] - x[1] < 20.0 - 0.1]
    t("thermostat: every state held at least its 20 s minimum", not short, short)
    below = [r["t_s"] for r in rows if r["soc"] < 0.40 - TOL and r["phase"] != 1]
    t("thermostat: SOC below 40 % only while the engine-generator runs", not below, below[:5])
    # after the stop at 60 % only regenerative braking charges the pack (a stop from 4.5 m/s
    # returns far less than 0.5 % of the pack)
    t("thermostat: SOC never above the 60 %% threshold by more than regeneration (max %.4f)"
      % d["soc_max"], d["soc_max"] < 0.605, d["soc_max"])
    # the low below 40 %: where the 3 A set-point meets the cycle's demand. From the start the
    # pack gives what the motor draws beyond 3 A and takes the rest (at the charge efficiency):
    # the lowest SOC of that integral of the run's own motor current, within 1 point (the
    # generator's PI holds the engine speed, its current is 3.1 A on average; the 16 A starter
    # for half a second costs 0.2 point)
    if on:
        i0, soc_pred, low_pred = on[0][3], rows[on[0][3]]["soc"], 1.0
        for r in rows[i0:]:
            if r["phase"] != 1:
                break
            i_pack = 3.0 - r["motor_current_a"]
            soc_pred += (ETA_CHARGE * i_pack if i_pack > 0 else i_pack) * 0.1 / Q_C
            low_pred = min(low_pred, soc_pred)
        low = min(r["soc"] for r in rows[i0:])
        t("thermostat: the low below 40 %% is where the 3 A charge meets the motor's current "
          "(%.4f, from the set-point %.4f)" % (low, low_pred), abs(low - low_pred) < 0.01,
          (low, low_pred))


def summary_of(path):
    try:
        return json.load(open(path))
    except (OSError, ValueError):
        return None


def parallel(t, d, rows, el):
    # Power follower (strategy_follower): the engine runs all the time and idles (throttle 0)
    # below the 5,000 rpm base speed of the motor (90 % of it here: the strategy reads the
    # measured speed); above it it supplies 4 W per m/s, plus 40 W below 40 % SOC until 45 %.
    idle = [r for r in rows if r["t_s"] > 10.0 and r["engine_state"] == 2 and r["motor_rpm"] < 4500]
    bad = [r["t_s"] for r in idle if r["throttle"] != 0.0]
    t("follower: the engine idles below the base speed (%d samples)" % len(idle),
      len(idle) > 10000 and not bad, bad[:5])
    assist_low = [r["t_s"] for r in rows if r["phase"] == 1 and r["soc"] < 0.40 - TOL]
    t("follower: above the base speed below 40 % SOC it charges", not assist_low, assist_low[:5])
    charge_high = [r["t_s"] for r in rows if r["phase"] == 2 and r["soc"] >= 0.45 + TOL]
    t("follower: it charges only below 45 % SOC", not charge_high, charge_high[:5])
    # the engine can only help above the base speed (13 % of the scaled UDDS): SOC falls, less
    # than the all-electric car's over the same cycle; and every joule of engine work on the ring
    # saves the pack at least a joule of the motor's input (the drive has losses)
    if el is None:
        t("follower: the all-electric run's summary to compare with", False, "no electric summary")
        return
    drop, drop_el = d["soc_start"] - d["soc_end"], el["soc_start"] - el["soc_end"]
    t("follower: SOC falls, less than all-electric over the cycle (%.3f vs %.3f)" % (drop, drop_el),
      0.0 < drop < drop_el, (drop, drop_el))
    saved = d["energy_j"]["battery_net_into_pack"] - el["energy_j"]["battery_net_into_pack"]
    eng = d["energy_j"]["engine_shaft"] - d["energy_j"]["starter"]
    t("follower: the pack saves at least the engine's work (%.0f J saved, %.0f J engine less "
      "starter)" % (saved, eng), eng > 0 and saved >= eng, (saved, eng))


def split(t, d, rows):
    # CD then CS (strategy_split): electric until SOC reaches the 50 % level, then sustaining
    # (latched); the engine runs while the reference is above 1 m/s or SOC is 3 points below the
    # level (47 %), at least 20 s on and 10 s off; its power is 12 W + 600 W per unit SOC below
    # the level, at most 50 W.
    st = stints(rows)
    i_cs = next((i for i, r in enumerate(rows) if r["soc"] <= 0.50), None)
    t("CD/CS: charge depleting reaches the 50 % level", i_cs is not None, d["soc_min"])
    if i_cs is None:
        return
    cd_engine = [r["t_s"] for r in rows[:i_cs] if r["phase"] != 0]
    cs_cd = [r["t_s"] for r in rows[i_cs + 1:] if r["phase"] == 0]
    t("CD/CS: electric until the level, sustaining after it (latched)", not cd_engine and not cs_cd,
      (cd_engine[:3], cs_cd[:3]))
    # the band: the engine's power rule saturates at (50 - 12) / 600 = 6.3 points below the level
    # and gives nothing at 12 / 600 = 2 points above it; 1 point more below for the 10 mph stretch,
    # which needs more than the 50 W
    lo, hi = 0.50 - 0.063 - 0.01, 0.50 + 0.02
    cs = [r["soc"] for r in rows[i_cs:]]
    t("CD/CS: SOC in CS within the band of its power rule (%.4f-%.4f in %.3f-%.2f)"
      % (min(cs), max(cs), lo, hi), lo <= min(cs) and max(cs) <= hi, (min(cs), max(cs)))
    t("CD/CS: the pass ends at the level (%.4f within 1 point of 50 %%)" % d["soc_end"],
      abs(d["soc_end"] - 0.50) < 0.01, d["soc_end"])
    bad_on, bad_off, short = [], [], []
    for k in range(1, len(st)):
        ph, t0, t1, i = st[k]
        if t0 < rows[i_cs]["t_s"]:
            continue
        ref = (rows[i - 1]["ref_speed_mps"], rows[i]["ref_speed_mps"])
        if ph == 2 and not (max(ref) > 1.0 or rows[i]["soc"] < 0.47 + TOL):
            bad_on.append(t0)
        if ph == 1 and not (min(ref) <= 1.0 and rows[i]["soc"] >= 0.47 - TOL):
            bad_off.append(t0)
        if k < len(st) - 1 and st[k - 1][0] != 0 and t1 - t0 < (20.0 if ph == 2 else 10.0) - 0.1:
            short.append(t0)
    t("CD/CS: the engine starts only above 1 m/s or 3 points below the level", not bad_on, bad_on)
    t("CD/CS: the engine stops only at or below 1 m/s and above 47 %", not bad_off, bad_off)
    t("CD/CS: engine on at least 20 s, off at least 10 s", not short, short)
    below = [r["t_s"] for r in rows[i_cs:] if r["soc"] < 0.47 - TOL and r["phase"] != 2]
    # below 47 % with the engine off only inside the 10 s minimum off time after a stop
    stops = [x[1] for x in st if x[0] == 1]
    late = [tb for tb in below if not any(0 <= tb - ts < 10.0 for ts in stops)]
    t("CD/CS: below 47 % the engine runs (but for its 10 s minimum off time)", not late, late[:5])
PYEOF

check_run() { # name extra-python
  if [ "$(cat "$T/$1.rc")" != 0 ]; then no "full fil $1 runs"; tail -3 "$T/$1.log"; return; fi
  ok "full fil $1 runs"
  python3 - "$T/$1/summary.json" "$T/sim_$1/summary.json" "$1" "$T" <<PYEOF
import json, sys
d = json.load(open(sys.argv[1])); f = d["fil"]; s = json.load(open(sys.argv[2])); n = sys.argv[3]
T = sys.argv[4]
exec(open(T + "/soc_checks.py").read())
def t(name, cond, detail=""):
    print(("ok - " if cond else "not ok - ") + "full " + n + ": " + name + ("" if cond else "  (" + str(detail) + ")"))
rows = rows_of(T + "/" + n + "/trace.csv")
t("whole cycle driven", abs(d["duration_s"] - s["duration_s"]) < 0.1, (d["duration_s"], s["duration_s"]))
t("rms speed error < 0.02 m/s", d["speed_error_rms_mps"] < 0.02, d["speed_error_rms_mps"])
t("distance within 0.5 % of hev sim", abs(d["distance_m"] - s["distance_m"]) < 0.005 * s["distance_m"], (d["distance_m"], s["distance_m"]))
t("final SOC within 0.01 of hev sim (%.4f vs %.4f)" % (d["soc_end"], s["soc_end"]), abs(d["soc_end"] - s["soc_end"]) < 0.01, "")
t("SOC low within 0.01 of hev sim (%.4f vs %.4f)" % (d["soc_min"], s["soc_min"]), abs(d["soc_min"] - s["soc_min"]) < 0.01, "")
t("coulomb counter within 0.5 % SOC of the plant", abs(d["soc_end"] - d["true_soc_end"]) < 0.005, (d["soc_end"], d["true_soc_end"]))
t("telemetry clean (no CRC errors, no gaps, none dropped)", f["crc_errors"] == 0 and f["seq_gaps"] == 0 and f["vcu_bad_frames"] == 0, f)
t("no fault, no I2C error", f["faults_seen"] == 0 and f["vcu_i2c_errors"] == 0, f)
t("conformance: every step bit-exact (%d/%d)" % (f["conf_bitexact"], f["conf_steps"]),
  f["conf_discrete_mismatch"] == 0 and f["conf_bitexact"] == f["conf_steps"] > 0, f)
# every step within [boards]' headroom target of 1,700 AVR cycles (measured: split 1,699, a
# generator-loop step; series 1,676; the budget is 2,000)
t("control step within 1,700 AVR cycles in every step (max %d; budget 2,000)" % f["step_cycles_max"], 0 < f["step_cycles_max"] <= 1700, f)
$2
PYEOF
}
run electric electric 0.7 & run series series 0.5; wait
run parallel parallel 0.6 & run split split 0.6; wait
check_run electric 't("SOC falls", d["soc_end"] < d["soc_start"] - 0.05, d["soc_end"])'
check_run series 'series(t, d, rows)'
check_run parallel 'parallel(t, d, rows, summary_of(T + "/electric/summary.json"))'
check_run split 'split(t, d, rows)'
