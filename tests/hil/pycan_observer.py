#!/usr/bin/python3
"""python-can observer of tests/cli/hil_udp.sh: an independent node on the udp_multicast bus of a
`hevlab bench run` and a `hevlab drives sim` (two processes), written against python-can only.

  pycan_observer.py GROUP SECONDS [--inject KIND AT_S] [--until-idle S]
Watches the bus for SECONDS (or until no SYNC came for --until-idle S after the first one),
prints one JSON object: SYNC count, period mean/min/max and percentiles from its own receive
times, frames per COB-id, EMCYs seen, and what it injected. KIND:
  nmt-stop    NMT stop of node 1 (000#0201), as `cansend` would
  emcy        an EMCY from node 2 (082#1000010000000000: generic error)
  short-pdo   RPDO1 of node 1 with 3 bytes (201#0F0000): the drive answers EMCY 0x8210
  garbage     10 datagrams that are not python-can frames (counted and dropped by hevlab)
'ready' goes to stderr once the bus is open.
"""
import json
import socket
import sys
import time

import can
from can.interfaces.udp_multicast import UdpMulticastBus

PORT = 43113


def percentile(v, p):
    if not v:
        return 0.0
    v = sorted(v)
    return v[min(len(v) - 1, int(p / 100.0 * (len(v) - 1) + 0.5))]


def inject(bus, group, kind):
    if kind == "nmt-stop":
        bus.send(can.Message(arbitration_id=0x000, is_extended_id=False, data=[0x02, 0x01]))
    elif kind == "emcy":
        bus.send(can.Message(arbitration_id=0x082, is_extended_id=False,
                             data=[0x00, 0x10, 0x01, 0, 0, 0, 0, 0]))
    elif kind == "short-pdo":
        bus.send(can.Message(arbitration_id=0x201, is_extended_id=False, data=[0x0F, 0x00, 0x00]))
    elif kind == "garbage":
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
        for i in range(10):
            s.sendto(bytes([0xC1, i, 0xFF, 0x00]) * (i + 1), (group, PORT))
    else:
        raise SystemExit("unknown injection " + kind)


def main():
    a = sys.argv[1:]
    group, seconds = a[0], float(a[1])
    kind, at = None, None
    idle = None
    if "--inject" in a:
        i = a.index("--inject")
        kind, at = a[i + 1], float(a[i + 2])
    if "--until-idle" in a:
        idle = float(a[a.index("--until-idle") + 1])
    bus = UdpMulticastBus(channel=group, port=PORT, hop_limit=0)
    print("ready", file=sys.stderr, flush=True)
    t0 = time.monotonic()
    syncs = []
    counts = {}
    emcys = []
    injected = None
    first_sync = None
    try:
        while True:
            now = time.monotonic()
            if now - t0 > seconds:
                break
            if idle is not None and syncs and now - syncs[-1] > idle:
                break
            if kind and injected is None and first_sync is not None and now - first_sync >= at:
                inject(bus, group, kind)
                injected = now - first_sync
            msg = bus.recv(0.05)
            if msg is None or msg.is_error_frame:
                continue
            t = time.monotonic()
            cid = msg.arbitration_id
            counts["%03X" % cid] = counts.get("%03X" % cid, 0) + 1
            if cid == 0x080 and not msg.is_extended_id:
                if first_sync is None:
                    first_sync = t
                syncs.append(t)
            elif 0x081 <= cid <= 0x0FF and len(msg.data) == 8:
                code = msg.data[0] | (msg.data[1] << 8)
                emcys.append({"node": cid - 0x80, "code": "0x%04X" % code,
                              "t_s": t - (first_sync or t)})
    finally:
        bus.shutdown()
    d = [(b - a) * 1e3 for a, b in zip(syncs, syncs[1:])]
    out = {"syncs": len(syncs), "period_ms_mean": sum(d) / len(d) if d else 0.0,
           "period_ms_min": min(d) if d else 0.0, "period_ms_max": max(d) if d else 0.0,
           "period_ms_p1": percentile(d, 1), "period_ms_p99": percentile(d, 99),
           "counts": counts, "emcys": emcys, "injected": kind, "injected_at_s": injected,
           "last_sync_s": (syncs[-1] - syncs[0]) if syncs else 0.0}
    print(json.dumps(out))


if __name__ == "__main__":
    main()
