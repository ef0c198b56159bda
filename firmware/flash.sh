#!/bin/sh
# make flash: writes one firmware image into one Uno through its bootloader (avrdude), one clear message per failure.
#   firmware/flash.sh ROLE PORT HEX [ATTEMPTS]      (called by firmware/firmware.mk; docs/firmware.md)
# Exit status: 0 flashed and verified; 1 the board does not answer or avrdude failed; 2 a set-up
# problem found before avrdude ran (no avrdude, no image, no port, not a serial port, port busy).
role=$1
port=$2
hex=$3
attempts=${4:-3}

say() { echo "make flash BOARD=$role: $*" >&2; }

if ! command -v avrdude >/dev/null 2>&1; then
  say "avrdude is not installed (make deps installs it with the other packages of docs/packages.txt)"
  exit 2
fi
if [ -z "$port" ]; then
  say "PORT is required (e.g. make flash BOARD=$role PORT=/dev/ttyACM0; ls /dev/ttyACM* /dev/ttyUSB*)"
  exit 2
fi
if [ ! -f "$hex" ]; then
  say "no image $hex (make firmware)"
  exit 2
fi
if [ ! -e "$port" ]; then
  say "$port: no such port (is the board plugged in? ls /dev/ttyACM* /dev/ttyUSB*)"
  exit 2
fi
if [ ! -c "$port" ]; then
  say "$port: not a serial port (not a character device)"
  exit 2
fi
if [ ! -r "$port" ] || [ ! -w "$port" ]; then
  say "$port: permission denied (add yourself to the group of $port, e.g. dialout, and log in again)"
  exit 2
fi
# Busy: a monitor or a terminal holding the port would eat the bootloader's answers. Every process
# of ours with the port open (/proc; other users' processes are not visible, avrdude then fails).
real=$(readlink -f "$port")
busy=""
# one find over /proc, not one readlink per descriptor (that took 10 s with 700 descriptors open)
for fd in $(find /proc/[0-9]*/fd -maxdepth 1 -lname "$real" 2>/dev/null); do
  pid=${fd#/proc/}
  pid=${pid%%/*}
  [ "$pid" = "$$" ] && continue
  busy="$busy $pid ($(cat "/proc/$pid/comm" 2>/dev/null))"
done
if [ -n "$busy" ]; then
  say "$port is busy: open in process$busy (close the monitor or terminal first)"
  exit 2
fi

log=$(mktemp "${TMPDIR:-/tmp}/hevlab-flash-XXXXXX")
trap 'rm -f "$log"' EXIT
echo "avrdude -c arduino -p m328p -b 115200 -P $port -x attempts=$attempts -U flash:w:$hex:i"
# timeout: avrdude 7.1 spins forever when a pseudo-terminal's other end goes away
timeout 300 avrdude -c arduino -p m328p -b 115200 -P "$port" -x attempts="$attempts" -U "flash:w:$hex:i" >"$log" 2>&1
rc=$?
if [ $rc -eq 0 ]; then
  grep -E "bytes of flash (written|verified)" "$log"
  echo "make flash BOARD=$role: $port flashed and verified"
  exit 0
fi
tail -n 4 "$log" | sed 's/^/  avrdude: /' >&2
if grep -qE "not in sync|not responding|stk500_getsync|Device signature = 0x000000" "$log"; then
  say "the board on $port does not answer (no bootloader reply in $attempts attempts): is it an Uno with its bootloader (optiboot, 115200 baud), and is PORT the right board? Press its reset button just before flashing if auto-reset does not work."
elif [ $rc -eq 124 ]; then
  say "avrdude did not finish within 300 s on $port"
else
  say "avrdude failed (status $rc) on $port: its last lines are above"
fi
exit 1
