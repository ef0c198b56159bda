#!/bin/sh
# Firmware in the loop through the bootloader [boards] (make test-long): optiboot built from Debian's
# arduino-core-avr, a simulated Uno (hevlab uno sim) on a pseudo-terminal, both images flashed by
# make flash (avrdude), the VCU decoded by hev monitor, the watchdog scenario through optiboot
# (reset cause, WATCHDOG fault, the coulomb counter kept).
set -u
. "$(dirname "$0")/../cli/lib/common.sh"
B=${HEVLAB_BUILD:-build}
OB=/usr/share/arduino/hardware/arduino/avr/bootloaders/optiboot
# optiboot's Makefile options for atmega328 (-Os -fno-inline-small-functions -fno-split-wide-types
# -mshort-calls) plus three that shrink it into the 512-byte boot section (docs/firmware.md)
OB_OPT="-Os -fno-inline-small-functions -fno-split-wide-types -mshort-calls -fno-inline-functions-called-once -fno-tree-scev-cprop -fno-move-loop-invariants"
t_start=$(date +%s)
SIM_PID=""
trap '[ -n "$SIM_PID" ] && kill "$SIM_PID" 2>/dev/null; rm -rf "$T"' EXIT

hex_span() { # FILE -> "lo hi bytes" of the data records (hex addresses, decimal count)
  awk 'function h(s,  i, v) { v = 0; for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789ABCDEF", toupper(substr(s, i, 1))) - 1; return v }
       /^:/ { n = h(substr($0, 2, 2)); a = h(substr($0, 4, 4))
         if (substr($0, 8, 2) == "00" && n > 0) { if (b == 0 || a < lo) lo = a; if (a + n > hi) hi = a + n; b += n } }
       END { printf "0x%04x 0x%04x %d\n", lo, hi, b }' "$1"
}

if [ ! -f "$OB/optiboot.c" ] || [ ! -f "$OB/Makefile" ]; then
  no "optiboot's source is installed ($OB: the arduino-core-avr package, docs/packages.txt)"
  exit 1
fi
for f in "$B/avr/vcu.hex" "$B/avr/speed.hex" "$H"; do
  [ -f "$f" ] || { no "$f exists (make firmware, make)"; exit 1; }
done

