# Shared helpers of the shell test suites (sourced, not run): results as "ok - name" /
# "not ok - name" lines that tests/run_suites.sh counts. Sets H (the hevlab binary) and T (a
# scratch directory removed on exit).
H=${HEVLAB:-build/host/hevlab}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

ok() { echo "ok - $1"; }
no() { echo "not ok - $1"; }

# check NAME cmd...: passes when the command exits 0.
check() {
  name=$1; shift
  if "$@" >"$T/out" 2>"$T/err"; then ok "$name"; else no "$name"; sed 's/^/    /' "$T/err" | head -5; fi
}

# expect_exit NAME STATUS PATTERN cmd...: the command exits with STATUS within 60 s, prints
# nothing on stdout and exactly one line on stderr that contains PATTERN.
expect_exit() {
  name=$1; want=$2; pat=$3; shift 3
  timeout 60 "$@" >"$T/out" 2>"$T/err"
  rc=$?
  lines=$(wc -l <"$T/err")
  if [ "$rc" -eq "$want" ] && [ ! -s "$T/out" ] && [ "$lines" -eq 1 ] && grep -q -- "$pat" "$T/err"; then
    ok "$name"
  else
    no "$name (rc=$rc, stdout $(wc -c <"$T/out") bytes, stderr: $(head -c 300 "$T/err"))"
  fi
}

# json_ok FILE KEY...: FILE is one JSON object holding every KEY.
json_ok() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); [d[k] for k in sys.argv[2:]]' "$@"; }

# Real-time runs on udp: (hil_udp, hil_config). stalled ERRFILE: the run tripped on a TPDO
# timeout (code 0x8100: no TPDO1 of a drive for the bench file's SYNCs), a stall of this shared
# machine when the case does not inject one
stalled() { grep -q "TPDO timeout: no TPDO1 from" "$1"; }
# attempts CASE NAME...: runs the function CASE (0 = pass, 1 = fail with the reason in $why,
# 2 = tripped by a stall, its stderr in $T/last.err) up to 3 times while it reports a stall,
# each retry said in a "# retry" line; then ok/no with NAME
attempts() {
  fn=$1; shift
  n=1
  while :; do
    $fn; r=$?
    [ $r -eq 0 ] && { ok "$*"; return; }
    if [ $r -eq 2 ] && [ $n -lt 3 ]; then
      echo "# retry $n of '$*': a TPDO timeout it did not inject ($(grep -m1 'trip at t' "$T/last.err" 2>/dev/null | head -c 300))"
      n=$((n + 1))
      continue
    fi
    no "$* ($why)"
    return
  done
}

# soc_kept WHAT FILE: the watchdog scenarios (boards_wdt, boards_bootloader): FILE's lines
# "before: soc N ppm ..." and "after: soc N ppm ..." say the SOC set by PARAM_SET (450,000 ppm)
# before the hang, and the same after the reset (the default 600,000 if the counter was lost)
soc_kept() {
  before=$(sed -n 's/^before: soc \([0-9]*\) ppm.*/\1/p' "$2")
  after=$(sed -n 's/^after: soc \([0-9]*\) ppm.*/\1/p' "$2")
  [ "${before:-0}" = 450000 ] && ok "$1: the SOC before the hang is the one set (450,000 ppm)" ||
    no "$1: the SOC before the hang is the one set (${before:-none} ppm)"
  [ -n "$after" ] && [ "$after" = "$before" ] &&
    ok "$1: the coulomb counter continues from it after the reset ($after ppm, not the default 600,000)" ||
    no "$1: the coulomb counter continues from it after the reset (${after:-none} ppm, before ${before:-none})"
}

# vcu_sim_prog OUT SOURCE: a tests/boards program that runs the VCU image in simavr
# (tests/boards/vcu_sim.c and the frame/message code it decodes with), built into $T/OUT; then
# "$ELF" must exist (B is the build directory). Prints "not ok" and exits on either failure.
vcu_sim_prog() {
  ELF="$B/avr/vcu.elf"
  if [ ! -f "$ELF" ]; then
    no "firmware image exists ($ELF: run make firmware)"
    exit 1
  fi
  if ! cc -std=c99 -O2 -Wall -Wextra -Werror -D_DEFAULT_SOURCE -I. $(pkg-config --cflags simavr) -o "$T/$1" \
    "$2" tests/boards/vcu_sim.c common/link/frame.c common/link/msg_serial.c common/base/crc.c \
    $(pkg-config --libs simavr) -lelf; then
    no "$2 builds"
    exit 1
  fi
}
