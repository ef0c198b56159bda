#!/bin/sh
# CLI suite of [hardening] (issue 15): logs that survive (kill -9 leaves whole rows, SIGINT and
# SIGTERM end bench sim, hev sim and hev fil with the summary written, "interrupted": true,
# exit 1), hev fil's --param parsed strictly,
# write errors on stdout, bench sim memory independent of the run's length, hex numbers and
# FIFOs refused. Prints "ok - name" / "not ok - name"; run by tests/run_suites.sh. About 50 s.
set -u
. "$(dirname "$0")/lib/common.sh"
D=${HEVLAB_DATA:-data}

# A cycle of 4 UDDS back to back (5,480 s): long enough to be killed in the middle.
python3 - "$D/cycles/udds.csv" "$T/udds4.csv" <<'EOF'
import sys
rows = [l.split(',') for l in open(sys.argv[1]) if l[:1].isdigit()]
end = float(rows[-1][0]) + 1
with open(sys.argv[2], 'w') as f:
    f.write('time_s,speed_mps\n')
    for k in range(4):
        for t, v in rows:
            f.write('%g,%s' % (float(t) + k * end, v))
EOF

# whole_rows FILE NFIELDS [killed]: every line after the header lines has NFIELDS numbers and
# ends in \n. killed: after a SIGKILL the file may end in a fragment without its \n, which is not
# a row: Linux ends a write() at a fatal signal between pages of the file, so the last flush of
# whole rows can be cut inside one (seen once in CI); every row before it must be whole.
whole_rows() {
  python3 - "$1" "$2" "${3:-}" <<'EOF'
import sys
data = open(sys.argv[1], 'rb').read()
if sys.argv[3] == 'killed' and not data.endswith(b'\n'):
    data = data[:data.rfind(b'\n') + 1]  # the fragment of a cut write, not a row
assert data.endswith(b'\n'), 'the last row is cut: %r' % data[-60:]
rows = [l for l in data.decode().split('\n')[:-1] if l and l[0] not in '#t']
assert rows, 'no row written'
for r in rows:
    f = r.split(',')
    assert len(f) == int(sys.argv[2]), 'row of %d fields: %r' % (len(f), r)
    [float(x) for x in f]
print(len(rows), rows[-1].split(',')[0])
EOF
}

# --- kill -9: the trace is whole rows up to its last second
# killed NAME DIR NFIELDS cmd...: runs cmd, kills it with SIGKILL after 2.5 s, checks DIR/trace.csv.
killed() {
  name=$1; dir=$2; nf=$3; shift 3
  "$@" >/dev/null 2>&1 &
  pid=$!
  sleep 2.5
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  if r=$(whole_rows "$dir/trace.csv" "$nf" killed 2>"$T/err"); then
    ok "$name: kill -9 leaves a trace of whole rows ($r s)"
  else
    no "$name: kill -9 leaves a trace of whole rows ($(tail -1 "$T/err"))"
  fi
}
killed "bench sim" "$T/k9b" 26 "$H" bench sim --bench bench_a --cycle "$T/udds4.csv" --out "$T/k9b" --no-plots
killed "hev sim" "$T/k9h" 18 "$H" hev sim --config series --cycle udds --repeat 20 --trace-hz 100 --out "$T/k9h" --no-plots

# --- SIGINT / SIGTERM: the run ends cleanly, summary written with "interrupted": true, exit 1
for sig in INT TERM; do
  "$H" hev sim --config series --cycle udds --repeat 20 --out "$T/h$sig" --no-plots >/dev/null 2>"$T/err" &
  pid=$!
  sleep 1.5
  kill -$sig $pid
  wait $pid
  rc=$?
  if [ "$rc" -eq 1 ] && [ "$(wc -l <"$T/err")" -eq 1 ] && grep -q "hev sim: interrupted at t = " "$T/err" &&
     r=$(whole_rows "$T/h$sig/trace.csv" 18 2>/dev/null) &&
     python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["interrupted"] is True; assert abs(d["duration_s"] - float(sys.argv[2])) < 0.2, (d["duration_s"], sys.argv[2])' \
       "$T/h$sig/summary.json" "$(echo "$r" | cut -d' ' -f2)" 2>"$T/perr"; then
    ok "hev sim: SIG$sig ends the run: exit 1, one line, summary interrupted at the trace's end ($(cat "$T/err" | sed 's/.*at t = //; s/ s .*//') s)"
  else
    no "hev sim: SIG$sig (rc=$rc, stderr: $(head -c 200 "$T/err"), $(tail -1 "$T/perr" 2>/dev/null))"
  fi
  "$H" bench sim --bench bench_a --cycle "$T/udds4.csv" --out "$T/b$sig" --no-plots >/dev/null 2>"$T/err" &
  pid=$!
  sleep 1.5
  kill -$sig $pid
  wait $pid
  rc=$?
  if [ "$rc" -eq 1 ] && grep -q "bench sim: interrupted at t = " "$T/err" &&
     whole_rows "$T/b$sig/trace.csv" 26 >/dev/null 2>&1 &&
     python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["interrupted"] is True and d["interrupted_t_s"] > 0' \
       "$T/b$sig/summary.json" 2>/dev/null; then
    ok "bench sim: SIG$sig ends the run: exit 1, summary with interrupted: true"
  else
    no "bench sim: SIG$sig (rc=$rc, stderr: $(head -c 200 "$T/err"))"
  fi