# 1. optiboot, built at test time from the installed package with its own Makefile
cp -r "$OB" "$T/optiboot" && rm -f "$T/optiboot"/*.hex
if make -s -C "$T/optiboot" atmega328 OPTIMIZE="$OB_OPT" >"$T/optiboot.log" 2>&1 &&
  [ -f "$T/optiboot/optiboot_atmega328.hex" ]; then
  ok "optiboot builds from arduino-core-avr (atmega328, 115200 baud, 16 MHz)"
else
  no "optiboot builds from arduino-core-avr"; tail -5 "$T/optiboot.log"; exit 1
fi
BOOT="$T/optiboot/optiboot_atmega328.hex"
set -- $(hex_span "$BOOT")
lo=$1 hi=$2 size=$3
echo "# optiboot: $size B at $lo-$hi (the prebuilt $(hex_span "$OB/optiboot_atmega328.hex"))"
[ "$size" -le 512 ] && [ $((lo)) -ge $((0x7e00)) ] && [ $((hi)) -le $((0x8000)) ] &&
  ok "optiboot fits the 512-byte boot section ($size B at $lo-$hi)" ||
  no "optiboot fits the 512-byte boot section ($size B at $lo-$hi)"
expect_exit "uno sim refuses the prebuilt optiboot (it runs past the end of flash)" 2 "do not fit" \
  "$H" uno sim --boot "$OB/optiboot_atmega328.hex" --seconds 1
printf ':10000000\n' >"$T/bad.hex"
expect_exit "uno sim refuses a cut HEX record, naming the line" 2 "bad.hex:1:" \
  "$H" uno sim --boot "$T/bad.hex" --seconds 1

# 2. a simulated Uno per board; make flash as a user runs it
start_uno() { # role
  rm -f "$T/uno-$1"
  "$H" uno sim --boot "$BOOT" --link "$T/uno-$1" --seconds 900 >"$T/$1.sim" 2>&1 &
  SIM_PID=$!
  for _ in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do
    [ -e "$T/uno-$1" ] && return 0
    sleep 0.25
  done
  return 1
}
stop_uno() { # role: SIGTERM, then its totals line
  kill "$SIM_PID" 2>/dev/null
  wait "$SIM_PID"
  rc=$?
  SIM_PID=""
  sed 's/^/    /' "$T/$1.sim"
  [ $rc -eq 0 ] && ok "$1: uno sim ends cleanly on SIGTERM" || no "$1: uno sim ends cleanly on SIGTERM (rc=$rc)"
}
flash() { # role -> flashed bytes in $written
  t0=$(date +%s)
  make --no-print-directory BUILD="$B" flash BOARD="$1" PORT="$T/uno-$1" >"$T/$1.flash" 2>&1
  rc=$?
  t1=$(date +%s)
  sed 's/^/    /' "$T/$1.flash"
  written=$(sed -n 's/^avrdude: \([0-9]*\) bytes of flash written/\1/p' "$T/$1.flash")
  verified=$(sed -n 's/^avrdude: \([0-9]*\) bytes of flash verified/\1/p' "$T/$1.flash")
  echo "# $1: make flash took $((t1 - t0)) s"
  [ $rc -eq 0 ] && [ -n "$written" ] && [ "$written" = "$verified" ] &&
    ok "$1: make flash BOARD=$1 writes and verifies $written B through optiboot" ||
    no "$1: make flash BOARD=$1 writes and verifies through optiboot (rc=$rc)"
  want=$(hex_span "$B/avr/$1.hex" | cut -d' ' -f3)
  [ "$written" = "$want" ] && ok "$1: the whole image was written ($want B)" ||
    no "$1: the whole image was written (${written:-0} of $want B)"
}
# the application started behind optiboot from the flash SPM wrote (after optiboot's own
# watchdog reset that ends a programming session)
started_from_flash() { # role bytes
  sleep 1
  grep -q "application started ($2 B of flash programmed)" "$T/$1.sim" &&
    ok "$1: the application starts behind optiboot from the flash it wrote ($2 B)" ||
    no "$1: the application starts behind optiboot from the flash it wrote ($2 B)"
}

if start_uno vcu; then ok "vcu: uno sim makes its pseudo-terminal"; else no "vcu: uno sim makes its pseudo-terminal"; cat "$T/vcu.sim"; exit 1; fi
flash vcu
started_from_flash vcu "$written"
# the Uno's optiboot cannot write the EEPROM: make flash loads the drive cycle through the firmware
grep -q "^--load-cycle udds: ok (1370 samples, 774 B in 49 writes, speeds in 0.1 mph x 1.000)" "$T/vcu.flash" &&
  ok "vcu: make flash loads the UDDS into its EEPROM through the firmware (774 B in 49 writes)" ||
  no "vcu: make flash loads the UDDS into its EEPROM through the firmware"
t0=$(date +%s)
"$H" hev monitor --port "$T/uno-vcu" --seconds 0 --load-cycle nycc >"$T/nycc.out" 2>&1
rc=$?
sed 's/^/    /' "$T/nycc.out"
echo "# vcu: --load-cycle nycc took $(($(date +%s) - t0)) s with the port's reset"
[ $rc -eq 0 ] && grep -q "^--load-cycle nycc: ok (599 samples, 446 B in 29 writes" "$T/nycc.out" &&
  ok "vcu: hev monitor --load-cycle nycc after the auto-reset" ||
  no "vcu: hev monitor --load-cycle nycc after the auto-reset (rc=$rc)"
# hev monitor: the port open resets the board (DTR), the monitor waits for its INFO after optiboot
"$H" hev monitor --port "$T/uno-vcu" --seconds 2 >"$T/mon.out" 2>&1
rc=$?
sed -n '1,3p;$p' "$T/mon.out" | sed 's/^/    /'
[ $rc -eq 0 ] && grep -q "^info: protocol 1, role 1, " "$T/mon.out" &&
  ok "vcu: hev monitor decodes its INFO after the bootloader" ||
  no "vcu: hev monitor decodes its INFO after the bootloader (rc=$rc)"
n_tm=$(grep -c "^t=" "$T/mon.out")
grep -Eq "^monitor: [0-9]+ frames, [0-9]+ telemetry, 0 CRC errors, 0 length errors, 0 bytes dropped, 0 sequence gaps" "$T/mon.out" &&
  [ "$n_tm" -ge 10 ] && ok "vcu: hev monitor decodes its telemetry ($n_tm frames in 2 s, no errors)" ||
  no "vcu: hev monitor decodes its telemetry ($n_tm frames)"
grep -q "port opened: DTR reset" "$T/vcu.sim" && ok "vcu: opening the port reset the board" ||
  no "vcu: opening the port reset the board"
# a command on port open: the monitor waits for the board before sending it
"$H" hev monitor --port "$T/uno-vcu" --seconds 0 --stop >"$T/stop.out" 2>&1
rc=$?
[ $rc -eq 0 ] && grep -q "^--stop: ok" "$T/stop.out" && ok "vcu: hev monitor --stop is answered after the auto-reset" ||
  no "vcu: hev monitor --stop is answered after the auto-reset (rc=$rc: $(tail -n 2 "$T/stop.out"))"

# the panel's pty: source on the same port: it waits for the board after the auto-reset; the
# simulated Uno has no speed board on its I2C, so the VCU has SPEED_LINK latched and refuses START
# (MSG_ACK_FAULT): the run must get that far, with the board's INFO (before: "did not answer the
# configuration", its first commands lost in the bootloader)
python3 - "$H" "$T/uno-vcu" "$T/runs" >"$T/panel.out" 2>&1 <<'PYEOF'
import http.client, json, re, subprocess, sys, time
hevlab, port, runs = sys.argv[1:4]
out = open(runs + ".out", "w+")
p = subprocess.Popen([hevlab, "panel", "--source", "pty:" + port, "--listen", "127.0.0.1:0", "--runs", runs,
                      "--seconds", "60"], stdout=out, stderr=subprocess.PIPE, text=True)
web = None
for _ in range(200):
    out.seek(0)
    m = re.match(r"panel: http://127\.0\.0\.1:(\d+)/", out.readline())
    if m:
        web = int(m.group(1))
        break
    time.sleep(0.05)
def req(method, path, body=None):
    c = http.client.HTTPConnection("127.0.0.1", web, timeout=10)
    c.request(method, path, body=body, headers={"Content-Type": "application/json"} if body else {})
    r = c.getresponse()
    d = r.read()
    c.close()
    return r.status, d
st, body = req("POST", "/api/command", json.dumps({"command": "start"}))
end, s = time.time() + 20, {}
while time.time() < end:
    s = json.loads(req("GET", "/api/status")[1])
    if s["state"] == "idle" and s.get("last_run"):
        break
    time.sleep(0.1)
p.terminate()
p.wait()
r = s.get("last_run") or {}
print("panel: start %d, run end %s: %s; %s" % (st, r.get("end"), r.get("detail"), r.get("firmware")))
PYEOF
sed 's/^/    /' "$T/panel.out"
grep -q "^panel: start 200, run end error: the board refused START .*; VCU firmware 1.0" "$T/panel.out" &&
  ok "vcu: the panel's pty: source waits for the board after the auto-reset (set-up answered, its INFO read)" ||
  no "vcu: the panel's pty: source waits for the board after the auto-reset"

# 3. the watchdog scenario through the real bootloader, the SOC first set off its default:
# soc_init_permille 450 by PARAM_SET (RAM only: a reset that loses the counter comes back at the
# EEPROM's default 600, i.e. 600,000 ppm), held 1 s (past the 50-step offset calibration), then
# TEST_HANG. The simulated Uno's A1 (current sensor) sits at a constant 0 V: the calibrated offset
# equals every sample, the net current is 0 and the counter cannot move while stopped, before or
# after the reset, so the SOC after it must be exactly the one before (tests/cli/boards_wdt.sh has
# the figures of the image that clamped the kept offset: 118 ppm off 0.1 s after the reset).
if cc -std=c99 -O2 -Wall -Wextra -Werror -D_DEFAULT_SOURCE -I. -o "$T/port_hang" tests/boards/port_hang.c \
  host/link/serial_link.c common/link/frame.c common/link/msg_serial.c common/base/crc.c; then
  timeout 30 "$T/port_hang" "$T/uno-vcu" 450 >"$T/hang.out" 2>&1
  rc=$?
  sed 's/^/    /' "$T/hang.out"
  [ $rc -eq 0 ] && ok "vcu: TEST_HANG: the watchdog resets it and it comes back" || no "vcu: TEST_HANG: the watchdog resets it and it comes back (rc=$rc)"
  grep -q "^boot: .*reset cause 0x00" "$T/hang.out" &&
    ok "vcu: after the DTR reset optiboot leaves no cause (0x00: it cleared MCUSR)" ||
    no "vcu: after the DTR reset optiboot leaves no cause"
  grep -q "^hang: .*reset cause 0x08" "$T/hang.out" &&
    ok "vcu: after TEST_HANG the reset cause is the watchdog (0x08) through optiboot" ||
    no "vcu: after TEST_HANG the reset cause is the watchdog (0x08) through optiboot"
  f=$(sed -n 's/^faults 0x\(....\)$/\1/p' "$T/hang.out")
  [ -n "$f" ] && [ $((0x$f & 0x0002)) -ne 0 ] && ok "vcu: the WATCHDOG fault is latched (faults 0x$f)" ||
    no "vcu: the WATCHDOG fault is latched (faults 0x${f:-none})"
  grep -q "watchdog reset (MCUSR 0x08)" "$T/vcu.sim" && ok "vcu: the simulated chip saw a watchdog reset (WDRF)" ||
    no "vcu: the simulated chip saw a watchdog reset"
  soc_kept "vcu through optiboot" "$T/hang.out"
else
  no "tests/boards/port_hang.c builds"
fi
stop_uno vcu

# 4. the speed board (I2C only: nothing on its UART): flashed, verified, its application runs
if start_uno speed; then ok "speed: uno sim makes its pseudo-terminal"; else no "speed: uno sim makes its pseudo-terminal"; exit 1; fi
flash speed
started_from_flash speed "$written"
sleep 2 # its watchdog (120 ms) would reset a board that does not run
after=$(sed -n '/application started/,$p' "$T/speed.sim" | grep -c "watchdog reset")
[ "$after" -eq 0 ] && ok "speed: the application keeps running (no watchdog reset in 2 s)" ||
  no "speed: the application keeps running ($after watchdog resets)"
stop_uno speed
echo "# boards_bootloader: $(($(date +%s) - t_start)) s"
