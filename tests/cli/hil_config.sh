#!/bin/sh
# CLI suite of [hil] item 1: node ids, PDO maps and scaling from the bench file's [canopen*]
# sections, and a node's EDS/DCF read for its dictionary. Lockstep on mem: (bench run
# --drives sim: the master and the simulated nodes from the same file) with the nodes moved to
# ids 5, 6, 7, the master's heartbeat to 100, PDOs remapped and five on COB-ids of their own
# gives the same trace as the default ids (the capture shows the new COB-ids); an EDS and a DCF
# named; refused files name FILE:LINE and the key; python3's configparser reads the shipped EDS
# files as an independent INI reader. About 10 s.
set -u
. "$(dirname "$0")/lib/common.sh"
DATA=$(dirname "$0")/../../data
DUR=${HIL_CONFIG_DURATION:-60}
BENCH="$DATA/vehicles/bench_a.ini"

run() { # run NAME BENCHFILE [OPTION...]: a lockstep bench run into $T/NAME
  n=$1 b=$2
  shift 2
  "$H" bench run --bus "mem:cfg$n" --drives sim --bench "$b" --cycle udds --duration "$DUR" \
    --out "$T/$n" --no-plots "$@" >"$T/$n.out" 2>"$T/$n.err"
}

run base "$BENCH" || { no "bench run with the default ids"; head -3 "$T/base.err"; }

# ids 5, 6, 7, master 100, PDOs remapped (the same objects in other places and orders), five
# PDOs on COB-ids of their own (the rest on the predefined set of the new ids)
cp "$BENCH" "$T/moved.ini"
cat >>"$T/moved.ini" <<'EOF'

[canopen]
master_id = 100

[canopen.dm]
node_id = 5
; velocity actual first; the mode moved from RPDO2 to RPDO3 with the torque limits
tpdo1 = 0x606C 0x6041 0x6077
rpdo2 = 0x2100, 0x60B2
rpdo3 = 0x60E0 0x60E1 0x6060
tpdo1_cob = 0x1F0
rpdo1_cob = 0x6A0

[canopen.dyno]
node_id = 6
; a raw mapping value (index, sub, bits) as 0x1A01:01 holds it
tpdo2 = 0x60640020 0x6061 0x603F
tpdo2_cob = 0x3F1
rpdo2_cob = 1266

[canopen.source]
node_id = 0x07
tpdo1 = 0x2004 0x2000 0x2001
tpdo2_cob = 0x2F3
EOF
if run moved "$T/moved.ini" --capture "$T/moved.log"; then
  ok "bench run with nodes 5, 6, 7, master 100 and remapped PDOs runs ${DUR} s of UDDS"
else
  no "bench run with nodes 5, 6, 7 and remapped PDOs"; head -3 "$T/moved.err"
fi
# the same values travel, only elsewhere: the trace's rows are the same to the last digit
python3 - "$T/base" "$T/moved" <<'PY' && ok "moved ids and remapped PDOs: the same trace rows and energies as the default ids" || no "moved ids and remapped PDOs: the same trace and energies"
import json, sys
a, b = (open(d + "/trace.csv").read().splitlines()[1:] for d in sys.argv[1:3])
assert len(a) == len(b) and len(a) > 100 * 50, (len(a), len(b))
diff = [i for i, (x, y) in enumerate(zip(a, b)) if x != y]
assert not diff, "rows differ from row %d: %s / %s" % (diff[0], a[diff[0]], b[diff[0]])
sa, sb = (json.load(open(d + "/summary.json")) for d in sys.argv[1:3])
assert sa["energy_wh"] == sb["energy_wh"], (sa["energy_wh"], sb["energy_wh"])
h = sb["hil"]
assert h["tpdo_missed_dm"] == 0 and h["tpdo_missed_dyno"] == 0 and h["tpdo_missed_source"] == 0, h
assert not h["tripped"], h
PY
# the capture (candump -L) shows the PDOs on the COB-ids the file gave and none on the ones they
# replaced: DM TPDO1 0x185 -> 0x1F0, RPDO1 0x205 -> 0x6A0; dyno TPDO2 0x286 -> 0x3F1, RPDO2
# 0x306 -> 0x4F2 (1266); source TPDO2 0x287 -> 0x2F3
python3 - "$T/moved.log" <<'PY' && ok "moved COB-ids: each PDO on the bench file's COB-id (capture), none on the predefined one it replaced" || no "moved COB-ids on the bus"
import collections, sys
n = collections.Counter(l.split()[2].split("#")[0] for l in open(sys.argv[1]) if "#" in l)
syncs = n["080"]
assert syncs > 1000, n.most_common(12)
for new, old in (("1F0", "185"), ("6A0", "205"), ("3F1", "286"), ("4F2", "306"), ("2F3", "287")):
    assert n[new] >= syncs - 5 and n[old] == 0, (new, n[new], old, n[old], syncs)
