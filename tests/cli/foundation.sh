#!/bin/sh
# CLI suite of [foundation]: --help everywhere, JSON output, exit status 2 with one clear line
# on stderr for bad input, and the avr-gcc compile of every common/ source.
# Prints "ok - name" / "not ok - name"; run by tests/run_suites.sh ($HEVLAB = the binary).
set -u
. "$(dirname "$0")/lib/common.sh"

check "hevlab --help" "$H" --help
check "cycle --help" "$H" cycle --help
check "road --help" "$H" road --help
for sub in $("$H" --help | awk '/^commands:/{f=1;next} f&&!NF{f=0} f{print $1}'); do
  check "$sub --help exits 0" "$H" "$sub" --help
done

"$H" cycle info udds --json >"$T/udds.json" 2>"$T/err" &&
  json_ok "$T/udds.json" duration_s distance_km max_speed_kmh mean_speed_kmh max_accel_mps2 \
    max_decel_mps2 idle_fraction && ok "cycle info --json is one JSON object" ||
  no "cycle info --json is one JSON object"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if abs(d["distance_km"]-11.9902)<0.012 else 1)' \
  "$T/udds.json" && ok "udds distance 11.99 km" || no "udds distance 11.99 km"

"$H" road --vehicle bench_b --cycle udds --json --csv "$T/b.csv" >"$T/road.json" 2>"$T/err" &&
  json_ok "$T/road.json" max_dm_torque_nm min_dm_torque_nm max_dyno_torque_nm min_dyno_torque_nm \
    distance_km energy_wh wh_per_km kwh_per_mi inertia_wheel_computed_kgm2 inertia_wheel_effective_kgm2 &&
  ok "road --json has the summary keys" || no "road --json has the summary keys"
python3 - "$T/road.json" <<'PY' && ok "road energy_wh has consumed/recovered/net/friction, net = sum" || no "road energy_wh has consumed/recovered/net/friction, net = sum"
import json, sys
e = json.load(open(sys.argv[1]))["energy_wh"]
assert abs(e["consumed"] + e["recovered"] - e["net"]) < 1e-3
assert e["recovered"] <= 0 and e["friction"] <= 0 and e["consumed"] > 0
PY
[ "$(wc -l <"$T/b.csv")" -eq 1370 ] && head -1 "$T/b.csv" | grep -q '^time_s,speed_mps,' &&
  ok "road --csv writes a header and one row per interval" || no "road --csv writes a header and one row per interval"
python3 - "$T/b.csv" <<'PY' && ok "brake on: DM torque never below the -50 N m regen limit" || no "brake on: DM torque never below the -50 N m regen limit"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert min(float(r["dm_torque_nm"]) for r in rows) >= -50.0001
# regen is zero at or below 200 rpm (20.94 rad/s)
assert all(float(r["regen_torque_nm"]) == 0 for r in rows if float(r["motor_speed_radps"]) <= 20.94)
PY

expect_exit "no command" 2 "no command given" "$H"
expect_exit "unknown command" 2 "unknown command 'frobnicate'" "$H" frobnicate
expect_exit "unknown cycle" 2 "nocycle: unknown cycle" "$H" cycle info nocycle
expect_exit "road without --vehicle" 2 "--vehicle FILE is required" "$H" road --cycle udds
expect_exit "road bad --brake" 2 "--brake takes on or off" "$H" road --vehicle bench_a --cycle udds --brake maybe
expect_exit "road unknown option" 2 "unknown argument '--fast'" "$H" road --vehicle bench_a --cycle udds --fast
expect_exit "road bad --repeat" 2 "--repeat takes a whole number" "$H" road --vehicle bench_a --cycle udds --repeat 1.5

printf 'time_s,speed_mps\n0,0\n1,2\n1,3\n' >"$T/dup.csv"
expect_exit "cycle file with duplicate time names file and line" 2 "dup.csv:4: duplicate time" "$H" cycle info "$T/dup.csv"
printf 'time_s,speed_mps\n0,0\n1,abc\n' >"$T/nan.csv"
expect_exit "cycle file non-numeric" 2 "nan.csv:3: speed 'abc' is not a number" "$H" road --vehicle bench_a --cycle "$T/nan.csv"
printf '[vehicle]\nmass_kg = -3\n' >"$T/neg.ini"
expect_exit "vehicle file out of range names file and line" 2 "neg.ini:2: mass_kg is outside its range" "$H" road --vehicle "$T/neg.ini" --cycle udds
: >"$T/empty.csv"
cp data/cycles/nycc.csv "$T/$(printf 'bad\377name\303.csv')"
"$H" cycle info "$T/$(printf 'bad\377name\303.csv')" --json >"$T/u8.json" 2>"$T/err" &&
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1], encoding="utf-8")); assert "\ufffd" in d["path"]' "$T/u8.json" &&
  ok "--json stays valid UTF-8 for a file name that is not" || no "--json stays valid UTF-8 for a file name that is not"
expect_exit "road --csv to an unwritable path" 2 "/nonexistent/dir/x.csv: cannot write" "$H" road --vehicle bench_a --cycle udds --csv /nonexistent/dir/x.csv
expect_exit "empty cycle file" 2 "empty.csv: empty file" "$H" cycle info "$T/empty.csv"
head -c 9000000 /dev/zero | tr '\0' '0' >"$T/huge.csv"
expect_exit "cycle file over the size limit" 2 "limit" "$H" cycle info "$T/huge.csv"

# The portable core: every common/ source through avr-gcc for the ATmega328P.
if command -v avr-gcc >/dev/null 2>&1; then
  for f in $(find common -name '*.c' | LC_ALL=C sort); do
    if avr-gcc -std=c99 -mmcu=atmega328p -Os -Wall -Wextra -Werror -Wdouble-promotion -I. \
        -c "$f" -o "$T/avr.o" 2>"$T/err"; then ok "avr-gcc compiles $f"; else no "avr-gcc compiles $f"; head -5 "$T/err"; fi
  done
  # and every folder keeps the include rule (docs/architecture.md)
  if python3 tests/tools/include_rules.py . >"$T/inc" 2>&1; then
    ok "include rule: $(tail -n 1 "$T/inc")"
  else
    no "include rule kept"; head -20 "$T/inc" | sed 's/^/    /'
  fi
else
  no "avr-gcc is installed (make deps)"
fi

# docs/architecture.md lists every module of every folder (a module: a .h, or a .c without one)
missing=""
for f in $(find common boards firmware sim host -name '*.[ch]' | LC_ALL=C sort); do
  stem=${f%.*}
  case "$f" in *.c) [ -f "$stem.h" ] && continue ;; esac
  grep -q -- "\`$stem[.\`]" docs/architecture.md || grep -q -- "\`$stem\`" docs/architecture.md || missing="$missing $f"
done
[ -z "$missing" ] && ok "docs/architecture.md lists every module" || no "docs/architecture.md lists every module (missing:$missing)"

# every tracked C source is formatted as .clang-format says (make format fixes it)
if command -v clang-format >/dev/null 2>&1; then
  if git ls-files '*.c' '*.h' | xargs clang-format --dry-run --Werror >"$T/fmt" 2>&1; then
    ok "clang-format: every C source formatted"
  else
    no "clang-format: $(grep -c 'warning:' "$T/fmt") places not formatted (make format)"; grep 'warning:' "$T/fmt" | head -5
  fi
else
  no "clang-format is installed (make deps)"
fi
