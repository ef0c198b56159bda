#!/bin/sh
# Suite: real SocketCAN inside qemu (tests/socketcan/run-in-qemu.sh): one ok/not ok line per check made in the guest.
# Then the HIL checks: hevlab's drives sim + bench run on vcan0 (NEDC's first 32 s), candump the
# observer, cansend an NMT stop (tests/socketcan/guest-hil.sh; about 43 s of CPU, docs/socketcan-tests.md).
# No qemu or no packages is a "not ok" with the reason, never a silent pass (make deps installs them).
build=${HEVLAB_BUILD:-build}
out=$(mktemp /tmp/sock-suite.XXXXXX)
trap 'rm -f "$out"' EXIT
sh tests/socketcan/run-in-qemu.sh "$build" >"$out" 2>&1
rc=$?
cat "$out"
if [ "$rc" -ne 0 ] && ! grep -q '^not ok - ' "$out"; then
  echo "not ok - socketcan: run-in-qemu.sh exited $rc without naming a failed check"
fi
if [ "$rc" -eq 0 ] && ! grep -q '^ok - ' "$out"; then
  echo "not ok - socketcan: run-in-qemu.sh passed without a single check"
fi
exit "$rc"