assert n["186"] >= syncs - 5 and n["385"] > 0, n.most_common(12)  # the predefined ones kept
PY

# no nodes on the bus: the master waited for the moved ids
expect_exit "no drives: the boot-up timeout names nodes 5, 6, 7" 1 \
  "from DM drive (node 5).*dyno drive (node 6).*DC source (node 7)" \
  "$H" bench run --bus mem:cfgmiss --bench "$T/moved.ini" --cycle udds --duration 1 \
  --out "$T/miss" --boot-timeout-ms 50

# drives sim and bench run as two processes on udp: (a private network namespace, as root, as
# tests/cli/hil_udp.sh does) read the same moved ids and maps from the file: 10 s of UDDS in
# real time, energies within 0.5 % of the lockstep run of the same file
{ cat "$T/moved.ini"; printf '\n[hil]\ntpdo_timeout_syncs = 5\n'; } >"$T/moved_rt.ini"
"$H" bench run --bus mem:cfg10 --drives sim --bench "$T/moved_rt.ini" --cycle udds --duration 10 \
  --out "$T/lock10" --no-plots >/dev/null 2>"$T/lock10.err" || no "lockstep 10 s of the moved ids"
if [ "$(id -u)" != 0 ] || ! command -v unshare >/dev/null 2>&1 || ! command -v ip >/dev/null 2>&1; then
  no "two processes on udp: needs root, unshare and ip for a private network namespace (make deps)"
else
  rt10_run() {
    unshare -n sh -c '
      ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo || exit 3
      "$1" drives sim --bus udp:239.74.163.3 --bench "$2" >"$3/drives10.log" 2>&1 &
      dp=$!
      sleep 0.3
      "$1" bench run --bus udp:239.74.163.3 --bench "$2" --cycle udds --duration 10 \
        --out "$3/rt10" --no-plots >"$3/rt10.out" 2>"$3/rt10.err"
      rc=$?
      kill -INT $dp; wait $dp
      exit $rc' sh "$H" "$T/moved_rt.ini" "$T"
    rc=$?
    cp "$T/rt10.err" "$T/last.err"
    python3 - "$T/lock10" "$T/rt10" <<'PY' && [ $rc -eq 0 ] && return 0
import json, sys
sa, sb = (json.load(open(d + "/summary.json")) for d in sys.argv[1:3])
h = sb["hil"]
assert not h["tripped"] and h["syncs"] >= 1000, h
for k in ("consumed", "recovered"):
    x, y = sa["energy_wh"][k], sb["energy_wh"][k]
    assert abs(y - x) <= 5e-3 * abs(x) + 0.01, (k, x, y)
PY
    why="rc=$rc: $(head -c 300 "$T/rt10.err")"
    stalled "$T/rt10.err" && return 2
    return 1
  }
  attempts rt10_run "drives sim + bench run on udp: with nodes 5, 6, 7 from the same file: 10 s, energies as in lockstep"
fi

# an EDS for the DM (its dictionary checks the maps; its 0x2101/0x2102 are the scaling) and a
# DCF for the dyno (its NodeID 6 and its ParameterValue of 0x6076 are used)
cp "$BENCH" "$T/eds.ini"
cp "$DATA/eds/hevlab_pmsm_drive.eds" "$T/dm.eds"
awk '{print} /^ParameterName=Motor rated torque$/ {print "ParameterValue=120000"}' \
  "$DATA/eds/hevlab_dyno_drive.eds" >"$T/dyno.dcf"
printf '[DeviceComissioning]\nNodeID=6\nBaudrate=500\nNodeName=dyno\n' >>"$T/dyno.dcf"
cat >>"$T/eds.ini" <<'EOF'

[canopen.dm]
eds = dm.eds

[canopen.dyno]
dcf = dyno.dcf
EOF
if run eds "$T/eds.ini"; then
  ok "bench run with the DM's EDS and the dyno's DCF (node id 6 from it)"
else
  no "bench run with an EDS and a DCF"; head -3 "$T/eds.err"
fi
# the scaling differs from the defaults (rated torque 120 N m for the dyno from the DCF, the
# velocity unit 10472 micro-rad/s of the EDS on both sides): energies within 0.1 %
python3 - "$T/base" "$T/eds" <<'PY' && ok "EDS/DCF scaling: energies within 0.1 % of the default run" || no "EDS/DCF scaling: energies within 0.1 %"
import json, sys
sa, sb = (json.load(open(d + "/summary.json")) for d in sys.argv[1:3])
for k in ("consumed", "recovered"):
    x, y = sa["energy_wh"][k], sb["energy_wh"][k]
    assert abs(y - x) <= 1e-3 * abs(x), (k, x, y)
