#!/bin/sh
# Real SocketCAN tests: boots a stock Debian kernel in qemu with vcan0 and a vxcan pair and runs hevlab's backend beside can-utils.
#   tests/socketcan/run-in-qemu.sh [BUILD]        (make socketcan-test; docs/socketcan-tests.md)
# Prints one "ok - socketcan: ..." / "not ok - socketcan: ..." line per check made inside the
# guest, then "socketcan: N passed, N failed"; exits 0 only when every check passed. A guest that
# hangs, panics or dies before its verdict line, and a host that lacks qemu or the packages, print
# "not ok" lines with the reason: this test is never skipped silently.
# Downloads (kernel, busybox-static, can-utils, libc6 .debs: fetched, unpacked, never installed)
# are cached in BUILD/socketcan/pkg; a warm run downloads nothing.
# Then hevlab itself (BUILD/host/hevlab or $HEVLAB, with the shared objects ldd names) runs the
# HIL loop in the guest: drives sim + bench run on vcan0, candump the observer, cansend an NMT stop.
# Environment: SOCKETCAN_ACCEL=tcg|kvm (default tcg), SOCKETCAN_HIL=CYCLE:SECONDS|0 (the HIL loop
# run, default nedc:32; 0: no HIL checks), SOCKETCAN_TRIP=seconds (the trip run, default 10),
# SOCKETCAN_ICOUNT=qemu -icount value (default shift=0,sleep=off; empty: the wall clock),
# SOCKETCAN_TIMEOUT=seconds (default 180 + 12 per HIL second), SOCKETCAN_INJECT=fail|hang|panic|nolib
# (proves that each of these is reported as a failure; make socketcan-selftest).
set -u
build=${1:-build}
here=tests/socketcan
cache="$build/socketcan"
pkg="$cache/pkg"
work="$cache/run"
# The HIL checks (guest-hil.sh): the loop run's cycle and length (0: no HIL checks), the trip
# run's --duration. NEDC's first 32 s: one whole hill (12-28 s), ending at standstill.
hil=${SOCKETCAN_HIL:-nedc:32}
trip_s=${SOCKETCAN_TRIP:-10}
case "$hil" in
  0) hil_s=0 ;;
  [a-z]*:[0-9]*) hil_s=${hil##*:} ;;
  *) hil_s=x ;;
esac
case "$hil_s$trip_s" in
  *[!0-9]*|'') echo "not ok - socketcan: SOCKETCAN_HIL is CYCLE:SECONDS or 0 ('$hil'), SOCKETCAN_TRIP whole seconds ('$trip_s')"
               echo "socketcan: 0 passed, 1 failed"; exit 1 ;;
esac
# The guest's clock: instruction counting (-icount shift=0: 1 ns per instruction; sleep=off: idle
# time is skipped), so the guest's 10 ms loop does not see the host's load, and a busy host only
# makes the run longer. SOCKETCAN_ICOUNT= (empty) runs the guest on the host's wall clock.
icount=${SOCKETCAN_ICOUNT-shift=0,sleep=off}
timeout_s=${SOCKETCAN_TIMEOUT:-$((180 + 12 * hil_s))}
inject=${SOCKETCAN_INJECT:-}
checks=12   # the checks guest-init.sh makes (docs/socketcan-tests.md lists them)
[ "$hil_s" -gt 0 ] && checks=$((checks + 9))   # and guest-hil.sh's

say() { echo "socketcan: $*" >&2; }
# skip REASON: qemu or the packages cannot be had; said as a failed check (never a silent pass).
skip() {
  echo "not ok - socketcan: qemu SocketCAN suite SKIPPED: $*"
  echo "socketcan: 0 passed, 1 failed"
  exit 1
}
# fail REASON: the set-up broke (a compile error, a package without the expected file).
fail() {
  echo "not ok - socketcan: set-up: $*"
  echo "socketcan: 0 passed, 1 failed"
  exit 1
}

