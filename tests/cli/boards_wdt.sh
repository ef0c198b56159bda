#!/bin/sh
# Watchdog behind the bootloader [boards]: the VCU image in simavr, its SOC set off the default, hung by TEST_HANG, its MCUSR cleared at the reset as optiboot does; the reset cause must still say watchdog (0x08), the WATCHDOG fault latched and the coulomb counter kept. About 10 s.
set -u
. "$(dirname "$0")/lib/common.sh"
B=${HEVLAB_BUILD:-build}
vcu_sim_prog wdt tests/boards/wdt_behind_bootloader.c
vec=$(avr-nm "$ELF" | awk '$3 == "__vector_6" { print "0x" $1 }')
cause=$(avr-nm "$ELF" | awk '$3 == "hal_wdt_mcusr" { print "0x" substr($1, 4) }')
[ -n "$vec" ] && [ -n "$cause" ] && ok "the image has WDT_vect and hal_wdt_mcusr" || no "the image has WDT_vect and hal_wdt_mcusr ($vec, $cause)"

# The SOC: soc_init_permille 450 by PARAM_SET (RAM only: a reset that loses the counter comes back
# at the EEPROM's default 600, i.e. 600,000 ppm). The simulated chip's A1 (current sensor) sits at
# a constant 0 V, so every sample is the same; the offset calibration (50 stopped steps) takes that
# value, the net current is 0 and the counter cannot move while stopped, before or after the
# reset: the SOC after the reset must be exactly the one before (the image that kept the offset
# as an int16, clamped at -32,768 mA of the -37,878 it calibrated, drifted 5,110 mA net after the
# reset: 449,882 ppm 0.1 s later). An image that lost the counter would read 600,000.
for mode in clear keep; do
  what=$([ $mode = clear ] && echo "behind a bootloader that clears MCUSR" || echo "without a bootloader")
  timeout 120 "$T/wdt" "$ELF" "$vec" "$cause" 450 $mode >"$T/$mode.out" 2>&1
  rc=$?
  sed 's/^/    /' "$T/$mode.out"
  [ $rc -eq 0 ] && ok "$what: SOC set, WDT_vect ran, then one reset" || no "$what: SOC set, WDT_vect ran, then one reset (rc=$rc)"
  grep -qx "cause 0x08" "$T/$mode.out" && ok "$what: reset cause is the watchdog (0x08)" ||
    no "$what: reset cause is the watchdog ($(tail -n 1 "$T/$mode.out"))"
  f=$(sed -n 's/^after: .*faults 0x\([0-9a-f]*\),.*/\1/p' "$T/$mode.out")
  [ -n "$f" ] && [ $((0x$f & 0x0002)) -ne 0 ] && ok "$what: the WATCHDOG fault is latched (faults 0x$f)" ||
    no "$what: the WATCHDOG fault is latched (faults 0x${f:-none})"
  soc_kept "$what" "$T/$mode.out"
done