assert not sb["hil"]["tripped"], sb["hil"]
PY

# a node whose device type is not its EDS's: the master refuses it at start-up
sed 's/^DefaultValue=0x00020192$/DefaultValue=0x00040192/' "$T/dm.eds" >"$T/dm_other.eds"
sed 's/^eds = dm.eds$/eds = dm_other.eds/' "$T/eds.ini" >"$T/other.ini"
expect_exit "device type 0x1000 not the EDS's: refused at start-up" 1 \
  "node 1: device type 0x1000 = 0x00020192, but .*dm_other.eds says 0x00040192" \
  "$H" bench run --bus mem:cfgtype --drives sim --bench "$T/other.ini" --cycle udds \
  --duration 1 --out "$T/other"

# bad sections: FILE:LINE, the section and key, exit 2; drives sim reads the same sections
L=$(($(wc -l <"$BENCH") + 2))
bad() { # bad NAME PATTERN TEXT...: bench run and drives sim refuse the file
  what=$1; pat=$2; shift 2
  cp "$BENCH" "$T/bad.ini"; printf '\n' >>"$T/bad.ini"; printf "$@" >>"$T/bad.ini"
  expect_exit "bench run: $what" 2 "$pat" "$H" bench run --bus mem:bad --drives sim \
    --bench "$T/bad.ini" --cycle udds --duration 1 --out "$T/bad"
  expect_exit "drives sim: $what" 2 "$pat" "$H" drives sim --bus mem:bad --bench "$T/bad.ini"
}
bad "node id out of range" "bad.ini:$((L + 1)): \[canopen.dm\] node_id must be a node id 1 to 127, not '0'" \
  '[canopen.dm]\nnode_id = 0\n'
bad "two nodes on one id" "bad.ini:$((L + 1)): \[canopen.dyno\] node_id 1 is also \[canopen.dm\]'s" \
  '[canopen.dyno]\nnode_id = 1\n'
bad "an object that is not PDO-mappable" \
  "bad.ini:$((L + 2)): \[canopen.dm\] tpdo2: .*hevlab_pmsm_drive.eds: object 0x6076 is not PDO-mappable" \
  '[canopen.dm]\neds = hevlab_pmsm_drive.eds\ntpdo2 = 0x6064 0x6076\n'
bad "a read-only object in an RPDO" \
  "bad.ini:$((L + 1)): \[canopen.dyno\] rpdo2: hevlab's simulated node: object 0x6041 is not writable" \
  '[canopen.dyno]\nrpdo2 = 0x6041\n'
bad "a mapping of the wrong size" "object 0x6071 has 16 bits, not 32" \
  '[canopen.dm]\nrpdo1 = 0x6040 0x60710020 0x60FF\n'
printf '[1000]\nParameterName=x\nAccessType=read\n' >"$T/broken.eds"
bad "a malformed EDS" "bad.ini: \[canopen.dm\] .*broken.eds:3: \[1000\] AccessType = 'read' is not ro" \
  '[canopen.dm]\neds = %s\n' "$T/broken.eds"

# an independent INI reader: python3's configparser (strict: no duplicate section or key) reads
# the shipped EDS files; PDO-mappable objects and SupportedObjects as hevlab's reader has them
python3 - "$DATA/eds" <<'PY' && ok "configparser reads data/eds/*.eds: object lists and PDO mapping agree" || no "configparser reads data/eds/*.eds"
import configparser, glob, sys
files = sorted(glob.glob(sys.argv[1] + "/*.eds"))
assert len(files) == 3, files
for f in files:
    c = configparser.ConfigParser(strict=True, interpolation=None)
    c.optionxform = str
    c.read(f)
    for lst in ("MandatoryObjects", "OptionalObjects", "ManufacturerObjects"):
        n = int(c[lst]["SupportedObjects"])
        idx = [int(c[lst][str(i)], 0) for i in range(1, n + 1)]
        for i in idx:
            assert "%04X" % i in c, (f, i)
    objs = [s for s in c.sections() if len(s) == 4 or "sub" in s]
    for s in objs:
        o = c[s]
        if o.get("ObjectType", "0x7").lower() == "0x9":
            subs = [t for t in objs if t.startswith(s + "sub")]
            assert int(o["SubNumber"]) == len(subs), (f, s)
            continue
        assert o["AccessType"] in ("ro", "rw", "wo", "const"), (f, s)
        assert o["PDOMapping"] in ("0", "1"), (f, s)
    if "pmsm" in f or "dyno" in f:
        assert c["6071"]["PDOMapping"] == "1" and c["6071"]["DataType"] == "0x0003"
        assert c["6076"]["PDOMapping"] == "0"
        assert int(c["1000"]["DefaultValue"], 0) == 0x00020192
PY
