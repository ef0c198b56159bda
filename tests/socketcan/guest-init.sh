#!/bin/busybox sh
# /init of the qemu SocketCAN test guest: loads the CAN modules, makes vcan0 and vxcan0/vxcan1, runs the checks, reports on ttyS1, powers off.
# Each check writes "ok - NAME" or "not ok - NAME" (+ indented detail) to /dev/ttyS1, the host's
# result file; the last line is "guest: N passed, N failed". tests/socketcan/run-in-qemu.sh treats
# a missing last line (hang, panic, crash) as a failure.
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
R=/dev/ttyS1
stty -F $R raw -echo 2>/dev/null
pass=0
nfail=0
# Each result also goes to the console with the guest's uptime (where the time goes).
up() { echo "[$(cut -d' ' -f1 /proc/uptime) s] $1" >/dev/console; }
ok() { echo "ok - $1" >$R; pass=$((pass + 1)); up "ok - $1"; }
no() { echo "not ok - $1" >$R; nfail=$((nfail + 1)); up "not ok - $1"; }
detail() { sed 's/^/    /' "$1" | head -n "${2:-12}" >$R; }
# check NAME cmd...: passes when the command exits 0; its output is the detail of a failure.
check() {
  name=$1; shift
  if "$@" >/tmp/out 2>&1; then ok "$name"; else no "$name"; detail /tmp/out; fi
  sed 's/^/    /' /tmp/out | head -n 12 >/dev/console
}
# entries IFACE: receive-list entries bound to IFACE (a socket is bound once its entry is there;
# "(vcan0: no entry)" lines do not count).
entries() { grep -c "^ *$1 " /proc/net/can/rcvlist_all 2>/dev/null; }
# wait_for CMD...: polls CMD every 10 ms for up to 20 s (generous: TCG on a loaded host).
wait_for() {
  i=0
  while ! "$@"; do i=$((i + 1)); [ $i -ge 2000 ] && return 1; usleep 10000; done
}
lines_at_least() { [ "$(wc -l <"$1" 2>/dev/null || echo 0)" -ge "$2" ]; }
# candump_start IFACE[,FILTER] FILE: candump -L in the background, returns once it is bound.
more_entries() { [ "$(entries "$1")" -gt "$2" ]; }
candump_start() {
  before=$(entries "${1%%,*}")
  candump -L "$1" >"$2" 2>/tmp/candump.err &
  cd_pid=$!
  wait_for more_entries "${1%%,*}" "$before"
}
candump_stop() { kill "$cd_pid" 2>/dev/null; wait "$cd_pid" 2>/dev/null; }

inject=$(sed -n 's/.*hevlab\.inject=\([a-z]*\).*/\1/p' /proc/cmdline)
backend=$(sed -n 's/.*hevlab\.backend=\([01]\).*/\1/p' /proc/cmdline)
capture=$(sed -n 's/.*hevlab\.capture=\([01]\).*/\1/p' /proc/cmdline)
[ "$backend" = 1 ] && who="hevlab socketcan backend" || who="raw CAN_RAW stand-in"
[ "$capture" = 1 ] && capwho="hevlab capture (can_capture)" || capwho="capture (test-side writer: no host/can/can_capture yet)"
echo "guest: kernel $(uname -r), checks against the $who" >$R
up "init started"

# ---- modules and links ---------------------------------------------------------------------------
load_modules() {
  for m in can can-raw can-dev vcan vxcan; do insmod /lib/modules/$m.ko || return 1; done
}
check "insmod can, can-raw, can-dev, vcan, vxcan (kernel $(uname -r))" load_modules
check "vcan0 up (ip link add type vcan)" sh -c 'ip link add dev vcan0 type vcan && ip link set vcan0 up'
# busybox ip ignores "peer name": the pair is made through rtnetlink by cantest.
check "vxcan0/vxcan1 pair up (rtnetlink)" sh -c \
  'cantest mklink vxcan0 vxcan1 && ip link set vxcan0 up && ip link set vxcan1 up && ip link show vxcan1'

# The frames of the exchange checks, written as candump -L prints them: 11- and 29-bit ids,
# DLC 0..8, RTR, the id extremes.
FRAMES="000# 123#DEADBEEF 7FF#0011223344556677 001#01 0AB#0102 456#112233 789#1122334455
6DE#112233445566 5A5#11223344556677 1F334455# 00000000#AA 1FFFFFFF#FFFFFFFFFFFFFFFF
123#R 10000000#R 7FF#R"
# Error frames injected with cansend (vcan has no controller: error frames only exist on it when a
# program sends them): controller problem (error passive), bus-off, lost arbitration at bit 7,
# protocol violation (stuff error at the ACK slot), no ACK, restarted.
ERRFRAMES="20000004#0030000000000000 20000040#0000000000000000 20000002#0700000000000000
20000008#0000041900000000 20000020#0000000000000000 20000100#0000000000000000"
nframes=$(echo $FRAMES | wc -w)
nerr=$(echo $ERRFRAMES | wc -w)
echo $FRAMES | tr ' ' '\n' >/tmp/frames.txt
echo $FRAMES $ERRFRAMES | tr ' ' '\n' >/tmp/all.txt

