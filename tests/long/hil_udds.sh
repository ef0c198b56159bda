#!/bin/sh
# Long suite of [hil] (make test-long): the CANopen path in lockstep on mem: against bench sim
# on the whole UDDS (1370 s), then the two-process run over the udp: bus for the whole UDDS in
# real time (about 23 minutes) with the python-can observer and the fault cases of hil_udp.sh
# (its completing runs take bench A with [hil] tpdo_timeout_syncs = 10: see that script).
set -u
here=$(dirname "$0")
HIL_DURATION=1369 sh "$here/../cli/hil.sh"
HIL_UDP_DURATION=1369 sh "$here/../cli/hil_udp.sh"
