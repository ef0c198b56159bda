/* CANopen SDO frame layouts (CiA 301 7.2.4.3): expedited and segmented download/upload, abort. */
#ifndef CANOPEN_SDO_H
#define CANOPEN_SDO_H

#include <stdbool.h>
#include <stdint.h>

#include "common/link/canopen.h"

/* One SDO message, either direction. Client requests go to 0x600 + node, server responses come
 * from 0x580 + node; the command specifier's meaning depends on the direction. Block transfer
 * (ccs 5/6) is not supported: decoding it gives CANOPEN_ERR_VALUE (answer abort 0x05040001). */
typedef enum {
    CANOPEN_SDO_INIT_DOWNLOAD = 0, /* client: ccs 1; server reply: scs 3 */
    CANOPEN_SDO_DOWNLOAD_SEGMENT,  /* client: ccs 0; server reply: scs 1 */
    CANOPEN_SDO_INIT_UPLOAD,       /* client: ccs 2; server reply: scs 2 */
    CANOPEN_SDO_UPLOAD_SEGMENT,    /* client: ccs 3; server reply: scs 0 */
    CANOPEN_SDO_ABORT,             /* either: cs 4 */
} canopen_sdo_kind_t;

typedef struct {
    canopen_sdo_kind_t kind;
    bool from_server;
    uint16_t index; /* initiate and abort */
    uint8_t sub;
    bool expedited;      /* initiate with data: e = 1 */
    bool size_indicated; /* s = 1: size (segmented) or len (expedited) is meaningful */
    uint32_t size;       /* segmented initiate with s = 1: bytes to follow */
    bool toggle;         /* segments */
    bool last;           /* segments: c = 1, no more segments */
    uint8_t len;         /* data bytes: expedited 0..4, segment 0..7 */
    uint8_t data[7];
    uint32_t abort_code; /* CANOPEN_SDO_ABORT */
} canopen_sdo_t;

/* Encodes s as the message from (s->from_server) or to the server of node_id. */
int canopen_sdo_encode(canopen_msg_t *m, uint8_t node_id, const canopen_sdo_t *s);
/* Decodes an SDO message; from_server says which direction the COB-id came from. Every SDO
 * message is 8 bytes long (CANOPEN_ERR_LENGTH otherwise). */
int canopen_sdo_decode(const canopen_msg_t *m, bool from_server, canopen_sdo_t *s);

/* SDO abort codes (CiA 301 table 22). Their words are on the host (host/canopen/co_sdo_abort). */
#define CANOPEN_SDO_ABORT_TOGGLE 0x05030000u
#define CANOPEN_SDO_ABORT_TIMEOUT 0x05040000u
#define CANOPEN_SDO_ABORT_COMMAND 0x05040001u
#define CANOPEN_SDO_ABORT_OUT_OF_MEMORY 0x05040005u
#define CANOPEN_SDO_ABORT_UNSUPPORTED 0x06010000u
#define CANOPEN_SDO_ABORT_WRITE_ONLY 0x06010001u
#define CANOPEN_SDO_ABORT_READ_ONLY 0x06010002u
#define CANOPEN_SDO_ABORT_NO_OBJECT 0x06020000u
#define CANOPEN_SDO_ABORT_NOT_MAPPABLE 0x06040041u
#define CANOPEN_SDO_ABORT_PDO_LENGTH 0x06040042u
#define CANOPEN_SDO_ABORT_PARAM_INCOMPATIBLE 0x06040043u
#define CANOPEN_SDO_ABORT_HARDWARE 0x06060000u
#define CANOPEN_SDO_ABORT_TYPE_LENGTH 0x06070010u
#define CANOPEN_SDO_ABORT_TYPE_TOO_HIGH 0x06070012u
#define CANOPEN_SDO_ABORT_TYPE_TOO_LOW 0x06070013u
#define CANOPEN_SDO_ABORT_NO_SUB 0x06090011u
#define CANOPEN_SDO_ABORT_INVALID_VALUE 0x06090030u
#define CANOPEN_SDO_ABORT_VALUE_TOO_HIGH 0x06090031u
#define CANOPEN_SDO_ABORT_VALUE_TOO_LOW 0x06090032u
#define CANOPEN_SDO_ABORT_GENERAL 0x08000000u
#define CANOPEN_SDO_ABORT_STORE 0x08000020u
#define CANOPEN_SDO_ABORT_LOCAL_CONTROL 0x08000021u
#define CANOPEN_SDO_ABORT_DEVICE_STATE 0x08000022u

#endif
