#!/bin/sh
# The firmware's drive-cycle packer (firmware/tools/cycle_pack, a host build tool of make firmware):
# the UDDS table it generates, and its refusals of bad cycle files (one line naming the file and
# line, exit status 1). Prints "ok - name" / "not ok - name".
set -u
. "$(dirname "$0")/lib/common.sh"
B=${HEVLAB_BUILD:-build}
P="$B/avr/fw/tools/cycle_pack"
if [ ! -x "$P" ]; then
  no "cycle_pack exists ($P: run make firmware)"
  exit 1
fi
ok "cycle_pack exists"

if "$P" data/cycles/udds.csv >"$T/udds.c" 2>"$T/err" && [ ! -s "$T/err" ] &&
  grep -q '^__attribute__((used, section(".eeprom"))) const uint8_t fw_nv_image\[128 + 774\] = {' "$T/udds.c" &&
  grep -q '1370 samples of 0.1 mph at 1 Hz, maximum 567, 766 B' "$T/udds.c" &&
  grep -q '^__asm__(".global fw_nv_cycle_at\\n.set fw_nv_cycle_at, 128");' "$T/udds.c" &&
  [ "$(grep '^    [0-9]' "$T/udds.c" | grep -o '[0-9]\+,' | wc -l)" -eq 902 ] &&
  [ "$(grep '^    [0-9]' "$T/udds.c" | grep -o '[0-9]\+,' | head -n 128 | sort -u)" = "255," ]; then
  ok "udds.csv: 1370 samples in an image of 774 B (766 B of code) behind 128 erased bytes"
else
  no "udds.csv: 1370 samples in an image of 774 B ($(head -c 300 "$T/err"))"
fi
cmp -s "$T/udds.c" "$B/avr/fw/gen/udds_image.c" && ok "the firmware's EEPROM image is the packer's output" ||
  no "the firmware's EEPROM image is the packer's output ($B/avr/fw/gen/udds_image.c)"
# what vcu.elf and vcu.eep carry: the same bytes
grep '^    [0-9]' "$T/udds.c" | grep -o '[0-9]\+' | LC_ALL=C awk '{ printf "%c", $1 }' >"$T/want.bin"
if avr-objcopy -O binary -j .eeprom "$B/avr/vcu.elf" "$T/elf.bin" 2>"$T/err" &&
  avr-objcopy -I ihex -O binary "$B/avr/vcu.eep" "$T/eep.bin" 2>>"$T/err" &&
  cmp -s "$T/want.bin" "$T/elf.bin" && cmp -s "$T/want.bin" "$T/eep.bin"; then
  ok "vcu.elf's .eeprom section and vcu.eep are that image ($(wc -c <"$T/elf.bin") B)"
else
  no "vcu.elf's .eeprom section and vcu.eep are that image ($(head -c 200 "$T/err"))"
fi

# bad NAME PATTERN LINES...: a cycle file of these lines is refused with PATTERN
bad() {
  name=$1; pat=$2; shift 2
  printf '%s\n' "$@" >"$T/bad.csv"
  expect_exit "refuses $name" 1 "$pat" "$P" "$T/bad.csv"
}
expect_exit "refuses a missing file" 1 "nothere.csv: No such file" "$P" "$T/nothere.csv"
bad "another header" "bad.csv:1: header 'time_s,speed_mps' expected" "t,v" "0,0" "1,0"
bad "a line that is not two numbers" "bad.csv:3: 'time_s,speed_mps' expected, found '1,fast'" \
  "time_s,speed_mps" "0,0" "1,fast"
bad "a third column" "bad.csv:2: 'time_s,speed_mps' expected" "time_s,speed_mps" "0,0,0" "1,0"
bad "times not at 1 Hz" "bad.csv:3: time 2 s, expected 1 s" "time_s,speed_mps" "0,0" "2,0"
bad "a negative speed" "bad.csv:3: speed -1 m/s outside 0..45.7322 m/s" "time_s,speed_mps" "0,0" "1,-1"
bad "a speed above 10 bits" "bad.csv:3: speed 46 m/s outside" "time_s,speed_mps" "0,0" "1,46"
bad "a speed that is not finite" "bad.csv:3: 'time_s,speed_mps' expected" "time_s,speed_mps" "0,0" "1,nan"
bad "one sample" "bad.csv: 1 samples, at least 2 needed" "time_s,speed_mps" "0,0"
bad "a jump beyond the code's range" "bad.csv:3: speed change (second difference) outside the code's -64..63" \
  "time_s,speed_mps" "0,0" "1,3"
expect_exit "refuses no argument" 2 "usage: cycle_pack" "$P"
