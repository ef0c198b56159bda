/* Unit tests of common/link/canopen*: COB-ids, NMT, SYNC, heartbeat, EMCY, SDO and PDO layouts
 * against the byte layouts of CiA 301. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "common/link/canopen.h"
#include "common/link/canopen_pdo.h"
#include "common/link/canopen_sdo.h"

static void test_cob_ids(void **st)
{
    (void)st;
    assert_int_equal(canopen_cob_tpdo(1, 5), 0x185);
    assert_int_equal(canopen_cob_tpdo(4, 5), 0x485);
    assert_int_equal(canopen_cob_rpdo(2, 0x7F), 0x37F);
    canopen_cob_t c = canopen_cob_classify(0x283);
    assert_int_equal(c.fn, CANOPEN_FN_TPDO);
    assert_int_equal(c.pdo_number, 2);
    assert_int_equal(c.node_id, 3);
    assert_int_equal(canopen_cob_classify(0x080).fn, CANOPEN_FN_SYNC);
    assert_int_equal(canopen_cob_classify(0x081).fn, CANOPEN_FN_EMCY);
    assert_int_equal(canopen_cob_classify(0x000).fn, CANOPEN_FN_NMT);
    assert_int_equal(canopen_cob_classify(0x581).fn, CANOPEN_FN_SDO_TX);
    assert_int_equal(canopen_cob_classify(0x601).fn, CANOPEN_FN_SDO_RX);
    assert_int_equal(canopen_cob_classify(0x77F).fn, CANOPEN_FN_HEARTBEAT);
    assert_int_equal(canopen_cob_classify(0x700).fn, CANOPEN_FN_OTHER); /* node 0 */
    assert_int_equal(canopen_cob_classify(0x7E5).fn, CANOPEN_FN_OTHER); /* LSS */
}

static void test_nmt(void **st)
{
    (void)st;
    canopen_msg_t m;
    assert_int_equal(canopen_nmt_encode(&m, CANOPEN_NMT_START, 0), 0);
    assert_int_equal(m.cob_id, 0x000);
    assert_int_equal(m.dlc, 2);
    assert_int_equal(m.data[0], 0x01);
    assert_int_equal(m.data[1], 0x00);
    canopen_nmt_cmd_t cmd = CANOPEN_NMT_START;
    uint8_t node = 0;
    m.data[0] = 0x02;
    m.data[1] = 3;
    assert_int_equal(canopen_nmt_decode(&m, &cmd, &node), 0);
    assert_int_equal(cmd, CANOPEN_NMT_STOP);
    assert_int_equal(node, 3);
    m.data[0] = 0x03; /* not a command */
    assert_int_equal(canopen_nmt_decode(&m, &cmd, &node), CANOPEN_ERR_VALUE);
    m.data[0] = 0x81;
    m.dlc = 1;
    assert_int_equal(canopen_nmt_decode(&m, &cmd, &node), CANOPEN_ERR_LENGTH);
    assert_int_equal(canopen_nmt_encode(&m, CANOPEN_NMT_START, 128), CANOPEN_ERR_ARG);
}

static void test_heartbeat_and_sync(void **st)
{
    (void)st;
    canopen_msg_t m;
    assert_int_equal(canopen_heartbeat_encode(&m, 2, CANOPEN_NMT_STATE_OPERATIONAL), 0);
    assert_int_equal(m.cob_id, 0x702);
    assert_int_equal(m.dlc, 1);
    assert_int_equal(m.data[0], 0x05);
    uint8_t node = 0;
    canopen_nmt_state_t s = CANOPEN_NMT_STATE_STOPPED;
    m.data[0] = 0x00; /* boot-up */
    assert_int_equal(canopen_heartbeat_decode(&m, &node, &s), 0);
    assert_int_equal(s, CANOPEN_NMT_STATE_BOOT_UP);
    m.data[0] = 0x85; /* node guarding toggle: not a heartbeat */
    assert_int_equal(canopen_heartbeat_decode(&m, &node, &s), CANOPEN_ERR_VALUE);
    m.dlc = 2;
    assert_int_equal(canopen_heartbeat_decode(&m, &node, &s), CANOPEN_ERR_LENGTH);
    assert_int_equal(canopen_sync_encode(&m, 0), 0);
    assert_int_equal(m.cob_id, 0x080);
    assert_int_equal(m.dlc, 0);
    uint8_t ctr = 9;
    assert_int_equal(canopen_sync_decode(&m, &ctr), 0);
    assert_int_equal(ctr, 0);
    assert_int_equal(canopen_sync_encode(&m, 240), 0);
    assert_int_equal(m.dlc, 1);
    assert_int_equal(canopen_sync_decode(&m, &ctr), 0);
    assert_int_equal(ctr, 240);
    m.data[0] = 241;
    assert_int_equal(canopen_sync_decode(&m, &ctr), CANOPEN_ERR_VALUE);
    assert_int_equal(canopen_sync_encode(&m, 241), CANOPEN_ERR_ARG);
}

