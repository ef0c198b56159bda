#!/usr/bin/env python3
"""Runs a command on a pseudo-terminal and types keys at it: the key mode of `hevlab bench run
--driver keys` as a person at a terminal would use it.

  pty_keys.py LOG STEP... -- COMMAND ARGS...

STEP is SECONDS:KEYS (wait, then type KEYS; \\x escapes allowed: \\x03 is Ctrl-C). The command
gets the terminal as its controlling terminal, so Ctrl-C is a SIGINT from the line discipline.
Everything the command writes to the terminal goes to LOG. Prints "rc N" (the exit status, or
-SIGNAL) and "terminal restored" or "terminal left in raw mode" (echo and line editing, checked
on the terminal after the command ended). Exit 0, or 2 on a usage error or a 60 s timeout."""
import fcntl
import os
import select
import subprocess
import sys
import termios
import time


def main():
    if "--" not in sys.argv or len(sys.argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    cut = sys.argv.index("--")
    log, steps, cmd = sys.argv[1], sys.argv[2:cut], sys.argv[cut + 1:]
    master, slave = os.openpty()
    before = termios.tcgetattr(slave)

    def own_terminal():
        os.setsid()
        fcntl.ioctl(0, termios.TIOCSCTTY, 0)

    p = subprocess.Popen(cmd, stdin=slave, stdout=subprocess.DEVNULL, stderr=slave,
                         preexec_fn=own_terminal)
    out = bytearray()
    deadline = time.monotonic() + 60

    def pump(until):
        while time.monotonic() < until:
            r, _, _ = select.select([master], [], [], 0.02)
            if r:
                try:
                    out.extend(os.read(master, 4096))
                except OSError:
                    return
            if p.poll() is not None and not r:
                return

    for s in steps:
        delay, keys = s.split(":", 1)
        pump(time.monotonic() + float(delay))
        if p.poll() is not None:
            break
        os.write(master, keys.encode().decode("unicode_escape").encode("latin-1"))
    while p.poll() is None and time.monotonic() < deadline:
        pump(time.monotonic() + 0.1)
    if p.poll() is None:
        p.kill()
        print("timeout")
        return 2
    pump(time.monotonic() + 0.1)
    after = termios.tcgetattr(slave)
    with open(log, "wb") as f:
        f.write(out)
    print("rc", p.returncode)
    lflag = termios.ICANON | termios.ECHO
    same = (after[3] & lflag) == (before[3] & lflag) == lflag
    print("terminal restored" if same else "terminal left in raw mode")
    return 0


if __name__ == "__main__":
    sys.exit(main())
