/* CANopen PDO mapping (CiA 301 7.4.8): mapping entries, and packing mapped values into a PDO. */
#ifndef CANOPEN_PDO_H
#define CANOPEN_PDO_H

#include <stdint.h>

#include "common/link/canopen.h"

/* One mapping entry as the mapping objects 0x1600.. / 0x1A00.. hold it (u32): index << 16 |
 * sub-index << 8 | length in bits. hevlab maps whole bytes: 8, 16 or 32 bits. */
typedef struct {
    uint16_t index;
    uint8_t sub;
    uint8_t bits;
} canopen_pdo_entry_t;

#define CANOPEN_PDO_ENTRIES_MAX 8u

typedef struct {
    uint8_t count; /* sub-index 0 of the mapping object */
    canopen_pdo_entry_t entry[CANOPEN_PDO_ENTRIES_MAX];
} canopen_pdo_map_t;

/* Communication parameter objects (0x1400.. RPDO, 0x1800.. TPDO), sub-index 1: COB-id; bit 31
 * set = the PDO is not valid (disabled), bit 30 = no RTR. Sub-index 2: transmission type. */
#define CANOPEN_PDO_COB_INVALID 0x80000000u
#define CANOPEN_PDO_COB_NO_RTR 0x40000000u
#define CANOPEN_PDO_TT_SYNC 1u    /* synchronous, every SYNC (1..240: every n-th SYNC) */
#define CANOPEN_PDO_TT_EVENT 255u /* event-driven (device profile): RPDO acted on at once */
#define CANOPEN_OBJ_RPDO_COMM 0x1400u
#define CANOPEN_OBJ_RPDO_MAP 0x1600u
#define CANOPEN_OBJ_TPDO_COMM 0x1800u
#define CANOPEN_OBJ_TPDO_MAP 0x1A00u

uint32_t canopen_pdo_entry_pack(const canopen_pdo_entry_t *e);
/* CANOPEN_ERR_VALUE unless the length is 8, 16 or 32 bits and the index is not 0. */
int canopen_pdo_entry_unpack(uint32_t raw, canopen_pdo_entry_t *e);

/* Total length of a mapping in bytes (0..8), or CANOPEN_ERR_VALUE for more than 64 bits, more
 * than CANOPEN_PDO_ENTRIES_MAX entries, or an entry that is not 8/16/32 bits. */
int canopen_pdo_map_bytes(const canopen_pdo_map_t *map);

/* Packs raw values (one per entry, the low `bits` bits used, little-endian) into m->data and
 * sets m->dlc. CANOPEN_ERR_VALUE on an invalid map. */
int canopen_pdo_pack(const canopen_pdo_map_t *map, const uint32_t *values, canopen_msg_t *m);
/* Unpacks a received PDO: CANOPEN_ERR_LENGTH when m->dlc is shorter than the mapping (CiA 301:
 * such a PDO is not processed, EMCY 0x8210). Values are zero-extended: cast to int16_t etc. */
int canopen_pdo_unpack(const canopen_pdo_map_t *map, const canopen_msg_t *m, uint32_t *values);

#endif
