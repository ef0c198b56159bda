#!/bin/sh
# Flashing suite [boards]: make flash / make flash-all and firmware/flash.sh on the ways they fail
# (no avrdude, no port, a regular file, a busy port, a pseudo-terminal nobody answers on): one
# clear message each and a nonzero status. Prints "ok - name" / "not ok - name". About 15 s.
set -u
. "$(dirname "$0")/lib/common.sh"
B=${HEVLAB_BUILD:-build}
HEX="$B/avr/vcu.hex"
if [ ! -f "$HEX" ] || [ ! -f "$B/avr/speed.hex" ]; then
  no "firmware images exist ($HEX: run make firmware)"
  exit 1
fi

# fails NAME STATUS PATTERN cmd...: the command exits with STATUS within 120 s and its stderr
# says PATTERN (avrdude's own lines may come before it).
fails() {
  name=$1; want=$2; pat=$3; shift 3
  timeout 120 "$@" >"$T/out" 2>"$T/err"
  rc=$?
  if [ "$rc" -eq "$want" ] && grep -q -- "$pat" "$T/err"; then
    ok "$name"
  else
    no "$name (rc=$rc, stderr: $(head -c 400 "$T/err"))"
  fi
}

# pty SECONDS: a pseudo-terminal whose other end reads and drops everything (a port with no
# board behind it); its name in $T/pty.name, the process in $pty_pid
pty() {
  python3 -c '
import os, pty, sys, time
m, s = pty.openpty()
print(os.ttyname(s), flush=True)
os.close(s)  # only the flasher opens the port
os.set_blocking(m, False)
end = time.time() + float(sys.argv[1])
while time.time() < end:
    try:
        os.read(m, 4096)
    except (BlockingIOError, OSError):
        pass
    time.sleep(0.02)
' "$1" >"$T/pty.name" &
  pty_pid=$!
  i=0
  while [ $i -lt 50 ] && [ ! -s "$T/pty.name" ]; do sleep 0.1; i=$((i + 1)); done
  P=$(head -n 1 "$T/pty.name")
}

FL="firmware/flash.sh"
fails "flash: no avrdude on PATH (exit 2, says make deps)" 2 "avrdude is not installed.*make deps" \
  env PATH=/nonexistent /bin/sh $FL vcu /dev/ttyACM0 "$HEX"
grep -qx avrdude docs/packages.txt && ok "avrdude is in docs/packages.txt (make deps installs it)" ||
  no "avrdude is in docs/packages.txt"
fails "flash: no PORT (exit 2)" 2 "PORT is required" sh $FL vcu "" "$HEX"
fails "flash: a port that does not exist (exit 2)" 2 "/dev/ttyNOPE9: no such port" sh $FL vcu /dev/ttyNOPE9 "$HEX"
touch "$T/regular"
fails "flash: a regular file as PORT (exit 2)" 2 "not a serial port" sh $FL vcu "$T/regular" "$HEX"
fails "flash: no image (exit 2)" 2 "no image" sh $FL vcu /dev/ttyACM0 "$T/none.hex"

pty 60
if [ -n "$P" ]; then
  sleep 60 <"$P" &
  holder=$!
  sleep 0.3
  fails "flash: a busy port names the process holding it (exit 2)" 2 "is busy: open in process.* $holder (sleep)" \
    sh $FL vcu "$P" "$HEX"
  kill "$holder" 2>/dev/null
  wait "$holder" 2>/dev/null
  t0=$(date +%s)
  fails "flash: nobody answers on the port: the board does not answer (exit 1)" 1 "does not answer" \
    sh $FL vcu "$P" "$HEX" 1
  [ "$rc" -eq 1 ] && [ $(($(date +%s) - t0)) -lt 60 ] && ok "flash: a silent port gives up within 60 s (1 attempt)" ||
    no "flash: a silent port gives up within 60 s (rc=$rc)"
  kill "$pty_pid" 2>/dev/null
  wait "$pty_pid" 2>/dev/null
else
  no "a pseudo-terminal for the flash tests"
fi

# through make (the images are not remade: -o)
MK="make -s --no-print-directory BUILD=$B -o $B/avr/vcu.hex -o $B/avr/speed.hex"
fails "make flash without BOARD (exit 2)" 2 "BOARD=vcu|speed" $MK flash
fails "make flash BOARD=vcu without PORT (exit 2)" 2 "PORT is required" $MK flash BOARD=vcu
fails "make flash BOARD=speed PORT=missing (exit 2)" 2 "speed: /dev/ttyNOPE9: no such port" $MK flash BOARD=speed PORT=/dev/ttyNOPE9
fails "make flash-all needs both ports (exit 2)" 2 "PORT_VCU=.*PORT_SPEED=" $MK flash-all PORT_VCU=/dev/ttyACM0
fails "make flash-all refuses one port for both boards (exit 2)" 2 "same port" $MK flash-all PORT_VCU=/dev/ttyACM0 PORT_SPEED=/dev/ttyACM0
fails "make flash-all starts with the speed board (exit 2 at its missing port)" 2 "BOARD=speed: /dev/ttyNOPE8: no such port" \
  $MK flash-all PORT_VCU=/dev/ttyNOPE9 PORT_SPEED=/dev/ttyNOPE8
