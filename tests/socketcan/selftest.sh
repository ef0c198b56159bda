#!/bin/sh
# Proves the qemu SocketCAN test can fail: an injected failing check, a hung guest, a guest panic and a shared object of hevlab missing in the guest each give exit 1 and a "not ok".
#   tests/socketcan/selftest.sh [BUILD]     (make socketcan-selftest; four boots)
set -u
build=${1:-build}
out=$(mktemp /tmp/sock-selftest.XXXXXX)
trap 'rm -f "$out"' EXIT
bad=0
# expect INJECT TIMEOUT PATTERN [HIL]: run-in-qemu.sh must exit 1 and print a "not ok" line
# matching PATTERN. HIL: SOCKETCAN_HIL for the boot (default 0: no HIL checks).
expect() {
  SOCKETCAN_HIL=${4:-0} SOCKETCAN_INJECT=$1 SOCKETCAN_TIMEOUT=${2} sh tests/socketcan/run-in-qemu.sh "$build" >"$out" 2>&1
  rc=$?
  if [ "$rc" -eq 1 ] && grep -q "^not ok - socketcan: .*$3" "$out"; then
    echo "ok - socketcan selftest: $1 is reported as a failure ($(grep -m1 "^not ok - .*$3" "$out" | cut -c1-110))"
  else
    echo "not ok - socketcan selftest: $1 (exit $rc; output follows)"
    sed 's/^/    /' "$out"
    bad=1
  fi
}
expect fail 90 'injected failure'
expect hang 20 'guest hung: no verdict after 20 s'
expect panic 90 'guest kernel panic'
# one of hevlab's shared objects left out of the guest: the loader's message names it
expect nolib 300 'hevlab runs in the guest: .*: cannot open shared object file' nedc:2
exit $bad
