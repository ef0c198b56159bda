#!/bin/sh
# The VCU image's command handler [boards]: every PC command with good and bad lengths, values and
# states, sent to the image in simavr (tests/boards/cmd_acks.c); each reply (ACK status,
# PARAM_VALUE, INFO) must be the one listed (docs/protocol-serial.md: -1 bad length, -2 bad value,
# -3 bad state, -4 unknown, -6 a latched fault: no speed board in simavr). The drive-cycle writes
# (MSG_CYCLE_WRITE, 0x30) break and mend the stored image: a header write is answered 0 only when
# the image is whole, and START in drive-cycle mode with no whole image latches MSG_FAULT_NO_CYCLE
# (0x0100, in the last telemetry's faults beside the jumpers' 0x0008 and the speed link's 0x0004).
# About 3 s.
set -u
. "$(dirname "$0")/lib/common.sh"
B=${HEVLAB_BUILD:-build}
vcu_sim_prog acks tests/boards/cmd_acks.c

# command (id:payload hex), then the reply expected ("-": none); the boot INFO comes first
cat >"$T/script" <<'END'
2f: INFO 1 1 0x01 1 256
2a:04 ACK 2a -2
2a:0400000000 VALUE 4 100
2a:1000000000 ACK 2a -2
24: ACK 24 -2
24:03 ACK 24 -2
24:0300 ACK 24 -2
24:01 ACK 24 0
2a:0100000000 VALUE 1 1
24:00 ACK 24 0
25: ACK 25 -1
25:04 ACK 25 -2
25:02 ACK 25 0
2a:0000000000 VALUE 0 2
25:01 ACK 25 0
28:0000 ACK 28 -1
28:01 ACK 28 -2
28:00 ACK 28 0
26:000000 ACK 26 -2
26:58025802 ACK 26 -2
26:c800e903 ACK 26 -2
26:14005802 ACK 26 -2
26:2c012003 ACK 26 0
2a:0200000000 VALUE 2 300
2a:0300000000 VALUE 3 800
27:00 ACK 27 -2
27:1127 ACK 27 -2
27:1027 ACK 27 0
29:00 ACK 29 -2
29:0500 ACK 29 -2
29:0f00 ACK 29 -2
29:60ea ACK 29 -2
29:3a75 ACK 29 -2
29:0000 ACK 29 0
29:c800 ACK 29 0
2a:0400000000 VALUE 4 200
2b:00 ACK 2b -1
2b:1000000000 ACK 2b -2
2b:0005000000 ACK 2b -2
2b:0d00000000 ACK 2b -2
2b:0da0bb0000 ACK 2b -2
2b:0d10270000 ACK 2b 0
2a:0d00000000 VALUE 13 10000
2b:0ffeffffff ACK 2b -2
2d: ACK 2d 0
2a:0d00000000 VALUE 13 5000
2a:0200000000 VALUE 2 400
2c: ACK 2c 0
2c:00 ACK 2c 0
2e:00 ACK 2e -2
2e:00000000000000 ACK 2e -3
24:02 ACK 24 0
2e:0000e903000000 ACK 2e -2
2e:00000000000008 ACK 2e -2
2e:00000000000000 -
3e:00 ACK 3e -2
3e: ACK 3e -2
31: ACK 31 -4
20: ACK 20 -4
41: -
a1: -
21: -
23: ACK 23 0
22:00 ACK 22 -1
22: ACK 22 -6
24:00 ACK 24 0
29:6400 ACK 29 0
29:0500 ACK 29 -2
2c: ACK 2c 0
2d: ACK 2d 0
2b:0d10270000 ACK 2b 0
22: ACK 22 -6
23: ACK 23 0
30: ACK 30 -1
30:0000 ACK 30 -1
30:0800000102030405060708090a0b0c0d0e0f10 ACK 30 -1
30:800300 ACK 30 -2
30:7f030000 ACK 30 -2
30:7f0300 ACK 30 0
30:08005b ACK 30 0
30:00005a053702fe02a02c ACK 30 -2
30:080000 ACK 30 0
30:00005a053702fe02a02c ACK 30 0
30:00000000 ACK 30 -2
22: ACK 22 -6
30:00005a05 ACK 30 0
2f: INFO 1 1 0x01 1 256
END
{ echo "INFO 1 1 0x01 1 256"; awk '$2 != "-" { $1 = ""; sub(/^ /, ""); print }' "$T/script"; echo "telemetry 1 faults 0x010c"; } >"$T/want"
# shellcheck disable=SC2046
heap=$(printf '%x' $((0x$(avr-nm "$ELF" | awk '$3 == "_end" { print $1 }') & 0xFFFF))) # SRAM: 0x800000 off
timeout 120 "$T/acks" --stack-from "$heap" "$ELF" $(awk '{ print $1 }' "$T/script") >"$T/got" 2>"$T/err"
rc=$?
[ $rc -eq 0 ] && ok "cmd_acks ran the $(wc -l <"$T/script") commands" || no "cmd_acks ran (rc=$rc: $(head -c 300 "$T/err"))"
if cmp -s "$T/want" "$T/got"; then
  ok "every reply is the expected one ($(wc -l <"$T/want") lines)"
else
  no "every reply is the expected one:"
  diff "$T/want" "$T/got" | sed 's/^/    /' | head -20
fi
# the stack of the command paths (among them PARAM_SAVE's 70 B image and CYCLE_WRITE's check), which
# the FIL runs' painted peak does not reach: within [boards]' 65 % of SRAM with the static RAM
static=$((0x$heap - 0x100))
stack=$(sed -n 's/^stack \([0-9]*\) B$/\1/p' "$T/err")
budget=$((2048 * 65 / 100 - static))
[ -n "$stack" ] && [ "$stack" -le "$budget" ] &&
  ok "the commands' deepest stack: $stack B (static $static B: $((static + stack)) B <= 65 % of 2 KB)" ||
  no "the commands' deepest stack: ${stack:-?} B within $budget B ($(head -c 200 "$T/err"))"
