/* Reader of EDS and DCF files (CiA 306): a device's object dictionary as its file describes it
 * (objects, types, access, PDO mapping, default/parameter values, limits), and a DCF's node id. */
#ifndef CO_EDS_READ_H
#define CO_EDS_READ_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* AccessType of CiA 306 (rww: written by the network, readable; rwr: read by it). */
typedef enum {
    CO_EDS_RO,
    CO_EDS_WO,
    CO_EDS_RW,
    CO_EDS_RWR,
    CO_EDS_RWW,
    CO_EDS_CONST,
} co_eds_access_t;

#define CO_EDS_NAME_MAX 64u
#define CO_EDS_STRING_MAX 64u

/* A value as the file writes it: a number (or $NODEID + number), or a string's text. */
typedef struct {
    bool given;
    bool plus_node_id; /* "$NODEID+0x180": the number is added to the node id */
    int line;          /* where the file gives it */
    int64_t number;
    char text[CO_EDS_STRING_MAX + 1]; /* VISIBLE_STRING etc.: the raw text */
} co_eds_value_t;

/* One sub-object (a VAR, or sub-index 0 of an ARRAY/RECORD with its SubNumber). */
typedef struct {
    uint16_t index;
    uint8_t sub;
    uint8_t object_type; /* 0x7 VAR, 0x8 ARRAY, 0x9 RECORD (also 0x0, 0x2, 0x5, 0x6) */
    uint16_t data_type;  /* CiA 301 numbers: 0x0001 BOOLEAN .. 0x001B UNSIGNED64 */
    co_eds_access_t access;
    bool pdo_mapping;
    unsigned sub_number;                  /* ARRAY/RECORD: SubNumber */
    co_eds_value_t def, param, low, high; /* DefaultValue, ParameterValue (DCF), limits */
    char name[CO_EDS_NAME_MAX + 1];
    int line; /* of the section header */
    bool has_data_type, has_access, has_object_type, has_name;
    bool sub_section; /* read from [IIIIsubS] (an ARRAY/RECORD's [IIII] line is folded away) */
} co_eds_obj_t;

typedef struct {
    char path[256];
    co_eds_obj_t *obj; /* sorted by index, sub after co_eds_read */
    size_t count, cap;
    bool dcf;               /* [DeviceComissioning] was present */
    uint8_t node_id;        /* its NodeID (0 = none given) */
    uint32_t baudrate_kbps; /* its Baudrate (0 = none given) */
    char product_name[CO_EDS_NAME_MAX + 1];
    char vendor_name[CO_EDS_NAME_MAX + 1];
} co_eds_t;

/* Reads an EDS or DCF. 0, or -1 with "FILE:LINE: problem" (or "FILE: problem") in err: syntax,
 * an unknown ObjectType/DataType/AccessType, a number that is not one (decimal, 0x hex or 0
 * octal, $NODEID+...), a value outside its data type, an object listed in [MandatoryObjects],
 * [OptionalObjects] or [ManufacturerObjects] without its section, an ARRAY/RECORD whose
 * SubNumber does not match its sub-objects, a VAR without DataType or AccessType. */
int co_eds_read(const char *path, co_eds_t *out, char *err, size_t err_len);
void co_eds_free(co_eds_t *e);

const co_eds_obj_t *co_eds_find(const co_eds_t *e, uint16_t index, uint8_t sub);

/* Size in bits of a numeric data type (BOOLEAN 1, INTEGER8 8, ..., UNSIGNED32 32, REAL32 32,
 * 24/40/48/56/64-bit types); 0 for strings and domains. */
unsigned co_eds_type_bits(uint16_t data_type);
bool co_eds_type_signed(uint16_t data_type);

/* The value a node starts with: ParameterValue (a DCF's) if given, else DefaultValue; $NODEID
 * resolved with node_id. False when neither is given or it is not a number. */
bool co_eds_value(const co_eds_obj_t *o, uint8_t node_id, int64_t *out);

/* Readable / writable over the network (SDO, TPDO / RPDO). */
bool co_eds_readable(co_eds_access_t a);
bool co_eds_writable(co_eds_access_t a);

#endif
