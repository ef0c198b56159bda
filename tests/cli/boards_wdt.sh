#!/bin/sh
# Watchdog behind the bootloader [boards]: the VCU image in simavr hung by TEST_HANG, its MCUSR cleared at the reset as optiboot does; the reset cause must still say watchdog (0x08). About 10 s.
set -u
. "$(dirname "$0")/lib/common.sh"
B=${HEVLAB_BUILD:-build}
ELF="$B/avr/vcu.elf"
if [ ! -f "$ELF" ]; then
  no "firmware image exists ($ELF: run make firmware)"
  exit 1
fi
if ! cc -std=c99 -O2 -Wall -Wextra -Werror -D_DEFAULT_SOURCE -I. $(pkg-config --cflags simavr) -o "$T/wdt" \
  tests/boards/wdt_behind_bootloader.c common/link/frame.c common/base/crc.c $(pkg-config --libs simavr) -lelf; then
  no "tests/boards/wdt_behind_bootloader.c builds"
  exit 1
fi
vec=$(avr-nm "$ELF" | awk '$3 == "__vector_6" { print "0x" $1 }')
cause=$(avr-nm "$ELF" | awk '$3 == "hal_wdt_mcusr" { print "0x" substr($1, 4) }')
[ -n "$vec" ] && [ -n "$cause" ] && ok "the image has WDT_vect and hal_wdt_mcusr" || no "the image has WDT_vect and hal_wdt_mcusr ($vec, $cause)"

for mode in clear keep; do
  what=$([ $mode = clear ] && echo "behind a bootloader that clears MCUSR" || echo "without a bootloader")
  timeout 120 "$T/wdt" "$ELF" "$vec" "$cause" $mode >"$T/$mode.out" 2>&1
  rc=$?
  sed 's/^/    /' "$T/$mode.out"
  [ $rc -eq 0 ] && ok "$what: WDT_vect ran, then one reset" || no "$what: WDT_vect ran, then one reset (rc=$rc)"
  grep -qx "cause 0x08" "$T/$mode.out" && ok "$what: reset cause is the watchdog (0x08)" ||
    no "$what: reset cause is the watchdog ($(tail -n 1 "$T/$mode.out"))"
done
