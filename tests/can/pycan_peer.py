#!/usr/bin/python3
"""python-can peer of tests/cli/can_bus.sh: an independent node on a udp_multicast bus.

  pycan_peer.py send GROUP FRAME...        send frames (cansend syntax) in order
  pycan_peer.py recv GROUP N TIMEOUT_S     print N received frames in candump text, one a line
  pycan_peer.py flood GROUP                send 0F0#<counter> every 10 ms until killed
  pycan_peer.py raw GROUP HEX|@SIZE...     send raw datagrams (hex bytes, or @N: N bytes of 0xAA)
  pycan_peer.py fd GROUP                   send one CAN FD frame (hevlab drops it as unsupported)
The cansend syntax is parsed here on its own (not with hevlab's parser). 'ready' goes to stderr
once the bus is open. Exit 1 when fewer than N frames arrive.
"""
import socket
import sys
import time

import can
from can.interfaces.udp_multicast import UdpMulticastBus
from can.interfaces.udp_multicast.utils import pack_message

PORT = 43113


def group_of(name):
    return {"ipv4": UdpMulticastBus.DEFAULT_GROUP_IPv4,
            "ipv6": UdpMulticastBus.DEFAULT_GROUP_IPv6}.get(name, name)


def parse(text):
    ident, sep, data = text.partition("#")
    if not sep or len(ident) not in (3, 8):
        raise ValueError("bad frame " + text)
    value = int(ident, 16)
    ext = len(ident) == 8
    err = ext and bool(value & 0x20000000)
    if err:
        value &= 0x1FFFFFFF
        ext = False
    if data[:1] in ("R", "r"):
        return can.Message(arbitration_id=value, is_extended_id=ext, is_remote_frame=True,
                           dlc=int(data[1:] or "0"))
    return can.Message(arbitration_id=value, is_extended_id=ext, is_error_frame=err,
                       data=bytes.fromhex(data.replace(".", "")))


def fmt(m):
    if m.is_error_frame:
        head = "%08X#" % (m.arbitration_id | 0x20000000)
    elif m.is_extended_id:
        head = "%08X#" % m.arbitration_id
    else:
        head = "%03X#" % m.arbitration_id
    if m.is_remote_frame:
        return head + "R" + (str(m.dlc) if m.dlc else "")
    return head + bytes(m.data).hex().upper()


def open_bus(group, fd=False):
    bus = can.Bus(interface="udp_multicast", channel=group_of(group), hop_limit=0, fd=fd)
    print("ready", file=sys.stderr, flush=True)
    return bus


def main(argv):
    mode, group = argv[1], argv[2]
    if mode == "send":
        bus = open_bus(group)
        for text in argv[3:]:
            bus.send(parse(text))
        bus.shutdown()
        return 0
    if mode == "recv":
        want, timeout_s = int(argv[3]), float(argv[4])
        bus = open_bus(group)
        end = time.monotonic() + timeout_s
        got = 0
        while got < want and time.monotonic() < end:
            m = bus.recv(max(0.01, end - time.monotonic()))
            if m is not None:
                print(fmt(m), flush=True)
                got += 1
        bus.shutdown()
        return 0 if got == want else 1
    if mode == "flood":
        bus = open_bus(group)
        n = 0
        while True:
            bus.send(can.Message(arbitration_id=0x0F0, is_extended_id=False,
                                 data=n.to_bytes(4, "little")))
            n += 1
            time.sleep(0.01)
    if mode == "fd":
        bus = open_bus(group, fd=True)
        bus.send(can.Message(arbitration_id=0x123, is_extended_id=False, is_fd=True,
                             data=bytes(range(12))))
        bus.shutdown()
        return 0
    if mode == "raw":
        g = group_of(group)
        fam = socket.AF_INET6 if ":" in g else socket.AF_INET
        s = socket.socket(fam, socket.SOCK_DGRAM)
        if fam == socket.AF_INET:
            s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
        for item in argv[3:]:
            payload = b"\xaa" * int(item[1:]) if item.startswith("@") else bytes.fromhex(item)
            s.sendto(payload, (g, PORT))
        return 0
    print("pycan_peer: unknown mode " + mode, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
