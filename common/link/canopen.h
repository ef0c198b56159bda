/* CANopen (CiA 301) frame layouts: COB-ids, NMT, SYNC, heartbeat/boot-up and EMCY. */
#ifndef CANOPEN_H
#define CANOPEN_H

#include <stdbool.h>
#include <stdint.h>

/* One CANopen message as the codecs see it: an 11-bit COB-id, a length and up to 8 bytes.
 * (The host's CAN layer carries it in its own frame type; common/ knows no bus.) */
typedef struct {
    uint16_t cob_id;
    uint8_t dlc;
    uint8_t data[8];
} canopen_msg_t;

/* Codec results: 0 = OK, negative = what is wrong with the message (the caller names where). */
typedef enum {
    CANOPEN_OK = 0,
    CANOPEN_ERR_LENGTH = -1, /* the data length is not the one the service defines */
    CANOPEN_ERR_COB_ID = -2, /* the COB-id is not of this service */
    CANOPEN_ERR_VALUE = -3,  /* a field holds a value the standard does not define */
    CANOPEN_ERR_ARG = -4,    /* bad argument (node id outside 1..127, NULL) */
} canopen_err_t;

/* Node ids: 1..127 (CiA 301 7.2.1); 0 addresses all nodes in an NMT command. */
#define CANOPEN_NODE_ID_MAX 127u

/* Function codes of the pre-defined connection set (CiA 301 7.3.3): COB-id = base + node id. */
#define CANOPEN_COB_NMT 0x000u
#define CANOPEN_COB_SYNC 0x080u
#define CANOPEN_COB_EMCY 0x080u      /* + node id (1..127) */
#define CANOPEN_COB_TPDO1 0x180u     /* + node id; TPDO2..4 at 0x280, 0x380, 0x480 */
#define CANOPEN_COB_RPDO1 0x200u     /* + node id; RPDO2..4 at 0x300, 0x400, 0x500 */
#define CANOPEN_COB_SDO_TX 0x580u    /* + node id: server -> client */
#define CANOPEN_COB_SDO_RX 0x600u    /* + node id: client -> server */
#define CANOPEN_COB_HEARTBEAT 0x700u /* + node id: heartbeat, node guarding, boot-up */

/* TPDO n (1..4) / RPDO n (1..4) default COB-id of a node. */
uint16_t canopen_cob_tpdo(uint8_t n, uint8_t node_id);
uint16_t canopen_cob_rpdo(uint8_t n, uint8_t node_id);

/* What a COB-id of the pre-defined connection set is, and for which node. */
typedef enum {
    CANOPEN_FN_NMT = 0,
    CANOPEN_FN_SYNC,
    CANOPEN_FN_EMCY,
    CANOPEN_FN_TPDO, /* pdo_number 1..4 */
    CANOPEN_FN_RPDO,
    CANOPEN_FN_SDO_TX,
    CANOPEN_FN_SDO_RX,
    CANOPEN_FN_HEARTBEAT,
    CANOPEN_FN_OTHER,
} canopen_fn_t;

typedef struct {
    canopen_fn_t fn;
    uint8_t node_id;    /* 0 for NMT and SYNC */
    uint8_t pdo_number; /* 1..4 for PDOs */
} canopen_cob_t;

canopen_cob_t canopen_cob_classify(uint16_t cob_id);

/* NMT (CiA 301 7.2.8.3.1): COB-id 0, 2 bytes: command specifier, node id (0 = all). */
typedef enum {
    CANOPEN_NMT_START = 0x01, /* to operational */
    CANOPEN_NMT_STOP = 0x02,  /* to stopped */
    CANOPEN_NMT_PRE_OPERATIONAL = 0x80,
    CANOPEN_NMT_RESET_NODE = 0x81,
    CANOPEN_NMT_RESET_COMMUNICATION = 0x82,
} canopen_nmt_cmd_t;