static void test_emcy(void **st)
{
    (void)st;
    canopen_emcy_t e = {.node_id = 1,
                        .error_code = 0x8130,
                        .error_register = 0x11,
                        .manufacturer = {1, 2, 3, 4, 5}};
    canopen_msg_t m;
    assert_int_equal(canopen_emcy_encode(&m, &e), 0);
    static const uint8_t want[8] = {0x30, 0x81, 0x11, 1, 2, 3, 4, 5};
    assert_int_equal(m.cob_id, 0x081);
    assert_int_equal(m.dlc, 8);
    assert_memory_equal(m.data, want, 8);
    canopen_emcy_t d = {0};
    assert_int_equal(canopen_emcy_decode(&m, &d), 0);
    assert_int_equal(d.error_code, 0x8130);
    assert_int_equal(d.error_register, 0x11);
    m.dlc = 7;
    assert_int_equal(canopen_emcy_decode(&m, &d), CANOPEN_ERR_LENGTH);
}

static void test_sdo_expedited(void **st)
{
    (void)st;
    /* write u16 0x6040 = 0x000F to node 1: 2B 40 60 00 0F 00 00 00 (CiA 301 example) */
    canopen_sdo_t s = {.kind = CANOPEN_SDO_INIT_DOWNLOAD,
                       .index = 0x6040,
                       .sub = 0,
                       .expedited = true,
                       .size_indicated = true,
                       .len = 2,
                       .data = {0x0F, 0x00}};
    canopen_msg_t m;
    assert_int_equal(canopen_sdo_encode(&m, 1, &s), 0);
    static const uint8_t w[8] = {0x2B, 0x40, 0x60, 0x00, 0x0F, 0x00, 0x00, 0x00};
    assert_int_equal(m.cob_id, 0x601);
    assert_memory_equal(m.data, w, 8);
    canopen_sdo_t d = {0};
    assert_int_equal(canopen_sdo_decode(&m, false, &d), 0);
    assert_int_equal(d.kind, CANOPEN_SDO_INIT_DOWNLOAD);
    assert_true(d.expedited);
    assert_int_equal(d.len, 2);
    assert_int_equal(d.index, 0x6040);
    /* u32 write: 0x23; u8 write: 0x2F; upload request 0x40; download response 0x60 */
    s.len = 4;
    assert_int_equal(canopen_sdo_encode(&m, 1, &s), 0);
    assert_int_equal(m.data[0], 0x23);
    s.len = 1;
    assert_int_equal(canopen_sdo_encode(&m, 1, &s), 0);
    assert_int_equal(m.data[0], 0x2F);
    canopen_sdo_t up = {.kind = CANOPEN_SDO_INIT_UPLOAD, .index = 0x1018, .sub = 1};
    assert_int_equal(canopen_sdo_encode(&m, 1, &up), 0);
    assert_int_equal(m.data[0], 0x40);
    canopen_sdo_t resp = {.kind = CANOPEN_SDO_INIT_DOWNLOAD, .from_server = true, .index = 0x6040};
    assert_int_equal(canopen_sdo_encode(&m, 1, &resp), 0);
    assert_int_equal(m.cob_id, 0x581);
    assert_int_equal(m.data[0], 0x60);
    /* upload response u32 expedited: 43 */
    canopen_sdo_t ur = {.kind = CANOPEN_SDO_INIT_UPLOAD,
                        .from_server = true,
                        .index = 0x1000,
                        .expedited = true,
                        .size_indicated = true,
                        .len = 4,
                        .data = {0x92, 0x01, 0x02, 0x00}};
    assert_int_equal(canopen_sdo_encode(&m, 1, &ur), 0);
    assert_int_equal(m.data[0], 0x43);
    assert_int_equal(canopen_sdo_decode(&m, true, &d), 0);
    assert_int_equal(d.kind, CANOPEN_SDO_INIT_UPLOAD);
    assert_int_equal(d.len, 4);
    assert_int_equal(canopen_get_u32(d.data), 0x00020192u);
}

