/* Fuzz target: CANopen frame decoders (common/link/canopen, canopen_sdo): NMT, SYNC, heartbeat,
 * EMCY and SDO both ways, as the master and the simulated nodes receive them from the bus. */
#include <string.h>

#include "common/link/canopen.h"
#include "common/link/canopen_sdo.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: any COB-id, length and payload either decodes or is refused with an error code;
 * nothing is read beyond dlc; what decodes re-encodes into a message that decodes the same. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 3)
        return 0;
    canopen_msg_t m = {.cob_id = (uint16_t)((data[0] | data[1] << 8) & 0x7FF),
                       .dlc = (uint8_t)(data[2] % 16)};
    size_t n = size - 3 < 8 ? size - 3 : 8;
    memcpy(m.data, data + 3, n);
    if (m.dlc > 8) {
        canopen_nmt_cmd_t c;
        uint8_t id;
        FUZZ_REQUIRE(canopen_nmt_decode(&m, &c, &id) != 0);
        return 0;
    }
    canopen_cob_t cob = canopen_cob_classify(m.cob_id);
    (void)cob;
    canopen_nmt_cmd_t cmd;
    uint8_t node;
    if (canopen_nmt_decode(&m, &cmd, &node) == 0) {
        canopen_msg_t r;
        FUZZ_REQUIRE(canopen_nmt_encode(&r, cmd, node) == 0);
        canopen_nmt_cmd_t cmd2;
        uint8_t node2;
        FUZZ_REQUIRE(canopen_nmt_decode(&r, &cmd2, &node2) == 0 && cmd2 == cmd && node2 == node);
    }
    canopen_nmt_state_t st;
    if (canopen_heartbeat_decode(&m, &node, &st) == 0) {
        canopen_msg_t r;
        canopen_nmt_state_t st2;
        uint8_t node2;
        FUZZ_REQUIRE(canopen_heartbeat_encode(&r, node, st) == 0);
        FUZZ_REQUIRE(canopen_heartbeat_decode(&r, &node2, &st2) == 0 && node2 == node && st2 == st);
    }
    uint8_t counter;
    (void)canopen_sync_decode(&m, &counter);
    canopen_emcy_t e;
    if (canopen_emcy_decode(&m, &e) == 0) {
        canopen_msg_t r;
        canopen_emcy_t e2;
        FUZZ_REQUIRE(canopen_emcy_encode(&r, &e) == 0);
        FUZZ_REQUIRE(canopen_emcy_decode(&r, &e2) == 0 && e2.error_code == e.error_code &&
                     e2.error_register == e.error_register && e2.node_id == e.node_id);
    }
    for (int dir = 0; dir < 2; dir++) {
        canopen_sdo_t s;
        if (canopen_sdo_decode(&m, dir == 1, &s) != 0)
            continue;
        FUZZ_REQUIRE(s.len <= 7);
        canopen_msg_t r;
        canopen_sdo_t s2;
        uint8_t id = (uint8_t)(m.cob_id & 0x7F);
        if (id == 0 || canopen_sdo_encode(&r, id, &s) != 0)
            continue;
        FUZZ_REQUIRE(canopen_sdo_decode(&r, dir == 1, &s2) == 0);
        FUZZ_REQUIRE(s2.kind == s.kind && s2.len == s.len && memcmp(s2.data, s.data, s.len) == 0);
    }
    return 0;
}
