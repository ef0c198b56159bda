#!/usr/bin/env python3
"""The include rule of docs/architecture.md, checked: which folder may include what.

Prints one line per violation (file:line: what) and exits 1 if there is any; 0 and a count
otherwise. Run by `make include-check` and by tests/cli/foundation.sh.
"""
import os
import re
import sys

STD_CORE = {'stdint.h', 'stdbool.h', 'stddef.h', 'math.h', 'string.h'}
# folder -> (root-relative quoted prefixes allowed, angle headers allowed: a set, or None for any)
RULES = {
    'common':   (('common/',), STD_CORE),
    'boards':   (('boards/', 'common/'), None),   # avr-libc lives here, and only here
    # the firmware reaches avr-libc only through the board seams (boards/hal_irq.h, hal_flash.h, ...)
    'firmware': (('firmware/', 'boards/', 'common/'), STD_CORE),
    'sim':      (('sim/', 'common/'), None),
    'host':     (('host/', 'sim/', 'common/'), None),
}
# exact files a subfolder may include beyond its folder's prefixes: the FIL harness (sim/avr/)
# takes the Uno's pin numbers and analog scaling from the one pure header the firmware uses too
# (no avr-libc in it), and nothing else of boards/
EXTRA = {
    'sim/avr/': ('boards/uno/pins.h',),
}
# angle headers each folder must never include, even where "any" is allowed
NEVER = {
    'sim': re.compile(r'^(avr/|util/)'),
    'host': re.compile(r'^(avr/|util/)'),
}
# build tools that run on the host while building the firmware (they print generated sources)
HOST_TOOLS = ('firmware/tools/',)
INC = re.compile(r'^\s*#\s*include\s+([<"])([^>"]+)[>"]')


def check(root):
    bad = 0
    n = 0
    for top, (quoted, angle) in RULES.items():
        for dp, _, fs in os.walk(os.path.join(root, top)):
            for f in sorted(fs):
                if not f.endswith(('.c', '.h')):
                    continue
                p = os.path.join(dp, f)
                rel = os.path.relpath(p, root)
                for ln, line in enumerate(open(p, encoding='utf-8', errors='replace'), 1):
                    m = INC.match(line)
                    if not m:
                        continue
                    n += 1
                    kind, name = m.groups()
                    extra = [x for d, files in EXTRA.items() if rel.startswith(d) for x in files]
                    if kind == '"':
                        if not name.startswith(quoted) and name not in extra:
                            print(f'{rel}:{ln}: "{name}": {top}/ may include only {", ".join(quoted)}')
                            bad += 1
                        elif not os.path.exists(os.path.join(root, name)):
                            print(f'{rel}:{ln}: "{name}": no such file (includes are root-relative)')
                            bad += 1
                    else:
                        if angle is not None and name not in angle and not rel.startswith(HOST_TOOLS):
                            print(f'{rel}:{ln}: <{name}>: {top}/ may include only <{">, <".join(sorted(angle))}>')
                            bad += 1
                        never = NEVER.get(top)
                        if never and never.match(name):
                            print(f'{rel}:{ln}: <{name}>: avr-libc only in boards/')
                            bad += 1
    for files in EXTRA.values():  # what another folder may include must itself stay pure
        for rel in files:
            for ln, line in enumerate(open(os.path.join(root, rel), encoding='utf-8', errors='replace'), 1):
                m = INC.match(line)
                if m and (m.group(1) == '"' or m.group(2) not in STD_CORE):
                    print(f'{rel}:{ln}: {m.group(2)}: {rel} is included from outside boards/: only <{">, <".join(sorted(STD_CORE))}>')
                    bad += 1
    return n, bad


if __name__ == '__main__':
    n, bad = check(sys.argv[1] if len(sys.argv) > 1 else '.')
    if bad:
        print(f'include rule: {bad} violation(s) in {n} includes')
        sys.exit(1)
    print(f'include rule: {n} includes, all allowed')