done
"$H" bench sim --bench bench_a --cycle udds --duration 5 --out "$T/b5" --no-plots >/dev/null 2>&1
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["interrupted"] is False and d["interrupted_t_s"] == 0' \
  "$T/b5/summary.json" 2>/dev/null && ok "bench sim: a whole run says interrupted: false" ||
  no "bench sim: a whole run says interrupted: false"
"$H" hev sim --config electric --cycle udds --out "$T/h5" --no-plots >/dev/null 2>&1
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["interrupted"] is False' \
  "$T/h5/summary.json" 2>/dev/null && ok "hev sim: a whole run says interrupted: false" ||
  no "hev sim: a whole run says interrupted: false"

# --- hev fil (firmware in the loop): the same signals and kill -9, the strict --param
# started_fil DIR ARGS...: starts hev fil into DIR in the background (pid in $pid) and waits
# until its trace has 5 data rows (up to 600 s: a sanitizer build runs the AVRs far slower).
started_fil() {
  dir=$1; shift
  "$H" hev fil --config series --cycle udds --out "$dir" --no-plots "$@" >/dev/null 2>"$T/err" &
  pid=$!
  n=0
  while [ $n -lt 6000 ] && kill -0 $pid 2>/dev/null; do
    rows=$(grep -c '^[0-9]' "$dir/trace.csv" 2>/dev/null)
    [ "${rows:-0}" -ge 5 ] && break
    sleep 0.1; n=$((n + 1))
  done
}
if [ -f "${HEVLAB_BUILD:-build}/avr/vcu.elf" ]; then
  for sig in INT TERM; do
    started_fil "$T/f$sig"
    kill -$sig $pid
    wait $pid
    rc=$?
    if [ "$rc" -eq 1 ] && [ "$(wc -l <"$T/err")" -eq 1 ] && grep -q "hev fil: interrupted at t = " "$T/err" &&
       r=$(whole_rows "$T/f$sig/trace.csv" 18 2>"$T/perr") &&
       python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["interrupted"] is True, d["interrupted"]; assert abs(d["duration_s"] - float(sys.argv[2])) < 0.2, (d["duration_s"], sys.argv[2]); assert d["fil"]["steps"] > 0'          "$T/f$sig/summary.json" "$(echo "$r" | cut -d' ' -f2)" 2>>"$T/perr"; then
      ok "hev fil: SIG$sig ends the run: exit 1, one line, summary interrupted at the trace's end ($(sed 's/.*at t = //; s/ s .*//' "$T/err") s)"
    else
      no "hev fil: SIG$sig (rc=$rc, stderr: $(head -c 200 "$T/err"), $(tail -1 "$T/perr" 2>/dev/null))"
    fi
  done
  # before START: the VCU on a pseudo-terminal waits for a PC that never comes
  "$H" hev fil --config series --cycle udds --out "$T/fpty" --no-plots --pty >/dev/null 2>"$T/err" &
  pid=$!
  n=0
  while [ $n -lt 600 ] && ! grep -q "VCU serial port on" "$T/err" 2>/dev/null; do sleep 0.1; n=$((n + 1)); done
  kill -TERM $pid
  wait $pid
  rc=$?
  if [ "$rc" -eq 1 ] && grep -q "hev fil: interrupted at t = 0.00 s" "$T/err" &&
     python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["interrupted"] is True and d["duration_s"] == 0'        "$T/fpty/summary.json" 2>/dev/null; then
    ok "hev fil --pty: SIGTERM before START ends the run: exit 1, summary interrupted, no step"
  else
    no "hev fil --pty: SIGTERM before START (rc=$rc, stderr: $(head -c 200 "$T/err"))"
  fi
  started_fil "$T/fk9" --trace-hz 100
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  if r=$(whole_rows "$T/fk9/trace.csv" 18 killed 2>"$T/perr"); then
    ok "hev fil: kill -9 leaves a trace of whole rows ($r s)"
  else
    no "hev fil: kill -9 leaves a trace of whole rows ($(tail -1 "$T/perr"))"
  fi
  "$H" hev fil --config series --cycle udds --seconds 1 --out "$T/f1" --no-plots >/dev/null 2>&1
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["interrupted"] is False' \
    "$T/f1/summary.json" 2>/dev/null && ok "hev fil: a whole run says interrupted: false" ||
    no "hev fil: a whole run says interrupted: false"
else
  no "hev fil: ${HEVLAB_BUILD:-build}/avr/vcu.elf is missing (make firmware)"