[ -f "$here/guest_cantest.c" ] || fail "run me from the top of the hevlab tree"
for tool in qemu-system-x86_64 timeout gcc cpio gzip xz dpkg-deb apt-get apt-cache tar; do
  command -v "$tool" >/dev/null 2>&1 ||
    skip "'$tool' not found (make deps installs docs/packages.txt: qemu-system-x86, cpio)"
done
mkdir -p "$pkg" "$work" || fail "cannot create $cache"
# One run at a time per build folder (two `make test` in one tree share the cache and run/).
if command -v flock >/dev/null 2>&1; then
  exec 9>"$cache/lock"
  flock -w 600 9 || fail "another run holds $cache/lock for more than 600 s"
fi

# ---- fetch and unpack the guest's packages once ------------------------------------------------
# as_root: apt-get update needs root; downloading does not.
as_root() {
  if [ "$(id -u)" = 0 ]; then "$@"
  elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then sudo -n "$@"
  else return 1; fi
}
apt_download() { # packages... into $pkg/deb
  (cd "$pkg/deb" && apt-get download -q "$@") >"$pkg/download.log" 2>&1
}
fetch_packages() {
  say "cold cache: fetching the guest kernel, busybox-static, can-utils and libc6 with apt-get download"
  kver_pkg=$(apt-cache depends linux-image-amd64 2>/dev/null |
             sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -n 1)
  if [ -z "$kver_pkg" ]; then
    as_root apt-get update -qq >/dev/null 2>&1
    kver_pkg=$(apt-cache depends linux-image-amd64 2>/dev/null |
               sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -n 1)
  fi
  [ -n "$kver_pkg" ] || skip "apt-cache knows no linux-image-amd64 (no Debian package lists?)"
  rm -rf "$pkg/deb" "$pkg/root" && mkdir -p "$pkg/deb" "$pkg/root"
  want="$kver_pkg busybox-static can-utils libc6"
  # Stale package lists make the download fail (the mirror drops old kernels): update and retry.
  # shellcheck disable=SC2086
  if ! apt_download $want; then
    tries=0
    until as_root apt-get update -qq >/dev/null 2>&1; do
      tries=$((tries + 1)); [ "$tries" -ge 3 ] && break; sleep 5
    done
    kver_pkg=$(apt-cache depends linux-image-amd64 2>/dev/null |
               sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -n 1)
    want="$kver_pkg busybox-static can-utils libc6"
    # shellcheck disable=SC2086
    apt_download $want || skip "apt-get download $want failed: $(tail -n 2 "$pkg/download.log" | tr '\n' ' ')"
  fi
  for deb in "$pkg"/deb/*.deb; do
    case "$deb" in
      */linux-image-*)  # only the kernel image and the two CAN module folders (the rest is 400 MB)
        dpkg-deb --fsys-tarfile "$deb" |
          tar -x -C "$pkg/root" --wildcards './boot/vmlinuz-*' './lib/modules/*/kernel/net/can' \
              './lib/modules/*/kernel/drivers/net/can' || fail "cannot unpack $deb" ;;
      *) dpkg-deb -x "$deb" "$pkg/root" || fail "cannot unpack $deb" ;;
    esac
  done
  # Keep only the files the guest needs, flat in $pkg/files: no package tree stays in the build
  # folder (its etc/*.d folders would look like dependency files to the top Makefile).
  files="$pkg/files"
  rm -rf "$files" && mkdir -p "$files" || fail "cannot create $files"
  kdir=$(ls -d "$pkg"/root/lib/modules/*/kernel 2>/dev/null | head -n 1)
  [ -n "$kdir" ] || fail "no kernel modules in $kver_pkg"
  for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko \
           drivers/net/can/vxcan.ko; do
    cp "$kdir/$m" "$files/" || fail "module $m missing from $kver_pkg"
  done
  basename "$(dirname "$kdir")" >"$files/kernel-release"
  cp "$pkg/root/bin/busybox" "$files/" || fail "busybox-static has no bin/busybox"
  for t in candump cansend; do
    cp "$pkg/root/usr/bin/$t" "$files/" || fail "can-utils has no usr/bin/$t"
  done
  # can-utils are dynamic: they need the loader and libc.so.6 of the same release's libc6
  # (regular files only: the package's /lib64 loader is an absolute symlink naming the host's).
  for lib in libc.so.6 ld-linux-x86-64.so.2; do
    f=$(find "$pkg/root" -name "$lib" -type f | head -n 1)
    [ -n "$f" ] && cp "$f" "$files/" || fail "libc6 has no $lib"
  done
  # The bzImage is xz-compressed; decompressing it under TCG costs ~3 s per boot. Unpack the ELF
  # vmlinux once and boot it through its PVH entry point.
  vmlinuz=$(ls "$pkg"/root/boot/vmlinuz-* 2>/dev/null | head -n 1)
  [ -n "$vmlinuz" ] || fail "no boot/vmlinuz-* in $kver_pkg"
  for off in $(LC_ALL=C grep -obUaP '\xFD7zXZ\x00' "$vmlinuz" | cut -d: -f1); do
    tail -c +$((off + 1)) "$vmlinuz" | xz -dcq --single-stream >"$files/vmlinux" 2>/dev/null
    [ "$(head -c 4 "$files/vmlinux" | od -An -c | tr -d ' ')" = '177ELF' ] && break
    rm -f "$files/vmlinux"
  done
  [ -s "$files/vmlinux" ] || fail "cannot find the xz-compressed vmlinux inside $vmlinuz"
  rm -rf "$pkg/deb" "$pkg/root"   # 72 MB of .debs and their unpacked trees
  echo "$want" >"$pkg/ready"
}
[ -f "$pkg/ready" ] && [ -s "$pkg/files/vmlinux" ] || fetch_packages
files="$pkg/files"
krel=$(cat "$files/kernel-release" 2>/dev/null)

# ---- the guest program: hevlab's SocketCAN backend, linked statically ---------------------------
# With host/can/ (the CAN seam, its socketcan backend, frame text) the guest program is built
# against all of host/can/*.c, as hevlab links it; before that exists, against raw CAN_RAW.
# Flags as the top Makefile's HOST_CFLAGS, plus -static.
backend=0
capture=0
libs=""
if [ -f host/can/can_bus.h ] && [ -f host/can/can_socketcan.c ] && [ -f host/can/can_frame.c ]; then
  backend=1
  libs="-lmsgpackc -lm -pthread"
fi
# hevlab's capture writer (host/can/can_capture.[ch]) once it is there; else the test-side writer.
[ "$backend" = 1 ] && [ -f host/can/can_capture.h ] && [ -f host/can/can_capture.c ] && capture=1
srcs="$here/guest_cantest.c"
[ "$backend" = 1 ] && srcs="$srcs $(ls host/can/*.c | LC_ALL=C sort | tr '\n' ' ')"
mode="backend=$backend capture=$capture"
# shellcheck disable=SC2086
if [ ! -x "$work/cantest" ] || [ "$(cat "$work/cantest.mode" 2>/dev/null)" != "$mode" ] ||
   [ -n "$(find $srcs $(ls host/can/*.h 2>/dev/null) -newer "$work/cantest" 2>/dev/null)" ]; then
  # shellcheck disable=SC2086
  gcc -static -std=c99 -O2 -flto=auto -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes \
      -Wmissing-prototypes -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -I. \
      -DHEVLAB_CAN_BACKEND=$backend -DHEVLAB_CAN_CAPTURE=$capture -o "$work/cantest" $srcs $libs \
      2>"$work/gcc.log" ||
    { rm -f "$work/cantest"; fail "gcc -static $srcs failed: $(grep -m 3 'error' "$work/gcc.log" | tr '\n' ' ')"; }
  echo "$mode" >"$work/cantest.mode"
fi

# ---- hevlab for the HIL checks: the host's binary, the shared objects ldd names, the host's loader -
# Not a static link: Debian ships no libxlsxwriter.a, and gnutls (under microhttpd) would pull
# p11-kit, which has none either. The host's userland runs on the guest's stock kernel; it is kept
# apart in /opt/hevlab (its own libc, libm and loader, matching each other), and /bin/hevlab runs
# it through that loader, so the guest's libc from the libc6 .deb (for can-utils) is not mixed in.
hev=${HEVLAB:-$build/host/hevlab}
if [ "$hil_s" -gt 0 ]; then
  [ -x "$hev" ] || fail "hil: $hev is not built (make BUILD=$build host): the HIL checks run it in the guest"
  hevlibs=$(ldd "$hev" 2>&1) || fail "hil: ldd $hev failed: $(echo "$hevlibs" | head -n 1)"
  missing=$(echo "$hevlibs" | grep 'not found' | awk '{print $1}' | tr '\n' ' ')
  [ -z "$missing" ] || fail "hil: $hev needs shared objects this host does not have: $missing"
fi

# ---- initramfs: busybox, the five modules, can-utils with glibc, cantest, /init ------------------
ird="$work/initramfs"
rm -rf "$ird" && mkdir -p "$ird/bin" "$ird/lib/modules" "$ird/lib64" "$ird/lib/x86_64-linux-gnu" \
                          "$ird/proc" "$ird/sys" "$ird/dev" "$ird/tmp" || fail "cannot build $ird"
for f in busybox candump cansend; do cp "$files/$f" "$ird/bin/" || fail "$files/$f missing (rm -rf $cache)"; done
for m in can can-raw can-dev vcan vxcan; do
  cp "$files/$m.ko" "$ird/lib/modules/" || fail "$files/$m.ko missing (rm -rf $cache)"
done
cp "$files/libc.so.6" "$ird/lib/x86_64-linux-gnu/" && cp "$files/ld-linux-x86-64.so.2" "$ird/lib64/" ||
  fail "libc.so.6 / ld-linux-x86-64.so.2 missing from $files (rm -rf $cache)"
cp "$work/cantest" "$ird/bin/cantest" && cp "$here/guest-init.sh" "$ird/init" &&
  chmod 755 "$ird/init" || fail "cannot copy the guest program"
if [ "$hil_s" -gt 0 ]; then
  o="$ird/opt/hevlab"
  mkdir -p "$o/bin" "$o/lib" && strip -o "$o/bin/hevlab" "$hev" 2>/dev/null || cp "$hev" "$o/bin/hevlab" ||
    fail "hil: cannot copy $hev"
  # "libX.so.N => /path (addr)" and the loader as "/lib64/ld-linux-x86-64.so.2 (addr)"
  for lib in $(echo "$hevlibs" | awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}'); do
    cp -L "$lib" "$o/lib/" || fail "hil: cannot copy $lib (ldd $hev)"
  done
  ld=$(ls "$o"/lib/ld-linux*.so.* 2>/dev/null | head -n 1)
  [ -n "$ld" ] || fail "hil: ldd $hev names no ld-linux loader"
  cp "$here/guest-hil.sh" "$ird/hil.sh" && mkdir -p "$o/data" && cp -R data/. "$o/data/" ||
    fail "hil: cannot copy guest-hil.sh and data/"
  printf '#!/bin/sh\nHEVLAB_DATA=/opt/hevlab/data exec /opt/hevlab/lib/%s --library-path /opt/hevlab/lib /opt/hevlab/bin/hevlab "$@"\n' \
    "$(basename "$ld")" >"$ird/bin/hevlab" && chmod 755 "$ird/bin/hevlab" || fail "hil: cannot write /bin/hevlab"
  # SOCKETCAN_INJECT=nolib: one of hevlab's shared objects (not libc, libm, the loader) left out
  if [ "$inject" = nolib ]; then
    gone=$(ls "$o/lib" | grep -v '^libc\.\|^libm\.\|^ld-' | head -n 1)
    rm -f "$o/lib/$gone"
    say "injected: $gone left out of the guest's /opt/hevlab/lib"
  fi
fi
(cd "$ird" && find . | LC_ALL=C sort | cpio -o -H newc --quiet -R 0:0) | gzip -1 >"$work/initramfs.cpio.gz" ||
  fail "cpio/gzip of the initramfs failed"

# ---- boot ----------------------------------------------------------------------------------------
# TCG by default: it runs everywhere. KVM only when asked (nested KVM hung on these VMs).
accel=${SOCKETCAN_ACCEL:-tcg}
[ "$accel" = tcg ] || icount=""   # instruction counting is TCG's
result="$work/result.txt"
console="$work/console.log"
rm -f "$result" "$console"
append="console=ttyS0 quiet panic=-1 cryptomgr.notests hevlab.backend=$backend hevlab.capture=$capture"
[ "$hil_s" -gt 0 ] && append="$append hevlab.hil=$hil hevlab.trip=$trip_s"
[ -n "$inject" ] && append="$append hevlab.inject=$inject"
t0=$(date +%s.%N)
timeout "$timeout_s" qemu-system-x86_64 -nodefaults -display none -no-reboot -m 256M \
  -accel "$accel" -smp 1 ${icount:+-icount "$icount"} \
  -serial "file:$console" -serial "file:$result" \
  -kernel "$files/vmlinux" -initrd "$work/initramfs.cpio.gz" -append "$append" \
  </dev/null >"$work/qemu.log" 2>&1
rc=$?
t1=$(date +%s.%N)
secs=$(echo "$t0 $t1" | awk '{printf "%.1f", $2 - $1}')

# ---- verdict: the guest's lines, and a failure for everything that kept it from finishing --------
[ -f "$result" ] && tr -d '\r' <"$result" | grep -E '^((not )?ok - |    )' | sed 's/^\(\(not \)\{0,1\}ok - \)/\1socketcan: /'
verdict=$( [ -f "$result" ] && tr -d '\r' <"$result" | grep -E '^guest: [0-9]+ passed, [0-9]+ failed$' | tail -n 1)
gp=$( [ -f "$result" ] && tr -d '\r' <"$result" | grep -c '^ok - ')
gf=$( [ -f "$result" ] && tr -d '\r' <"$result" | grep -c '^not ok - ')
gp=${gp:-0}; gf=${gf:-0}
hostf=0
if [ -z "$verdict" ]; then
  if [ "$rc" -eq 124 ]; then why="guest hung: no verdict after ${timeout_s} s (timeout)"
  elif grep -q 'Kernel panic' "$console" 2>/dev/null; then
    why="guest kernel panic: $(grep -m1 'Kernel panic' "$console" | tr -d '\r')"
  else why="guest ended without its verdict line (qemu exit $rc: $(tail -n 1 "$work/qemu.log" 2>/dev/null))"; fi
  echo "not ok - socketcan: guest finished and reported ($why)"
  echo "    console ($console), last lines:"
  tail -n 15 "$console" 2>/dev/null | tr -d '\r' | sed 's/^/    | /'
  hostf=1
elif [ "$rc" -ne 0 ]; then
  echo "not ok - socketcan: qemu exited cleanly (exit $rc)"
  hostf=1
elif [ $((gp + gf)) -lt "$checks" ]; then  # a guest that skipped checks is not a pass
  echo "not ok - socketcan: guest finished and reported (only $((gp + gf)) of $checks checks ran)"
  hostf=1
else
  echo "ok - socketcan: guest finished and reported ($accel, $secs s, $(echo "$verdict" | cut -d' ' -f2-))"
  gp=$((gp + 1))
fi
say "booted $krel with accel=$accel in $secs s; $(
  [ "$backend" = 1 ] && echo "hevlab's backend (host/can/*.c)" || echo "raw CAN_RAW stand-in (no host/can yet)"); capture: $(
  [ "$capture" = 1 ] && echo "hevlab's can_capture" || echo "test-side writer (no host/can/can_capture yet)")"
echo "socketcan: $gp passed, $((gf + hostf)) failed"
[ "$gf" -eq 0 ] && [ "$hostf" -eq 0 ]