# ---- cansend -> hevlab, and hevlab's capture against candump's own log ----------------------------
rm -f /tmp/ready
candump_start vcan0,#FFFFFFFF /tmp/candump.log
cantest recv vcan0 $((nframes + nerr)) --errors --capture /tmp/hevlab.log --ready /tmp/ready \
  >/tmp/recv.txt 2>/tmp/recv.err &
rx_pid=$!
wait_for test -f /tmp/ready
for f in $FRAMES $ERRFRAMES; do cansend vcan0 "$f"; done
wait $rx_pid
rx_rc=$?
wait_for lines_at_least /tmp/candump.log $((nframes + nerr))
candump_stop
if [ $rx_rc -eq 0 ] && cut -d' ' -f3 /tmp/recv.txt | cmp -s - /tmp/all.txt; then
  ok "cansend -> hevlab on vcan0: $nframes frames + $nerr error frames, every field intact"
else
  no "cansend -> hevlab on vcan0 (cantest exit $rx_rc; got | want)"
  { cat /tmp/recv.err; cut -d' ' -f3 /tmp/recv.txt | diff - /tmp/all.txt; } >/tmp/d; detail /tmp/d
fi
if [ -s /tmp/hevlab.log ] && cmp -s /tmp/hevlab.log /tmp/candump.log; then
  ok "$capwho .log equals candump -L line for line ($(wc -l </tmp/hevlab.log) lines, timestamps included)"
else
  no "$capwho .log equals candump -L line for line (diff hevlab candump)"
  diff /tmp/hevlab.log /tmp/candump.log >/tmp/d; detail /tmp/d 16
fi

# ---- hevlab -> candump ---------------------------------------------------------------------------
hevlab_to_candump() { # IFACE_SEND IFACE_DUMP
  candump_start "$2" /tmp/cd2.log || { echo "candump did not bind"; return 1; }
  cantest send "$1" $FRAMES || { candump_stop; return 1; }
  wait_for lines_at_least /tmp/cd2.log "$nframes"
  candump_stop
  sed 's/^([0-9]*\.[0-9]*) //' /tmp/cd2.log >/tmp/cd2.txt
  sed "s/^/$2 /" /tmp/frames.txt | diff /tmp/cd2.txt - && return 0
  return 1
}
check "hevlab -> candump on vcan0: $nframes frames as sent" hevlab_to_candump vcan0 vcan0
check "hevlab on vxcan0 -> candump on vxcan1: $nframes frames as sent" hevlab_to_candump vxcan0 vxcan1

# ---- cansend on vxcan1 -> hevlab on vxcan0 -------------------------------------------------------
# Five of the frames (each cansend is an exec of a dynamic program: ~0.1-0.2 s under TCG).
FEW="000# 7FF#0011223344556677 1FFFFFFF#FFFFFFFFFFFFFFFF 123#R 10000000#R"
cansend_to_hevlab() { # IFACE_SEND IFACE_RECV
  rm -f /tmp/ready
  cantest recv "$2" 5 --ready /tmp/ready >/tmp/recv2.txt &
  pid=$!
  wait_for test -f /tmp/ready || return 1
  for f in $FEW; do cansend "$1" "$f"; done
  wait $pid || return 1
  echo $FEW | tr ' ' '\n' >/tmp/few.txt
  cut -d' ' -f3 /tmp/recv2.txt | diff - /tmp/few.txt
}
check "cansend on vxcan1 -> hevlab on vxcan0: 5 frames (11/29-bit, RTR, DLC 0/8) as sent" cansend_to_hevlab vxcan1 vxcan0

# ---- accounting: overflow, error frames, timestamps, non-blocking --------------------------------
check "receive-queue overflow counted (SO_RXQ_OVFL: 2 floods of 1000 frames into a reader that does not read)" \
  cantest overflow vcan0 1000
check "error frames decoded (bus-off, error passive, lost arbitration, protocol, counters) and only with the error mask" \
  cantest errors vcan0
check "kernel receive timestamps present, monotonic, within the receive window (500 frames)" \
  cantest stamps vcan0 500
check "non-blocking receive on an idle bus returns at once with no frame" cantest idle vcan0

# ---- hevlab's HIL loop on vcan0 (guest-hil.sh): drives sim + bench run, candump, an NMT stop -----
[ -f /hil.sh ] && . /hil.sh

case "$inject" in
  fail) check "injected failure (SOCKETCAN_INJECT=fail)" false ;;
  hang) while :; do :; done ;;   # busy: with -icount sleep=off an idle guest's sleep ends at once
  panic) exit 1 ;;   # init exits: the kernel panics ("Attempted to kill init")
esac

echo "guest: $pass passed, $nfail failed" >$R
sync
poweroff -f