static void test_sdo_segmented_and_abort(void **st)
{
    (void)st;
    canopen_msg_t m;
    canopen_sdo_t s = {.kind = CANOPEN_SDO_INIT_UPLOAD,
                       .from_server = true,
                       .index = 0x1008,
                       .size_indicated = true,
                       .size = 11};
    assert_int_equal(canopen_sdo_encode(&m, 2, &s), 0);
    assert_int_equal(m.data[0], 0x41);
    assert_int_equal(canopen_get_u32(m.data + 4), 11);
    /* last upload segment with 4 bytes, toggle 1: 0001 011 1 = 0x17 */
    canopen_sdo_t seg = {.kind = CANOPEN_SDO_UPLOAD_SEGMENT,
                         .from_server = true,
                         .toggle = true,
                         .last = true,
                         .len = 4,
                         .data = {'a', 'b', 'c', 'd'}};
    assert_int_equal(canopen_sdo_encode(&m, 2, &seg), 0);
    assert_int_equal(m.data[0], 0x17);
    canopen_sdo_t d = {0};
    assert_int_equal(canopen_sdo_decode(&m, true, &d), 0);
    assert_int_equal(d.kind, CANOPEN_SDO_UPLOAD_SEGMENT);
    assert_true(d.toggle);
    assert_true(d.last);
    assert_int_equal(d.len, 4);
    assert_memory_equal(d.data, "abcd", 4);
    /* upload segment request toggle 0: 0x60, toggle 1: 0x70 */
    canopen_sdo_t rq = {.kind = CANOPEN_SDO_UPLOAD_SEGMENT, .toggle = true};
    assert_int_equal(canopen_sdo_encode(&m, 2, &rq), 0);
    assert_int_equal(m.data[0], 0x70);
    /* download segment, 7 bytes, not last, toggle 0: 0x00; response toggle 0: 0x20 */
    canopen_sdo_t ds = {.kind = CANOPEN_SDO_DOWNLOAD_SEGMENT, .len = 7};
    assert_int_equal(canopen_sdo_encode(&m, 2, &ds), 0);
    assert_int_equal(m.data[0], 0x00);
    ds.from_server = true;
    assert_int_equal(canopen_sdo_encode(&m, 2, &ds), 0);
    assert_int_equal(m.data[0], 0x20);
    /* abort: 80 idx sub code */
    canopen_sdo_t ab = {.kind = CANOPEN_SDO_ABORT,
                        .from_server = true,
                        .index = 0x6060,
                        .abort_code = CANOPEN_SDO_ABORT_NO_OBJECT};
    assert_int_equal(canopen_sdo_encode(&m, 2, &ab), 0);
    static const uint8_t w[8] = {0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x02, 0x06};
    assert_memory_equal(m.data, w, 8);
    assert_int_equal(canopen_sdo_decode(&m, true, &d), 0);
    assert_int_equal(d.abort_code, 0x06020000u);
    /* block transfer is refused; a short SDO frame too */
    m.cob_id = 0x602;
    m.data[0] = 0xC0;
    assert_int_equal(canopen_sdo_decode(&m, false, &d), CANOPEN_ERR_VALUE);
    m.dlc = 7;
    assert_int_equal(canopen_sdo_decode(&m, false, &d), CANOPEN_ERR_LENGTH);
    m.dlc = 8;
    assert_int_equal(canopen_sdo_decode(&m, true, &d), CANOPEN_ERR_COB_ID);
}

static void test_pdo(void **st)
{
    (void)st;
    canopen_pdo_entry_t e;
    /* 0x60410010: statusword, 16 bits (CiA 301 mapping example) */
    assert_int_equal(canopen_pdo_entry_unpack(0x60410010u, &e), 0);
    assert_int_equal(e.index, 0x6041);
    assert_int_equal(e.bits, 16);
    assert_int_equal(canopen_pdo_entry_pack(&e), 0x60410010u);
    assert_int_equal(canopen_pdo_entry_unpack(0x60410001u, &e), CANOPEN_ERR_VALUE);
    canopen_pdo_map_t map = {.count = 3,
                             .entry = {{0x6041, 0, 16}, {0x6077, 0, 16}, {0x606C, 0, 32}}};
    assert_int_equal(canopen_pdo_map_bytes(&map), 8);
    uint32_t v[3] = {0x0237, (uint16_t)(int16_t)-500, (uint32_t)(int32_t)-123456};
    canopen_msg_t m = {.cob_id = 0x181};
    assert_int_equal(canopen_pdo_pack(&map, v, &m), 0);
    static const uint8_t w[8] = {0x37, 0x02, 0x0C, 0xFE, 0xC0, 0x1D, 0xFE, 0xFF};
    assert_int_equal(m.dlc, 8);
    assert_memory_equal(m.data, w, 8);
    uint32_t r[3];
    assert_int_equal(canopen_pdo_unpack(&map, &m, r), 0);
    assert_int_equal((int16_t)r[1], -500);
    assert_int_equal((int32_t)r[2], -123456);
    m.dlc = 7;
    assert_int_equal(canopen_pdo_unpack(&map, &m, r), CANOPEN_ERR_LENGTH);
    canopen_pdo_map_t big = {.count = 3,
                             .entry = {{0x606C, 0, 32}, {0x6064, 0, 32}, {0x6041, 0, 8}}};
    assert_int_equal(canopen_pdo_map_bytes(&big), CANOPEN_ERR_VALUE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cob_ids),
        cmocka_unit_test(test_nmt),
        cmocka_unit_test(test_heartbeat_and_sync),
        cmocka_unit_test(test_emcy),
        cmocka_unit_test(test_sdo_expedited),
        cmocka_unit_test(test_sdo_segmented_and_abort),
        cmocka_unit_test(test_pdo),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