fi
expect_exit "hev fil: --param 4=300abc is refused (was 300)" 2 "hev fil: --param '4=300abc': the value must be a whole number" \
  "$H" hev fil --config series --cycle udds --out "$T/fp" --param 4=300abc
expect_exit "hev fil: --param 4=4294967396 is refused (was 100)" 2 "hev fil: --param '4=4294967396': the value must be a whole number" \
  "$H" hev fil --config series --cycle udds --out "$T/fp" --param 4=4294967396
expect_exit "hev fil: --param 260=200 is refused (was setting 4)" 2 "the parameter id must be a whole number 0..255" \
  "$H" hev fil --config series --cycle udds --out "$T/fp" --param 260=200
expect_exit "hev fil: --param 4=0x10 is refused" 2 "hev fil: --param '4=0x10': the value must be a whole number" \
  "$H" hev fil --config series --cycle udds --out "$T/fp" --param 4=0x10
expect_exit "hev fil: --param 250=1 names the unknown setting" 2 "hev fil: --param '250=1': there is no setting 250" \
  "$H" hev fil --config series --cycle udds --out "$T/fp" --param 250=1
expect_exit "hev fil: --param 4=99999999 gives the setting's range" 2 "hev fil: --param '4=99999999': setting 4 takes 0..30000" \
  "$H" hev fil --config series --cycle udds --out "$T/fp" --param 4=99999999

# --- write errors on stdout: a full stdout is a failure (exit 1), not "ok"
if [ -w /dev/full ]; then
  for a in "--json" ""; do
    "$H" bench sim --bench bench_a --cycle udds --duration 2 --out "$T/full" --no-plots $a >/dev/full 2>"$T/err"
    rc=$?
    [ "$rc" -eq 1 ] && grep -q "writing to stdout failed" "$T/err" &&
      ok "bench sim ${a:-report} to a full stdout: exit 1 with a message" ||
      no "bench sim ${a:-report} to a full stdout (rc=$rc, stderr: $(head -c 200 "$T/err"))"
  done
  "$H" hev sim --config electric --cycle udds --out "$T/fullh" --no-plots --json >/dev/full 2>"$T/err"
  rc=$?
  [ "$rc" -eq 1 ] && grep -q "writing to stdout failed" "$T/err" &&
    ok "hev sim --json to a full stdout: exit 1 with a message" ||
    no "hev sim --json to a full stdout (rc=$rc, stderr: $(head -c 200 "$T/err"))"
fi

# --- bench sim memory: independent of the run's length (the speed metrics were 24 B a row)
peak() { /usr/bin/time -f %M "$H" bench sim --bench bench_a --cycle udds --duration "$1" --out "$T/m$1" --no-plots 2>&1 >/dev/null | tail -1; }
if [ -x /usr/bin/time ]; then
  m1=$(peak 600)
  m2=$(peak 1200)
  if python3 -c 'import sys; a, b = int(sys.argv[1]), int(sys.argv[2]); assert b <= 1.10 * a' "$m1" "$m2" 2>/dev/null; then
    ok "bench sim: peak memory of 1,200 s within 10 % of 600 s ($m1 KB, $m2 KB)"
  else
    no "bench sim: peak memory grows with the run ($m1 KB for 600 s, $m2 KB for 1,200 s)"
  fi
else
  no "bench sim memory: /usr/bin/time is missing (package time)"
fi

# --- numbers and files
expect_exit "hev sim: --repeat 0x10 is refused (was 16)" 2 "--repeat needs a number" \
  "$H" hev sim --config electric --cycle udds --repeat 0x10 --out "$T/hx" --no-plots
expect_exit "bench sim: --duration 0x10 is refused" 2 "--duration must be a positive number" \
  "$H" bench sim --bench bench_a --cycle udds --duration 0x10 --out "$T/bx" --no-plots
printf '[vehicle]\nmass_kg = 0x190\n' >"$T/hex.ini"
expect_exit "road: mass_kg = 0x190 is refused (was 400 kg)" 2 "hex.ini:2: " \
  "$H" road --vehicle "$T/hex.ini" --cycle udds
mkfifo "$T/fifo.csv"
expect_exit "cycle: a FIFO is refused at once (was a hang)" 2 "fifo.csv: cannot open: not a regular file" \
  "$H" cycle info "$T/fifo.csv"
: >"$T/empty.ini"
expect_exit "car: an empty .ini is refused (was all defaults)" 2 "empty.ini: no key = value line" \
  "$H" hev sim --config electric --cycle udds --car "$T/empty.ini" --out "$T/he" --no-plots
printf 'time_s,speed_mps\n100,0\n101,1\n' >"$T/t100.csv"
expect_exit "cycle: a cycle starting at t = 100 s is refused (was shifted to 0)" 2 "t100.csv:2: the first sample is at t = 100 s" \
  "$H" cycle info "$T/t100.csv"