int canopen_nmt_encode(canopen_msg_t *m, canopen_nmt_cmd_t cmd, uint8_t node_id);
int canopen_nmt_decode(const canopen_msg_t *m, canopen_nmt_cmd_t *cmd, uint8_t *node_id);

/* NMT states as a heartbeat reports them (CiA 301 7.2.8.3.2.1); 0x00 is the boot-up message. */
typedef enum {
    CANOPEN_NMT_STATE_BOOT_UP = 0x00,
    CANOPEN_NMT_STATE_STOPPED = 0x04,
    CANOPEN_NMT_STATE_OPERATIONAL = 0x05,
    CANOPEN_NMT_STATE_PRE_OPERATIONAL = 0x7F,
} canopen_nmt_state_t;

/* Heartbeat / boot-up: COB-id 0x700 + node, 1 byte: the state (bit 7, the guarding toggle, is 0
 * for a heartbeat and rejected here). */
int canopen_heartbeat_encode(canopen_msg_t *m, uint8_t node_id, canopen_nmt_state_t state);
int canopen_heartbeat_decode(const canopen_msg_t *m, uint8_t *node_id, canopen_nmt_state_t *state);

/* SYNC: COB-id 0x080, no data, or 1 byte: the counter 1..240 (CiA 301 7.2.5; 0x1019 overflow). */
#define CANOPEN_SYNC_COUNTER_MAX 240u
int canopen_sync_encode(canopen_msg_t *m, uint8_t counter);        /* counter 0 = no counter byte */
int canopen_sync_decode(const canopen_msg_t *m, uint8_t *counter); /* 0 when absent */

/* EMCY (CiA 301 7.2.7.3.1): COB-id 0x080 + node, 8 bytes: error code (u16, little-endian),
 * error register 0x1001 (u8), 5 manufacturer-specific bytes. Error code 0x0000 = error reset. */
typedef struct {
    uint8_t node_id;
    uint16_t error_code;
    uint8_t error_register;
    uint8_t manufacturer[5];
} canopen_emcy_t;

/* Error register 0x1001 bits (CiA 301 7.5.2.2). */
#define CANOPEN_ERR_REG_GENERIC 0x01u
#define CANOPEN_ERR_REG_CURRENT 0x02u
#define CANOPEN_ERR_REG_VOLTAGE 0x04u
#define CANOPEN_ERR_REG_TEMPERATURE 0x08u
#define CANOPEN_ERR_REG_COMMUNICATION 0x10u
#define CANOPEN_ERR_REG_PROFILE 0x20u
#define CANOPEN_ERR_REG_MANUFACTURER 0x80u

/* Emergency error codes used by hevlab (CiA 301 table 21 and CiA 402 annex). */
#define CANOPEN_EMCY_NO_ERROR 0x0000u
#define CANOPEN_EMCY_GENERIC 0x1000u
#define CANOPEN_EMCY_COMMUNICATION 0x8100u
#define CANOPEN_EMCY_HEARTBEAT 0x8130u  /* life guard or heartbeat error */
#define CANOPEN_EMCY_BUS_OFF 0x8140u    /* recovered from bus off */
#define CANOPEN_EMCY_PDO_LENGTH 0x8210u /* PDO not processed due to length error */
#define CANOPEN_EMCY_RPDO_TIMEOUT 0x8250u
#define CANOPEN_EMCY_OVERSPEED 0x8400u /* velocity speed controller (CiA 402: 0x8400) */

int canopen_emcy_encode(canopen_msg_t *m, const canopen_emcy_t *e);
int canopen_emcy_decode(const canopen_msg_t *m, canopen_emcy_t *e);

/* Little-endian field access in a message's data (bounds are the caller's: offset + size <= 8). */
void canopen_put_u16(uint8_t *p, uint16_t v);
void canopen_put_u32(uint8_t *p, uint32_t v);
uint16_t canopen_get_u16(const uint8_t *p);
uint32_t canopen_get_u32(const uint8_t *p);

#endif
