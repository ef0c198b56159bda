#!/bin/sh
# Long suite (make test-long): the HIL checks of the qemu SocketCAN guest on a longer run, UDDS's
# first 130 s (its first hill, 21-125 s, ending at standstill), plus every check of the short run.
# One boot of tests/socketcan/run-in-qemu.sh; its ok/not ok lines pass through.
build=${HEVLAB_BUILD:-build}
out=$(mktemp /tmp/sock-long.XXXXXX)
trap 'rm -f "$out"' EXIT
SOCKETCAN_HIL=udds:130 sh tests/socketcan/run-in-qemu.sh "$build" >"$out" 2>&1
rc=$?
sed 's/^\(\(not \)\{0,1\}ok - socketcan\)/\1 (udds 130 s)/' "$out"
if [ "$rc" -ne 0 ] && ! grep -q '^not ok - ' "$out"; then
  echo "not ok - socketcan (udds 130 s): run-in-qemu.sh exited $rc without naming a failed check"
fi
exit "$rc"
